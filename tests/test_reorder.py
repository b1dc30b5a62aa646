"""The internal breadth-first renumbering is invisible: bitwise equal
results, every array in vertex order."""

import numpy as np
import pytest
from conftest import created, load_sample

import pysmooth


@pytest.fixture(scope="module")
def shuffled_bunny():
    """The bunny with its vertices in random order: poor locality."""
    _, V, F = load_sample("bunny.obj")
    p = np.random.default_rng(0).permutation(len(V))
    inv = np.empty_like(p)
    inv[p] = np.arange(len(p))
    return V[p], inv[F].astype(np.int32)


@pytest.mark.parametrize("boundary", ["graph", "meshlab"])
def test_reordering_is_bitwise_invisible(shuffled_bunny, boundary):
    V, F = shuffled_bunny
    a = pysmooth.Laplacian.from_mesh(V, F, boundary=boundary, reorder=False)
    b = pysmooth.Laplacian.from_mesh(V, F, boundary=boundary)  # auto
    assert b.reordered and not a.reordered
    for d in (
        pysmooth.taubin(lam=0.5, mu=-0.53, steps=4),
        pysmooth.window(k_pb=0.1, degree=12, sigma="auto"),
    ):
        assert np.array_equal(pysmooth.filter(a, V, d), pysmooth.filter(b, V, d))
        assert np.array_equal(pysmooth.filter(a, V[:, 1], d), pysmooth.filter(b, V[:, 1], d))
    assert np.array_equal(a.matvec(V), b.matvec(V))
    assert np.array_equal(
        pysmooth.filter(a, V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=2), dtype=np.float32),
        pysmooth.filter(b, V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=2), dtype=np.float32),
    )
    assert (a.to_scipy() != b.to_scipy()).nnz == 0
    assert np.array_equal(a.boundary_vertices, b.boundary_vertices)
    assert np.array_equal(a.fixed_vertices, b.fixed_vertices)
    if a.mass is not None:
        assert np.array_equal(a.mass, b.mass)


@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
def test_rows_sorted_by_length_within_windows(shuffled_bunny, weights):
    """After the breadth-first order, the rows of each window of 16 are
    sorted by length, equal ones in breadth-first order: the numbering is
    that of a plain breadth-first search over the rows as built, then a
    stable sort by length inside each window."""
    V, F = shuffled_bunny
    a = pysmooth.Laplacian.from_mesh(V, F, weights=weights, reorder=False)
    b = pysmooth.Laplacian.from_mesh(V, F, weights=weights, reorder=True)
    order, window, n = b.kernel.order, 16, b.n
    length = np.diff(b._rowptr)
    assert np.array_equal(length, np.diff(a._rowptr)[order])
    assert (a.to_scipy() != b.to_scipy()).nnz == 0
    # the plain search: components one after the other, each from its
    # lowest vertex, neighbours in the order of the row's entries
    rowptr, col = a._rowptr.tolist(), a._col.tolist()
    seen, bfs = [False] * n, []
    for seed in range(n):
        if seen[seed]:
            continue
        seen[seed] = True
        bfs.append(seed)
        head = len(bfs) - 1
        while head < len(bfs):
            v = bfs[head]
            head += 1
            for j in col[rowptr[v] : rowptr[v + 1]]:
                if not seen[j]:
                    seen[j] = True
                    bfs.append(j)
    bfs = np.array(bfs)
    key = np.lexsort((np.arange(n), np.diff(a._rowptr)[bfs], np.arange(n) // window))
    assert np.array_equal(order, bfs[key])
    assert np.array_equal(b.kernel.inverse[order], np.arange(n))
    assert not np.all(np.diff(a._rowptr)[bfs] == length)  # the sort moved rows


def test_auto_keeps_a_well_ordered_mesh(shuffled_bunny):
    """A grid-ordered torus (40000 vertices) stays as it is; pymeshlab's
    bunny, whose vertex order joins a fifth of its neighbours across far
    parts of memory, is renumbered; reorder=True and False force it."""
    from pysmooth.grids.gridmesh import grid_faces

    u, v = np.meshgrid(
        np.linspace(0, 2 * np.pi, 200, endpoint=False),
        np.linspace(0, 2 * np.pi, 200, endpoint=False),
        indexing="ij",
    )
    T = np.column_stack(
        [((2 + np.cos(v)) * np.cos(u)).ravel(), ((2 + np.cos(v)) * np.sin(u)).ravel(), np.sin(v).ravel()]
    )
    G = grid_faces(200, 200, wrap_u=True, wrap_v=True)
    assert not pysmooth.Laplacian.from_mesh(T, G).reordered
    assert pysmooth.Laplacian.from_mesh(T, G, reorder=True).reordered
    _, V, F = load_sample("bunny.obj")
    assert pysmooth.Laplacian.from_mesh(V, F).reordered
    assert not pysmooth.Laplacian.from_mesh(V, F, reorder=False).reordered
    with pytest.raises(ValueError, match="reorder"):
        pysmooth.Laplacian.from_mesh(V, F, reorder="yes")


def test_fixed_vertices_follow_the_vertices(shuffled_bunny):
    V, F = shuffled_bunny
    fixed = np.zeros(len(V), dtype=bool)
    fixed[::7] = True
    L = pysmooth.Laplacian.from_mesh(V, F, fixed=fixed, reorder=True)
    y = pysmooth.filter(L, V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=3))
    assert np.array_equal(y[fixed], V[fixed])
    assert not np.array_equal(y[~fixed], V[~fixed])


def test_thread_count_does_not_change_results():
    """Row-parallel kernels: bitwise equal for one and two threads (163842
    vertices: above the 65536-row threshold where the loops go parallel)."""
    _, V, F = created("create_sphere", subdiv=7)
    V = V + np.random.default_rng(2).normal(scale=1e-3, size=V.shape)
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    d = pysmooth.window(k_pb=0.1, degree=10, sigma=0.0) * pysmooth.taubin(lam=0.5, mu=-0.53, steps=3)
    colours = np.random.default_rng(1).random((len(V), 5))
    with pysmooth.num_threads(1):
        assert pysmooth.get_num_threads() == 1
        one = [pysmooth.filter(L, V, d), pysmooth.filter(L, colours, d), L.matvec(V)]
    with pysmooth.num_threads(2):
        two = [pysmooth.filter(L, V, d), pysmooth.filter(L, colours, d), L.matvec(V)]
    for a, b in zip(one, two):
        assert np.array_equal(a, b)
    with pytest.raises(ValueError):
        pysmooth.set_num_threads(0)


@pytest.mark.parametrize(
    "boundary,weights", [("meshlab", "uniform"), ("graph", "cotangent"), ("fixed", "inverse_length")]
)
def test_operator_build_is_the_same_on_any_thread_count(boundary, weights):
    """The threaded build (faces split between threads, rows merged in
    parallel) gives bitwise the same operator as the serial one, on a
    scrambled sphere of 327680 faces (2M half-edges: above the 1M where
    builds go parallel)."""
    _, V, F = created("create_sphere", subdiv=7)
    p = np.random.default_rng(1).permutation(len(V))
    inv = np.empty_like(p)
    inv[p] = np.arange(len(p))
    V, F = V[p], inv[F].astype(np.int32)
    F = np.vstack([F, F[:50]])  # repeated faces: multiplicities cross thread chunks
    if boundary == "fixed":
        F = F[len(F) // 10 :]  # an open mesh: boundary vertices to fix
    built = []
    for threads in (1, 2, 3):
        with pysmooth.num_threads(threads):
            built.append(
                pysmooth.Laplacian.from_mesh(V, F, boundary=boundary, weights=weights, reorder=False)
            )
    for L in built[1:]:
        assert np.array_equal(L._rowptr, built[0]._rowptr)
        assert np.array_equal(L._col, built[0]._col)
        assert (L._val is None) == (built[0]._val is None)
        if L._val is not None:
            assert np.array_equal(L._val, built[0]._val)
        assert np.array_equal(L._rowscale, built[0]._rowscale)
        assert np.array_equal(L._diag, built[0]._diag)
        assert np.array_equal(L.boundary_vertices, built[0].boundary_vertices)


@pytest.mark.parametrize("weights", ["cotangent", "inverse_length"])
def test_reordering_with_geometric_weights(shuffled_bunny, weights):
    V, F = shuffled_bunny
    fixed = np.arange(0, len(V), 11)
    a = pysmooth.Laplacian.from_mesh(V, F, weights=weights, fixed=fixed, reorder=False)
    b = pysmooth.Laplacian.from_mesh(V, F, weights=weights, fixed=fixed, reorder=True)
    d = pysmooth.window(k_pb=0.2, degree=8, kmax=max(2.0, a.kmax), sigma=0.0)
    assert np.array_equal(pysmooth.filter(a, V, d), pysmooth.filter(b, V, d))
    assert (a.to_scipy() != b.to_scipy()).nnz == 0 and a.kmax == b.kmax


def test_graph_and_matrix_operators_reorder_too(shuffled_bunny):
    V, F = shuffled_bunny
    edges = np.vstack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    a = pysmooth.Laplacian.from_edges(len(V), edges, reorder=False)
    b = pysmooth.Laplacian.from_edges(len(V), edges)
    assert b.reordered
    d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=3)
    assert np.array_equal(pysmooth.filter(a, V, d), pysmooth.filter(b, V, d))
    m = pysmooth.Laplacian.from_matrix(a.to_scipy() * -1.0)
    assert m.reordered
    assert np.allclose(m.matvec(V), a.matvec(V), rtol=0, atol=1e-12)
