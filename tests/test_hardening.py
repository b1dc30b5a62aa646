"""The input validation matrix of the Python layer: every bad input
gives a clear ValueError / TypeError -- or a documented correct result --
never a crash, and never changes the caller's arrays."""

import warnings

import numpy as np
import pytest

import pysmooth
from pysmooth import design as D

INT32_MAX = np.iinfo(np.int32).max


@pytest.fixture
def tet():
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    F = np.array([[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]])
    return V, F


@pytest.fixture
def grid():
    """A 12 x 12 open grid of triangles, slightly bumpy."""
    n = 12
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    V = np.column_stack([i.ravel(), j.ravel(), 0.1 * np.sin(i.ravel() * 1.3 + j.ravel())])
    q = (i[:-1, :-1] * n + j[:-1, :-1]).ravel()
    F = np.concatenate([np.column_stack([q, q + n, q + 1]), np.column_stack([q + 1, q + n, q + n + 1])])
    return V.astype(float), F


class Frozen:
    """Snapshots arrays and checks afterwards that nothing changed them."""

    def __init__(self, *arrays):
        self.arrays = [a for a in arrays if isinstance(a, np.ndarray)]
        self.copies = [a.copy() for a in self.arrays]

    def check(self):
        for a, c in zip(self.arrays, self.copies):
            assert a.dtype == c.dtype and a.shape == c.shape
            assert np.array_equal(a, c, equal_nan=a.dtype.kind == "f")


def raises(exc, match, fn, *args, **kw):
    """fn(*args, **kw) raises exc matching `match` and changes no array."""
    frozen = Frozen(*args, *kw.values())
    with pytest.raises(exc, match=match):
        fn(*args, **kw)
    frozen.check()


def fan(spokes):
    """A closed fan: centre 0, ring 1..spokes, triangles (0, i, i+1)."""
    t = 2 * np.pi * np.arange(spokes) / spokes
    V = np.vstack([[0, 0, 0.5], np.column_stack([np.cos(t), np.sin(t), np.zeros(spokes)])])
    ring = np.arange(1, spokes + 1)
    F = np.column_stack([np.zeros(spokes, dtype=np.int64), ring, np.roll(ring, -1)])
    return V, F


# ------------------------------------------------------------ NaN / inf


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_everywhere(tet, bad):
    V, F = tet
    Vb = V.copy()
    Vb[1, 2] = bad
    for weights in ("uniform", "cotangent", "inverse_length"):
        raises(ValueError, "NaN or infinite.*vertex 1", pysmooth.Laplacian.from_mesh, Vb, F, weights=weights)
    L = pysmooth.Laplacian.from_mesh(V, F)
    raises(ValueError, "NaN or infinite", pysmooth.filter, L, Vb, D.taubin(lam=0.5, mu=-0.53))
    raises(
        ValueError,
        "NaN or infinite",
        pysmooth.filter,
        L,
        Vb[:, 2],
        D.window(k_pb=0.1, degree=4, sigma=0.0),
        dtype=np.float32,
    )
    raises(ValueError, "NaN or infinite", L.matvec, Vb)
    raises(ValueError, "finite", D.chebyshev, np.array([1.0, bad]))
    raises(ValueError, "finite", D.ProductDesign, np.array([0.5, bad]))
    with pytest.raises(ValueError):
        D.taubin(lam=bad, mu=-0.53)
    with pytest.raises(ValueError):
        D.window(k_pb=bad, degree=4, sigma=0.0)
    with pytest.raises(ValueError):
        D.window(k_pb=0.1, degree=4, kmax=bad, sigma=0.0)
    raises(
        ValueError,
        "NaN or infinite",
        pysmooth.Laplacian.from_edges,
        4,
        [[0, 1], [1, 2]],
        weights="inverse_length",
        vertices=Vb,
    )
    W = np.ones((3, 3))
    W[0, 1] = bad
    raises(ValueError, "NaN or infinite", pysmooth.Laplacian.from_matrix, W)


def test_values_near_overflow_are_fine(tet):
    """Huge but finite coordinates: the uniform operator does not look at
    them; the geometric weights either work or report degeneracy."""
    V, F = tet
    Vh = V * 1e300
    L = pysmooth.Laplacian.from_mesh(Vh, F)
    y = pysmooth.filter(L, V, D.taubin(lam=0.5, mu=-0.53))
    assert np.isfinite(y).all()
    for weights in ("cotangent", "inverse_length"):
        try:
            Lg = pysmooth.Laplacian.from_mesh(Vh, F, weights=weights)
        except ValueError as exc:
            assert "degenerate" in str(exc)
        else:
            assert np.isfinite(Lg.weight_values()).all()


# ------------------------------------------------------------ indices


@pytest.mark.parametrize("index", [4, 5, 2**31 - 1, 2**31, 2**31 + 1, 2**32 + 1, 2**40, 2**63 - 1])
def test_out_of_range_indices_beyond_int32(tet, index):
    """Large int64 indices never wrap around to valid int32 ones."""
    V, F = tet
    Fb = F.astype(np.int64)
    Fb[2, 1] = index
    raises(ValueError, f"vertex index {index}, but there are only 4", pysmooth.Laplacian.from_mesh, V, Fb)
    raises(ValueError, f"index {index}", pysmooth.Laplacian.from_mesh, V, [[0, 1, 2], [0, 1, index, 3]])
    raises(
        ValueError,
        f"index {index}",
        pysmooth.Laplacian.from_edges,
        4,
        np.array([[0, 1], [1, index]], dtype=np.int64),
    )
    raises(
        ValueError,
        f"index {index}",
        pysmooth.Laplacian.from_mesh,
        V,
        F,
        fixed=np.array([0, index], dtype=np.int64),
    )


@pytest.mark.parametrize("index", [-1, -4, -(2**31), -(2**31) - 1, -(2**63)])
def test_negative_indices(tet, index):
    V, F = tet
    Fb = F.astype(np.int64)
    Fb[0, 0] = index
    raises(ValueError, "negative vertex index", pysmooth.Laplacian.from_mesh, V, Fb)
    raises(ValueError, "negative", pysmooth.Laplacian.from_edges, 4, np.array([[index, 1]]))
    raises(ValueError, "negative", pysmooth.Laplacian.from_mesh, V, F, fixed=np.array([index]))


def test_unsigned_and_float_indices(tet):
    V, F = tet
    Fu = F.astype(np.uint64)
    Fu[0, 0] = np.iinfo(np.uint64).max  # would be -1 as int64
    raises(ValueError, "only 4 vertices", pysmooth.Laplacian.from_mesh, V, Fu)
    # small unsigned and whole-number float indices are accepted as indices
    Lu = pysmooth.Laplacian.from_mesh(V, F.astype(np.uint8))
    Lf = pysmooth.Laplacian.from_mesh(V, F.astype(np.float64))
    L = pysmooth.Laplacian.from_mesh(V, F)
    assert np.array_equal(Lu.to_scipy().toarray(), L.to_scipy().toarray())
    assert np.array_equal(Lf.to_scipy().toarray(), L.to_scipy().toarray())
    for bad in (F + 0.5, np.where(F == 0, np.nan, F), F.astype(bool), F.astype(complex)):
        raises(TypeError, "integer", pysmooth.Laplacian.from_mesh, V, bad)
    raises(TypeError, "integer", pysmooth.Laplacian.from_mesh, V, F.astype(str))


def test_vertex_count_beyond_int32_is_refused_before_allocating():
    with pytest.raises(ValueError, match="at most"):
        pysmooth.Laplacian.from_edges(2**31, [[0, 1]])
    with pytest.raises(ValueError, match="at most"):
        pysmooth.Laplacian.from_edges(2**40, [[0, 1]])
    with pytest.raises((ValueError, TypeError)):
        pysmooth.Laplacian.from_edges(0, np.zeros((0, 2), dtype=int))


def test_hand_made_csr_is_checked_before_c_reads_it():
    """Laplacian(...) from raw CSR arrays: sizes and indices are checked in
    Python (the C check would read past short arrays)."""
    ok = dict(rowptr=[0, 1, 2, 2], col=[1, 0], val=[1.0, 1.0], rowscale=np.zeros(3), diag=[1.0, 1.0, 0.0])
    L = pysmooth.Laplacian(3, **ok)
    assert np.allclose(L.matvec(np.array([1.0, 3.0, 5.0])), [-2.0, 2.0, 0.0])
    for key, value, match in (
        ("rowptr", [0, 1], "rowptr"),
        ("col", [1], "col"),
        ("col", [1, 3], "col"),
        ("col", [1, -1], "col"),
        ("col", np.array([1, 2**32], dtype=np.int64), "col"),
        ("val", [1.0], "val"),
        ("diag", [1.0], "diag"),
        ("rowscale", [0.0], "rowscale"),
        ("rowptr", [0, 2, 1, 2], "invalid operator"),
        ("val", [np.nan, 1.0], "invalid operator"),
    ):
        bad = dict(ok, **{key: value})
        with pytest.raises(ValueError, match=match):
            pysmooth.Laplacian(3, **bad)
    with pytest.raises(ValueError, match="mass"):
        pysmooth.Laplacian(3, **ok, mass=np.ones(2))
    with pytest.raises(ValueError, match="n must"):
        pysmooth.Laplacian(-1, **ok)


# ------------------------------------------------------------ shapes, dtypes, strides


def test_wrong_shapes_and_dtypes(tet):
    V, F = tet
    L = pysmooth.Laplacian.from_mesh(V, F)
    d = D.taubin(lam=0.5, mu=-0.53)
    for bad in (V[:, :2], V.reshape(4, 3, 1), V.ravel(), V[None]):
        raises(ValueError, "shape", pysmooth.Laplacian.from_mesh, bad, F)
    for bad in (F.ravel(), F[:, :1], F[None]):
        raises(ValueError, "shape", pysmooth.Laplacian.from_mesh, V, bad)
    raises(ValueError, "shape", pysmooth.Laplacian.from_edges, 4, np.array([[0, 1, 2]]))
    raises(ValueError, "shape", pysmooth.Laplacian.from_edges, 4, np.array([0, 1]))
    raises(TypeError, "real numeric", pysmooth.Laplacian.from_mesh, V.astype(complex), F)
    raises(TypeError, "real numeric", pysmooth.Laplacian.from_mesh, V.astype(bool), F)
    raises(TypeError, "numeric", pysmooth.Laplacian.from_mesh, [[0, 0], [1, 2, 3]], F)
    raises(TypeError, "real numeric", pysmooth.filter, L, V.astype(complex), d)
    raises(TypeError, "real numeric", pysmooth.filter, L, V.astype(object), d)
    raises(ValueError, "3 rows but the operator has 4", pysmooth.filter, L, V[:3], d)
    raises(ValueError, "5 rows but the operator has 4", pysmooth.filter, L, np.ones((5, 3)), d)
    raises(ValueError, "5 rows", L.matvec, np.ones(5))
    raises(ValueError, "no columns", pysmooth.filter, L, np.ones((4, 0)), d)
    raises(ValueError, "shape", pysmooth.filter, L, np.ones((4, 3, 2)), d)
    raises(ValueError, "shape", pysmooth.filter, L, np.float64(1.0), d)
    raises(ValueError, "dtype", pysmooth.filter, L, V, d, dtype=np.float16)
    # integer, float16 and float32 signals are accepted and computed in float64
    y = pysmooth.filter(L, V, d)
    for dt in (np.int64, np.float16, np.float32):
        Vi = np.round(V * 4).astype(dt)
        assert np.allclose(pysmooth.filter(L, Vi, d), pysmooth.filter(L, Vi.astype(float), d))
    assert y.dtype == np.float64


def test_out_argument(tet):
    V, F = tet
    L = pysmooth.Laplacian.from_mesh(V, F)
    d = D.window(k_pb=0.2, degree=6, sigma=0.0)
    want = pysmooth.filter(L, V, d)
    out = np.empty_like(V)
    assert pysmooth.filter(L, V, d, out=out) is out and np.array_equal(out, want)
    ro = np.empty_like(V)
    ro.setflags(write=False)
    for bad in (
        np.empty((4, 3), np.float32),
        np.empty((3, 3)),
        np.empty((6, 4))[::2, :3],
        ro,
        [[0.0] * 3] * 4,
    ):
        with pytest.raises(ValueError, match="out must be"):
            pysmooth.filter(L, V, d, out=bad)
    out32 = np.empty((4, 3), np.float32)
    pysmooth.filter(L, V, d, out=out32, dtype=np.float32)
    assert np.allclose(out32, want, atol=1e-6)


@pytest.mark.parametrize("layout", ["fortran", "every_other", "reversed", "readonly", "list", "big_endian"])
def test_strides_and_layouts_give_the_same_result(grid, layout):
    V, F = grid
    L = pysmooth.Laplacian.from_mesh(V, F, weights="cotangent")
    d = D.window(k_pb=0.1, degree=10, sigma=0.0)
    want = pysmooth.filter(L, V, d)
    if layout == "fortran":
        Vx, Fx = np.asfortranarray(V), np.asfortranarray(F)
    elif layout == "every_other":
        Vx, Fx = np.repeat(V, 2, axis=0)[::2], np.repeat(F, 2, axis=1)[:, ::2]
    elif layout == "reversed":
        Vx, Fx = V[::-1][::-1], F[:, ::-1][:, ::-1]
    elif layout == "readonly":
        Vx, Fx = V.copy(), F.copy()
        Vx.setflags(write=False)
        Fx.setflags(write=False)
    elif layout == "list":
        Vx, Fx = V.tolist(), F.tolist()
    else:
        Vx, Fx = V.astype(">f8"), F.astype(">i4")
    frozen = Frozen(Vx, Fx)
    Lx = pysmooth.Laplacian.from_mesh(Vx, Fx, weights="cotangent")
    assert np.array_equal(pysmooth.filter(Lx, Vx, d), want)
    assert np.array_equal(Lx.matvec(Vx), L.matvec(V))
    frozen.check()


# ------------------------------------------------------------ empty / isolated


def test_empty_inputs(tet):
    V, F = tet
    raises(ValueError, "empty", pysmooth.Laplacian.from_mesh, np.zeros((0, 3)), F[:0])
    raises(ValueError, "empty", pysmooth.Laplacian.from_mesh, np.zeros((0, 3)), [])
    # no faces at all: every vertex is isolated, every filter is the identity
    for faces in (np.zeros((0, 3), dtype=int), []):
        L = pysmooth.Laplacian.from_mesh(V, faces)
        assert L.nnz == 0 and L.fixed_vertices.all()
        assert np.array_equal(pysmooth.filter(L, V, D.taubin(lam=0.5, mu=-0.53, steps=3)), V)
        # f(K) x = f(0) x = (sum c_j) x, 1 up to the rounding of the coefficients
        assert np.allclose(
            pysmooth.filter(L, V, D.window(k_pb=0.1, degree=7, sigma=0.0)), V, rtol=1e-15, atol=0
        )
    L = pysmooth.Laplacian.from_edges(3, np.zeros((0, 2), dtype=int))
    assert L.nnz == 0
    # a design of degree 0 is c0 * x; an empty taubin is the identity
    L = pysmooth.Laplacian.from_mesh(V, F)
    assert np.array_equal(pysmooth.filter(L, V, D.taubin(lam=0.5, mu=-0.53, steps=0)), V)
    assert np.array_equal(pysmooth.filter(L, V, D.chebyshev([0.5])), 0.5 * V)
    raises(ValueError, "at least one coefficient", D.chebyshev, np.array([]))
    with pytest.raises(ValueError, match="fewer than 2"):
        pysmooth.Laplacian.from_mesh(V, [[0, 1, 2], []])


@pytest.mark.parametrize("weights", ["uniform", "cotangent", "inverse_length"])
def test_isolated_vertices_never_move(tet, weights):
    V, F = tet
    V2 = np.vstack([V, [[5.0, 5, 5], [-3, 2, 1]]])  # vertices 4, 5: no face uses them
    L = pysmooth.Laplacian.from_mesh(V2, F, weights=weights)
    assert L.fixed_vertices[4:].all() and not L.fixed_vertices[:4].any()
    for d in (
        D.taubin(lam=0.6, mu=-0.64, steps=5),
        D.window(k_pb=0.1, degree=12, sigma=0.0),
        D.highpass(k_pb=0.5, degree=8),
    ):
        y = pysmooth.filter(L, V2, d)
        # row of K is zero, so f(K) x = f(0) x there: exactly x for f(0) = 1
        assert np.allclose(y[4:], d.response(0.0) * V2[4:], rtol=0, atol=1e-15)
    y = pysmooth.filter(L, V2, D.taubin(lam=0.6, mu=-0.64, steps=5))
    assert np.array_equal(y[4:], V2[4:])
    assert L.mass is not None and np.all(L.mass[4:] == 1.0)


# ------------------------------------------------------------ huge degree


def test_vertex_of_huge_degree():
    """A 100k-spoke fan: the centre's row holds 100k entries."""
    spokes = 100_000
    V, F = fan(spokes)
    frozen = Frozen(V, F)
    for weights in ("uniform", "cotangent"):
        L = pysmooth.Laplacian.from_mesh(V, F, weights=weights)
        lengths = np.diff(L._rowptr)  # in the internal row order
        assert lengths.max() == spokes and np.count_nonzero(lengths == 3) == spokes
        x = np.random.default_rng(1).normal(size=(spokes + 1, 3))
        assert np.allclose(L.matvec(x), L.to_scipy() @ x, rtol=0, atol=1e-12)
        y = pysmooth.filter(L, V, D.taubin(lam=0.5, mu=-0.53, steps=2))
        assert np.isfinite(y).all()
    # the centre averages the ring: uniform weights put it at the ring's centroid
    L = pysmooth.Laplacian.from_mesh(V, F)
    assert np.allclose(L.matvec(V)[0], V[0] - V[1:].mean(axis=0), atol=1e-12)
    frozen.check()


# ------------------------------------------------------------ non-manifold, degenerate


def test_non_manifold_edges_and_vertices():
    # three triangles on edge 0-1 (a "book"), plus a bow-tie at vertex 0
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [-1, 0.5, 0], [-1, -0.5, 0.0]])
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [0, 5, 6]])
    for weights in ("uniform", "cotangent", "inverse_length"):
        for boundary in ("graph", "fixed", "meshlab"):
            if boundary == "meshlab" and weights != "uniform":
                continue
            L = pysmooth.Laplacian.from_mesh(V, F, weights=weights, boundary=boundary)
            y = pysmooth.filter(L, V, D.taubin(lam=0.5, mu=-0.53, steps=3))
            assert np.isfinite(y).all()
    L = pysmooth.Laplacian.from_mesh(V, F)
    # edge 0-1 is in three faces: interior (documented), the others are boundary
    K = L.to_scipy().toarray()
    assert L.boundary_vertices[[2, 3, 4, 5, 6]].all()
    assert np.count_nonzero(K[0]) == 1 + 6  # the diagonal and six neighbours
    Lm = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    assert np.isfinite(Lm.to_scipy().toarray()).all()


def test_degenerate_faces():
    V = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [1, 1, 0.0]])
    # repeated vertices, a collapsed face, a two-vertex face (an edge), a
    # duplicate face and a zero-area (collinear) triangle
    F = [[0, 0, 1], [2, 2, 2], [3, 4], [0, 1, 3], [0, 1, 3], [0, 1, 2]]
    L = pysmooth.Laplacian.from_mesh(V, F)
    K = L.to_scipy().toarray()
    assert np.allclose(K.sum(axis=1), 0)
    assert K[2, 2] == 1 and K[2, 1] == K[2, 0] == -0.5  # vertex 2 is only in face 5
    assert K[3, 4] != 0 and K[4, 3] != 0
    assert np.isfinite(pysmooth.filter(L, V, D.window(k_pb=0.2, degree=9, sigma=0.0))).all()
    # cotangent: the collinear triangle adds no weight (documented)
    Ft = np.array([[0, 1, 3], [1, 4, 3], [0, 1, 2]])
    Lc = pysmooth.Laplacian.from_mesh(V, Ft[:2], weights="cotangent")
    with pytest.raises(ValueError, match="degenerate"):
        # vertex 2 is only in the collinear triangle: its weights sum to 0
        pysmooth.Laplacian.from_mesh(V, Ft, weights="cotangent")
    assert np.isfinite(Lc.to_scipy().toarray()).all()
    # all vertices on one point: the geometric weights are degenerate
    raises(
        ValueError,
        "degenerate",
        pysmooth.Laplacian.from_mesh,
        np.zeros((5, 3)),
        Ft[:2],
        weights="inverse_length",
    )
    raises(
        ValueError, "degenerate", pysmooth.Laplacian.from_mesh, np.zeros((5, 3)), Ft[:2], weights="cotangent"
    )
    # a sliver triangle: vertex 0's cotangent weights +-1/2 cancel to about
    # d of their absolute sum, so its normalised weights are about +-1/(2 d);
    # at d = 1e-8 (5e7, summing to 1 only to about 1e-8) the row is rejected
    for d, ok in [(1e-4, True), (1e-8, False)]:
        Vs = np.array([[0, 0, 0], [1, 0, 0], [1 + d, d, 0.0]])
        if ok:
            Ks = pysmooth.Laplacian.from_mesh(Vs, [[0, 1, 2]], weights="cotangent")
            row = Ks.to_scipy().toarray()[0]
            assert abs(row[1]) > 4e3 and abs(row.sum()) < 1e-11
        else:
            raises(
                ValueError, "degenerate", pysmooth.Laplacian.from_mesh, Vs, [[0, 1, 2]], weights="cotangent"
            )


# ------------------------------------------------------------ unstable designs


def test_lambda_beyond_eq_4_1_warns_and_overflow_is_an_error(grid):
    V, F = grid
    L = pysmooth.Laplacian.from_mesh(V, F)
    k_pb = 0.1
    lam_max = D.taubin_limit_lambda(k_pb)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        D.taubin(lam=0.99 * lam_max, k_pb=k_pb, steps=10)  # stable: no warning
    with pytest.warns(pysmooth.UnstableDesignWarning, match="eq. 4.1"):
        unstable = D.taubin(lam=1.5 * lam_max, k_pb=k_pb, steps=10)
    # a few steps: a finite (amplified) result, as the response says
    y = pysmooth.filter(L, V, unstable)
    assert np.isfinite(y).all()
    # many steps: the signal overflows, which is an error, not inf in the result
    with pytest.warns(pysmooth.UnstableDesignWarning), np.errstate(over="ignore", invalid="ignore"):
        blowup = D.taubin(lam=1.5 * lam_max, k_pb=k_pb, steps=20_000)
    out = np.full_like(V, 7.0)
    frozen = Frozen(V, F)
    with pytest.raises(ValueError, match="overflowed"), np.errstate(over="ignore", invalid="ignore"):
        pysmooth.filter(L, V, blowup, out=out)
    assert np.all(out == 7.0)  # out is written only on success
    frozen.check()


def test_degree_1e5_on_a_small_mesh(tet):
    V, F = tet
    L = pysmooth.Laplacian.from_mesh(V, F)
    d = D.window(k_pb=0.3, degree=100_000, sigma=0.0)
    assert d.degree == 100_000
    y = pysmooth.filter(L, V, d)
    # exact check by the eigendecomposition of the 4 x 4 operator
    K = L.to_scipy().toarray()
    k, U = np.linalg.eig(K)
    want = (U @ np.diag(d.response(k.real)) @ np.linalg.inv(U) @ V).real
    assert np.allclose(y, want, atol=1e-9)
    # with a chunked progress callback, and cancellation part way
    calls = []
    pysmooth.filter(L, V, d, progress=lambda done, total: calls.append(done))
    assert calls[-1] == 100_000 and len(calls) <= 101
    with pytest.raises(pysmooth.CancelledError):
        pysmooth.filter(L, V, d, progress=lambda done, total: done < 50_000)


def test_design_argument_errors():
    for kw, exc in (
        (dict(k_pb=0.1, degree=-1), ValueError),
        (dict(k_pb=0.1, degree=2.5), TypeError),
        (dict(k_pb=0.1, degree=True), TypeError),
        (dict(k_pb=0, degree=4), ValueError),
        (dict(k_pb=-0.1, degree=4), ValueError),
        (dict(k_pb=2.5, degree=4), ValueError),
        (dict(k_pb=0.1, degree=4, window="kaiser"), ValueError),
        (dict(k_pb=0.1, degree=4, power=0), ValueError),
        (dict(k_pb="0.1", degree=4), TypeError),
    ):
        with pytest.raises(exc):
            D.window(**kw)
    with pytest.raises(ValueError):
        D.taubin(lam=0.5, mu=0.5)
    with pytest.raises(ValueError):
        D.taubin(lam=0.5, mu=-0.53, k_pb=0.1)
    with pytest.raises(TypeError):
        D.taubin(lam=0.5, mu=-0.53, steps=1.5)


def test_progress_exception_propagates_and_leaves_inputs(tet):
    V, F = tet
    L = pysmooth.Laplacian.from_mesh(V, F)
    frozen = Frozen(V, F)

    def boom(done, total):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        pysmooth.filter(L, V, D.window(k_pb=0.1, degree=50, sigma=0.0), progress=boom, chunk=5)
    frozen.check()
