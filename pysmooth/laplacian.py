"""The operator layer: the Laplacian K = diag(s) - W of a mesh, a graph or a
user weight matrix (paper section 2, eq. 2.2), built once in C as CSR.

``(K x)_i = sum_{j in i*} w_ij (x_i - x_j)``; a vertex with an empty
neighbourhood has a zero row (it is a fixed point).  With row-normalised
weights ``W = M^-1 A`` (A symmetric) K is self-adjoint in ``<x, y> = x^T M y``;
``Laplacian.mass`` is that diagonal M (DESIGN.md section 3).
"""
import numpy as np

from . import _validate as check
from ._lib import check as check_code
from ._lib import ffi, lib, ptr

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


class Laplacian:
    """The operator K of a mesh or graph, stored as CSR.

    Build it with :meth:`from_mesh`, :meth:`from_edges` or
    :meth:`from_matrix`.  Attributes:

    n : int
        number of vertices (rows).
    kmax : float
        an upper bound of the spectrum of K (Gershgorin: the largest
        ``s_i + sum_j |w_ij|``; 2 or less whenever the weights are
        non-negative).  Chebyshev designs use an interval ``[0, kmax]``.
    mass : ndarray or None
        the diagonal M in which K is self-adjoint (vertex degree for uniform
        weights, row sums of the cotangent or inverse-length weights), or
        None when no such M exists: the MeshLab rule on a mesh with a
        boundary, and any operator with fixed vertices.  Vertices with no
        neighbours get mass 1.
    boundary_vertices : ndarray of bool
        vertices on a boundary edge (an edge used by exactly one face; for
        graphs: vertices of degree one).
    fixed_vertices : ndarray of bool
        vertices whose row is empty (fixed, boundary-fixed or unreferenced).
    weights, boundary : str
        how the operator was built.
    factor_dtype : numpy dtype
        the precision lambda-mu factors are rounded to before they are
        applied: float32 for ``boundary="meshlab"`` (pymeshlab passes lambda
        and mu as C floats), float64 otherwise.
    """

    def __init__(self, n, rowptr, col, val, rowscale, diag, *, mass=None,
                 boundary_vertices=None, weights="custom", boundary="graph", _trusted=False):
        # _trusted: the arrays come from pysmooth's own C builders, which
        # already guarantee what the checks below would verify again
        self.n = int(n)
        if not 0 <= self.n <= check.INT32_MAX:
            raise ValueError(f"n must be in 0 .. {check.INT32_MAX}, got {self.n}")
        col = np.asarray(col)
        if not _trusted and col.size and (col.min() < 0 or col.max() >= self.n):
            raise ValueError(f"col holds a column index outside 0 .. {self.n - 1}")  # before int32 wraps it
        self._rowptr = np.ascontiguousarray(rowptr, dtype=np.int64)
        self._col = np.ascontiguousarray(col, dtype=np.int32)
        self._val = None if val is None else np.ascontiguousarray(val, dtype=np.float64)
        self._rowscale = np.ascontiguousarray(rowscale, dtype=np.float64)
        self._diag = np.ascontiguousarray(diag, dtype=np.float64)
        self.mass = None if mass is None else np.ascontiguousarray(mass, dtype=np.float64)
        # the C check reads these arrays at the sizes n implies: check them first
        sizes = {"rowptr": (self._rowptr, self.n + 1), "rowscale": (self._rowscale, self.n),
                 "diag": (self._diag, self.n)}
        for name, (arr, size) in sizes.items():
            if arr.shape != (size,):
                raise ValueError(f"{name} must have shape ({size},), got {arr.shape}")
        degree = np.diff(self._rowptr)
        if self._rowptr[0] != 0 or (not _trusted and np.any(degree < 0)):
            raise ValueError("invalid operator: rowptr must start at 0 and be non-decreasing")
        nnz = int(self._rowptr[-1])
        for name, arr in (("col", self._col), ("val", self._val)):
            if arr is not None and arr.shape != (nnz,):
                raise ValueError(f"{name} must have shape (rowptr[-1],) = ({nnz},), got {arr.shape}")
        if self.mass is not None and self.mass.shape != (self.n,):
            raise ValueError(f"mass must have shape ({self.n},), got {self.mass.shape}")
        if boundary_vertices is None:
            boundary_vertices = np.zeros(self.n, dtype=bool)
        self.boundary_vertices = np.asarray(boundary_vertices, dtype=bool)
        self.fixed_vertices = degree == 0
        self.weights = weights
        self.boundary = boundary
        self.factor_dtype = np.dtype(np.float32 if boundary == "meshlab" else np.float64)
        self.kmax = self._gershgorin(degree)
        self._perm = None  # internal row r is vertex _perm[r] (None: same numbering)
        self._inv = None
        self._make_op()
        if not _trusted:
            check_code(lib.ps_operator_check(self._op), "invalid operator")

    def _make_op(self):
        self._empty_rows = np.flatnonzero(np.diff(self._rowptr) == 0)  # internal order
        self._op = ffi.new("ps_operator *")
        self._op.n = self.n
        self._op.rowptr = ptr(self._rowptr)
        self._op.col = ptr(self._col) if self._col.size else ffi.NULL
        self._op.val = ptr(self._val)
        self._op.rowscale = ptr(self._rowscale)
        self._op.diag = ptr(self._diag)

    # ------------------------------------------------------------ numbering
    def _reorder(self, mode):
        """Renumber the internal CSR in breadth-first order when that helps
        locality (mode "auto"), always (True) or never (False).  Results are
        bitwise the same either way: only the memory layout changes."""
        if mode not in ("auto", True, False):
            raise ValueError(f"reorder must be 'auto', True or False; got {mode!r}")
        if mode is False or self.n < 2 or (mode == "auto" and not self._poor_locality()):
            return
        order = np.empty(self.n, dtype=np.int32)
        inverse = np.empty(self.n, dtype=np.int32)
        rowptr = np.empty_like(self._rowptr)
        col = np.empty_like(self._col)
        val = None if self._val is None else np.empty_like(self._val)
        rowscale = np.empty_like(self._rowscale)
        diag = np.empty_like(self._diag)
        check_code(lib.ps_operator_bfs_renumber(self._op, ptr(order), ptr(inverse), ptr(rowptr),
                                                ptr(col) if col.size else ffi.NULL, ptr(val),
                                                ptr(rowscale), ptr(diag)), "reorder")
        self._rowptr, self._col, self._val = rowptr, col, val
        self._rowscale, self._diag = rowscale, diag
        self._perm, self._inv = order, inverse
        self._make_op()

    def _poor_locality(self, samples=4096):
        """True for large operators where more than 5 % of the entries of
        sampled rows join vertices more than 8 sqrt(n) apart in memory (a
        well ordered surface mesh has a front of about sqrt(n) vertices; a
        grid-ordered one has next to no such entries, a subdivided one
        where new vertices were appended has many).  Measured: 88 % on the
        1M-vertex subdivided bunny, 21 % on pymeshlab's bunny (a pass 1.4-1.8x
        faster after renumbering), 2-4 % on create_sphere (1.1-1.2x, less
        than the renumbering costs one filter), 0.1 % on a grid torus."""
        if self.n < 20000 or self.nnz == 0:
            return False
        rows = np.unique(np.linspace(0, self.n - 1, samples).astype(np.int64))
        start, count = self._rowptr[rows], np.diff(self._rowptr)[rows]
        if count.sum() == 0:
            return False
        entry = np.repeat(start - np.cumsum(count) + count, count) + np.arange(count.sum())
        gap = np.abs(self._col[entry].astype(np.int64) - np.repeat(rows, count))
        return float(np.mean(gap > 8.0 * np.sqrt(self.n))) > 0.05

    @property
    def reordered(self):
        """Whether the internal numbering differs from the vertices'."""
        return self._perm is not None

    def _internal(self, x):
        """(n, d) C-contiguous rows in vertex order -> internal order (a new
        array if permuted)."""
        return x if self._perm is None else _gather_rows(x, self._perm)

    def _external(self, y):
        """(n, d) C-contiguous rows in internal order -> vertex order."""
        return y if self._inv is None else _gather_rows(y, self._inv)

    # ------------------------------------------------------------ builders
    @classmethod
    def from_mesh(cls, vertices, faces, *, weights="uniform", boundary="graph", fixed=None,
                  reorder="auto"):
        """The Laplacian of a polygon mesh.

        vertices : (n, 3) array of coordinates (finite).
        faces : (m, k) integer array (k = 3 for triangles) or a list of
            index lists (polygons; edges join consecutive vertices).
        weights : "uniform" (1/|i*|), "cotangent" (row-normalised
            ``(cot a + cot b) / 2``; triangles only) or "inverse_length"
            (Fujiwara, ``1/|x_i - x_j|`` normalised).  Cotangent weights of
            edges facing obtuse angles are negative and are kept as they
            are: K stays self-adjoint in ``mass`` and positive
            semi-definite, but its spectrum can exceed 2 (``kmax`` says how
            far).  A row whose weights sum to 0 or less, or cancel to 1e-6
            of their absolute sum or less (a sliver triangle on a boundary,
            whose normalised weights would be huge), raises ValueError.
            Degenerate (zero-area) triangles add no cotangent weight.
        boundary : "graph" (plain first-order neighbourhoods), "fixed"
            (vertices on a boundary edge do not move) or "meshlab" (VCG's
            rule: interior edges counted once per incident face; a vertex on
            a boundary edge averages itself and its boundary neighbours).
        fixed : boolean mask (n,) or index array of vertices that must not
            move (their neighbourhood is emptied).
        reorder : "auto" (default), True or False: store the operator in a
            breadth-first vertex order when the mesh's own order has poor
            locality (e.g. after subdivision), which makes each mat-vec
            faster.  Invisible from outside: results are bitwise the same
            and every array in and out is in the mesh's vertex order.

        Repeated vertices in a face (self-edges) are ignored; duplicate
        faces count as separate faces (they make their edges look interior
        to the boundary rules); edges of three or more faces are interior;
        vertices no face uses get empty rows and never move.
        """
        # uniform weights need only the vertex count: no contiguous copy
        v = check.vertices(vertices, convert=weights != "uniform")
        n = v.shape[0]
        w = WEIGHTS[check.choice(weights, "weights", tuple(WEIGHTS))]
        b = BOUNDARIES[check.choice(boundary, "boundary", tuple(BOUNDARIES))]
        if boundary == "meshlab" and weights != "uniform":
            raise ValueError('boundary="meshlab" reproduces MeshLab\'s uniform-weight rule; use weights="uniform"')
        fstart, fvert, arity = check.faces(faces, n)
        if weights == "cotangent" and (arity != 3 if fstart is None else np.any(np.diff(fstart) != 3)):
            raise ValueError('weights="cotangent" needs a triangle mesh (every face with 3 vertices)')
        flags = check.mask(fixed, n)
        cfaces = ffi.new("ps_faces *")
        cfaces.nfaces = len(fvert) // max(arity, 1) if fstart is None else len(fstart) - 1
        cfaces.fstart = ffi.NULL if fstart is None else ptr(fstart)
        cfaces.arity = arity
        cfaces.fvert = ptr(fvert) if fvert.size else ffi.NULL
        bound = ffi.new("int64_t *")
        check_code(lib.ps_faces_entry_bound(cfaces, bound), "faces")
        return cls._build(lib.ps_laplacian_from_faces, n, (cfaces,), int(bound[0]),
                          None if weights == "uniform" else v,
                          w, b, flags, weights, boundary, reorder)

    @classmethod
    def from_edges(cls, n, edges, *, weights="uniform", vertices=None, boundary="graph", fixed=None,
                   reorder="auto"):
        """The Laplacian of a graph or curve with n vertices and (m, 2) edges.

        weights : "uniform" or "inverse_length" (needs ``vertices`` (n, 3)).
        boundary : "graph" or "fixed" (vertices of degree one, e.g. the two
            ends of an open polyline, do not move).
        Duplicate edges and self-edges are ignored.  reorder: as in
        :meth:`from_mesh`.
        """
        n = check.count(n, "n", minimum=1)
        if n > check.INT32_MAX:
            raise ValueError(f"n = {n}: at most {check.INT32_MAX} vertices are supported")
        w = WEIGHTS[check.choice(weights, "weights", ("uniform", "inverse_length"))]
        b = BOUNDARIES[check.choice(boundary, "boundary", ("graph", "fixed"))]
        v = None
        if weights == "inverse_length":
            if vertices is None:
                raise ValueError('weights="inverse_length" needs vertices=(n, 3) coordinates')
            v = check.vertices(vertices)
            if v.shape[0] != n:
                raise ValueError(f"vertices has {v.shape[0]} rows, expected n = {n}")
        e = check.edges(edges, n)
        flags = check.mask(fixed, n)
        ne = e.size // 2
        return cls._build(lib.ps_laplacian_from_edges, n, (ne, ptr(e) if e.size else ffi.NULL),
                          2 * ne, v, w, b, flags, weights, boundary, reorder)

    @classmethod
    def _build(cls, cfunc, n, topology, cap, v, w, b, flags, weights, boundary, reorder):
        rowptr = np.empty(n + 1, dtype=np.int64)
        col = np.empty(max(cap, 1), dtype=np.int32)
        rowscale = np.empty(n, dtype=np.float64)
        diag = np.empty(n, dtype=np.float64)
        mass = np.empty(n, dtype=np.float64)
        bflag = np.empty(n, dtype=np.uint8)
        uniform = ffi.new("int *")
        wsize = lib.ps_laplacian_work_size(n, cap)
        work = np.empty(max(int(wsize), 1), dtype=np.uint8)

        def run(val):
            return cfunc(n, *topology, ptr(v), w, b, ptr(flags), cap, ptr(work), wsize,
                         ptr(rowptr), ptr(col), ptr(val), ptr(rowscale), ptr(diag),
                         ptr(mass), ptr(bflag), uniform)

        # Uniform weights need no per-entry values (rows carry rowscale),
        # which saves 8 bytes per half-edge; only the MeshLab rule on
        # non-manifold edges gives unequal weights and needs them after all.
        val = None
        code = run(None) if weights == "uniform" else lib.PS_ECAPACITY
        if code == lib.PS_ECAPACITY:
            val = np.empty(max(cap, 1), dtype=np.float64)
            code = run(val)
        check_code(code, "could not build the Laplacian")
        del work, run
        # Shrink the entry arrays to the entries written, in place (realloc:
        # no copy, the tail goes back to the system; no views of them exist).
        nnz = int(rowptr[n])
        col.resize(max(nnz, 1), refcheck=False)
        col = col[:nnz]
        if uniform[0] or val is None:
            val = None
        else:
            val.resize(max(nnz, 1), refcheck=False)
            val = val[:nnz]
        empty = np.diff(rowptr) == 0
        bverts = bflag.astype(bool)
        self_adjoint = not (flags is not None and flags.any())
        if boundary == "fixed" and bverts.any():
            self_adjoint = False
        if boundary == "meshlab" and bverts.any():
            self_adjoint = False
        if self_adjoint:
            mass[empty] = 1.0
        L = cls(n, rowptr, col, val, rowscale, diag,
                mass=mass if self_adjoint else None,
                boundary_vertices=bverts, weights=weights, boundary=boundary, _trusted=True)
        L._reorder(reorder)
        return L

    @classmethod
    def from_matrix(cls, W, *, mass=None, reorder="auto"):
        """The Laplacian ``K = diag(s) - W`` of any weight matrix W
        (scipy.sparse or dense, square, finite), with ``s_i = sum_j w_ij``
        over the off-diagonal entries (the diagonal of W is ignored: it does
        not enter ``sum_j w_ij (x_i - x_j)``).  ``mass`` may give the
        diagonal in which K is self-adjoint; it is not checked.  reorder:
        as in :meth:`from_mesh`."""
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
            m = check.signal(mass, n, name="mass")[0].ravel()
            if np.any(m <= 0):
                raise ValueError("mass must be positive")
            mass = m
        L = cls(n, W.indptr.astype(np.int64), W.indices.astype(np.int32), W.data,
                np.zeros(n), diag, mass=mass, weights="custom", boundary="graph")
        L._reorder(reorder)
        return L

    # ------------------------------------------------------------ queries
    def _gershgorin(self, degree):
        if self._val is None:
            rowsum = np.abs(self._rowscale) * degree
        else:
            rows = np.repeat(np.arange(self.n), degree)
            rowsum = np.bincount(rows, weights=np.abs(self._val), minlength=self.n)
        bound = float(np.max(np.abs(self._diag) + rowsum)) if self.n else 0.0
        return bound if bound > 0 else 2.0

    @property
    def nnz(self):
        """Number of off-diagonal entries."""
        return int(self._rowptr[-1])

    def weight_values(self):
        """The off-diagonal weights w_ij, one per entry of the internal CSR
        (use :meth:`to_scipy` for the matrix in vertex order)."""
        if self._val is not None:
            return self._val
        return np.repeat(self._rowscale, np.diff(self._rowptr))

    def to_scipy(self):
        """K = diag(s) - W as a scipy.sparse CSR matrix."""
        import scipy.sparse as sp

        W = sp.csr_matrix((self.weight_values(), self._col, self._rowptr), shape=(self.n, self.n))
        K = (sp.diags(self._diag) - W).tocsr()
        if self._inv is not None:
            K = K[self._inv][:, self._inv]
        K.sort_indices()
        return K

    def matvec(self, X):
        """K X for a signal X of shape (n,) or (n, d); returns the same shape."""
        x, was_1d = check.signal(X, self.n, reorder=self._internal if self.reordered else None)
        y = np.empty_like(x)
        check_code(lib.ps_matvec(self._op, x.shape[1], ptr(x), ptr(y)), "matvec")
        y = self._external(y)
        return y.ravel() if was_1d else y

    def __repr__(self):
        return (f"Laplacian(n={self.n}, nnz={self.nnz}, weights={self.weights!r}, "
                f"boundary={self.boundary!r}, kmax={self.kmax:.4g}, "
                f"self_adjoint={self.mass is not None})")


def _gather_rows(x, index):
    """y[r] = x[index[r]] in C (ps_gather_rows, threaded), for C-contiguous x."""
    x = np.ascontiguousarray(x)
    y = np.empty_like(x)
    row_bytes = x.strides[0] if x.ndim > 1 else x.itemsize
    check_code(lib.ps_gather_rows(len(index), row_bytes, ptr(index), ffi.from_buffer(x),
                                  ffi.from_buffer(y)), "gather rows")
    return y
