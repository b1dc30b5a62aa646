"""Row-normalised operators from weighted neighbour lists, built in numpy:
the common last step of the point-cloud, volume-mesh and crease builders
(``points.py``, ``cells.py``, ``creases.py``), whose rows are not those of
the C builders (Gaussian weights, rows restricted to part of their
neighbours).

Row i of ``K = diag(s) - W`` gets ``w_ij = a_ij / sum_j a_ij`` over the
entries given for it, so ``s_i = 1``; a row without entries (fixed,
isolated) stays empty, ``s_i = 0`` (docs/design.md, "Laplacian rows with no
neighbours").  When the entries form a symmetric A, K is self-adjoint in
``M = diag(sum_j a_ij)`` (docs/design.md, "the inner product").
"""

import numpy as np

from .build import CSRArrays


def symmetric_pairs(i, j, n):
    """The undirected pairs ``{i, j}`` (i != j) named by the directed lists
    i, j, once each, as two int64 arrays with ``lo < hi`` sorted by (lo, hi)."""
    i = np.asarray(i, dtype=np.int64).ravel()
    j = np.asarray(j, dtype=np.int64).ravel()
    keep = i != j
    lo = np.minimum(i[keep], j[keep])
    hi = np.maximum(i[keep], j[keep])
    key = np.sort(lo * n + hi)  # sort, not np.unique: its hash path is slower here
    if key.size:
        key = key[np.concatenate(([True], key[1:] != key[:-1]))]
    return key // n, key % n


def weighted_operator(n, rows, cols, a, *, empty=None, self_adjoint, weights, boundary, boundary_vertices):
    """The CSR arrays of the row-normalised operator with entries
    ``(rows[e], cols[e])`` of raw weight ``a[e] > 0`` (distinct pairs, no
    diagonal; entries of zero weight are dropped), rows flagged in ``empty``
    emptied.  ``self_adjoint``: the caller's statement that the entries kept
    form a symmetric A, so that the row sums of A are the mass (vertices
    without entries: mass 1); otherwise ``mass`` is None."""
    rows = np.asarray(rows, dtype=np.int64).ravel()
    cols = np.asarray(cols, dtype=np.int64).ravel()
    a = np.asarray(a, dtype=np.float64).ravel()
    keep = a > 0
    if empty is not None:
        keep &= ~np.asarray(empty, dtype=bool)[rows]
    rows, cols, a = rows[keep], cols[keep], a[keep]
    # CSR order: by row, then by column (a stable, deterministic layout)
    order = np.argsort(rows * n + cols)  # one int64 key: faster than lexsort
    rows, cols, a = rows[order], cols[order], a[order]
    count = np.bincount(rows, minlength=n)
    rowptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(count, out=rowptr[1:])
    rowsum = np.bincount(rows, weights=a, minlength=n)
    has = count > 0
    diag = has.astype(np.float64)
    rowscale = np.zeros(n, dtype=np.float64)
    rowscale[has] = 1.0 / count[has]
    # uniform rows (every raw weight of the row equal) need no values
    uniform = bool(np.all(a == a[rowptr[:-1][rows]])) if a.size else True
    val = None if uniform else a / rowsum[rows]
    mass = None
    if self_adjoint:
        mass = np.where(has, rowsum, 1.0)
    return CSRArrays(
        n, rowptr, cols.astype(np.int32), val, rowscale, diag, mass,
        np.asarray(boundary_vertices, dtype=bool), weights, boundary, trusted=False,
    )  # fmt: skip


__all__ = ["symmetric_pairs", "weighted_operator"]
