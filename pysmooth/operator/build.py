"""The C builders of the operator: mesh faces, graph edges or a weight
matrix in, the CSR arrays of ``K = diag(s) - W`` out (no operator object).

Every input is validated here, at the boundary, before C sees it; the C
builders then guarantee what ``Laplacian`` would
otherwise check again (distinct columns, finite weights, row sums).
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from .._core import check, ffi, lib, ptr, ptr_or_null
from .._core import validate as valid

WEIGHTS = {
    "uniform": lib.PS_WEIGHTS_UNIFORM,
    "cotangent": lib.PS_WEIGHTS_COTANGENT,
    "inverse_length": lib.PS_WEIGHTS_INVERSE_LENGTH,
}
BOUNDARIES = {
    "graph": lib.PS_BOUNDARY_GRAPH,
    "fixed": lib.PS_BOUNDARY_FIXED,
    "meshlab": lib.PS_BOUNDARY_MESHLAB,
}


@dataclass
class CSRArrays:
    """The arrays of one operator, in vertex order.

    ``val`` is None when every entry of row i weighs ``rowscale[i]``
    (uniform weights); ``mass`` is None when no diagonal inner product
    makes K self-adjoint."""

    n: int
    rowptr: np.ndarray
    col: np.ndarray
    val: Optional[np.ndarray]
    rowscale: np.ndarray
    diag: np.ndarray
    mass: Optional[np.ndarray]
    boundary_vertices: Optional[np.ndarray]
    weights: str
    boundary: str
    trusted: bool  # built by pysmooth's own C builders


def c_faces(fstart, fvert, arity):
    """The C view (``ps_faces *``) of checked faces (``validate.faces``) and
    the bound on the operator entries they make (``ps_faces_entry_bound``).
    The arrays must outlive the returned struct."""
    cfaces = ffi.new("ps_faces *")
    cfaces.nfaces = len(fvert) // max(arity, 1) if fstart is None else len(fstart) - 1
    cfaces.fstart = ffi.NULL if fstart is None else ptr(fstart)
    cfaces.arity = arity
    cfaces.fvert = ptr_or_null(fvert)
    bound = ffi.new("int64_t *")
    check(lib.ps_faces_entry_bound(cfaces, bound), "faces")
    return cfaces, int(bound[0])


def faces_operator(vertices, faces, *, weights, boundary, fixed):
    """The CSR arrays of the Laplacian of a polygon mesh (the arguments of
    ``pysmooth.Laplacian.from_mesh``)."""
    # uniform weights need only the vertex count: no contiguous copy
    v = valid.vertices(vertices, convert=weights != "uniform")
    n = v.shape[0]
    w = WEIGHTS[valid.choice(weights, "weights", tuple(WEIGHTS))]
    b = BOUNDARIES[valid.choice(boundary, "boundary", tuple(BOUNDARIES))]
    if boundary == "meshlab" and weights != "uniform":
        raise ValueError(
            'boundary="meshlab" reproduces MeshLab\'s uniform-weight rule; use weights="uniform"'
        )
    fstart, fvert, arity = valid.faces(faces, n)
    if weights == "cotangent" and (arity != 3 if fstart is None else np.any(np.diff(fstart) != 3)):
        raise ValueError('weights="cotangent" needs a triangle mesh (every face with 3 vertices)')
    flags = valid.mask(fixed, n)
    cfaces, bound = c_faces(fstart, fvert, arity)
    return _build(
        lib.ps_laplacian_from_faces,
        n,
        (cfaces,),
        bound,
        None if weights == "uniform" else v,
        w,
        b,
        flags,
        weights,
        boundary,
    )


def edges_operator(n, edges, *, weights, vertices, boundary, fixed):
    """The CSR arrays of the Laplacian of a graph (the arguments of
    ``pysmooth.Laplacian.from_edges``)."""
    n = valid.count(n, "n", minimum=1)
    if n > valid.INT32_MAX:
        raise ValueError(f"n = {n}: at most {valid.INT32_MAX} vertices are supported")
    w = WEIGHTS[valid.choice(weights, "weights", ("uniform", "inverse_length"))]
    b = BOUNDARIES[valid.choice(boundary, "boundary", ("graph", "fixed"))]
    v = None
    if weights == "inverse_length":
        if vertices is None:
            raise ValueError('weights="inverse_length" needs vertices=(n, 3) coordinates')
        v = valid.vertices(vertices)
        if v.shape[0] != n:
            raise ValueError(f"vertices has {v.shape[0]} rows, expected n = {n}")
    e = valid.edges(edges, n)
    flags = valid.mask(fixed, n)
    ne = e.size // 2
    return _build(
        lib.ps_laplacian_from_edges,
        n,
        (ne, ptr_or_null(e)),
        2 * ne,
        v,
        w,
        b,
        flags,
        weights,
        boundary,
    )


def _build(cfunc, n, topology, cap, v, w, b, flags, weights, boundary):
    rowptr = np.empty(n + 1, dtype=np.int64)
    col = np.empty(max(cap, 1), dtype=np.int32)
    rowscale = np.empty(n, dtype=np.float64)
    diag = np.empty(n, dtype=np.float64)
    mass = np.empty(n, dtype=np.float64)
    bflag = np.empty(n, dtype=np.uint8)
    opt = ffi.new("ps_build_options *")  # zeroed: flags 0
    opt.weights, opt.boundary = w, b
    opt.vertices, opt.fixed = ptr(v), ptr(flags)
    out = ffi.new("ps_build_output *")
    out.rowptr, out.col, out.capacity = ptr(rowptr), ptr(col), cap
    out.rowscale, out.diag, out.mass, out.boundary_flag = ptr(rowscale), ptr(diag), ptr(mass), ptr(bflag)
    wsize = lib.ps_laplacian_work_size(n)
    scratch = [np.empty(max(int(wsize), 1), dtype=np.uint8)]  # freed after the build

    def run(val):
        out.val = ptr(val)
        return cfunc(n, *topology, opt, ptr(scratch[0]), wsize, out)

    # Uniform weights need no per-entry values (rows carry rowscale),
    # which saves 8 bytes per half-edge; only the MeshLab rule on
    # non-manifold edges gives unequal weights and needs them after all.
    val = None
    code = run(None) if weights == "uniform" else lib.PS_ECAPACITY
    if code == lib.PS_ECAPACITY:
        val = np.empty(max(cap, 1), dtype=np.float64)
        code = run(val)
    check(code, "could not build the Laplacian")
    scratch.clear()
    # Shrink the entry arrays to the entries written, in place (realloc:
    # no copy, the tail goes back to the system; no views of them exist).
    nnz = int(out.nnz)
    col.resize(max(nnz, 1), refcheck=False)
    col = col[:nnz]
    if out.uniform or val is None:
        val = None
    else:
        val.resize(max(nnz, 1), refcheck=False)
        val = val[:nnz]
    empty = np.diff(rowptr) == 0
    bverts = bflag.astype(bool)
    self_adjoint = not (flags is not None and flags.any())
    if boundary in ("fixed", "meshlab") and bverts.any():
        self_adjoint = False
    if self_adjoint:
        mass[empty] = 1.0
    return CSRArrays(
        n, rowptr, col, val, rowscale, diag, mass if self_adjoint else None, bverts,
        weights, boundary, trusted=True,
    )  # fmt: skip


def matrix_operator(W, *, mass):
    """The CSR arrays of ``K = diag(s) - W`` for a weight matrix (the
    arguments of ``pysmooth.Laplacian.from_matrix``)."""
    import scipy.sparse as sp

    if not sp.issparse(W):
        arr = np.asarray(W)
        if arr.dtype == object or not np.issubdtype(arr.dtype, np.number):
            raise TypeError(f"W must be a scipy.sparse matrix or a numeric array, got {type(W).__name__}")
        W = sp.csr_matrix(arr)
    W = sp.csr_matrix(W, dtype=np.float64)
    if W.ndim != 2 or W.shape[0] != W.shape[1] or W.shape[0] == 0:
        raise ValueError(f"W must be a non-empty square matrix, got shape {W.shape}")
    W = (W - sp.diags(W.diagonal())).tocsr()
    W.eliminate_zeros()
    W.sort_indices()
    if not np.all(np.isfinite(W.data)):
        raise ValueError("W holds NaN or infinite weights")
    n = W.shape[0]
    diag = np.asarray(W.sum(axis=1)).ravel()
    if mass is not None:
        m = valid.signal(mass, n, name="mass")[0].ravel()
        if np.any(m <= 0):
            raise ValueError("mass must be positive")
        mass = m
    return CSRArrays(
        n, W.indptr.astype(np.int64), W.indices.astype(np.int32), W.data, np.zeros(n), diag,
        mass, None, "custom", "graph", trusted=False,
    )  # fmt: skip
