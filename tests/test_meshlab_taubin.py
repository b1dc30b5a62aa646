"""boundary="meshlab" + taubin(lam, mu, steps) reproduces pymeshlab's
apply_coord_taubin_smoothing on real meshes, to 1e-9 of the bounding-box
diagonal (DESIGN.md section 3)."""
import numpy as np
import pytest

import pysmooth
from conftest import created, load_sample


def meshlab_taubin(ms, lam, mu, steps):
    ms.apply_coord_taubin_smoothing(lambda_=lam, mu=mu, stepsmoothnum=steps)
    return ms.current_mesh().vertex_matrix().copy()


def bbox_diagonal(V):
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def referenced(V, F):
    used = np.zeros(len(V), dtype=bool)
    used[F.ravel()] = True
    return used


@pytest.mark.parametrize("name", ["bunny.obj", "bunny10k_textured.obj", "rangemaps/face000.ply",
                                  "airplane.obj", "bone.ply", "cow.obj"])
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
