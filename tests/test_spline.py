"""B-spline interpolation against exact values (Table 1), the interpolation
conditions, and scipy (ndimage.spline_filter1d / map_coordinates,
interpolate.make_interp_spline) as oracles."""

from fractions import Fraction

import numpy as np
import pytest
from scipy import ndimage
from scipy.interpolate import make_interp_spline

from pysmooth.grids import spline as sp

# Table 1 of the paper, as printed
TABLE1 = {
    2: "2.0",
    3: "3.0",
    4: "4.8",
    5: "7.5",
    6: "11.803",
    7: "18.530",
    8: "29.112",
    9: "45.726",
    10: "71.828",
    11: "112.826",
    12: "177.226",
    13: "278.386",
}


def test_table1_within_one_unit_and_the_three_rounded_rows():
    off = []
    for n, printed in TABLE1.items():
        digits = len(printed.split(".")[1])
        unit = 10.0**-digits
        kappa = sp.condition_number(n)
        assert abs(kappa - float(printed)) <= unit * (1 + 1e-9), n
        if round(kappa, digits) != float(printed):
            off.append(n)
    # the paper's rows 7, 12, 13 are one unit off their correctly rounded value
    assert off == [7, 12, 13]
    assert sp.condition_number(6, exact=True) == Fraction(720, 61)
    assert sp.condition_number(7, exact=True) == Fraction(315, 17)


def test_symbol_samples_and_poles():
    assert sp.samples(3) == [Fraction(2, 3), Fraction(1, 6)]
    assert sp.samples(2) == [Fraction(3, 4), Fraction(1, 8)]
    f = np.linspace(-0.5, 0.5, 101)
    np.testing.assert_allclose(sp.symbol(3, f), (2 + np.cos(2 * np.pi * f)) / 3, rtol=1e-15)
    # the symbol is the spectrum of the integer samples
    for n in range(1, 10):
        s = [float(v) for v in sp.samples(n)]
        seq = np.zeros(64)
        seq[0] = s[0]
        for k in range(1, len(s)):
            seq[k] = seq[-k] = s[k]
        np.testing.assert_allclose(np.fft.fft(seq).real, sp.symbol(n, np.arange(64) / 64), atol=1e-15)
        assert sp.symbol(n, [0.0])[0] == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(sp.poles(3), [np.sqrt(3) - 2], rtol=1e-15)
    np.testing.assert_allclose(sp.poles(5), [-0.430575347099973, -0.0430962882032647], rtol=1e-13)


def interp_residual(c, f, degree, boundary, axes=None):
    back = sp.knot_values(c, degree=degree, boundary=boundary, ndim=c.ndim if axes is None else len(axes))
    return np.max(np.abs(back - f)) / np.max(np.abs(f))


@pytest.mark.parametrize("n", [100, 257, 1000])
@pytest.mark.parametrize("degree", range(1, 8))
@pytest.mark.parametrize("boundary", ["periodic", "mirror"])
def test_1d_reproduces_data_both_methods(n, degree, boundary):
    rng = np.random.default_rng(n * 10 + degree)
    f = rng.standard_normal(n)
    cf = sp.interpolate(f, degree=degree, boundary=boundary, method="fft")
    cr = sp.interpolate(f, degree=degree, boundary=boundary, method="recursive")
    assert interp_residual(cf, f, degree, boundary) < 1e-12
    assert interp_residual(cr, f, degree, boundary) < 1e-12
    assert np.max(np.abs(cf - cr)) <= 1e-12 * np.max(np.abs(cr))


@pytest.mark.parametrize("n", [5003, 65537])
@pytest.mark.parametrize("boundary", ["periodic", "mirror"])
def test_long_lines_recursive_in_pieces(n, boundary):
    """Lines long enough for the recursive prefilter to run each pole's
    recursion in independent pieces (each started from its truncated
    exact value): the data are reproduced, and the coefficients agree with
    the Fourier route and with scipy's spline_filter1d."""
    rng = np.random.default_rng(n)
    f = rng.standard_normal(n) + np.sin(np.arange(n) / 50.0)
    mode = {"periodic": "grid-wrap", "mirror": "mirror"}[boundary]
    for degree in (2, 3, 5, 7):
        cr = sp.interpolate(f, degree=degree, boundary=boundary, method="recursive")
        assert interp_residual(cr, f, degree, boundary) < 1e-12
        cf = sp.interpolate(f, degree=degree, boundary=boundary, method="fft")
        assert np.max(np.abs(cf - cr)) <= 1e-12 * np.max(np.abs(cr))
        if degree <= 5:
            ref = ndimage.spline_filter1d(f, order=degree, mode=mode)
            assert np.max(np.abs(cr - ref)) <= 1e-12 * np.max(np.abs(ref))


@pytest.mark.parametrize("degree", range(1, 8))
def test_2d_3d_reproduce_data(degree):
    rng = np.random.default_rng(degree)
    for shape in [(17, 19, 23), (32, 20)]:
        f = rng.standard_normal(shape)
        for boundary in ["periodic", "mirror", ("periodic", "mirror", "periodic")[: len(shape)]]:
            cf = sp.interpolate(f, degree=degree, boundary=boundary, method="fft")
            cr = sp.interpolate(f, degree=degree, boundary=boundary, method="recursive")
            assert interp_residual(cf, f, degree, boundary) < 1e-12
            assert interp_residual(cr, f, degree, boundary) < 1e-12
            assert np.max(np.abs(cf - cr)) <= 1e-12 * np.max(np.abs(cr))


@pytest.mark.parametrize("order", [2, 3, 4, 5])
def test_against_scipy_spline_filter(order):
    rng = np.random.default_rng(order)
    x = rng.standard_normal(101)
    img = rng.standard_normal((30, 41))
    for ours, mode in [("periodic", "grid-wrap"), ("mirror", "mirror")]:
        ref = ndimage.spline_filter1d(x, order=order, mode=mode)
        ref2 = ndimage.spline_filter(img, order=order, mode=mode)
        for method in ("fft", "recursive"):
            c = sp.interpolate(x, degree=order, boundary=ours, method=method)
            np.testing.assert_allclose(c, ref, rtol=0, atol=1e-10 * np.abs(ref).max())
            c2 = sp.interpolate(img, degree=order, boundary=ours, method=method)
            np.testing.assert_allclose(c2, ref2, rtol=0, atol=1e-10 * np.abs(ref2).max())
        # evaluation at random points agrees with map_coordinates on the same coefficients
        pts = rng.uniform(-5, 45, size=(2, 50))
        c2 = sp.interpolate(img, degree=order, boundary=ours)
        ref_v = ndimage.map_coordinates(c2, pts, order=order, mode=mode, prefilter=False)
        np.testing.assert_allclose(
            sp.evaluate(c2, pts.T, degree=order, boundary=ours), ref_v, atol=1e-10 * np.abs(ref_v).max()
        )


@pytest.mark.parametrize("degree", [1, 3, 5, 7])
def test_against_make_interp_spline_periodic(degree):
    rng = np.random.default_rng(degree)
    n = 60
    f = rng.standard_normal(n)
    ref = make_interp_spline(
        np.arange(n + 1), np.append(f, f[0]), k=degree, bc_type="periodic" if degree > 1 else None
    )
    u = rng.uniform(0, n, 200)
    for method in ("fft", "recursive"):
        c = sp.interpolate(f, degree=degree, boundary="periodic", method=method)
        np.testing.assert_allclose(sp.evaluate(c, u, degree=degree), ref(u), atol=1e-10)
    # a curve in the plane: trailing channel axis
    xy = rng.standard_normal((n, 2))
    ref2 = make_interp_spline(
        np.arange(n + 1), np.vstack([xy, xy[:1]]), k=degree, bc_type="periodic" if degree > 1 else None
    )
    c = sp.interpolate(xy, degree=degree, axes=0)
    np.testing.assert_allclose(sp.evaluate(c, u, degree=degree), ref2(u), atol=1e-10)


def test_open_end_multiplicity():
    step = np.r_[np.zeros(10), np.ones(10)]
    for m in (1, 2, 3):
        c = sp.interpolate(step, degree=3, boundary="open", end_multiplicity=m)
        assert c.shape == (20 + 2 * (m - 1),)
        back = sp.knot_values(c, degree=3, boundary="open", end_multiplicity=m)
        np.testing.assert_allclose(back, step, atol=1e-12)
    u = np.linspace(0, 19, 400)

    def overshoot_near_ends(m):
        c = sp.interpolate(step, degree=3, boundary="open", end_multiplicity=m)
        v = sp.evaluate(c, u, degree=3, boundary="open", end_multiplicity=m)
        ends = (u < 3) | (u > 16)
        return np.max(np.abs(v[ends] - np.round(v[ends])))

    # repeated end points damp the end oscillation of the periodic seam (Fig. 5)
    assert overshoot_near_ends(3) < overshoot_near_ends(2) < overshoot_near_ends(1)
    assert overshoot_near_ends(3) < 0.3 * overshoot_near_ends(1)


def test_resample_and_grid():
    n = 40
    t = np.arange(n) / n
    f = np.sin(2 * np.pi * t)
    c = sp.interpolate(f, degree=5)
    dense = sp.resample(c, 400, degree=5)
    np.testing.assert_allclose(dense, np.sin(2 * np.pi * np.arange(400) / 400), atol=1e-6)
    np.testing.assert_allclose(dense[::10], f, atol=1e-12)
    img = np.add.outer(np.linspace(0, 1, 12) ** 2, np.linspace(0, 2, 15))
    c2 = sp.interpolate(img, degree=3, boundary="mirror")
    r = sp.resample(c2, (23, 29), degree=3, boundary="mirror")
    assert r.shape == (23, 29)
    np.testing.assert_allclose(r[::2, ::2], img, atol=1e-12)
    pts = np.column_stack([np.linspace(0, 11, 9), np.linspace(0, 14, 9)])
    grid = sp.evaluate_grid(c2, [pts[:, 0], pts[:, 1]], degree=3, boundary="mirror")
    np.testing.assert_allclose(np.diag(grid), sp.evaluate(c2, pts, degree=3, boundary="mirror"), atol=1e-13)


def test_bad_input():
    with pytest.raises(ValueError, match="NaN"):
        sp.interpolate([1.0, np.nan, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match="empty"):
        sp.interpolate(np.zeros(0))
    with pytest.raises(ValueError, match="degree"):
        sp.interpolate(np.zeros(10), degree=0)
    with pytest.raises(ValueError, match="degree"):
        sp.interpolate(np.zeros(30), degree=16)
    with pytest.raises(TypeError):
        sp.interpolate(np.zeros(10), degree=2.5)
    with pytest.raises(ValueError, match="boundary"):
        sp.interpolate(np.zeros(10), boundary="reflect")
    with pytest.raises(ValueError, match="too short"):
        sp.interpolate(np.zeros(5), degree=5)
    with pytest.raises(ValueError, match="too short"):
        sp.interpolate(np.zeros((20, 3)), degree=3)
    with pytest.raises(ValueError, match="method"):
        sp.interpolate(np.zeros(10), method="matrix")
    with pytest.raises(ValueError, match="end_multiplicity"):
        sp.interpolate(np.zeros(10), boundary="open", end_multiplicity=0)
    with pytest.raises(ValueError, match="NaN"):
        sp.evaluate(np.zeros(10), [np.nan])
    with pytest.raises(ValueError, match="boundary"):
        sp.evaluate(np.zeros(10), [1.0], boundary="nearest")
    with pytest.raises(TypeError):
        sp.interpolate(np.zeros(10, complex))


# ------------------------------------------------------------ command line


def _cli(argv):
    from pysmooth.cli import main

    return main(argv)


def test_cli_spline_fit_and_warp(tmp_path):
    from pysmooth.cli import warp
    from pysmooth.grids import wiener

    rng = np.random.default_rng(0)
    grid = np.add.outer(np.sin(np.linspace(0, 3, 40)), np.cos(np.linspace(0, 2, 30)))
    noisy = grid + 0.05 * rng.standard_normal(grid.shape)
    np.save(tmp_path / "in.npy", noisy)
    assert _cli(["spline-fit", str(tmp_path / "in.npy"), str(tmp_path / "c.npy")]) == 0
    np.testing.assert_allclose(np.load(tmp_path / "c.npy"), wiener.fit(noisy).coeffs)
    assert (
        _cli(
            [
                "spline-fit",
                str(tmp_path / "in.npy"),
                str(tmp_path / "i.npy"),
                "--mode",
                "interpolate",
                "--boundary",
                "periodic",
                "--degree",
                "5",
            ]
        )
        == 0
    )
    np.testing.assert_allclose(np.load(tmp_path / "i.npy"), sp.interpolate(noisy, degree=5), atol=1e-12)
    # a bad value is the documented one-line error: "pysmooth: error: ...", exit 1
    assert _cli(["spline-fit", str(tmp_path / "in.npy"), str(tmp_path / "x.npy"), "--degree", "0"]) == 1
    # image warp: the identity grid leaves the image (nearly) unchanged
    img = np.clip(np.add.outer(np.linspace(0, 1, 48), np.linspace(0, 0.5, 64)), 0, 1)
    rgb = np.dstack([img, 1 - img, img**2])
    import matplotlib.image as mpimg

    mpimg.imsave(tmp_path / "img.png", rgb)
    ident = warp.warp_image(rgb, warp.preset_grid("identity", 6, 6, 48, 64))
    assert np.abs(ident - rgb).max() < 1e-12
    assert _cli(["warp", str(tmp_path / "img.png"), str(tmp_path / "w.png"), "--grid", "twist"]) == 0
    out = mpimg.imread(tmp_path / "w.png")
    assert out.shape[:2] == (48, 64)
    assert _cli(["warp", str(tmp_path / "img.png"), str(tmp_path / "w2.png"), "--grid", "nonsense"]) == 1
