"""The internal breadth-first renumbering is invisible: bitwise equal
results, every array in vertex order."""

import numpy as np
import pytest
from conftest import created, load_sample

import pysmooth
from pysmooth.operator import reorder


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


def _plain_bfs(rowptr, col, part, n):
    """The parts in increasing value, each a plain breadth-first search over
    the edges between its own vertices: components one after the other,
    each from its lowest vertex, neighbours in the order of the row's
    entries."""
    rowptr, col, part = rowptr.tolist(), col.tolist(), part.tolist()
    seen, bfs = [False] * n, []
    for p in sorted(set(part)):
        for seed in range(n):
            if seen[seed] or part[seed] != p:
                continue
            seen[seed] = True
            bfs.append(seed)
            head = len(bfs) - 1
            while head < len(bfs):
                v = bfs[head]
                head += 1
                for j in col[rowptr[v] : rowptr[v + 1]]:
                    if not seen[j] and part[j] == p:
                        seen[j] = True
                        bfs.append(j)
    return np.array(bfs)


def _split_reference(V):
    """ps_split_vertices in numpy: 1024 equal bins along the longest side of
    the bounding box; part 0 the bins up to the one holding the median."""
    lo, hi = V.min(axis=0), V.max(axis=0)
    axis = int(np.argmax(hi - lo))  # the first of equal sides, as in C
    scale = 1024 / (hi[axis] - lo[axis])
    b = np.minimum(((V[:, axis] - lo[axis]) * scale).astype(np.int64), 1023)
    split = int(np.searchsorted(np.cumsum(np.bincount(b, minlength=1024)), (len(V) + 1) // 2))
    return (b > split).astype(np.uint8)


def test_split_vertices_into_halves_along_the_longest_side(shuffled_bunny):
    V, _ = shuffled_bunny
    part = reorder.split_vertices(V)
    assert np.array_equal(part, _split_reference(V))
    n0 = int((part == 0).sum())
    assert len(V) // 2 <= n0 <= len(V) // 2 + len(V) // 50  # a bin's share at most
    axis = int(np.argmax(np.ptp(V, axis=0)))
    assert V[part == 0, axis].max() <= V[part == 1, axis].min()
    with pytest.raises(ValueError, match="finite"):
        reorder.split_vertices(np.array([[0.0, 0, 0], [np.nan, 0, 0]]))
    assert reorder.split_vertices(np.zeros((5, 3))).tolist() == [0] * 5  # coincident: one part


@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
def test_rows_sorted_by_length_within_windows(shuffled_bunny, weights):
    """From a mesh the two halves of the vertices (split_vertices) are
    numbered one after the other, each breadth-first over its own edges,
    and the rows of each window of 16 are then sorted by length, equal ones
    in that order; from a matrix (no coordinates) the breadth-first search
    runs over the whole graph."""
    V, F = shuffled_bunny
    a = pysmooth.Laplacian.from_mesh(V, F, weights=weights, reorder=False)
    b = pysmooth.Laplacian.from_mesh(V, F, weights=weights, reorder=True)
    W = -a.to_scipy()
    c0 = pysmooth.Laplacian.from_matrix(W, mass=a.mass, reorder=False)
    c = pysmooth.Laplacian.from_matrix(W, mass=a.mass, reorder=True)
    n, window = b.n, 16
    for built, L, part in ((a, b, reorder.split_vertices(V)), (c0, c, np.zeros(n, np.uint8))):
        order, length = L.kernel.order, np.diff(L._rowptr)
        assert np.array_equal(length, np.diff(built._rowptr)[order])
        assert (built.to_scipy() != L.to_scipy()).nnz == 0
        bfs = _plain_bfs(built._rowptr, built._col, part, n)
        key = np.lexsort((np.arange(n), np.diff(built._rowptr)[bfs], np.arange(n) // window))
        assert np.array_equal(order, bfs[key])
        assert np.array_equal(L.kernel.inverse[order], np.arange(n))
        assert not np.all(np.diff(built._rowptr)[bfs] == length)  # the sort moved rows
    assert not np.array_equal(b.kernel.order, c.kernel.order)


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


def first_appearance_rows(n, faces):
    """Each vertex's neighbours in the order the faces first name them:
    face by face, edge (f[k], f[k+1]) by edge, the other end appended to
    the row of each end unless already there (self-edges dropped)."""
    rows = [[] for _ in range(n)]
    for f in faces:
        for k in range(len(f)):
            a, b = int(f[k]), int(f[(k + 1) % len(f)])
            if a == b:
                continue
            if b not in rows[a]:
                rows[a].append(b)
            if a not in rows[b]:
                rows[b].append(a)
    return rows


@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
@pytest.mark.parametrize("subdiv", [3, 7])
def test_rows_keep_their_neighbours_in_face_order(weights, subdiv):
    """The order within a row is what makes renumbered and threaded results
    bitwise equal, so the builder keeps it exactly: a scrambled sphere with
    repeated faces and (uniform weights) triangles that repeat a vertex, in
    each of the three places, among the others; serial and (subdiv 7, 2M
    half-edges) threaded builds."""
    _, V, F = created("create_sphere", subdiv=subdiv)
    rng = np.random.default_rng(subdiv)
    p = rng.permutation(len(V))
    inv = np.empty_like(p)
    inv[p] = np.arange(len(p))
    V, F = V[p], inv[F].astype(np.int32)
    F = F[rng.permutation(len(F))]
    if weights == "uniform":  # cotangent rows left with one face could cancel
        for k, (i, j) in enumerate([(0, 1), (1, 2), (2, 0)]):
            F[k::11, j] = F[k::11, i]  # a repeated vertex in every 11th face
    F = np.vstack([F, F[:40]])  # repeated faces
    with pysmooth.num_threads(2):  # subdiv 7 is above the serial build's size
        L = pysmooth.Laplacian.from_mesh(V, F, weights=weights, reorder=False)
    rows = first_appearance_rows(len(V), F)
    assert np.array_equal(np.diff(L._rowptr), [len(r) for r in rows])
    assert np.array_equal(L._col, np.concatenate(rows))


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
