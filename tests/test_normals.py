"""``noise.vertex_normals`` (the C kernel ``ps_vertex_normals``) against the
numpy computation it replaced: padded neighbourhoods of the operator's graph
and a batched ``np.linalg.eigh`` of their covariances (``noise._padded``,
``noise._normals``), on pymeshlab's sample meshes, reordered or not, with
fixed vertices; the sign rule; the errors."""

import numpy as np
import pytest
from conftest import created, load_sample

import pysmooth
from pysmooth.analysis import noise


def reference(L, Y):
    """The numpy normals (vertex order), the ratio of the two smaller
    principal variances, and which vertices have two neighbours or more."""
    kernel = L.kernel
    y = kernel.to_internal(np.ascontiguousarray(Y, dtype=np.float64))
    A = kernel.pattern()
    n = y.shape[0]
    rows = np.arange(n)
    cnt = np.diff(A.indptr)
    out = np.tile(np.array([0.0, 0.0, 1.0]), (n, 1))
    ratio = np.zeros(n)
    good = rows[cnt >= 2]
    order = good[np.argsort(cnt[good], kind="stable")]
    for chunk in np.array_split(order, max(1, order.size // 65536)):
        idx, mask, _ = noise._padded(A[chunk], int(cnt[chunk].max()))
        out[chunk], ratio[chunk] = noise._normals(y, idx, mask, chunk)
    ext = kernel.to_external
    return (
        ext(out),
        ext(np.ascontiguousarray(ratio[:, None]))[:, 0],
        ext(np.ascontiguousarray(cnt[:, None]))[:, 0] >= 2,
    )


def check_against_reference(L, Y):
    got = noise.vertex_normals(L, Y)
    # the internal-order variant holds the same rows, in the operator's order
    assert np.array_equal(L.kernel.to_external(noise.internal_vertex_normals(L, Y)), got)
    ref, ratio, good = reference(L, Y)
    assert got.shape == Y.shape
    # (0, 0, 1) rows: the same
    assert np.array_equal(got[~good], ref[~good])
    g = got[good]
    assert np.allclose(np.linalg.norm(g, axis=1), 1.0, rtol=0, atol=1e-14)
    # the sign: the largest-magnitude component positive
    assert np.all(g[np.arange(len(g)), np.argmax(np.abs(g), axis=1)] > 0)
    # up to sign, the reference's axis where it is well defined
    dot = np.abs((got * ref).sum(1))
    sel = good & (ratio < 0.5)
    assert sel.mean() > 0.5
    assert dot[sel].min() >= 1 - 1e-10
    return got, good


@pytest.mark.parametrize("reorder", [True, False])
@pytest.mark.parametrize(
    "name, level",
    [("bone.ply", 0.0), ("cow.obj", 0.0), ("bunny10k_textured.obj", 0.002), ("bunny.obj", 0.001)],
)
def test_normals_match_the_numpy_eigh(name, level, reorder):
    V, F = load_sample(name)[1:]
    rng = np.random.default_rng(7)
    X = V + level * np.linalg.norm(np.ptp(V, axis=0)) * rng.standard_normal(V.shape)
    L = pysmooth.Laplacian.from_mesh(V, F, reorder=reorder)
    assert L.kernel.reordered == reorder
    check_against_reference(L, X)


@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
def test_fixed_vertices_get_the_default(weights):
    """Fixed vertices' rows are empty: (0, 0, 1); their points still count
    as their neighbours' neighbours."""
    V, F = load_sample("bunny10k_textured.obj")[1:]
    fixed = np.zeros(len(V), bool)
    fixed[::7] = True
    L = pysmooth.Laplacian.from_mesh(V, F, weights=weights, fixed=fixed, reorder=True)
    got, good = check_against_reference(L, V)
    assert not good[fixed].any()
    assert np.array_equal(got[fixed], np.tile([0.0, 0.0, 1.0], (int(fixed.sum()), 1)))


def test_sphere_normals_are_radial():
    V, F = created("create_sphere", subdiv=4)[1:]
    L = pysmooth.Laplacian.from_mesh(V, F)
    N = noise.vertex_normals(L, V)
    r = V / np.linalg.norm(V, axis=1, keepdims=True)
    # a vertex and its one-ring are nearly symmetric about the radius
    assert np.abs((N * r).sum(1)).min() > 0.999
    # the same bits for the same points, whatever the memory they are in
    assert np.array_equal(noise.vertex_normals(L, np.asfortranarray(V)), N)


def test_errors():
    V, F = created("create_sphere", subdiv=2)[1:]
    L = pysmooth.Laplacian.from_mesh(V, F)
    X = V.copy()
    X[5, 1] = np.nan
    with pytest.raises(ValueError, match="vertex_normals"):
        noise.vertex_normals(L, X)
    with pytest.raises(ValueError, match="shape"):
        noise.vertex_normals(L, V[:, :2])
    with pytest.raises(ValueError, match="shape"):
        noise.vertex_normals(L, V[:-1])


def test_split_denoise_changes_only_by_rounding(monkeypatch):
    """The split gains of ``pysmooth.denoise`` read the normals: with the
    numpy ones they give the same result up to rounding."""
    V, F = load_sample("bone.ply")[1:]
    X = V + 0.002 * np.linalg.norm(np.ptp(V, axis=0)) * np.random.default_rng(1).standard_normal(V.shape)
    L = pysmooth.Laplacian.from_mesh(V, F)
    Y, sigma = pysmooth.denoise(L, X, split=True)

    def numpy_normals(L, Y, internal=False):
        k = L.kernel
        return k.to_internal(reference(L, k.to_external(Y) if internal else Y)[0])

    monkeypatch.setattr(noise, "internal_vertex_normals", numpy_normals)
    Yr, sigma_r = pysmooth.denoise(L, X, split=True)
    assert not np.array_equal(Y, Yr)  # the numpy normals were used
    assert np.abs(Y - Yr).max() < 1e-8 * np.abs(Yr).max()
    assert sigma == pytest.approx(sigma_r, rel=1e-12)
