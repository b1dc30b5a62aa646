"""The operator's memory order: when to renumber its rows breadth-first,
the renumbering itself (breadth-first, in two halves of the mesh numbered
by two threads when there are coordinates, then rows sorted by length
within windows of 16), and row gathers between the two numberings.

Renumbering changes only the memory layout: results are bitwise the same,
since each row keeps its neighbours in the same order (docs/core.md).
"""

import numpy as np

from .._core import bytes_ptr, check, lib, ptr, ptr_or_null


def poor_locality(rowptr, col, n, samples=4096):
    """True for large operators where more than 1 % of the entries of
    sampled rows join vertices more than 8 sqrt(n) apart in memory (a
    well ordered surface mesh has a front of about sqrt(n) vertices; a
    grid-ordered one has next to no such entries, a subdivided one
    where new vertices were appended has many; breadth-first order has
    none).  Measured: 88 % on the 1M-vertex subdivided bunny, 21 % on
    pymeshlab's bunny (a pass 1.4-1.8x faster after renumbering), 1.8-3.5 %
    on create_sphere (its subdivision levels: a pass 1.7-2.1x faster
    after renumbering at 655k vertices), 0.08-0.34 % on grid tori."""
    if n < 20000 or rowptr[-1] == 0:
        return False
    rows = np.unique(np.linspace(0, n - 1, samples).astype(np.int64))
    start, count = rowptr[rows], np.diff(rowptr)[rows]
    if count.sum() == 0:
        return False
    entry = np.repeat(start - np.cumsum(count) + count, count) + np.arange(count.sum())
    gap = np.abs(col[entry].astype(np.int64) - np.repeat(rows, count))
    return float(np.mean(gap > 8.0 * np.sqrt(n))) > 0.01


def bfs_renumber(op, rowptr, col, val, rowscale, diag, part=None):
    """The operator ``op`` (over the given arrays) renumbered in breadth-first
    order: returns ``(order, inverse, rowptr, col, val, rowscale, diag)``,
    internal row r being vertex ``order[r]``.  With ``part`` ((n,) uint8),
    the parts one after the other, each swept by its own thread
    (``ps_operator_bfs_renumber_parts``)."""
    n = len(diag)
    order = np.empty(n, dtype=np.int32)
    inverse = np.empty(n, dtype=np.int32)
    new_rowptr = np.empty_like(rowptr)
    new_col = np.empty_like(col)
    new_val = None if val is None else np.empty_like(val)
    new_rowscale = np.empty_like(rowscale)
    new_diag = np.empty_like(diag)
    outputs = (ptr(order), ptr(inverse), ptr(new_rowptr), ptr_or_null(new_col), ptr(new_val),
               ptr(new_rowscale), ptr(new_diag))  # fmt: skip
    if part is None:
        err = lib.ps_operator_bfs_renumber(op, *outputs)
    else:
        err = lib.ps_operator_bfs_renumber_parts(op, ptr(part), *outputs)
    check(err, "reorder")
    return order, inverse, new_rowptr, new_col, new_val, new_rowscale, new_diag


def sort_windows(op, order, inverse, rowptr, col, val, rowscale, diag, out=None):
    """The operator ``op`` (over the given arrays) with its rows sorted by
    length within each window of 16 (``ps_operator_sort_windows``): returns
    ``(rowptr, col, val, rowscale, diag)``, written into ``out`` (arrays of
    the same shapes, apart from the inputs) when given; ``order`` and
    ``inverse`` are updated in place."""
    if out is None:
        out = tuple(None if a is None else np.empty_like(a) for a in (rowptr, col, val, rowscale, diag))
    o_rowptr, o_col, o_val, o_rowscale, o_diag = out
    work = np.empty(len(diag), dtype=np.int32)
    check(
        lib.ps_operator_sort_windows(
            op, ptr(order), ptr(inverse), ptr(o_rowptr), ptr_or_null(o_col), ptr(o_val),
            ptr(o_rowscale), ptr(o_diag), ptr(work), work.nbytes,
        ),
        "reorder",
    )  # fmt: skip
    return o_rowptr, o_col, o_val, o_rowscale, o_diag


def split_vertices(vertices):
    """(n,) uint8: 0 for the lower half of the vertices along the longest
    side of their bounding box, 1 for the upper half
    (``ps_split_vertices``)."""
    part = np.empty(len(vertices), dtype=np.uint8)
    check(lib.ps_split_vertices(len(vertices), ptr(vertices), ptr(part)), "reorder")
    return part


def gather_rows(x, index):
    """``y[r] = x[index[r]]`` in C (ps_gather_rows, threaded), for any
    C-contiguous array whose first axis has ``len(index)`` rows."""
    x = np.ascontiguousarray(x)
    y = np.empty_like(x)
    row_bytes = x.strides[0] if x.ndim > 1 else x.itemsize
    check(
        lib.ps_gather_rows(len(index), row_bytes, ptr(index), bytes_ptr(x), bytes_ptr(y)),
        "gather rows",
    )
    return y


__all__ = ["bfs_renumber", "gather_rows", "poor_locality", "sort_windows"]
