"""boundary="meshlab" + taubin(lam, mu, steps) reproduces pymeshlab's
apply_coord_taubin_smoothing on real meshes, to 1e-9 of the bounding-box
diagonal (docs/design.md, "MeshLab's Taubin")."""

import numpy as np
import pytest
from conftest import created, load_sample

import pysmooth


def meshlab_taubin(ms, lam, mu, steps):
    ms.apply_coord_taubin_smoothing(lambda_=lam, mu=mu, stepsmoothnum=steps)
    return ms.current_mesh().vertex_matrix().copy()


def bbox_diagonal(V):
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def referenced(V, F):
    used = np.zeros(len(V), dtype=bool)
    used[F.ravel()] = True
    return used


@pytest.mark.parametrize(
    "name",
    ["bunny.obj", "bunny10k_textured.obj", "rangemaps/face000.ply", "airplane.obj", "bone.ply", "cow.obj"],
)
def test_matches_pymeshlab(name):
    ms, V, F = load_sample(name)
    lam, mu, steps = 0.5, -0.53, 10
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    got = pysmooth.filter(L, V, pysmooth.taubin(lam=lam, mu=mu, steps=steps))
    want = meshlab_taubin(ms, lam, mu, steps)
    err = np.abs(got - want).max() / bbox_diagonal(V)
    assert err < 1e-9, err
    moved = np.abs(want - V).max() / bbox_diagonal(V)
    assert moved > 1e-5  # the filter really did something we reproduced
    # vertices no face uses never move, in MeshLab and here
    assert np.array_equal(got[~referenced(V, F)], V[~referenced(V, F)])


def test_boundary_rule_is_what_matters():
    """On an open scan the plain graph rule does not match MeshLab, the
    MeshLab rule does: the test above is sensitive to the boundary rule."""
    ms, V, F = load_sample("bunny10k_textured.obj")
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    assert L.boundary_vertices.any() and L.mass is None
    d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=5)
    want = meshlab_taubin(ms, 0.5, -0.53, 5)
    plain = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F), V, d)
    assert np.abs(plain - want).max() / bbox_diagonal(V) > 1e-6


def test_float32_rounding_of_lambda_mu_matters():
    """MeshLab rounds lambda and mu to float32; without that rounding the
    result differs by more than the tolerance."""
    ms, V, F = created("create_sphere", subdiv=4)
    V = V + np.random.default_rng(3).normal(scale=0.01, size=V.shape)
    m = ms.current_mesh()
    import pymeshlab

    ms2 = pymeshlab.MeshSet()
    ms2.add_mesh(pymeshlab.Mesh(V, m.face_matrix()))
    lam, mu, steps = 0.63, -0.6701, 50
    want = meshlab_taubin(ms2, lam, mu, steps)
    L = pysmooth.Laplacian.from_mesh(V, m.face_matrix(), boundary="meshlab")
    got = pysmooth.filter(L, V, pysmooth.taubin(lam=lam, mu=mu, steps=steps))
    assert np.abs(got - want).max() / bbox_diagonal(V) < 1e-9
    L64 = pysmooth.Laplacian.from_mesh(V, m.face_matrix(), boundary="graph")
    unrounded = pysmooth.filter(L64, V, pysmooth.taubin(lam=lam, mu=mu, steps=steps))
    assert np.abs(unrounded - want).max() / bbox_diagonal(V) > 1e-9


def _meshlab_on_arrays(V, F, lam, mu, steps):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V, F))
    return meshlab_taubin(ms, lam, mu, steps)


def test_non_manifold_and_duplicate_faces_match_pymeshlab():
    """Edges in three faces count as interior (once per face); a duplicated
    face makes its edges interior; a fan sharing one vertex (non-manifold
    vertex) works: all as VCG does."""
    rng = np.random.default_rng(7)
    _, V, F = created("create_sphere", subdiv=2)
    V = V + rng.normal(scale=0.02, size=V.shape)
    # a fin: three extra vertices each making a triangle on edge F[0][0:2]
    a, b = F[0][0], F[0][1]
    extra = V[[a, b]].mean(axis=0) + rng.normal(scale=0.3, size=(3, 3))
    V2 = np.vstack([V, extra])
    n = len(V)
    fins = np.array([[a, b, n], [b, a, n + 1], [a, b, n + 2]])
    dup = F[5:6]
    # an open flap hanging off one vertex only (non-manifold vertex)
    flap = np.array([[F[10][0], n + 1, n + 2]])
    F2 = np.vstack([F, fins, dup, flap]).astype(np.int32)
    want = _meshlab_on_arrays(V2, F2, 0.5, -0.53, 7)
    L = pysmooth.Laplacian.from_mesh(V2, F2, boundary="meshlab")
    got = pysmooth.filter(L, V2, pysmooth.taubin(lam=0.5, mu=-0.53, steps=7))
    assert np.abs(got - want).max() / bbox_diagonal(V2) < 1e-9
    assert L._val is not None  # the fin edge has multiplicity 3 + 2: non-uniform rows


def test_polygon_free_open_strip_matches_pymeshlab():
    """A strip of triangles: every vertex on the boundary, only boundary
    edges averaged ((P + Pa + Pb) / 3 rule), corners with two neighbours."""
    xs = np.arange(6, dtype=float)
    V = np.array([[x, y, 0.1 * np.sin(3 * x + y)] for y in (0.0, 1.0) for x in xs])
    F = []
    for i in range(5):
        F += [[i, i + 1, 6 + i], [i + 1, 7 + i, 6 + i]]
    F = np.array(F, dtype=np.int32)
    want = _meshlab_on_arrays(V, F, 0.6, -0.62, 4)
    got = pysmooth.filter(
        pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab"), V, pysmooth.taubin(lam=0.6, mu=-0.62, steps=4)
    )
    assert np.abs(got - want).max() / bbox_diagonal(V) < 1e-9
