"""Volume meshes: the Laplacian of a tetrahedral or hexahedral mesh
(``Laplacian.from_cells``).

Neighbours are joined by the edges of the cells: the 6 vertex pairs of a
tetrahedron, the 12 edges of a hexahedron in VTK's vertex order (0-3 the
bottom quad, 4-7 the top one, i + 4 above i).  A boundary face is a face
(a triangle of a tetrahedron, a quad of a hexahedron) used by exactly one
cell; the boundary surface is made of them.  Mixed meshes of both kinds
come as a list of index lists.

Boundary rules:

- ``"graph"``: every vertex averages all its cell neighbours; K is
  self-adjoint in ``mass`` (docs/design.md, "the inner product").
- ``"fixed"``: vertices of the boundary surface keep their values bit for
  bit (empty rows, docs/design.md, "Laplacian rows with no neighbours").
- ``"surface"``: boundary vertices are smoothed along the boundary surface
  only: their neighbours are restricted to their neighbours across
  boundary-face edges (MeshLab's boundary rule for surface meshes, one
  dimension up; without the vertex itself, so ``K = diag(s) - W`` keeps
  row sums 1).  Interior vertices average all their neighbours.  K is then
  block triangular (the boundary rows never read interior vertices): its
  spectrum is that of the interior block and of the surface Laplacian,
  real and in [0, 2], but no diagonal product makes it self-adjoint and
  ``mass`` is None.
"""

import numpy as np

from .._core import validate as valid
from . import build
from .weighted import symmetric_pairs, weighted_operator

WEIGHTS = ("uniform", "inverse_length")
BOUNDARIES = ("graph", "fixed", "surface")

# arity: (name, edges, faces); faces are cyclic, so consecutive vertices of
# a face are the edges of the boundary surface
CELL_TYPES = {
    4: (
        "tetrahedron",
        ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)),
        ((1, 2, 3), (0, 3, 2), (0, 1, 3), (0, 2, 1)),
    ),
    8: (
        "hexahedron",
        ((0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7)),
        ((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)),
    ),
}


def _indices(cells, n):
    """The index checks of faces (pysmooth._core.validate), worded for cells."""
    try:
        return valid.faces(cells, n)
    except (TypeError, ValueError) as exc:
        raise type(exc)(str(exc).replace("faces", "cells").replace("face ", "cell ")) from None


def parse_cells(cells, n):
    """Cells as ``{arity: (cell numbers, (m_a, arity) int64 vertices)}`` for
    arities 4 (tetrahedra) and 8 (hexahedra), checked: integer indices in
    range, no vertex twice in a cell."""
    kinds = "(m, 4) for tetrahedra or (m, 8) for hexahedra"
    if isinstance(cells, np.ndarray) and cells.dtype != object:
        if cells.ndim != 2 or cells.shape[1] not in CELL_TYPES:
            raise ValueError(f"cells must have shape {kinds}, got {cells.shape}")
        _, flat, arity = _indices(cells, n)
        groups = {arity: (np.arange(cells.shape[0]), flat.reshape(-1, arity).astype(np.int64))}
    else:
        try:
            sizes = np.array([np.size(c) for c in cells], dtype=np.int64)
        except TypeError as exc:
            raise TypeError(f"cells must be an integer array {kinds}, or a list of index lists") from exc
        bad = np.flatnonzero((sizes != 4) & (sizes != 8))
        if bad.size:
            raise ValueError(
                f"cell {int(bad[0])} has {int(sizes[bad[0]])} vertices: a tetrahedron has 4, a hexahedron 8"
            )
        fstart, flat, _ = _indices(cells, n)
        groups = {}
        for arity in CELL_TYPES:
            which = np.flatnonzero(sizes == arity)
            if which.size:
                pick = (fstart[which][:, None] + np.arange(arity)).ravel()
                groups[arity] = (which, flat[pick].reshape(-1, arity).astype(np.int64))
    for arity, (which, c) in groups.items():
        s = np.sort(c, axis=1)
        rep = np.flatnonzero(np.any(s[:, 1:] == s[:, :-1], axis=1))
        if rep.size:
            row = s[rep[0]]
            vertex = int(row[1:][row[1:] == row[:-1]][0])
            raise ValueError(
                f"cell {int(which[rep[0]])} repeats vertex {vertex}: a {CELL_TYPES[arity][0]} "
                f"needs {arity} distinct vertices"
            )
    return groups


def cell_topology(groups, n):
    """``(lo, hi, boundary_vertices, surface_lo, surface_hi)``: the cell
    edges once each, the vertices of boundary faces, and the edges of the
    boundary surface once each."""
    ei, ej, surf_i, surf_j = [], [], [], []
    bverts = np.zeros(n, dtype=bool)
    for arity, (_, c) in groups.items():
        _, edges, faces = CELL_TYPES[arity]
        for a, b in edges:
            ei.append(c[:, a])
            ej.append(c[:, b])
        f = np.concatenate([c[:, list(face)] for face in faces])  # (len(faces) m, size)
        _, inverse, count = np.unique(np.sort(f, axis=1), axis=0, return_inverse=True, return_counts=True)
        boundary = f[count[inverse.ravel()] == 1]
        bverts[boundary.ravel()] = True
        size = boundary.shape[1]
        for s in range(size):
            surf_i.append(boundary[:, s])
            surf_j.append(boundary[:, (s + 1) % size])

    def pairs(i, j):
        if not i:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        return symmetric_pairs(np.concatenate(i), np.concatenate(j), n)

    lo, hi = pairs(ei, ej)
    slo, shi = pairs(surf_i, surf_j)
    return lo, hi, bverts, slo, shi


def cells_operator(vertices, cells, *, weights="uniform", boundary="graph", fixed=None):
    """The CSR arrays of the Laplacian of a volume mesh (the arguments of
    ``pysmooth.Laplacian.from_cells``)."""
    v = valid.vertices(vertices)
    n = v.shape[0]
    valid.choice(weights, "weights", WEIGHTS)
    valid.choice(boundary, "boundary", BOUNDARIES)
    flags = valid.mask(fixed, n)
    groups = parse_cells(cells, n)
    lo, hi, bverts, slo, shi = cell_topology(groups, n)
    if boundary in ("graph", "fixed"):
        keep = np.zeros(n, dtype=bool) if flags is None else flags.astype(bool)
        if boundary == "fixed":
            keep |= bverts
        arrays = build.edges_operator(
            n,
            np.column_stack([lo, hi]),
            weights=weights,
            vertices=v if weights == "inverse_length" else None,
            boundary="graph",
            fixed=keep if keep.any() else None,
        )
        arrays.boundary_vertices = bverts
        arrays.boundary = boundary
        return arrays
    # "surface": interior rows keep every cell edge, boundary rows only the
    # edges of the boundary surface (both directions of each)
    inner = ~bverts[lo]
    inner_rev = ~bverts[hi]
    rows = np.concatenate([lo[inner], hi[inner_rev], slo, shi])
    cols = np.concatenate([hi[inner], lo[inner_rev], shi, slo])
    a = np.ones(rows.size)
    if weights == "inverse_length":
        length = np.linalg.norm(v[rows] - v[cols], axis=1)
        if np.any(length == 0):
            e = int(np.argmax(length == 0))
            raise ValueError(
                f"cells: the edge ({int(rows[e])}, {int(cols[e])}) has zero length; "
                'weights="inverse_length" needs distinct vertex positions'
            )
        a = 1.0 / length
    empty = None if flags is None else flags.astype(bool)
    return weighted_operator(
        n,
        rows,
        cols,
        a,
        empty=empty,
        # without a boundary surface and fixed vertices, the graph Laplacian
        self_adjoint=not bverts.any() and (empty is None or not empty.any()),
        weights=weights,
        boundary="surface",
        boundary_vertices=bverts,
    )


__all__ = ["BOUNDARIES", "CELL_TYPES", "WEIGHTS", "cell_topology", "cells_operator", "parse_cells"]
