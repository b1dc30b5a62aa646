"""Designs on their own: the paper's numbers, stability, composition."""

import warnings

import numpy as np
import pytest

from pysmooth import design as D


@pytest.mark.parametrize("lam,mu", [(0.3, -0.3093), (0.5, -0.5263), (0.7, -0.7527), (0.9, -0.9890)])
def test_fig5_pairs(lam, mu):
    """Fig. 5: at k_pb = 0.1 these lambdas give these mus."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", D.UnstableDesignWarning)  # 0.9 is beyond eq. (4.1)
        d = D.taubin(lam=lam, k_pb=0.1)
    assert d.mu == pytest.approx(mu, abs=5e-5)
    assert 1 / d.lam + 1 / d.mu == pytest.approx(0.1, abs=1e-12)


def test_eq41_limit_of_fig4():
    """Eq. (4.1) at k_pb = 0.09 puts the limit at lambda ~ 0.70 (Fig. 4 C)."""
    lim = D.taubin_limit_lambda(0.09)
    assert lim == pytest.approx(0.70, abs=0.005)
    paper = (-0.09 + np.sqrt((2 - 0.09) ** 2 + 4)) / (2 * (2 - 0.09))
    assert lim == pytest.approx(paper, rel=1e-14)
    # at the limit f(2) = -1 exactly, the edge of stability
    d = D.taubin(lam=lim, k_pb=0.09, steps=1)
    assert d.response(2.0) == pytest.approx(-1.0, abs=1e-12)


def test_instability_warns_only_past_the_limit():
    with warnings.catch_warnings():
        warnings.simplefilter("error", D.UnstableDesignWarning)
        D.taubin(lam=0.5, k_pb=0.09)  # Fig. 4 A: stable
        D.taubin(lam=0.6, k_pb=0.09)  # Fig. 4 B: stable
    with pytest.warns(D.UnstableDesignWarning, match="eq. 4.1"):
        D.taubin(lam=0.8, k_pb=0.09)  # Fig. 4 D: unstable
    # on a smaller spectrum the same lambda is fine (section 4)
    with warnings.catch_warnings():
        warnings.simplefilter("error", D.UnstableDesignWarning)
        D.taubin(lam=0.8, k_pb=0.09, kmax=1.5)


def test_taubin_parameters():
    d = D.taubin(lam=0.5, mu=-0.53, steps=10)
    assert d.degree == 20
    k = np.linspace(0, 2, 101)
    assert np.allclose(d.response(k), ((1 - 0.5 * k) * (1 + 0.53 * k)) ** 10)
    assert D.taubin(mu=-0.53, k_pb=d.k_pb).lam == pytest.approx(0.5)
    with pytest.raises(ValueError, match="exactly two"):
        D.taubin(lam=0.5)
    with pytest.raises(ValueError, match="exactly two"):
        D.taubin(lam=0.5, mu=-0.53, k_pb=0.1)
    with pytest.raises(ValueError, match="0 < lam < -mu"):
        D.taubin(lam=0.6, mu=-0.5)
    with pytest.raises(ValueError, match="outside"):
        D.taubin(lam=0.1, k_pb=3.0, kmax=2.0)
    with pytest.raises(ValueError):
        D.taubin(lam=-0.5, mu=-0.53)
    with pytest.raises(ValueError):
        D.taubin(lam=0.5, mu=-0.53, steps=-1)


def test_schedule_like_fig5():
    """Small lambda first, then larger at the same k_pb: the schedule is a
    low-pass with the same pass-band and fewer mat-vecs than plain lambda=0.3."""
    slow = D.taubin(lam=0.3, k_pb=0.1, steps=60)
    sched = D.taubin_schedule(k_pb=0.1, lams=[0.3, 0.5, 0.7], steps=[4, 6, 6])
    assert sched.degree < slow.degree
    assert sched.response(0.1) == pytest.approx(1.0, abs=1e-12)
    k = np.linspace(0.1, 2, 500)
    assert np.max(np.abs(sched.response(k))) <= 1.0
    assert abs(sched.response(1.0)) < abs(slow.response(1.0))  # sharper with a quarter of the work


def test_window_design_properties():
    for window in D.WINDOWS:
        for interval in ("spectrum", "paper"):
            d = D.window(k_pb=0.1, degree=20, window=window, sigma="auto", interval=interval)
            assert d.response(0.0) == pytest.approx(1.0, abs=1e-14)
            assert d.response(0.1) == pytest.approx(1.0, abs=1e-10)
            assert d.degree == 20
            assert d.kmax == (4.0 if interval == "paper" else 2.0)
    # the paper's variable T_n(1 - k/2) is reproduced exactly
    d = D.window(k_pb=0.1, degree=10, window="rectangular", interval="paper", normalize=False, sigma=0.0)
    theta = np.arccos(1 - 0.1 / 2)
    k = np.linspace(0, 2, 7)
    ref = theta / np.pi + sum(
        2 * np.sin(n * theta) / (n * np.pi) * np.cos(n * np.arccos(1 - k / 2)) for n in range(1, 11)
    )
    assert np.allclose(d.response(k), ref, atol=1e-13)
    # power iterates the filter
    p = D.window(k_pb=0.1, degree=10, power=3, sigma=0.0)
    assert p.degree == 30
    assert np.allclose(p.response(k), D.window(k_pb=0.1, degree=10, sigma=0.0).response(k) ** 3)


def test_spectrum_interval_is_sharper_than_the_papers():
    """docs/design.md, "the paper's Chebyshev variable": mapping [0, 2] instead of [0, 4] gives a sharper filter
    for the same degree: the stop band (|f| < 1 %) starts at a lower k."""
    k = np.linspace(0.0, 2.0, 20001)

    def stop_band_start(d):
        loud = np.nonzero(np.abs(d.response(k)) > 0.01)[0]
        return k[min(loud[-1] + 1, k.size - 1)]

    for window in ("hanning", "hamming", "blackman"):
        for sigma in (0.0, "auto"):
            a = D.window(k_pb=0.1, degree=20, window=window, sigma=sigma)
            b = D.window(k_pb=0.1, degree=20, window=window, sigma=sigma, interval="paper")
            assert stop_band_start(a) < 0.9 * stop_band_start(b)


def test_bandpass_and_highpass():
    lo = D.window(k_pb=0.3, degree=40, sigma=0.0)
    hi = D.window(k_pb=0.8, degree=40, sigma=0.0)
    bp = D.bandpass(k_low=0.3, k_high=0.8, degree=40)
    k = np.linspace(0, 2, 50)
    assert np.allclose(bp.response(k), hi.response(k) - lo.response(k), atol=1e-13)
    assert bp.response(0.0) == pytest.approx(0.0, abs=1e-14)
    assert bp.response(0.55) == pytest.approx(1.0, abs=0.02)
    hp = D.highpass(k_pb=0.3, degree=40)
    assert np.allclose(hp.response(k), 1 - lo.response(k), atol=1e-13)
    with pytest.raises(ValueError):
        D.bandpass(k_low=0.8, k_high=0.3, degree=10)


def test_composition():
    a = D.taubin(lam=0.5, mu=-0.53, steps=3)
    b = D.window(k_pb=0.2, degree=8, sigma=0.0)
    c = a * b
    assert c.degree == a.degree + b.degree
    k = np.linspace(0, 2, 33)
    assert np.allclose(c.response(k), a.response(k) * b.response(k))
    first, second = c.stages()  # b runs first; the stages keep their own (sub)classes
    assert isinstance(first, D.ChebyshevDesign) and isinstance(second, D.ProductDesign)
    assert len((c * c).stages()) == 4


def test_bad_design_arguments():
    with pytest.raises(ValueError, match="window"):
        D.window(k_pb=0.1, degree=10, window="kaiser", sigma=0.0)
    with pytest.raises(ValueError, match="degree"):
        D.window(k_pb=0.1, degree=-1, sigma=0.0)
    with pytest.raises(TypeError):
        D.window(k_pb=0.1, degree=2.5, sigma=0.0)
    with pytest.raises(ValueError, match="outside"):
        D.window(k_pb=2.5, degree=10, sigma=0.0)
    with pytest.raises(ValueError):
        D.window(k_pb=0.0, degree=10, sigma=0.0)
    with pytest.raises(ValueError, match="interval"):
        D.window(k_pb=0.1, degree=10, interval="other", sigma=0.0)
    with pytest.raises(ValueError, match="sigma"):
        D.window(k_pb=0.1, degree=10, sigma="best")


def test_one_default_for_window_sigma_everywhere():
    """window's sigma defaults to "auto" in Python, on the command line and in
    the pymeshlab filter, so the same words give the same filter and k_pb is
    where the response is 1."""
    import inspect

    from pysmooth.cli import build_parser
    from pysmooth.meshlab import apply_coord_chebyshev_smoothing

    d = D.window(k_pb=0.1, degree=20)
    assert d.sigma > 0 and abs(float(d.response(0.1)) - 1.0) < 1e-12
    assert inspect.signature(D.window).parameters["sigma"].default == "auto"
    assert inspect.signature(apply_coord_chebyshev_smoothing).parameters["sigma"].default == "auto"
    args = build_parser().parse_args(["design", "--filter", "window"])
    assert args.sigma == "auto"
    plain = D.window(k_pb=0.1, degree=20, sigma=0.0)
    assert abs(float(plain.response(0.1)) - 0.5) < 0.05  # the paper's series: about 1/2 at k_pb


def test_designs_plot_and_show_themselves_in_notebooks(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    d = D.window(k_pb=0.1, degree=20)
    ax = d.plot()
    line = ax.get_lines()[0]
    assert np.allclose(line.get_ydata(), d.response(line.get_xdata()))
    assert any(t.get_text() == "k_pb" for t in ax.texts)
    ax.figure.savefig(tmp_path / "tf.png")
    html = d._repr_html_()
    assert "WindowDesign" in html and "degree" in html and "20" in html
    s = d.summary()
    assert s["degree"] == 20 and abs(s["f(k_pb)"] - 1) < 1e-12
    from pysmooth import Laplacian

    L = Laplacian.from_edges(3, [[0, 1], [1, 2]])
    assert "<table>" in L._repr_html_() and "vertices" in L._repr_html_()
