"""The operator: the Laplacian K = diag(s) - W of a mesh, a graph or a
user weight matrix (paper section 2, eq. 2.2), built once in C as CSR.

``(K x)_i = sum_{j in i*} w_ij (x_i - x_j)``; a vertex with an empty
neighbourhood has a zero row (it is a fixed point).  With row-normalised
weights ``W = M^-1 A`` (A symmetric) K is self-adjoint in ``<x, y> = x^T M y``;
``Laplacian.mass`` is that diagonal M (docs/design.md, "the inner product").
"""

import numpy as np

from .._core import check, ffi, lib, ptr, ptr_or_null
from .._core import validate as valid
from ..interop import mesh_arrays
from . import build
from .reorder import bfs_renumber, gather_rows, poor_locality, sort_windows, split_vertices


class OperatorKernel:
    """What the apply and analysis layers need to run C kernels on an
    operator, and nothing more: the C handle ``op`` (a ``ps_operator *``
    over arrays in the internal row order) and the maps between vertex
    order and internal order.

    Obtained as ``Laplacian.kernel``; it stays valid while the
    Laplacian lives (it holds a reference to it)."""

    __slots__ = ("_owner", "op", "n", "order", "inverse")

    def __init__(self, owner, op, order, inverse):
        self._owner = owner  # keeps the arrays behind op alive
        self.op = op
        self.n = owner.n
        self.order = order  # internal row r is vertex order[r] (None: same)
        self.inverse = inverse

    @property
    def reordered(self):
        return self.order is not None

    def to_internal(self, x):
        """(n, ...) C-contiguous rows in vertex order -> internal order (a
        new array if permuted)."""
        return x if self.order is None else gather_rows(x, self.order)

    def to_external(self, y):
        """(n, ...) C-contiguous rows in internal order -> vertex order."""
        return y if self.inverse is None else gather_rows(y, self.inverse)

    def reorder_hook(self):
        """The ``reorder=`` argument of ``pysmooth._core.validate.signal``."""
        return self.to_internal if self.reordered else None

    def pattern(self):
        """The graph of the operator (its off-diagonal non-zeros) in internal
        order, as a 0/1 scipy CSR matrix: cheaper than ``to_scipy``, which
        renumbers into vertex order (rows of fixed vertices are empty)."""
        return self._owner.internal_pattern()

    def neighbours(self, rows):
        """``(row, col)``: the entries of ``pattern()[rows]`` (rows sorted and
        distinct, internal order) in its order, without building it."""
        return self._owner.internal_neighbours(rows)

    def degrees(self):
        """The number of neighbours of every internal row (the row lengths
        of ``pattern()``), without building it."""
        return self._owner.internal_degrees()


class Laplacian:
    """The operator K of a mesh or graph, stored as CSR.

    Build it with ``from_mesh``, ``from_edges`` or
    ``from_matrix``.  Attributes:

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
    volume : bool
        built from volume cells (``from_cells``): its vertices are points of
        a solid, not of a surface with a tangent plane.
    factor_dtype : numpy dtype
        the precision lambda-mu factors are rounded to before they are
        applied: float32 for ``boundary="meshlab"`` (pymeshlab passes lambda
        and mu as C floats), float64 otherwise.
    kernel : OperatorKernel
        the C handle and the internal numbering, for the kernels' wrappers.

    Examples
    --------
    >>> import numpy as np, pysmooth
    >>> L = pysmooth.Laplacian.from_edges(3, [[0, 1], [1, 2]])
    >>> L.n, L.nnz
    (3, 4)
    >>> L.matvec(np.array([0.0, 1.0, 0.0]))
    array([-1.,  1., -1.])
    """

    volume = False  # a class default: pickles written before it existed read False

    def __init__(
        self,
        n,
        rowptr,
        col,
        val,
        rowscale,
        diag,
        *,
        mass=None,
        boundary_vertices=None,
        weights="custom",
        boundary="graph",
        _trusted=False,
    ):
        # _trusted: the arrays come from pysmooth's own C builders, which
        # already guarantee what the checks below would verify again
        self.n = int(n)
        if not 0 <= self.n <= valid.INT32_MAX:
            raise ValueError(f"n must be in 0 .. {valid.INT32_MAX}, got {self.n}")
        col = np.asarray(col)
        if not _trusted and col.size and (col.min() < 0 or col.max() >= self.n):
            # before the conversion to int32 wraps it
            raise ValueError(f"col holds a column index outside 0 .. {self.n - 1}")
        self._rowptr = np.ascontiguousarray(rowptr, dtype=np.int64)
        self._col = np.ascontiguousarray(col, dtype=np.int32)
        self._val = None if val is None else np.ascontiguousarray(val, dtype=np.float64)
        self._rowscale = np.ascontiguousarray(rowscale, dtype=np.float64)
        self._diag = np.ascontiguousarray(diag, dtype=np.float64)
        self.mass = None if mass is None else np.ascontiguousarray(mass, dtype=np.float64)
        # the C check reads these arrays at the sizes n implies: check them first
        sizes = {
            "rowptr": (self._rowptr, self.n + 1),
            "rowscale": (self._rowscale, self.n),
            "diag": (self._diag, self.n),
        }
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
        self._order = None  # internal row r is vertex _order[r] (None: same numbering)
        self._inverse = None
        self._scipy = None
        self._pattern = None  # internal_pattern, built once
        self._make_kernel()
        if not _trusted:
            marks = np.empty(max(int(lib.ps_operator_check_work_size(self.n)), 1), dtype=np.uint8)
            check(lib.ps_operator_check(self.kernel.op, ptr(marks), marks.size), "invalid operator")

    @classmethod
    def _from_arrays(cls, a, reorder, vertices=None):
        L = cls(
            a.n,
            a.rowptr,
            a.col,
            a.val,
            a.rowscale,
            a.diag,
            mass=a.mass,
            boundary_vertices=a.boundary_vertices,
            weights=a.weights,
            boundary=a.boundary,
            _trusted=a.trusted,
        )
        # the class's own method, on the new instance; the builders' own
        # arrays (trusted) may be written over
        cls._reorder(L, reorder, overwrite=a.trusted, vertices=vertices)
        return L

    def _make_kernel(self):
        op = ffi.new("ps_operator *")
        op.n = self.n
        op.rowptr = ptr(self._rowptr)
        op.col = ptr_or_null(self._col)
        op.val = ptr(self._val)
        op.rowscale = ptr(self._rowscale)
        op.diag = ptr(self._diag)
        self.kernel = OperatorKernel(self, op, self._order, self._inverse)

    # ------------------------------------------------------------ pickling
    def __getstate__(self):
        state = self.__dict__.copy()
        del state["kernel"]  # C pointers: rebuilt from the arrays
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._make_kernel()

    # ------------------------------------------------------------ numbering
    def _reorder(self, mode, overwrite=False, vertices=None):
        """Renumber the internal CSR in breadth-first order when that helps
        locality (mode "auto"), always (True) or never (False).  Results are
        bitwise the same either way: only the memory layout changes.
        ``vertices``: (n, 3) coordinates, when there are any; the two
        halves of the mesh along its longest side are then numbered one
        after the other, each by its own thread (docs/core.md).
        ``overwrite``: the arrays as built have no reference outside this
        operator, so the renumbered ones may be written over them."""
        if mode not in ("auto", True, False):
            raise ValueError(f"reorder must be 'auto', True or False; got {mode!r}")
        if mode is False or self.n < 2:
            return
        if mode == "auto" and not poor_locality(self._rowptr, self._col, self.n):
            return
        built = (self._rowptr, self._col, self._val, self._rowscale, self._diag)
        part = None
        if vertices is not None and np.shape(vertices) == (self.n, 3):
            part = split_vertices(np.ascontiguousarray(vertices, dtype=np.float64))
        self._order, self._inverse, *bfs = bfs_renumber(self.kernel.op, *built, part=part)
        # then rows sorted by length within windows (docs/core.md), over the
        # arrays as built when allowed: the build's peak memory stays
        self._rowptr, self._col, self._val, self._rowscale, self._diag = bfs
        self._make_kernel()
        out = built if overwrite else None
        del built
        sorted_arrays = sort_windows(self.kernel.op, self._order, self._inverse, *bfs, out=out)
        self._rowptr, self._col, self._val, self._rowscale, self._diag = sorted_arrays
        self._make_kernel()

    @property
    def reordered(self):
        """Whether the internal numbering differs from the vertices'."""
        return self._order is not None

    # ------------------------------------------------------------ builders
    @classmethod
    def from_mesh(
        cls,
        vertices,
        faces=None,
        *,
        weights="uniform",
        boundary="graph",
        fixed=None,
        features=None,
        reorder="auto",
    ):
        """The Laplacian of a polygon mesh.

        Parameters
        ----------
        vertices : (n, 3) array of coordinates (finite); or, with faces
            omitted, a mesh object: trimesh.Trimesh, pyvista.PolyData,
            open3d.geometry.TriangleMesh, meshio.Mesh, pymeshlab.Mesh or a
            (V, F) tuple, read by ``pysmooth.interop``.
        faces : (m, k) integer array (k = 3 for triangles), a list of
            index lists (polygons; edges join consecutive vertices), or a
            flat PyVista / VTK padded array ``[n0, i.., n1, j.., ...]``.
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
        features : None (default), or an angle in degrees: edges whose
            dihedral angle exceeds it (and boundary edges) are creases; a
            vertex on two crease edges is smoothed along its crease only, a
            vertex on one or three or more is fixed, the others are
            smoothed as usual (uniform weights; ``from_mesh_with_features``
            has the detection options, ``docs/domains.md`` the rule).
        reorder : "auto" (default), True or False: store the operator in a
            breadth-first vertex order when the mesh's own order has poor
            locality (e.g. after subdivision), which makes each mat-vec
            faster.  Invisible from outside: results are bitwise the same
            and every array in and out is in the mesh's vertex order.

        Notes
        -----
        Repeated vertices in a face (self-edges) are ignored; duplicate
        faces count as separate faces (they make their edges look interior
        to the boundary rules); edges of three or more faces are interior;
        vertices no face uses get empty rows and never move.

        Examples
        --------
        >>> import numpy as np, pysmooth
        >>> V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)
        >>> L = pysmooth.Laplacian.from_mesh(V, [[0, 1, 2], [1, 3, 2]])
        >>> int(L.boundary_vertices.sum()), L.mass.tolist()
        (4, [2.0, 3.0, 3.0, 2.0])
        """
        vertices, faces = mesh_arrays(vertices, faces)
        if features is not None:
            if weights != "uniform" or boundary != "graph":
                raise ValueError(
                    "features= is the uniform crease rule (boundary edges are creases): use "
                    'weights="uniform", boundary="graph"'
                )
            return cls.from_mesh_with_features(
                vertices, faces, features=features, fixed=fixed, reorder=reorder
            )
        arrays = build.faces_operator(vertices, faces, weights=weights, boundary=boundary, fixed=fixed)
        return cls._from_arrays(arrays, reorder, vertices)

    @classmethod
    def from_edges(
        cls, n, edges, *, weights="uniform", vertices=None, boundary="graph", fixed=None, reorder="auto"
    ):
        """The Laplacian of a graph or curve with n vertices and (m, 2) edges.

        weights : "uniform" or "inverse_length" (needs ``vertices`` (n, 3)).
        boundary : "graph" or "fixed" (vertices of degree one, e.g. the two
            ends of an open polyline, do not move).
        Duplicate edges and self-edges are ignored.  reorder: as in
        ``from_mesh``.
        """
        arrays = build.edges_operator(
            n, edges, weights=weights, vertices=vertices, boundary=boundary, fixed=fixed
        )
        return cls._from_arrays(arrays, reorder, vertices if weights == "inverse_length" else None)

    @classmethod
    def from_matrix(cls, W, *, mass=None, reorder="auto"):
        """The Laplacian ``K = diag(s) - W`` of any weight matrix W
        (scipy.sparse or dense, square, finite), with ``s_i = sum_j w_ij``
        over the off-diagonal entries (the diagonal of W is ignored: it does
        not enter ``sum_j w_ij (x_i - x_j)``).  ``mass`` may give the
        diagonal in which K is self-adjoint; it is not checked.  reorder:
        as in ``from_mesh``."""
        return cls._from_arrays(build.matrix_operator(W, mass=mass), reorder)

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
        (use ``to_scipy`` for the matrix in vertex order)."""
        if self._val is not None:
            return self._val
        return np.repeat(self._rowscale, np.diff(self._rowptr))

    def internal_pattern(self):
        """The off-diagonal non-zeros of K as a 0/1 scipy CSR matrix in the
        internal row order (like ``weight_values``; rows of fixed vertices
        are empty).  Built once and kept, like ``to_scipy``'s matrix: it must
        not be modified."""
        if getattr(self, "_pattern", None) is not None:  # absent in pickles of 0.3.0
            return self._pattern
        import scipy.sparse as sp

        rows, cols = self.internal_neighbours(np.arange(self.n))
        indptr = np.zeros(self.n + 1, dtype=np.int64)
        np.cumsum(np.bincount(rows, minlength=self.n), out=indptr[1:])
        self._pattern = sp.csr_matrix((np.ones(cols.size), cols, indptr), shape=(self.n, self.n))
        return self._pattern

    def internal_neighbours(self, rows):
        """The off-diagonal non-zeros of the internal rows ``rows`` (sorted
        and distinct) as ``(row, col)`` arrays, in the order of
        ``internal_pattern()[rows]``: reads only those rows' entries."""
        rows = np.asarray(rows, dtype=np.int64)
        start = self._rowptr[rows]
        count = self._rowptr[rows + 1] - start
        # entry indices start[r] .. start[r] + count[r] - 1, row after row
        first = np.cumsum(count) - count
        k = np.arange(int(count.sum()), dtype=np.int64) + np.repeat(start - first, count)
        row, col = np.repeat(rows, count), self._col[k]
        w = self._val[k] if self._val is not None else np.repeat(self._rowscale[rows], count)
        keep = (w != 0) & (col != row)
        return row[keep], col[keep]

    def internal_degrees(self):
        """The number of off-diagonal non-zeros of every internal row (the
        row lengths of ``internal_pattern``), without building it.  No row
        holds its own column (``ps_operator_check``'s rule, which every
        builder keeps), so only zero weights are left out."""
        counts = np.diff(self._rowptr)
        if self._val is None:
            return np.where(self._rowscale != 0, counts, 0)
        nonzero = np.zeros(self._val.size + 1, dtype=np.int64)
        np.cumsum(self._val != 0, out=nonzero[1:])
        return nonzero[self._rowptr[1:]] - nonzero[self._rowptr[:-1]]

    def to_scipy(self, *, copy=True):
        """K = diag(s) - W as a scipy.sparse CSR matrix in vertex order.

        The matrix is built once and kept (the operator never changes);
        ``copy=False`` returns the kept matrix itself, which must then not
        be modified."""
        if self._scipy is None:
            import scipy.sparse as sp

            W = sp.csr_matrix((self.weight_values(), self._col, self._rowptr), shape=(self.n, self.n))
            K = (sp.diags(self._diag) - W).tocsr()
            if self._inverse is not None:
                K = K[self._inverse][:, self._inverse]
            K.sort_indices()
            self._scipy = K
        return self._scipy.copy() if copy else self._scipy

    def matvec(self, X):
        """K X for a signal X of shape (n,) or (n, d); returns the same shape."""
        k = self.kernel
        x, was_1d = valid.signal(X, self.n, reorder=k.reorder_hook())
        y = np.empty_like(x)
        check(lib.ps_matvec(k.op, x.shape[1], ptr(x), ptr(y)), "matvec")
        y = k.to_external(y)
        return y.ravel() if was_1d else y

    def _repr_html_(self):
        items = {
            "vertices": self.n,
            "entries": self.nnz,
            "weights": self.weights,
            "boundary": self.boundary,
            "kmax (Gershgorin)": f"{self.kmax:.6g}",
            "self-adjoint in mass": self.mass is not None,
            "fixed or unreferenced vertices": int(self.fixed_vertices.sum()),
            "boundary vertices": int(self.boundary_vertices.sum()),
            "stored in breadth-first order": self.reordered,
        }
        rows = "".join(f"<tr><th style='text-align:left'>{k}</th><td>{v}</td></tr>" for k, v in items.items())
        return f"<table><caption>Laplacian</caption>{rows}</table>"

    def __repr__(self):
        return (
            f"Laplacian(n={self.n}, nnz={self.nnz}, weights={self.weights!r}, "
            f"boundary={self.boundary!r}, kmax={self.kmax:.4g}, "
            f"self_adjoint={self.mass is not None})"
        )

    # ------------------------------------------------ more domains (docs/domains.md)
    @classmethod
    def from_points(
        cls, X, *, k=None, radius=None, weights="uniform", sigma=None, fixed=None, reorder="auto"
    ):
        """The Laplacian of a point cloud: a symmetric k-nearest-neighbour
        graph (i ~ j when either is among the other's k nearest) or radius
        graph, found with ``scipy.spatial.cKDTree`` (threaded queries).

        Parameters
        ----------
        X : (n, d) array of point coordinates (finite; any d >= 1).
        k : number of nearest neighbours (1 <= k < n); or
        radius : neighbours at most this far apart.  Exactly one of them.
        weights : "uniform" (``W = D^-1 A``, A the adjacency matrix, mass =
            degree) or "gaussian" (``a_ij = exp(-d_ij^2 / (2 sigma^2))``,
            ``W = M^-1 A``, mass = row sums of A).
        sigma : the Gaussian's width (weights="gaussian" only); default the
            mean distance of a point to its k nearest neighbours (with
            radius: the mean length of the graph's edges).
        fixed : boolean mask (n,) or index array of points that must not
            move.  Isolated points (no neighbour) do not move either: both
            get empty rows (isolated points get mass 1).
        reorder : as in ``from_mesh``.

        Notes
        -----
        The spectrum lies in [0, 2] (``kmax = 2``) for any k; a pass band
        ``k_pb`` keeps details longer than about ``sqrt(pi k / (2 rho
        k_pb))`` for a surface sampled with density rho, so pass bands grow
        with k and fall with the density (``pysmooth.operator.points``,
        ``docs/domains.md``).

        Examples
        --------
        >>> import numpy as np, pysmooth
        >>> X = np.array([[0.0, 0], [1, 0], [2, 0], [10, 0]])
        >>> L = pysmooth.Laplacian.from_points(X, radius=1.5)
        >>> L.mass.tolist(), L.fixed_vertices.tolist()
        ([1.0, 2.0, 1.0, 1.0], [False, False, False, True])
        """
        from .points import points_operator

        arrays = points_operator(X, k=k, radius=radius, weights=weights, sigma=sigma, fixed=fixed)
        return cls._from_arrays(arrays, reorder, X)

    @classmethod
    def from_cells(cls, vertices, cells, *, weights="uniform", boundary="graph", fixed=None, reorder="auto"):
        """The Laplacian of a volume mesh of tetrahedra (m, 4) or hexahedra
        (m, 8, VTK's vertex order), or a list of index lists mixing both.

        Neighbours are joined by cell edges (6 per tetrahedron, 12 per
        hexahedron).  A boundary face is a face (triangle, quad) of exactly
        one cell.

        Parameters
        ----------
        vertices : (n, 3) array of coordinates (finite).
        cells : (m, 4) or (m, 8) integer array, or a list of index lists of
            4 or 8 vertices.  A cell with a repeated or out-of-range vertex
            raises ValueError.
        weights : "uniform" or "inverse_length" (``1/|x_i - x_j|``
            normalised).
        boundary : "graph" (all cell neighbours), "fixed" (vertices of the
            boundary surface do not move: empty rows) or "surface"
            (boundary vertices average only their neighbours across edges of
            the boundary surface; interior vertices all their neighbours).
            K is self-adjoint in ``mass`` for "graph" only.
        fixed : boolean mask (n,) or index array of vertices that must not
            move.  Vertices no cell uses do not move either.
        reorder : as in ``from_mesh``.

        Examples
        --------
        >>> import numpy as np, pysmooth
        >>> V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], float)
        >>> L = pysmooth.Laplacian.from_cells(V, [[0, 1, 2, 3], [1, 2, 3, 4]])
        >>> L.mass.tolist(), int(L.boundary_vertices.sum())
        ([3.0, 4.0, 4.0, 4.0, 3.0], 5)
        """
        from .cells import cells_operator

        arrays = cells_operator(vertices, cells, weights=weights, boundary=boundary, fixed=fixed)
        L = cls._from_arrays(arrays, reorder, vertices)
        L.volume = True
        return L

    @classmethod
    def from_mesh_with_features(
        cls,
        vertices,
        faces,
        *,
        features=45.0,
        detect_on="smoothed",
        presmooth_steps=2,
        normal_iterations=5,
        fixed=None,
        reorder="auto",
    ):
        """The uniform Laplacian of a polygon mesh that keeps its creases.

        Edges whose dihedral angle exceeds ``features`` degrees are feature
        edges, and so are boundary and non-manifold edges.  A vertex on
        exactly two feature edges averages its two neighbours along them
        (1-D smoothing of the feature curve); a vertex on one, or on three
        or more, does not move (empty row); every other vertex averages all
        its neighbours.  Linear, so every design applies; ``mass`` is None
        unless the mesh has no feature edge (``pysmooth.operator.creases``).

        Parameters
        ----------
        vertices, faces : as in ``from_mesh``; faces need not be
            consistently oriented.
        features : the feature angle in degrees, in [0, 180).
        detect_on : "smoothed" (default: the angles of a denoised copy,
            ``presmooth_steps`` lambda|mu steps of the plain Laplacian, then
            ``normal_iterations`` passes of bilateral normal filtering) or
            "input" (the mesh as given, exact for clean meshes).
        fixed : boolean mask (n,) or index array of vertices that must not
            move.
        reorder : as in ``from_mesh``.

        ``pysmooth.operator.creases.feature_edges`` returns the edges found.
        """
        from .creases import features_operator

        arrays = features_operator(
            vertices,
            faces,
            features,
            detect_on=detect_on,
            presmooth_steps=presmooth_steps,
            normal_iterations=normal_iterations,
            fixed=fixed,
        )
        return cls._from_arrays(arrays, reorder, vertices)
