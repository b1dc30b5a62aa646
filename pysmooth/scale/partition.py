"""Parts of a mesh with the halo a polynomial filter of degree N needs.

A filter of degree N changes vertex i only through the vertices within N
edges of it.  A part P is filtered exactly by a local operator whose rows
are exact on P and its first N - 1 rings: those rows need every face around
their vertex, so the local mesh is every face touching P or its first N - 1
rings, and its vertices (P and up to N rings) are the local signal.  The
rows of the outermost ring are wrong (their faces are cut off) and so are
their results; after N mat-vecs the error has crept in N - 1 rings, never
onto P.  Faces keep their global order, so each exact row lists its
neighbours in the global order and sums them in the same order: the part's
results are the same bits as the whole mesh's.
"""

from dataclasses import dataclass

import numpy as np

from .._core import validate as valid


@dataclass
class Part:
    """One part of a partitioned mesh, in global vertex and face numbers.

    vertices : sorted global indices of the local mesh's vertices (the
        part and its halo); the local mesh uses them in this order.
    faces : indices of the global faces the local mesh keeps (sorted).
    own : positions in ``vertices`` of the part's own vertices, whose
        results are kept.
    """

    vertices: np.ndarray
    faces: np.ndarray
    own: np.ndarray

    @property
    def halo_overhead(self):
        """Local vertices per own vertex (1 = no halo)."""
        return self.vertices.size / max(self.own.size, 1)


def _adjacency(n, F):
    import scipy.sparse as sp

    k = F.shape[1]
    rows = np.concatenate([F[:, j] for j in range(k)])
    cols = np.concatenate([F[:, (j + 1) % k] for j in range(k)])
    A = sp.csr_matrix((np.ones(rows.size, dtype=np.int8), (rows, cols)), shape=(n, n))
    A = (A + A.T).tocsr()
    A.data[:] = 1
    return A


def _bfs_order(A):
    """A breadth-first order of all vertices, component after component, so
    consecutive runs of it are compact parts."""
    from scipy.sparse.csgraph import breadth_first_order

    n = A.shape[0]
    seen = np.zeros(n, dtype=bool)
    runs = []
    for start in range(n):
        if seen[start]:
            continue
        order = breadth_first_order(A, start, directed=False, return_predecessors=False)
        seen[order] = True
        runs.append(order)
    return np.concatenate(runs) if runs else np.zeros(0, dtype=np.int64)


def halo_parts(n, faces, *, parts, rings):
    """Cut a mesh of ``n`` vertices and (m, k) ``faces`` into ``parts``
    compact parts (runs of a breadth-first order) with the halo that a
    filter of degree ``rings`` needs.  Returns a list of ``Part``."""
    n = valid.count(n, "n", minimum=1)
    parts = valid.count(parts, "parts", minimum=1)
    rings = valid.count(rings, "rings", minimum=0)
    F = np.asarray(faces)
    if F.ndim != 2 or F.shape[1] < 3 or not np.issubdtype(F.dtype, np.integer):
        raise ValueError(f"faces must be an (m, k) integer array with k >= 3, got shape {F.shape}")
    if F.size and (F.min() < 0 or F.max() >= n):
        raise ValueError(f"faces hold a vertex index outside 0 .. {n - 1}")
    A = _adjacency(n, F)
    order = _bfs_order(A)
    out = []
    for own in np.array_split(order, min(parts, n)):
        inner = np.zeros(n, dtype=bool)  # the part and its first rings - 1 rings
        inner[own] = True
        frontier = inner.copy()
        for _ in range(max(rings - 1, 0)):
            frontier = (A @ frontier) > 0
            frontier &= ~inner
            if not frontier.any():
                break
            inner |= frontier
        keep = np.flatnonzero(inner[F].any(axis=1)) if rings > 0 else np.zeros(0, dtype=np.int64)
        local = np.zeros(n, dtype=bool)
        local[own] = True
        local[F[keep].ravel()] = True
        vertices = np.flatnonzero(local)
        out.append(Part(vertices, keep, np.searchsorted(vertices, np.sort(own))))
    return out
