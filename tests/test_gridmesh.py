"""Grid surfaces <-> meshes, and range maps (real scans on a grid) as inputs."""

import os

import numpy as np
import pytest

pymeshlab = pytest.importorskip("pymeshlab")

from pysmooth.grids import gridmesh, metrics, wiener  # noqa: E402

FACE = os.path.join(os.path.dirname(pymeshlab.__file__), "tests", "sample_meshes", "rangemaps", "face000.ply")


def _face_mesh():
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(FACE)
    m = ms.current_mesh()
    # a copy: the MeshSet owns its meshes and frees them with itself
    return pymeshlab.Mesh(vertex_matrix=m.vertex_matrix(), face_matrix=m.face_matrix())


@pytest.fixture(scope="module")
def face():
    if not os.path.exists(FACE):
        pytest.skip("pymeshlab's sample range map is not installed")
    return gridmesh.load_rangemap(FACE), _face_mesh()


def test_ply_camera_is_read():
    if not os.path.exists(FACE):
        pytest.skip("no sample range map")
    cam = gridmesh.read_ply_camera(FACE)
    assert tuple(cam.viewport) == (640, 480)
    assert np.allclose(cam.axes @ cam.axes.T, np.eye(3))
    assert cam.focal > 0 and np.all(cam.pixel_size > 0)


def test_rangemap_grid_structure(face):
    g, m = face
    v = m.vertex_matrix()
    assert g.mask.sum() == m.vertex_number()
    assert g.residual < 0.15  # vertices sit on the lattice
    assert g.shape[0] * g.shape[1] <= 640 * 480
    # every sample is where its vertex is, and the grid positions of the valid
    # cells are the vertices, in the source's scan-line order
    np.testing.assert_array_equal(g.xyz[g.mask], v[g.index[g.mask]])
    assert np.all(np.diff(g.index[g.mask]) > 0)
    # each triangle of the scan joins grid neighbours: the recovered grid's
    # own triangulation contains every source face
    src = {tuple(f) for f in np.sort(m.face_matrix(), axis=1)}
    ours = {tuple(f) for f in np.sort(g.faces(), axis=1)}
    assert src <= ours and len(ours) - len(src) < 0.01 * len(src)
    # the fill rule: missing cells are the mean of their 4 neighbours
    miss = np.argwhere(~g.mask)
    i, j = miss[len(miss) // 2]
    nb = [
        g.xyz[a, b]
        for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1))
        if 0 <= a < g.shape[0] and 0 <= b < g.shape[1]
    ]
    np.testing.assert_allclose(g.xyz[i, j], np.mean(nb, axis=0), atol=1e-8)


def test_rangemap_round_trip(face):
    g, m = face
    back = g.to_mesh()
    np.testing.assert_array_equal(back.vertex_matrix(), m.vertex_matrix())
    np.testing.assert_array_equal(back.face_matrix(), m.face_matrix())
    again = gridmesh.rangemap_grid(back, camera=g.camera)
    np.testing.assert_array_equal(again.index, g.index)
    np.testing.assert_array_equal(again.xyz[g.mask], g.xyz[g.mask])
    own = g.to_mesh(faces="grid")
    assert own.face_number() >= m.face_number()


def test_wiener_fit_of_noisy_scan(face):
    g, _ = face
    rng = np.random.default_rng(42)
    clean = g.xyz
    for sigma in (0.6,):  # the scan itself carries ~0.18 of noise
        noisy = clean.copy()
        noisy[..., 2][g.mask] += sigma * rng.standard_normal(int(g.mask.sum()))
        noisy = gridmesh.fill_missing(noisy, g.mask)
        fit = wiener.fit(noisy, axes=(0, 1))
        before = metrics.l2_error(noisy[g.mask], clean[g.mask])
        after = metrics.l2_error(fit.fitted[g.mask], clean[g.mask])
        assert after < 0.7 * before
        mesh = g.to_mesh(fit.fitted)
        assert mesh.vertex_number() == g.mask.sum()


def test_heightfield_round_trip_with_holes():
    rng = np.random.default_rng(3)
    z = rng.standard_normal((13, 17))
    m = gridmesh.heightfield_to_mesh(z)
    v, f = m.vertex_matrix(), m.face_matrix()
    keep = np.ones(len(v), bool)
    keep[rng.choice(len(v), 40, replace=False)] = False
    keep[0] = keep[-1] = True
    g = gridmesh.rangemap_grid(v[keep])
    assert g.camera is None and g.shape == (13, 17)
    assert g.mask.sum() == keep.sum()
    np.testing.assert_array_equal(g.mask.ravel(), keep)
    np.testing.assert_array_equal(g.xyz[g.mask], v[keep])
    np.testing.assert_array_equal(g.height[g.mask], z.ravel()[keep])
    np.testing.assert_array_equal(g.vertices(), v[keep])
    # with no hole the grid's faces are those of heightfield_to_mesh
    full = gridmesh.rangemap_grid(m)
    assert {tuple(t) for t in np.sort(full.faces(), 1)} == {tuple(t) for t in np.sort(f, 1)}


def test_fill_missing_reproduces_harmonic_functions():
    # a linear function is harmonic: the fill recovers it exactly inside
    i, j = np.mgrid[0:20, 0:30]
    lin = (2.0 * i - 0.5 * j + 3.0)[..., None]
    mask = np.ones((20, 30), bool)
    mask[5:12, 8:20] = False
    filled = gridmesh.fill_missing(np.where(mask[..., None], lin, np.nan), mask)
    np.testing.assert_allclose(filled, lin, atol=1e-9)
    with pytest.raises(ValueError, match="no valid"):
        gridmesh.fill_missing(np.zeros((3, 3)), np.zeros((3, 3), bool))


def test_not_a_grid_is_rejected():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError):
        gridmesh.rangemap_grid(rng.standard_normal((200, 3)))
    with pytest.raises(ValueError, match="vertices"):
        gridmesh.rangemap_grid(np.zeros((2, 3)))


def test_cli_spline_fit_accepts_a_range_map(tmp_path, face):
    from pysmooth.cli import build_parser

    g, m = face
    parser = build_parser()
    out = tmp_path / "fit.ply"
    args = parser.parse_args(["spline-fit", FACE, str(out)])
    assert args.func(args) == 0
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(out))
    fitted = ms.current_mesh().vertex_matrix()
    assert ms.current_mesh().face_number() == m.face_number()
    assert fitted.shape == m.vertex_matrix().shape
    expect = wiener.fit(g.xyz, axes=(0, 1), boundary="mirror").fitted[g.mask]
    np.testing.assert_allclose(fitted[g.index[g.mask]], expect, atol=1e-4)
    args = parser.parse_args(["spline-fit", FACE, str(tmp_path / "c.npy"), "--mode", "interpolate"])
    assert args.func(args) == 0
    assert np.load(tmp_path / "c.npy").shape == g.xyz.shape
    np.save(tmp_path / "grid.npy", np.zeros((8, 8)))
    # a grid cannot become a mesh: the documented one-line error, exit 1
    from pysmooth.cli import main

    assert main(["spline-fit", str(tmp_path / "grid.npy"), str(out)]) == 1


def test_grid_faces_wrap_both_axes_is_closed():
    """wrap_u and wrap_v together give a torus: every edge in two faces, no
    boundary, each vertex of degree 6 (the regular triangulated grid)."""
    import pysmooth
    from pysmooth.grids.gridmesh import grid_faces

    n, m = 7, 5
    F = grid_faces(n, m, wrap_u=True, wrap_v=True)
    assert F.shape == (2 * n * m, 3)
    V = np.random.default_rng(0).random((n * m, 3))
    L = pysmooth.Laplacian.from_mesh(V, F)
    assert not L.boundary_vertices.any()
    assert np.all(np.diff(L.to_scipy().indptr) == 7)  # 6 neighbours + the diagonal
    open_grid = pysmooth.Laplacian.from_mesh(V, grid_faces(n, m, wrap_u=True))
    assert open_grid.boundary_vertices.sum() == 2 * n  # the two rims
