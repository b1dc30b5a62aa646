"""The grid commands' outputs (``spline-fit``, ``warp``) and ``spectrum
--plot``, through the real command line in a subprocess: every output path
is checked before the work with the one-line errors of the other commands
(docs/files.md), outputs are written atomically (renamed into place: a
hard link to the old file keeps the old bytes, no temporary is left), an
input is never overwritten without ``--force``.

The written values are checked against scipy (``ndimage.spline_filter``
gives the cubic B-spline coefficients of the same mirror boundary) and
against the grid the range map was made from.
"""

import os

import numpy as np
import pytest
from conftest import run_cli

from pysmooth import files
from pysmooth.grids import gridmesh

pymeshlab = pytest.importorskip("pymeshlab")
mpimg = pytest.importorskip("matplotlib.image")
ndimage = pytest.importorskip("scipy.ndimage")


def one_error_line(err):
    line = err.strip()
    assert line.startswith("pysmooth: error: ") and "\n" not in line, err
    assert "Traceback" not in line and "Errno" not in line, err
    return line


def temporaries(folder):
    return [n for n in os.listdir(folder) if n.startswith(files.TEMP_PREFIX)]


@pytest.fixture
def inputs(tmp_path):
    """A noisy grid (.npy), an RGB image (.png), a warp grid (.npy) and a
    small range-map mesh (.ply, a height field with a hole) in tmp_path."""
    rng = np.random.default_rng(0)
    i, j = np.mgrid[0:24, 0:32]
    grid = np.sin(i / 5.0) + np.cos(j / 7.0) + 0.05 * rng.standard_normal(i.shape)
    np.save(tmp_path / "in.npy", grid)
    img = np.dstack([i / 23.0, j / 31.0, (i * j) / (23.0 * 31.0)])
    mpimg.imsave(tmp_path / "img.png", img)
    gy, gx = np.meshgrid(np.linspace(0, 23, 4), np.linspace(0, 31, 4), indexing="ij")
    np.save(tmp_path / "warp.npy", np.stack([gy, gx], axis=-1))  # the identity grid
    z = 0.3 * np.sin(i[:16, :20] / 4.0) * np.cos(j[:16, :20] / 5.0)
    m = gridmesh.heightfield_to_mesh(z)
    V, F = m.vertex_matrix(), m.face_matrix()
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V, face_matrix=F))
    ms.save_current_mesh(str(tmp_path / "range.ply"))
    return tmp_path


# ------------------------------------------------------------ fail fast
@pytest.mark.parametrize(
    "args, named",
    [
        (("spline-fit", "{tmp}/in.npy", "{tmp}/missing/c.npy"), "missing/c.npy"),
        (("spline-fit", "{tmp}/in.npy", "{tmp}/missing/v.png"), "missing/v.png"),
        (("spline-fit", "{tmp}/range.ply", "{tmp}/missing/fit.ply"), "missing/fit.ply"),
        (("spline-fit", "{tmp}/in.npy", "/proc/x.npy"), "/proc/x.npy"),
        (("spline-fit", "{tmp}/in.npy", "{tmp}/c.txt"), "c.txt"),
        (("spline-fit", "{tmp}/in.npy", "{tmp}/fit.ply"), "fit.ply"),  # a grid cannot become a mesh
        (("warp", "{tmp}/img.png", "{tmp}/missing/w.png"), "missing/w.png"),
        (("warp", "{tmp}/img.png", "{tmp}/missing/w.npy", "--grid", "{tmp}/warp.npy"), "missing/w.npy"),
        (("warp", "{tmp}/img.png", "/proc/x.png"), "/proc/x.png"),
        (("warp", "{tmp}/img.png", "{tmp}/w.ply"), "w.ply"),
        (("spectrum", "{tmp}/range.ply", "--plot", "{tmp}/missing/s.png"), "missing/s.png"),
    ],
    ids=[
        "spline-npy",
        "spline-png",
        "spline-mesh",
        "spline-proc",
        "spline-unknown-format",
        "spline-grid-to-mesh",
        "warp-png",
        "warp-npy",
        "warp-proc",
        "warp-unknown-format",
        "spectrum-plot",
    ],
)
def test_bad_output_fails_fast_with_one_line_and_leaves_nothing(inputs, args, named):
    before = sorted(os.listdir(inputs))
    code, out, err = run_cli(*(a.format(tmp=inputs) for a in args))
    assert code == 1, (out, err)
    line = one_error_line(err)
    assert line.startswith("pysmooth: error: cannot write ") and named in line, line
    assert out == ""  # nothing was computed (no noise estimate, no summary)
    assert sorted(os.listdir(inputs)) == before  # no output, no temporary, no folder made
    assert not os.path.exists("/proc/x.npy") and not os.path.exists("/proc/x.png")


@pytest.mark.parametrize(
    "args",
    [
        ("spline-fit", "{tmp}/nothing.npy", "{tmp}/missing/c.npy"),
        ("spline-fit", "{tmp}/nothing.ply", "{tmp}/missing/c.ply"),
        ("warp", "{tmp}/nothing.png", "{tmp}/missing/w.png", "--grid", "{tmp}/nothing.npy"),
    ],
    ids=["spline-grid", "spline-mesh", "warp"],
)
def test_output_is_checked_before_the_input_is_read(tmp_path, args):
    code, _, err = run_cli(*(a.format(tmp=tmp_path) for a in args))
    assert code == 1
    assert "does not exist" in one_error_line(err) and "missing/" in err


@pytest.mark.parametrize(
    "args, named",
    [
        (("spline-fit", "{tmp}/nothing.npy", "{tmp}/c.npy"), "no such file: "),
        (("spline-fit", "{tmp}/nothing.ply", "{tmp}/c.ply"), "no such mesh file: "),
        (("warp", "{tmp}/nothing.png", "{tmp}/w.png"), "no such file: "),
        (("warp", "{tmp}/img.png", "{tmp}/w.png", "--grid", "{tmp}/nothing.npy"), "no such file: "),
        (("spline-fit", "{tmp}/in.npy", "{tmp}/c.npy", "--mode", "lowpass"), "--mode lowpass needs --cutoff"),
        (("warp", "{tmp}/img.png", "{tmp}/w.png", "--grid", "spiral"), "unknown warp grid 'spiral'"),
    ],
    ids=["grid", "mesh", "image", "warp-grid", "lowpass-cutoff", "warp-preset"],
)
def test_bad_input_or_option_is_one_line_and_writes_nothing(inputs, args, named):
    before = sorted(os.listdir(inputs))
    code, _, err = run_cli(*(a.format(tmp=inputs) for a in args))
    assert code == 1
    assert named in one_error_line(err)
    assert sorted(os.listdir(inputs)) == before


# ------------------------------------------------------------ normal runs
def replaced_atomically(path, run):
    """Run ``run()`` (which rewrites ``path``) with a hard link to the old
    ``path`` beside it: an atomic write renames a new file into place, so
    the link keeps the old bytes; a write in place would change both."""
    old = path.read_bytes()
    link = path.parent / "old-link"
    os.link(path, link)
    run()
    assert link.read_bytes() == old
    assert not os.path.samefile(link, path)
    assert temporaries(path.parent) == []
    link.unlink()
    return path


def test_spline_fit_npy_matches_scipy_and_is_replaced_atomically(inputs):
    data = np.load(inputs / "in.npy")
    out = inputs / "c.npy"
    np.save(out, np.zeros(3))  # an earlier output

    def fit():
        code, _, err = run_cli("spline-fit", inputs / "in.npy", out, "--mode", "interpolate")
        assert code == 0, err

    replaced_atomically(out, fit)
    coeffs = np.load(out)
    np.testing.assert_allclose(coeffs, ndimage.spline_filter(data, order=3, mode="mirror"), atol=1e-12)
    # the spline through the coefficients passes through the data
    back = ndimage.map_coordinates(coeffs, np.indices(data.shape), order=3, mode="mirror", prefilter=False)
    np.testing.assert_allclose(back, data, atol=1e-12)


def test_spline_fit_png_values_written_atomically(inputs):
    out = inputs / "v.png"
    mpimg.imsave(out, np.zeros((2, 2)))

    def fit():
        code, _, err = run_cli("spline-fit", inputs / "img.png", out, "--mode", "interpolate")
        assert code == 0, err

    replaced_atomically(out, fit)
    back = mpimg.imread(out)  # the interpolated values are the image itself
    np.testing.assert_allclose(back[..., :3], mpimg.imread(inputs / "img.png")[..., :3], atol=1 / 255)


def test_spline_fit_range_map_mesh_written_atomically(inputs):
    out = inputs / "fit.ply"
    src = pymeshlab.MeshSet()
    src.load_new_mesh(str(inputs / "range.ply"))
    V, F = src.current_mesh().vertex_matrix(), src.current_mesh().face_matrix()
    src.save_current_mesh(str(out))  # an earlier output

    def fit():
        code, out_text, err = run_cli("spline-fit", inputs / "range.ply", out, "--mode", "interpolate")
        assert code == 0, err
        assert "range map: 16 x 20 grid" in out_text

    replaced_atomically(out, fit)
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(out))
    m = ms.current_mesh()
    assert m.face_number() == len(F)
    # interpolation: the fitted surface passes through the scan's samples
    np.testing.assert_allclose(m.vertex_matrix(), V, atol=1e-6)


def test_warp_identity_grid_reproduces_the_image_atomically(inputs):
    out = inputs / "w.npy"
    np.save(out, np.zeros(3))

    def warp():
        code, _, err = run_cli("warp", inputs / "img.png", out, "--grid", inputs / "warp.npy")
        assert code == 0, err

    replaced_atomically(out, warp)
    img = mpimg.imread(inputs / "img.png").astype(np.float64)
    np.testing.assert_allclose(np.load(out), img, atol=1e-10)
    code, _, err = run_cli("warp", inputs / "img.png", inputs / "w.png", "--grid", "twist")
    assert code == 0, err
    assert mpimg.imread(inputs / "w.png").shape[:2] == img.shape[:2]
    assert temporaries(inputs) == []


def test_spectrum_plot_written_atomically(inputs):
    out = inputs / "s.png"
    mpimg.imsave(out, np.zeros((2, 2)))

    def spectrum():
        code, _, err = run_cli("spectrum", inputs / "range.ply", "--plot", out, "--bands", "4", "-q")
        assert code == 0, err

    replaced_atomically(out, spectrum)
    assert mpimg.imread(out).shape[0] > 100  # a real figure, not the 2 x 2 placeholder


# ------------------------------------------------------------ the input is kept
@pytest.mark.parametrize(
    "args, victim",
    [
        (("spline-fit", "{tmp}/in.npy", "{tmp}/in.npy"), "in.npy"),
        (("spline-fit", "{tmp}/img.png", "{tmp}/img.png"), "img.png"),
        (("spline-fit", "{tmp}/range.ply", "{tmp}/range.ply"), "range.ply"),
        (("spline-fit", "{tmp}/in.npy", "{tmp}/link.npy"), "in.npy"),  # a symbolic link to the input
        (("warp", "{tmp}/img.png", "{tmp}/img.png"), "img.png"),
        (("warp", "{tmp}/img.png", "{tmp}/warp.npy", "--grid", "{tmp}/warp.npy"), "warp.npy"),
    ],
    ids=["spline-npy", "spline-png", "spline-mesh", "spline-symlink", "warp-image", "warp-grid"],
)
def test_input_is_not_overwritten_without_force(inputs, args, victim):
    os.symlink(inputs / "in.npy", inputs / "link.npy")
    old = (inputs / victim).read_bytes()
    argv = [a.format(tmp=inputs) for a in args]
    code, out, err = run_cli(*argv)
    assert code == 1, (out, err)
    assert "refusing to overwrite the input file" in one_error_line(err) and "--force" in err
    assert (inputs / victim).read_bytes() == old
    assert temporaries(inputs) == []


def test_force_overwrites_the_input(inputs):
    data = np.load(inputs / "in.npy")
    code, _, err = run_cli(
        "spline-fit", inputs / "in.npy", inputs / "in.npy", "--mode", "interpolate", "--force"
    )
    assert code == 0, err
    np.testing.assert_allclose(
        np.load(inputs / "in.npy"), ndimage.spline_filter(data, order=3, mode="mirror"), atol=1e-12
    )
    assert temporaries(inputs) == []
