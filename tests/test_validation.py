"""Bad input gives a clear ValueError / TypeError naming the problem and
changes nothing."""

import numpy as np
import pytest

import pysmooth
from pysmooth import design as D


@pytest.fixture
def tet():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    F = np.array([[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]])
    return V, F


def test_bad_vertices(tet):
    V, F = tet
    bad = V.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="NaN or infinite.*vertex 2"):
        pysmooth.Laplacian.from_mesh(bad, F)
    bad[2, 1] = np.inf
    with pytest.raises(ValueError, match="NaN or infinite"):
        pysmooth.Laplacian.from_mesh(bad, F)
    with pytest.raises(ValueError, match=r"shape \(n, 3\)"):
        pysmooth.Laplacian.from_mesh(V[:, :2], F)
    with pytest.raises(ValueError, match="empty"):
        pysmooth.Laplacian.from_mesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
    with pytest.raises(TypeError, match="numeric"):
        pysmooth.Laplacian.from_mesh(np.array([["a", "b", "c"]]), F)


def test_bad_faces(tet):
    V, F = tet
    with pytest.raises(ValueError, match="index 4, but there are only 4"):
        pysmooth.Laplacian.from_mesh(V, F + 1)
    with pytest.raises(ValueError, match="negative"):
        pysmooth.Laplacian.from_mesh(V, F - 1)
    with pytest.raises(TypeError, match="integer"):
        pysmooth.Laplacian.from_mesh(V, F + 0.5)
    with pytest.raises(ValueError, match="shape"):
        pysmooth.Laplacian.from_mesh(V, F.ravel())
    with pytest.raises(ValueError, match="triangle"):
        pysmooth.Laplacian.from_mesh(V, [[0, 1, 2, 3]], weights="cotangent")
    with pytest.raises(ValueError, match="weights"):
        pysmooth.Laplacian.from_mesh(V, F, weights="mean")
    with pytest.raises(ValueError, match="boundary"):
        pysmooth.Laplacian.from_mesh(V, F, boundary="open")
    with pytest.raises(ValueError, match="meshlab"):
        pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab", weights="cotangent")
    with pytest.raises(ValueError, match="fixed"):
        pysmooth.Laplacian.from_mesh(V, F, fixed=np.array([True, False]))
    with pytest.raises(ValueError, match="zero"):
        pysmooth.Laplacian.from_mesh(np.zeros((4, 3)), F, weights="inverse_length")


def test_bad_signal_and_design(tet):
    V, F = tet
    L = pysmooth.Laplacian.from_mesh(V, F)
    d = D.taubin(lam=0.5, mu=-0.53)
    with pytest.raises(ValueError, match="3 rows but the operator has 4"):
        pysmooth.filter(L, V[:3], d)
    bad = V.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        pysmooth.filter(L, bad, d)
    with pytest.raises(TypeError, match="design"):
        pysmooth.filter(L, V, "taubin")
    with pytest.raises(TypeError, match="Laplacian"):
        pysmooth.filter(L.to_scipy(), V, d)
    with pytest.raises(ValueError, match="dtype"):
        pysmooth.filter(L, V, d, dtype=np.int32)
    with pytest.raises(ValueError, match="out"):
        pysmooth.filter(L, V, d, out=np.empty((4, 2)))
    with pytest.raises(ValueError, match="shape"):
        pysmooth.filter(L, V.reshape(4, 3, 1), d)


def test_inputs_are_never_changed(tet):
    V, F = tet
    V0, F0 = V.copy(), F.copy()
    L = pysmooth.Laplacian.from_mesh(V, F, weights="cotangent")
    Vr = V.copy()
    Vr.setflags(write=False)
    y = pysmooth.filter(L, Vr, D.window(k_pb=0.2, degree=5, sigma=0.0))
    assert np.array_equal(V, V0) and np.array_equal(F, F0)
    assert not np.shares_memory(y, Vr)
    # non-contiguous and integer-typed inputs are accepted (copied)
    Vn = np.asfortranarray(V)
    assert np.allclose(
        pysmooth.filter(L, Vn, D.taubin(lam=0.5, mu=-0.53)),
        pysmooth.filter(L, V, D.taubin(lam=0.5, mu=-0.53)),
    )


def test_polygons_degenerate_and_unreferenced():
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [5, 5, 5.0]])
    L = pysmooth.Laplacian.from_mesh(V, [[0, 1, 2, 3]])
    assert L.nnz == 8 and L.fixed_vertices[4]  # quad ring, vertex 4 unused
    assert L.boundary_vertices[:4].all()
    # a degenerate face (repeated vertex) adds only its proper edge
    L2 = pysmooth.Laplacian.from_mesh(V, np.array([[0, 1, 2], [0, 0, 1]]))
    assert L2.nnz == 6
    y = pysmooth.filter(L, V, D.taubin(lam=0.5, mu=-0.53))
    assert np.array_equal(y[4], V[4])


def test_from_edges_and_matrix():
    n = 6
    edges = np.array([[i, i + 1] for i in range(n - 1)])
    L = pysmooth.Laplacian.from_edges(n, edges, boundary="fixed")
    assert L.fixed_vertices[[0, n - 1]].all() and not L.fixed_vertices[1:-1].any()
    x = np.arange(n, dtype=float) ** 2
    y = pysmooth.filter(L, x, D.taubin(lam=0.5, mu=-0.53, steps=2))
    assert y[0] == x[0] and y[-1] == x[-1]
    closed = np.vstack([edges, [[n - 1, 0]]])
    Lc = pysmooth.Laplacian.from_edges(n, closed)
    # the closed polygon: eq. (2.1), Delta x_i = (x_{i-1} - x_i)/2 + (x_{i+1} - x_i)/2
    assert np.allclose(Lc.matvec(x)[2], x[2] - 0.5 * (x[1] + x[3]))
    W = Lc.to_scipy()
    W = -(W - np.diag(W.diagonal()))
    Lm = pysmooth.Laplacian.from_matrix(W, mass=np.full(n, 2.0))
    assert np.allclose(Lm.matvec(x), Lc.matvec(x))
    with pytest.raises(ValueError, match="square"):
        pysmooth.Laplacian.from_matrix(np.ones((2, 3)))
    with pytest.raises(ValueError, match="vertices"):
        pysmooth.Laplacian.from_edges(n, edges, weights="inverse_length")
    with pytest.raises(ValueError, match="index 9"):
        pysmooth.Laplacian.from_edges(n, [[0, 9]])


def test_cotangent_negative_weights_documented_behaviour():
    """An obtuse triangle gives a negative cotangent weight: kept, K stays
    self-adjoint in mass, and kmax (Gershgorin) grows past 2."""
    V = np.array([[0, 0, 0], [4, 0, 0], [2, 0.3, 0], [2, -3, 0.0]])
    F = np.array([[0, 1, 2], [0, 3, 1]])
    L = pysmooth.Laplacian.from_mesh(V, F, weights="cotangent")
    assert (L.weight_values() < 0).any()
    K = L.to_scipy().toarray()
    M = np.diag(L.mass)
    assert np.allclose(M @ K, (M @ K).T)
    assert L.kmax > 2
    assert np.linalg.eigvals(K).real.max() <= L.kmax + 1e-12


def test_fixed_vertices_keep_their_values_bit_for_bit():
    """A normalised design has f(0) = 1, so fixed and unreferenced vertices
    keep x exactly, for the Chebyshev form as for the product form."""
    V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.3], [0.5, 0.5, 1], [9, 9, 9.0]])
    F = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    L = pysmooth.Laplacian.from_mesh(V, F, fixed=[0, 2])
    for d in (
        D.window(k_pb=0.1, degree=17, window="blackman", sigma="auto"),
        D.window(k_pb=0.3, degree=9, power=3, sigma=0.0),
        D.taubin(lam=0.5, mu=-0.53, steps=4),
    ):
        y = pysmooth.filter(L, V * np.pi, d)
        assert np.array_equal(y[[0, 2, 5]], (V * np.pi)[[0, 2, 5]])
        assert not np.array_equal(y[4], (V * np.pi)[4])
