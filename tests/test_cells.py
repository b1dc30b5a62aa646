"""Laplacian.from_cells: tetrahedra and hexahedra, boundary rules "graph",
"fixed" and "surface", against independent oracles: brute-force
neighbourhoods, scipy's convex hull for the boundary of a Delaunay mesh,
dense eigendecompositions (tests/_oracle.py; tests/_oracle_blocks.py for
the block-triangular "surface" rule), the surface mesh's own operator for the
boundary rows; the bad-input matrix."""

import functools
import itertools

import numpy as np
import pytest
from _oracle import DenseSpectrum
from _oracle_blocks import BlockSpectrum
from scipy.spatial import Delaunay

import pysmooth
from pysmooth import design as D


@functools.cache
def tets(n=250, seed=2):
    """Delaunay tetrahedra of random points in the unit cube; the boundary
    surface is the convex hull (scipy's own list of hull facets)."""
    P = np.random.default_rng(seed).uniform(size=(n, 3))
    tri = Delaunay(P)
    return P, tri.simplices.astype(np.int64), tri.convex_hull.astype(np.int64)


@functools.cache
def hexes(nx=5, ny=4, nz=4, jitter=0.15, seed=5):
    """A structured grid of hexahedra in VTK order, vertices jittered."""
    g = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"), -1).reshape(-1, 3)
    V = g + np.random.default_rng(seed).uniform(-jitter, jitter, size=g.shape)
    idx = lambda i, j, k: (i * ny + j) * nz + k
    cells = []
    for i, j, k in itertools.product(range(nx - 1), range(ny - 1), range(nz - 1)):
        bottom = [idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k)]
        top = [idx(a // (ny * nz), (a // nz) % ny, k + 1) for a in bottom]
        cells.append(bottom + top)
    on_box = np.any((g == 0) | (g == [nx - 1, ny - 1, nz - 1]), axis=1)
    return V, np.array(cells, dtype=np.int64), g, on_box


def raw_mass(K, V, weights):
    """Row sums of the raw weights over each row's entries (1 or 1/length
    per neighbour): the mass of the block the row belongs to."""
    K = K.tocoo()
    off = K.row != K.col
    i, j = K.row[off], K.col[off]
    a = np.ones(i.size) if weights == "uniform" else 1.0 / np.linalg.norm(V[i] - V[j], axis=1)
    return np.bincount(i, weights=a, minlength=K.shape[0])


def designs():
    return [
        D.taubin(lam=0.5, mu=-0.53, steps=8),
        D.window(k_pb=0.1, degree=12, window="hamming"),
        D.window(k_pb=0.2, degree=10, window="blackman", sigma=0.0, power=2),
        D.lowpass(k_pb=0.1, k_stop=0.3),
        D.bandpass(k_low=0.2, k_high=0.6, degree=20),
    ]


def relative_error(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def dense_W(L):
    W = -L.to_scipy().toarray()
    np.fill_diagonal(W, 0)
    return W


def test_tetrahedra_join_all_six_pairs_and_find_the_hull():
    V, T, hull = tets()
    L = pysmooth.Laplacian.from_cells(V, T)
    A = np.zeros((len(V), len(V)), dtype=bool)
    for a, b in itertools.combinations(range(4), 2):
        A[T[:, a], T[:, b]] = A[T[:, b], T[:, a]] = True
    assert np.array_equal(dense_W(L) != 0, A)
    assert np.array_equal(L.mass, A.sum(axis=1).astype(float))
    want = np.zeros(len(V), dtype=bool)
    want[hull.ravel()] = True
    assert np.array_equal(L.boundary_vertices, want)


def test_hexahedra_join_the_twelve_edges():
    V, H, g, on_box = hexes()
    L = pysmooth.Laplacian.from_cells(V, H)
    # neighbours are the grid's axis neighbours: no face or body diagonals
    gap = np.abs(g[:, None, :] - g[None, :, :]).sum(axis=2)
    assert np.array_equal(dense_W(L) != 0, gap == 1)
    assert np.array_equal(L.boundary_vertices, on_box)
    # a single hexahedron: each corner has its 3 edge neighbours
    one = pysmooth.Laplacian.from_cells(V[H[0]], [list(range(8))])
    assert np.array_equal(one.mass, np.full(8, 3.0)) and one.boundary_vertices.all()


CASES = [("tets", "uniform"), ("tets", "inverse_length"), ("hexes", "uniform"), ("hexes", "inverse_length")]


def mesh(name):
    if name == "tets":
        V, C, _ = tets()
    else:
        V, C, _, _ = hexes()
    return V, C


@pytest.mark.parametrize("name,weights", CASES)
def test_graph_rule_matches_eigendecomposition(name, weights):
    V, C = mesh(name)
    L = pysmooth.Laplacian.from_cells(V, C, weights=weights)
    spec = DenseSpectrum(L.to_scipy(), L.mass)
    assert spec.asymmetry < 1e-12
    assert spec.k.min() > -1e-12 and spec.k.max() <= 2 + 1e-12
    X = np.column_stack([V, np.sin(2 * V[:, 0]) * V[:, 2]])
    for d in designs():
        assert relative_error(pysmooth.filter(L, X, d), spec.apply(d.response, X)) < 1e-10, d


@pytest.mark.parametrize("name,weights", CASES)
def test_fixed_rule_keeps_the_boundary(name, weights):
    V, C = mesh(name)
    L = pysmooth.Laplacian.from_cells(V, C, weights=weights, boundary="fixed")
    assert L.mass is None and np.array_equal(L.fixed_vertices, L.boundary_vertices)
    L0 = pysmooth.Laplacian.from_cells(V, C, weights=weights)
    spec = DenseSpectrum(L.to_scipy(), L0.mass, free=~L.fixed_vertices)
    assert spec.asymmetry < 1e-12
    for d in designs()[:4]:  # unit DC gain
        Y = pysmooth.filter(L, V, d)
        assert np.array_equal(Y[L.boundary_vertices], V[L.boundary_vertices])
        assert relative_error(Y, spec.apply(d.response, V)) < 1e-10, d


@pytest.mark.parametrize("weights", ["uniform", "inverse_length"])
def test_surface_rule_rows_are_the_boundary_surface_rows(weights):
    """Boundary rows of the "surface" rule are those of the boundary surface
    mesh's own Laplacian (from_mesh on scipy's hull facets), interior rows
    those of the "graph" rule; so boundary vertices filter exactly as the
    surface mesh alone does."""
    V, T, hull = tets()
    L = pysmooth.Laplacian.from_cells(V, T, weights=weights, boundary="surface")
    S = pysmooth.Laplacian.from_mesh(V, hull, weights=weights)
    G = pysmooth.Laplacian.from_cells(V, T, weights=weights)
    b = L.boundary_vertices
    K, KS, KG = (M.to_scipy().toarray() for M in (L, S, G))
    assert np.allclose(K[b], KS[b], rtol=0, atol=1e-15)
    assert np.array_equal(K[~b], KG[~b])
    assert np.allclose(K.sum(axis=1), 0, atol=1e-14)  # row sums of W are 1
    assert L.mass is None
    d = D.window(k_pb=0.1, degree=20)
    assert np.allclose(pysmooth.filter(L, V, d)[b], pysmooth.filter(S, V, d)[b], rtol=0, atol=1e-13)


@pytest.mark.parametrize("name,weights", CASES)
def test_surface_rule_matches_eigendecomposition(name, weights):
    V, C = mesh(name)
    L = pysmooth.Laplacian.from_cells(V, C, weights=weights, boundary="surface")
    K = L.to_scipy()
    m = raw_mass(K, V, weights)
    spec = BlockSpectrum(K, ~L.boundary_vertices, m, m)
    assert spec.asymmetry < 1e-12  # each diagonal block is self-adjoint in its mass
    assert spec.k.min() > -1e-12 and spec.k.max() <= 2 + 1e-12
    X = np.column_stack([V, np.cos(3 * V[:, 1])])
    for d in designs():
        assert relative_error(pysmooth.filter(L, X, d), spec.apply(d.response, X, d.degree)) < 1e-10, d


def test_lists_mixed_cells_and_unused_vertices():
    V, T, _ = tets()
    Vh, H, _, _ = hexes()
    off = len(V)
    Vall = np.vstack([V, Vh + 10.0, [[50.0, 50, 50]]])  # the last vertex no cell uses
    cells = [list(t) for t in T] + [list(h + off) for h in H]
    L = pysmooth.Laplacian.from_cells(Vall, cells, boundary="surface")
    Lt = pysmooth.Laplacian.from_cells(V, T, boundary="surface")
    Lh = pysmooth.Laplacian.from_cells(Vh, H, boundary="surface")
    K = L.to_scipy().toarray()
    assert np.array_equal(K[:off, :off], Lt.to_scipy().toarray())
    assert np.array_equal(K[off:-1, off:-1], Lh.to_scipy().toarray())
    assert L.fixed_vertices[-1] and not L.fixed_vertices[:-1].any()
    Y = pysmooth.filter(L, Vall, D.lowpass(k_pb=0.1, k_stop=0.3))
    assert np.array_equal(Y[-1], Vall[-1])
    # an array and the same cells as a list give the same operator
    La = pysmooth.Laplacian.from_cells(V, T, weights="inverse_length")
    Ll = pysmooth.Laplacian.from_cells(V, T.tolist(), weights="inverse_length")
    assert (La.to_scipy() != Ll.to_scipy()).nnz == 0


def test_fixed_mask_with_every_rule():
    V, C = mesh("hexes")
    fixed = np.zeros(len(V), dtype=bool)
    fixed[[7, 31, 40]] = True
    for rule in ("graph", "fixed", "surface"):
        L = pysmooth.Laplacian.from_cells(V, C, boundary=rule, fixed=fixed)
        assert L.mass is None and L.fixed_vertices[fixed].all()
        d = D.window(k_pb=0.1, degree=10)
        Y = pysmooth.filter(L, V, d)
        assert np.array_equal(Y[fixed], V[fixed])
        if rule == "surface":
            m = raw_mass(L.to_scipy(), V, "uniform")
            spec = BlockSpectrum(L.to_scipy(), ~L.boundary_vertices, m, m)
            assert spec.asymmetry < 1e-12
            assert relative_error(Y, spec.apply(d.response, V, d.degree)) < 1e-10


V8 = np.random.default_rng(0).uniform(size=(9, 3))
BAD = [
    (dict(cells=np.array([[0, 1, 2]])), ValueError, r"\(m, 4\) for tetrahedra or \(m, 8\)"),
    (dict(cells=np.array([[0, 1, 2, 3, 4]])), ValueError, r"\(m, 4\) for tetrahedra"),
    (dict(cells=np.arange(4)), ValueError, r"\(m, 4\) for tetrahedra"),
    (dict(cells=[[0, 1, 2, 3], [0, 1, 2, 3, 4]]), ValueError, "cell 1 has 5 vertices"),
    (dict(cells=[[0, 1, 2, 3], 7]), ValueError, "cell 1 has 1 vertices"),
    (dict(cells=np.array([[0, 1, 2, 2]])), ValueError, "cell 0 repeats vertex 2: a tetrahedron"),
    (
        dict(cells=[[0, 1, 2, 3], [0, 1, 2, 3, 4, 5, 6, 0]]),
        ValueError,
        "cell 1 repeats vertex 0: a hexahedron",
    ),
    (dict(cells=np.array([[0, 1, 2, 9]])), ValueError, "cells holds vertex index 9, but there are only 9"),
    (dict(cells=np.array([[0, 1, 2, -1]])), ValueError, "cells holds a negative vertex index"),
    (dict(cells=np.array([[0, 1, 2, 3.5]])), TypeError, "cells must hold integer vertex indices"),
    (dict(cells=[["a", "b", "c", "d"]]), TypeError, "cells must hold integer vertex indices"),
    (dict(cells=None), TypeError, "cells must be an integer array"),
    (dict(weights="cotangent"), ValueError, "weights must be one of 'uniform', 'inverse_length'"),
    (dict(boundary="meshlab"), ValueError, "boundary must be one of 'graph', 'fixed', 'surface'"),
    (dict(fixed=[12]), ValueError, "only 9 vertices"),
    (dict(vertices=np.zeros((9, 2))), ValueError, r"shape \(n, 3\)"),
    (dict(vertices=np.full((9, 3), np.nan)), ValueError, "NaN"),
    (dict(vertices=np.zeros((9, 3)), weights="inverse_length"), ValueError, "zero length|degenerate"),
    (
        dict(vertices=np.zeros((9, 3)), weights="inverse_length", boundary="surface"),
        ValueError,
        "zero length",
    ),
]


@pytest.mark.parametrize("kwargs,exc,message", BAD)
def test_bad_input(kwargs, exc, message):
    kwargs = dict(kwargs)
    V = kwargs.pop("vertices", V8)
    cells = kwargs.pop("cells", np.array([[0, 1, 2, 3], [1, 2, 3, 4]]))
    with pytest.raises(exc, match=message):
        pysmooth.Laplacian.from_cells(V, cells, **kwargs)


def test_empty_and_whole_number_float_cells():
    L = pysmooth.Laplacian.from_cells(V8, np.zeros((0, 4), dtype=np.int64))
    assert L.nnz == 0 and L.fixed_vertices.all()
    a = pysmooth.Laplacian.from_cells(V8, np.array([[0.0, 1, 2, 3]]))
    b = pysmooth.Laplacian.from_cells(V8, [[0, 1, 2, 3]])
    assert (a.to_scipy() != b.to_scipy()).nnz == 0
