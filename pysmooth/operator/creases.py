"""Creases: the Laplacian of a surface mesh that smooths along feature
edges and keeps corners (``Laplacian.from_mesh_with_features``).

An edge is a **feature edge** when the dihedral angle across it (the angle
between the normals of its two faces) exceeds ``angle`` degrees; boundary
edges (one face) and non-manifold edges (three or more faces) are feature
edges too.  Counting the feature edges at each vertex:

- 0: the vertex averages all its neighbours (uniform weights);
- 2: it lies on a feature curve and averages its two neighbours along it
  (1-D smoothing of the curve);
- 1 or 3 and more: an end or a corner; its row is empty, it does not move
  (docs/design.md, "Laplacian rows with no neighbours").

This is the rule of VTK's windowed-sinc and Laplacian filters with feature
edge smoothing.  The operator is linear once the features are found, so
every design applies.  It is not self-adjoint in a diagonal product (a
curve vertex ignores its flat neighbours, which do not ignore it), so
``mass`` is None; its spectrum is still real and in [0, 2]: in the order
(free, curve, corner) K is block triangular, with the uniform Laplacian of
the free vertices and the path Laplacian of the curves on the diagonal.

Feature detection that noise does not fool: ``detect_on="smoothed"`` (the
default) measures the dihedral angles on a denoised copy: the mesh after
``presmooth_steps`` lambda|mu steps of the plain uniform Laplacian
(lambda 0.5, mu -0.53, Taubin's values), then its face normals after
``normal_iterations`` passes of bilateral normal filtering (each normal
averages those of the faces around it, weighted by area, distance and how
close the normals are, so that the averaging stops at a crease).  The first
removes most of the noise, the second sharpens the creases the first
rounded.  ``"input"`` measures the angles on the mesh as given, which is
exact on clean meshes.  ``docs/domains.md`` gives the precision and recall
of both on noisy CAD-like meshes.
"""

import numpy as np

from .._core import check, ffi, lib, ptr, ptr_or_null
from .._core import validate as valid
from . import build
from .build import CSRArrays, c_faces
from .weighted import weighted_operator

DETECT_ON = ("smoothed", "input")
# the width of the bilateral filter's Gaussian of normal differences
SIGMA_NORMAL = 0.35
# the exponential of the numpy filter below; ps_crease_normals calls the C
# library's exp, which numpy's SIMD exp (AVX-512, say) can miss by an ulp, so
# the tests that compare the two bit for bit put math.exp in its place
_exp = np.exp


class FaceCorners:
    """The corners of a polygon mesh's faces: ``fstart`` (m + 1) offsets
    into ``fvert``, ``face_of_corner`` and ``nxt`` (the next corner of the
    same face) per corner."""

    def __init__(self, n, fstart, fvert, arity):
        m = len(fvert) // max(arity, 1) if fstart is None else len(fstart) - 1
        if fstart is None:
            fstart = np.arange(0, arity * m + 1, max(arity, 1), dtype=np.int64)
        self.n, self.nfaces_total = n, m
        self.fstart, self.fvert = np.ascontiguousarray(fstart, dtype=np.int64), fvert.astype(np.int64)
        self.fvert32 = np.ascontiguousarray(fvert, dtype=np.int32)
        size = np.diff(fstart)
        self.face_of_corner = np.repeat(np.arange(m, dtype=np.int64), size)
        nxt = np.arange(1, len(fvert) + 1, dtype=np.int64)
        last = fstart[1:] - 1
        nxt[last[size > 0]] = fstart[:-1][size > 0]
        self.nxt = nxt

    def face_normals(self, V):
        """Area vectors of the faces (Newell's method: twice the area times
        the unit normal for planar polygons), summed over the corners in
        order as ``ps_crease_laplacian`` does."""
        fv = self.fvert
        c = np.cross(V[fv], V[fv[self.nxt]])
        out = np.zeros((self.nfaces_total, 3))
        for d in range(3):
            out[:, d] = np.bincount(self.face_of_corner, weights=c[:, d], minlength=self.nfaces_total)
        return out

    def mean_edge_length(self, V):
        """The mean length of the faces' edges, each counted once per face
        (self-edges left out); 1 when there is none or it is 0."""
        u, v = self.fvert, self.fvert[self.nxt]
        keep = u != v
        if not keep.any():
            return 1.0
        h = float(np.mean(np.linalg.norm(V[u[keep]] - V[v[keep]], axis=1)))
        return h if h > 0 else 1.0


def _unit(normals):
    """(unit normals, lengths), the length as ``sqrt((x*x + y*y) + z*z)``
    (the order ``ps_crease_laplacian`` computes it in); zero-length rows
    stay zero."""
    x, y, z = normals[:, 0], normals[:, 1], normals[:, 2]
    length = np.sqrt(x * x + y * y + z * z)
    unit = np.divide(normals, length[:, None], out=np.zeros_like(normals), where=length[:, None] > 0)
    return unit, length


class MeshEdges(FaceCorners):
    """The undirected edges of a polygon mesh and the faces around them.

    ``edges`` (m, 2) int64 with ``edges[:, 0] < edges[:, 1]``, sorted;
    ``nfaces`` (m,) faces per edge; for edges of exactly two faces,
    ``f1``, ``f2`` (m,) the two faces (-1 elsewhere) and ``same`` (m,) True
    when both faces traverse the edge in the same direction (inconsistent
    orientation: one normal must be flipped to compare them)."""

    def __init__(self, n, fstart, fvert, arity):
        super().__init__(n, fstart, fvert, arity)
        u, v = self.fvert, self.fvert[self.nxt]
        keep = u != v  # repeated vertices in a face: self-edges are ignored
        u, v, face = u[keep], v[keep], self.face_of_corner[keep]
        key = np.minimum(u, v) * n + np.maximum(u, v)
        order = np.argsort(key, kind="stable")
        key, u, face = key[order], u[order], face[order]
        ukey, start, count = np.unique(key, return_index=True, return_counts=True)
        self.edges = np.column_stack([ukey // n, ukey % n])
        self.nfaces = count
        two = count == 2
        self.f1 = np.full(len(ukey), -1, dtype=np.int64)
        self.f2 = np.full(len(ukey), -1, dtype=np.int64)
        self.f1[two], self.f2[two] = face[start[two]], face[start[two] + 1]
        self.same = np.zeros(len(ukey), dtype=bool)
        self.same[two] = u[start[two]] == u[start[two] + 1]

    def dihedral_angles(self, normals):
        """The angle in degrees between the unit normals of the two faces of
        each edge (orientation-corrected); NaN for edges without exactly two
        faces or next to a zero-area face."""
        unit, length = _unit(normals)
        out = np.full(len(self.edges), np.nan)
        two = np.flatnonzero(self.nfaces == 2)
        f1, f2 = self.f1[two], self.f2[two]
        a, b = unit[f1], unit[f2]
        cos = a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]  # ps_crease_laplacian's order
        cos[self.same[two]] *= -1.0
        ok = (length[f1] > 0) & (length[f2] > 0)
        out[two[ok]] = np.degrees(np.arccos(np.clip(cos[ok], -1.0, 1.0)))
        return out


def _filtered_normals(topo, V, iterations):
    """Bilateral filtering of the face normals (Zheng et al. 2011): each unit
    normal becomes the normalised sum, over the faces sharing a vertex with
    its face, of their unit normals weighted by area, by a Gaussian of the
    distance between the face centroids (sigma: the mean length of the faces'
    edges) and by
    a Gaussian of the normal difference (sigma 0.35: a 90 degree crease,
    |n_i - n_j|^2 = 2, weighs exp(-8)).  Noise is averaged out, creases stay."""
    import scipy.sparse as sp

    m = topo.nfaces_total
    normals, area = _unit(topo.face_normals(V))
    if iterations == 0 or m == 0:
        return normals
    incidence = sp.csr_matrix(
        (np.ones(len(topo.fvert)), (topo.face_of_corner, topo.fvert)), shape=(m, topo.n)
    )
    pairs = (incidence @ incidence.T).tocsr()  # faces sharing a vertex (and itself)
    pairs.sort_indices()
    fi = np.repeat(np.arange(m), np.diff(pairs.indptr))
    fj = pairs.indices
    size = np.diff(topo.fstart)
    centroid = np.zeros((m, 3))
    for d in range(3):
        centroid[:, d] = np.bincount(topo.face_of_corner, weights=V[topo.fvert, d], minlength=m)
    centroid /= np.maximum(size, 1)[:, None]
    h = topo.mean_edge_length(V)
    gap = np.take(centroid, fi, axis=0) - np.take(centroid, fj, axis=0)
    gap *= gap
    spatial = area[fj] * _exp(-(gap[:, 0] + gap[:, 1] + gap[:, 2]) / (2.0 * h * h))
    # |n_i - n_j|^2 / (2 sigma^2) = (1 - n_i . n_j) / sigma^2 for unit normals
    inv_s2 = 1.0 / (SIGMA_NORMAL * SIGMA_NORMAL)
    for _ in range(iterations):
        prod = np.take(normals, fi, axis=0)
        prod *= np.take(normals, fj, axis=0)
        dot = prod[:, 0] + prod[:, 1] + prod[:, 2]
        pairs.data = spatial * _exp((dot - 1.0) * inv_s2)
        new = pairs @ normals
        length = np.sqrt(new[:, 0] * new[:, 0] + new[:, 1] * new[:, 1] + new[:, 2] * new[:, 2])
        normals = np.divide(new, length[:, None], out=normals, where=length[:, None] > 0)
    return normals * (area > 0)[:, None]


def _taubin_presmooth(v, faces, steps):
    """``steps`` lambda|mu pairs (0.5, -0.53) of the uniform graph Laplacian
    on a copy of the vertices (scipy products: the operator layer does not
    use the apply layer above it)."""
    import scipy.sparse as sp

    if steps == 0:
        return v
    a = build.faces_operator(v, faces, weights="uniform", boundary="graph", fixed=None)
    W = sp.csr_matrix((np.repeat(a.rowscale, np.diff(a.rowptr)), a.col, a.rowptr), shape=(a.n, a.n))
    K = (sp.diags(a.diag) - W).tocsr()
    x = v.copy()
    for _ in range(steps):
        x -= 0.5 * (K @ x)
        x += 0.53 * (K @ x)
    return x


def _check(v, faces, angle, detect_on, presmooth_steps, normal_iterations):
    """The checked arguments: (angle, presmooth_steps, normal_iterations,
    (fstart, fvert, arity))."""
    n = v.shape[0]
    angle = valid.positive_number(angle, "angle", allow_zero=True)
    if angle >= 180.0:
        raise ValueError(f"angle must be in [0, 180) degrees, got {angle}")
    valid.choice(detect_on, "detect_on", DETECT_ON)
    presmooth_steps = valid.count(presmooth_steps, "presmooth_steps", maximum=10000)
    normal_iterations = valid.count(normal_iterations, "normal_iterations", maximum=10000)
    return angle, presmooth_steps, normal_iterations, valid.faces(faces, n)


def _detection_normals(v, faces, topo, detect_on, presmooth_steps, normal_iterations, builder="numpy"):
    """The face normals whose angles decide the feature edges: None for
    "input" (the builders take the mesh's own), else the filtered normals
    of the pre-smoothed copy (in C, ``ps_crease_normals``, or numpy)."""
    if detect_on == "input":
        return None
    smooth = _taubin_presmooth(v, faces, presmooth_steps)
    if builder == "c" and topo.nfaces_total <= valid.INT32_MAX:
        return _filtered_normals_c(topo, smooth, normal_iterations)
    return _filtered_normals(topo, smooth, normal_iterations)


def _c_faces(topo):
    cfaces = ffi.new("ps_faces *")
    cfaces.nfaces = topo.nfaces_total
    cfaces.fstart = ptr(topo.fstart)
    cfaces.fvert = ptr_or_null(topo.fvert32)
    return cfaces


def _filtered_normals_c(topo, V, iterations):
    """``_filtered_normals`` by ``ps_crease_normals`` (csrc/src/creases.c):
    the same arithmetic in the same order, without the face-pair arrays."""
    m = topo.nfaces_total
    cfaces = _c_faces(topo)
    x = np.ascontiguousarray(V, dtype=np.float64)
    out = np.empty((m, 3))
    wsize = lib.ps_crease_normals_work_size(topo.n, m, len(topo.fvert))
    work = np.empty(max(int(wsize), 1), dtype=np.uint8)
    h = topo.mean_edge_length(V)
    code = lib.ps_crease_normals(
        topo.n, cfaces, ptr(x), iterations, h, SIGMA_NORMAL, ptr(work), wsize, ptr(out)
    )
    check(code, "crease normals")
    return out


def _detect(v, faces, angle, detect_on, presmooth_steps, normal_iterations, builder="numpy"):
    """(MeshEdges, is_feature) after checking the arguments; ``builder``:
    who filters the detection normals (the same arithmetic; see _exp)."""
    angle, steps, iterations, (fstart, fvert, arity) = _check(
        v, faces, angle, detect_on, presmooth_steps, normal_iterations
    )
    topo = MeshEdges(v.shape[0], fstart, fvert, arity)
    normals = _detection_normals(v, faces, topo, detect_on, steps, iterations, builder=builder)
    dihedral = topo.dihedral_angles(topo.face_normals(v) if normals is None else normals)
    with np.errstate(invalid="ignore"):
        sharp = dihedral > angle  # NaN (not two faces, zero area) is False
    return topo, sharp | (topo.nfaces != 2)


def feature_edges(
    vertices, faces, angle=45.0, *, detect_on="smoothed", presmooth_steps=2, normal_iterations=5
):
    """The feature edges of a polygon mesh, as ``from_mesh_with_features``
    finds them: ``(edges, is_feature)`` with ``edges`` (m, 2) every
    undirected edge once (``i < j``, sorted) and ``is_feature`` (m,) bool
    (dihedral angle above ``angle`` degrees, boundary or non-manifold)."""
    v = valid.vertices(vertices)
    topo, is_feature = _detect(v, faces, angle, detect_on, presmooth_steps, normal_iterations, builder="c")
    return topo.edges.copy(), is_feature


BUILDERS = ("c", "numpy")


def detection_normals(vertices, faces, *, presmooth_steps=2, normal_iterations=5, builder="c"):
    """The face normals ``detect_on="smoothed"`` measures dihedral angles
    on: (m, 3) unit normals (zero for zero-area faces) of the mesh after
    ``presmooth_steps`` lambda|mu steps, bilaterally filtered
    ``normal_iterations`` times; ``builder`` "c" (``ps_crease_normals``)
    or "numpy" (scipy products): the same arithmetic, bit for bit the
    same where numpy's exp rounds as the C library's does."""
    v = valid.vertices(vertices)
    valid.choice(builder, "builder", BUILDERS)
    _, steps, iterations, (fstart, fvert, arity) = _check(
        v, faces, 45.0, "smoothed", presmooth_steps, normal_iterations
    )
    topo = FaceCorners(v.shape[0], fstart, fvert, arity)
    return _detection_normals(v, faces, topo, "smoothed", steps, iterations, builder=builder)


def features_operator(
    vertices,
    faces,
    angle=45.0,
    *,
    detect_on="smoothed",
    presmooth_steps=2,
    normal_iterations=5,
    fixed=None,
    builder="c",
):
    """The CSR arrays of the crease-aware uniform Laplacian of a polygon
    mesh (the arguments of ``Laplacian.from_mesh_with_features``; the rule
    is in the module's docstring).

    ``builder``: "c" (``ps_crease_laplacian``, csrc/src/creases.c: the
    edges, angles and rows in C, O(n) counting sorts) or "numpy" (the same
    rule in numpy, kept as the reference the C builder is tested against:
    the two give the same arrays bit for bit).  The detection normals of
    ``detect_on="smoothed"`` come from the same builder (for "c",
    ``ps_crease_normals``; see ``_exp`` on their bits)."""
    v = valid.vertices(vertices)
    valid.choice(builder, "builder", BUILDERS)
    if builder == "c":
        return _features_operator_c(v, faces, angle, detect_on, presmooth_steps, normal_iterations, fixed)
    n = v.shape[0]
    topo, is_feature = _detect(v, faces, angle, detect_on, presmooth_steps, normal_iterations)
    flags = valid.mask(fixed, n)
    e = topo.edges
    count = np.bincount(e[is_feature].ravel(), minlength=n)
    corner = (count == 1) | (count >= 3)
    curve = count == 2
    boundary = np.zeros(n, dtype=bool)
    boundary[e[topo.nfaces == 1].ravel()] = True
    # free rows keep every edge, curve rows their two feature edges
    rows = np.concatenate([e[:, 0], e[:, 1]])
    cols = np.concatenate([e[:, 1], e[:, 0]])
    keep = np.where(curve[rows], np.concatenate([is_feature, is_feature]), True)
    empty = corner if flags is None else corner | flags.astype(bool)
    return weighted_operator(
        n,
        rows[keep],
        cols[keep],
        np.ones(int(keep.sum())),
        empty=empty,
        # no curve and nothing fixed: the plain uniform Laplacian
        self_adjoint=not (curve.any() or empty.any()),
        weights="uniform",
        boundary="features",
        boundary_vertices=boundary,
    )


def _features_operator_c(v, faces, angle, detect_on, presmooth_steps, normal_iterations, fixed):

    n = v.shape[0]
    angle, steps, iterations, (fstart, fvert, arity) = _check(
        v, faces, angle, detect_on, presmooth_steps, normal_iterations
    )
    flags = valid.mask(fixed, n)
    normals = None
    if detect_on != "input":
        topo = FaceCorners(n, fstart, fvert, arity)
        normals = np.ascontiguousarray(
            _detection_normals(v, faces, topo, detect_on, steps, iterations, builder="c"), dtype=np.float64
        )
    cfaces, cap = c_faces(fstart, fvert, arity)
    opt = ffi.new("ps_crease_options *")
    check(lib.ps_crease_options_init(opt), "crease options")
    opt.angle = angle
    vc = np.ascontiguousarray(v, dtype=np.float64)
    opt.vertices = ptr(vc)
    opt.normals = ffi.NULL if normals is None else ptr(normals)
    opt.fixed = ptr(flags)
    rowptr = np.empty(n + 1, dtype=np.int64)
    col = np.empty(max(cap, 1), dtype=np.int32)
    rowscale, diag, mass = np.empty(n), np.empty(n), np.empty(n)
    bflag = np.empty(n, dtype=np.uint8)
    kind = np.empty(n, dtype=np.uint8)
    out = ffi.new("ps_build_output *")
    out.rowptr, out.col, out.capacity = ptr(rowptr), ptr(col), cap
    out.rowscale, out.diag, out.mass, out.boundary_flag = ptr(rowscale), ptr(diag), ptr(mass), ptr(bflag)
    wsize = lib.ps_crease_work_size(n, cfaces.nfaces, cap // 2)
    work = np.empty(max(int(wsize), 1), dtype=np.uint8)
    check(lib.ps_crease_laplacian(n, cfaces, opt, ptr(work), wsize, out, ptr(kind)), "crease operator")
    del work
    nnz = int(out.nnz)
    col.resize(max(nnz, 1), refcheck=False)
    col = col[:nnz]
    empty = np.diff(rowptr) == 0
    curve = kind == lib.PS_CREASE_CURVE
    fixed_rows = (kind == lib.PS_CREASE_CORNER) | (flags.astype(bool) if flags is not None else False)
    self_adjoint = not (curve.any() or np.any(fixed_rows))
    mass[empty] = 1.0
    return CSRArrays(
        n, rowptr, col, None, rowscale, diag, mass if self_adjoint else None, bflag.astype(bool),
        "uniform", "features", trusted=True,
    )  # fmt: skip


__all__ = [
    "BUILDERS",
    "DETECT_ON",
    "SIGMA_NORMAL",
    "FaceCorners",
    "MeshEdges",
    "detection_normals",
    "feature_edges",
    "features_operator",
]
