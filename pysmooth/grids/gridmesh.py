"""Grid surfaces to and from triangle meshes (pymeshlab), so spline results
can be saved, viewed in MeshLab and compared with mesh filters."""

from collections import namedtuple

import numpy as np

from .._core.optional import require
from ..filecheck.ply import TYPES as _PLY_TYPES  # plylib's type names -> numpy

__all__ = [
    "grid_faces",
    "heightfield_to_mesh",
    "parametric_to_mesh",
    "RangeCamera",
    "RangeGrid",
    "read_ply_camera",
    "rangemap_grid",
    "load_rangemap",
    "fill_missing",
]


def grid_faces(rows, cols, *, wrap_u=False, wrap_v=False):
    """Two triangles per cell of a ``rows x cols`` vertex grid (row-major
    vertex order), consistently oriented; ``wrap_u`` closes the first axis
    (a periodic parameter such as the angle of a surface of revolution),
    ``wrap_v`` the second (both: a torus)."""
    if rows < 2 or cols < 2:
        raise ValueError(f"a grid mesh needs at least 2 x 2 vertices, got {rows} x {cols}")
    r = np.arange(rows if wrap_u else rows - 1)
    c = np.arange(cols if wrap_v else cols - 1)
    i, j = np.meshgrid(r, c, indexing="ij")
    i, j = i.ravel(), j.ravel()
    i1, j1 = (i + 1) % rows, (j + 1) % cols
    v00, v01 = i * cols + j, i * cols + j1
    v10, v11 = i1 * cols + j, i1 * cols + j1
    return np.vstack([np.column_stack([v00, v10, v11]), np.column_stack([v00, v11, v01])]).astype(np.int32)


def heightfield_to_mesh(z, *, x=None, y=None):
    """A pymeshlab.Mesh of the height field ``z`` (rows, cols), vertices at
    (x[j], y[i], z[i, j]) (default x = column index, y = row index)."""
    pymeshlab = require("pymeshlab", "meshlab")

    z = np.asarray(z, dtype=np.float64)
    if z.ndim != 2:
        raise ValueError(f"a height field is a 2-D array, got shape {z.shape}")
    rows, cols = z.shape
    x = np.arange(cols, dtype=float) if x is None else np.asarray(x, dtype=float)
    y = np.arange(rows, dtype=float) if y is None else np.asarray(y, dtype=float)
    if x.shape != (cols,) or y.shape != (rows,):
        raise ValueError("x must have one value per column and y one per row")
    X, Y = np.meshgrid(x, y)
    v = np.column_stack([X.ravel(), Y.ravel(), z.ravel()])
    return pymeshlab.Mesh(vertex_matrix=v, face_matrix=grid_faces(rows, cols))


def parametric_to_mesh(xyz, *, wrap_u=False):
    """A pymeshlab.Mesh of a parametric grid surface ``xyz`` (U, V, 3)."""
    pymeshlab = require("pymeshlab", "meshlab")

    xyz = np.asarray(xyz, dtype=np.float64)
    if xyz.ndim != 3 or xyz.shape[2] != 3:
        raise ValueError(f"a parametric grid is (U, V, 3), got shape {xyz.shape}")
    rows, cols, _ = xyz.shape
    return pymeshlab.Mesh(vertex_matrix=xyz.reshape(-1, 3), face_matrix=grid_faces(rows, cols, wrap_u=wrap_u))


# ------------------------------------------------------------ range maps
#
# A range map (a scan taken from one viewpoint, e.g. pymeshlab's
# rangemaps/face000.ply) is a grid in the scanner's image: what VCG writes is
# a PLY with one `camera` element (view point, axes, focal length, pixel size,
# image centre and viewport, here 640 x 480) followed by the vertices of the
# *valid* pixels only, in row-major (scan-line) order, and the two triangles
# (v00, v10, v11), (v00, v11, v01) of every grid cell whose corners are valid
# (fewer near depth jumps).  The pixel of a vertex is not stored; it is
# recovered from the geometry: for a perspective scan by projecting the
# points through the camera, for an orthographic one (a height field, or a
# mesh without camera) from x and y, and the result is checked to lie on an
# integer lattice with one vertex per cell.

RangeCamera = namedtuple("RangeCamera", "viewpoint axes focal pixel_size center viewport")
RangeCamera.__doc__ = """The `camera` element of a VCG range-map PLY.

viewpoint   (3,) position of the camera;  axes  (3, 3) its x, y, z axes (rows);
focal       focal length;  pixel_size  (2,) pixel size, same unit as focal;
center      (2,) image centre in pixels;  viewport  (2,) image size (cols, rows).
"""


def read_ply_camera(path):
    """The ``RangeCamera`` of a PLY file, or None if it has none (or it
    follows an element with list properties in a binary file)."""
    with open(path, "rb") as fh:
        if fh.readline().strip() != b"ply":
            return None
        fmt, elements = None, []
        while True:
            line = fh.readline()
            if not line:
                return None
            words = line.decode("ascii", "replace").split()
            if not words or words[0] in ("comment", "obj_info"):
                continue
            if words[0] == "end_header":
                break
            if words[0] == "format":
                fmt = words[1]
            elif words[0] == "element":
                elements.append((words[1], int(words[2]), []))
            elif words[0] == "property" and elements:
                elements[-1][2].append(words[1:])
        names = [e[0] for e in elements]
        if "camera" not in names:
            return None
        values = None
        if fmt == "ascii":
            for name, count, props in elements:
                rows = [fh.readline().split() for _ in range(count)]
                if name == "camera":
                    values = {p[-1]: float(v) for p, v in zip(props, rows[0])}
                    break
        else:
            end = "<" if fmt == "binary_little_endian" else ">"
            for name, count, props in elements:
                if any(p[0] == "list" for p in props):
                    return None
                dt = np.dtype([(p[1], end + _PLY_TYPES[p[0]]) for p in props])
                rec = np.frombuffer(fh.read(dt.itemsize * count), dtype=dt, count=count)
                if name == "camera":
                    values = {k: float(rec[0][k]) for k in dt.names}
                    break
    if values is None:
        return None
    g = lambda *keys: np.array([values.get(k, 0.0) for k in keys])  # noqa: E731
    return RangeCamera(
        viewpoint=g("view_px", "view_py", "view_pz"),
        axes=np.vstack(
            [
                g("x_axisx", "x_axisy", "x_axisz"),
                g("y_axisx", "y_axisy", "y_axisz"),
                g("z_axisx", "z_axisy", "z_axisz"),
            ]
        ),
        focal=float(values.get("focal", 0.0)),
        pixel_size=g("scalex", "scaley"),
        center=g("centerx", "centery"),
        viewport=g("viewportx", "viewporty").astype(int),
    )


def _adjacent_steps(u, v):
    """Steps between consecutive vertices that look like neighbours in a row."""
    du, dv = np.diff(u), np.diff(v)
    a = np.abs(du)
    if a.size == 0:
        return a
    med = np.median(a[a > 0]) if np.any(a > 0) else 1.0
    sel = (np.abs(dv) < 0.5 * med) & (a > 0.5 * med) & (a < 1.5 * med)
    return a[sel]


def _image_coords(points, camera):
    """Approximate pixel coordinates (u, v) of the points, one pixel apart."""
    if camera is None:
        u, v = points[:, 0].copy(), points[:, 1].copy()
    else:
        from scipy.optimize import minimize_scalar

        c = (points - camera.viewpoint) @ np.asarray(camera.axes).T
        if np.median(c[:, 2]) < 0:
            c[:, 2] = -c[:, 2]
        pix = np.asarray(camera.pixel_size, dtype=float)
        k = camera.focal / np.where(pix > 0, pix, 1.0)
        # The depth origin of the projection centre is not stored reliably
        # (face000.ply's points project through a centre about one focal
        # length from view_p), so it is fitted: the one that makes the steps
        # between neighbouring pixels most uniform.
        zmin = float(np.min(c[:, 2]))
        if zmin <= 0:
            raise ValueError("the points are not all in front of the range-map camera")

        def proj(d):
            z = c[:, 2] + d
            return k[0] * c[:, 0] / z, k[1] * c[:, 1] / z

        def spread(d):
            s = _adjacent_steps(*proj(d))
            return s.std() / s.mean() if s.size > 8 else np.inf

        d = minimize_scalar(
            spread, bounds=(-0.9 * zmin, 0.9 * zmin), method="bounded", options={"xatol": 1e-9 * zmin}
        ).x
        u, v = proj(d)
    steps = _adjacent_steps(u, v)
    if steps.size < 8:
        raise ValueError(
            "cannot find neighbouring grid samples in the vertex order; "
            "is this a range map (vertices in scan-line order)?"
        )
    s = np.median(steps)
    return u / s, v / s


def _lattice(w):
    """Integer lattice indices of approximately integer-spaced values."""
    off = np.angle(np.mean(np.exp(2j * np.pi * w))) / (2 * np.pi)
    idx = np.round(w - off)
    return idx.astype(np.int64), float(np.max(np.abs(w - off - idx)))


def fill_missing(values, mask):
    """``values`` (rows, cols, ...) with the cells where ``mask`` is False
    replaced by the harmonic (membrane) interpolation of the valid ones:
    every missing cell is the mean of its 4 grid neighbours, the grid border
    being free (zero normal derivative).  The filled surface is continuous,
    has no new extrema and the least Dirichlet energy, so it adds little high
    frequency energy to a spectrum.  Valid cells are returned unchanged."""
    import scipy.sparse as sp
    from scipy.sparse.linalg import spsolve

    values = np.array(values, dtype=np.float64)
    mask = np.asarray(mask, dtype=bool)
    if mask.shape != values.shape[:2]:
        raise ValueError(f"mask {mask.shape} does not match the grid {values.shape[:2]}")
    if not mask.any():
        raise ValueError("the mask has no valid sample to fill from")
    miss = ~mask
    nm = int(miss.sum())
    if nm == 0:
        return values
    rows, cols = mask.shape
    num = -np.ones(mask.shape, dtype=np.int64)
    num[miss] = np.arange(nm)
    flat = values.reshape(rows, cols, -1)
    rhs = np.zeros((nm, flat.shape[2]))
    deg = np.zeros(nm)
    ii, jj, vv = [], [], []
    for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        src = (slice(max(0, -di), rows - max(0, di)), slice(max(0, -dj), cols - max(0, dj)))
        dst = (slice(max(0, di), rows - max(0, -di)), slice(max(0, dj), cols - max(0, -dj)))
        a, b = num[src], num[dst]  # a cell and its neighbour
        m = a >= 0
        deg_add = np.bincount(a[m], minlength=nm)
        deg += deg_add
        known = m & (b < 0)
        np.add.at(rhs, a[known], flat[dst][known])
        unk = m & (b >= 0)
        ii.append(a[unk])
        jj.append(b[unk])
        vv.append(-np.ones(int(unk.sum())))
    A = sp.csr_matrix(
        (
            np.concatenate(vv + [deg]),
            (np.concatenate(ii + [np.arange(nm)]), np.concatenate(jj + [np.arange(nm)])),
        ),
        shape=(nm, nm),
    )
    sol = spsolve(A.tocsc(), rhs)
    flat[miss] = sol.reshape(nm, -1)
    return flat.reshape(values.shape)


class RangeGrid:
    """A range map as a regular grid: see ``rangemap_grid``.

    xyz      (rows, cols, 3) positions of the samples, missing ones filled by
             ``fill_missing`` (the fill rule); give it to
             ``spline.interpolate`` / ``wiener.wiener`` with ``axes=(0, 1)``.
    mask     (rows, cols) True where the scan has a sample.
    index    (rows, cols) vertex index of each sample in the source mesh, -1
             where missing.
    origin   lattice (row, col) of cell (0, 0): relative to the image centre
             with a camera, (y, x) / spacing without.
    residual largest distance (in pixels) of a vertex from its lattice point.
    camera   the ``RangeCamera``, or None (orthographic grid from x, y).
    source_faces  (m, 3) faces of the source mesh, or None.
    """

    def __init__(self, xyz, mask, index, origin, residual, camera, source_faces=None):
        self.xyz, self.mask, self.index = xyz, mask, index
        self.origin, self.residual, self.camera = origin, residual, camera
        self.source_faces = source_faces

    @property
    def shape(self):
        return self.mask.shape

    @property
    def height(self):
        """(rows, cols) height field: the coordinate along the viewing
        direction (z of the camera, or world z without camera)."""
        if self.camera is None:
            return self.xyz[..., 2].copy()
        return -(self.xyz - self.camera.viewpoint) @ np.asarray(self.camera.axes)[2]

    def vertices(self, xyz=None):
        """(n, 3) positions of the valid samples in the source vertex order."""
        xyz = self.xyz if xyz is None else np.asarray(xyz, dtype=np.float64)
        if xyz.shape != self.xyz.shape:
            raise ValueError(f"xyz has shape {xyz.shape}, the grid is {self.xyz.shape}")
        out = np.empty((int(self.mask.sum()), 3))
        out[self.index[self.mask]] = xyz[self.mask]
        return out

    def faces(self):
        """Two triangles per grid cell whose corners are all valid, indexed
        like ``vertices`` and oriented as ``grid_faces``."""
        rows, cols = self.shape
        f = grid_faces(rows, cols)
        ok = self.mask.ravel()[f].all(axis=1)
        return self.index.ravel()[f[ok]].astype(np.int32)

    def to_mesh(self, xyz=None, *, faces="source"):
        """A pymeshlab.Mesh of the valid samples at positions ``xyz`` (a
        (rows, cols, 3) grid such as a spline fit; default the scan's own),
        vertices in the source order.  ``faces="source"`` keeps the source
        mesh's triangles (when known), ``"grid"`` uses ``faces``."""
        pymeshlab = require("pymeshlab", "meshlab")

        if faces not in ("source", "grid"):
            raise ValueError(f"faces must be 'source' or 'grid', got {faces!r}")
        f = self.source_faces if faces == "source" and self.source_faces is not None else self.faces()
        return pymeshlab.Mesh(vertex_matrix=self.vertices(xyz), face_matrix=f)


def rangemap_grid(mesh, *, camera=None, fill=True, tol=0.3):
    """Recovers the grid of a range map.

    mesh : a pymeshlab.Mesh, an (n, 3) vertex array, or a path to a mesh file
        (for a PLY its `camera` element is read).  The vertices must be grid
        samples, in scan-line order or not.
    camera : a ``RangeCamera`` to project with; default the file's, or
        none: then the grid is taken orthographic in x, y (as written by
        ``heightfield_to_mesh``).
    fill : fill the missing samples (``fill_missing``); else they are NaN.
    tol : largest accepted distance of a vertex from its lattice point, in
        grid spacings; beyond it (or if two vertices share a cell) the
        points are not a grid and ValueError is raised.

    Returns a ``RangeGrid`` cropped to the bounding box of the samples;
    rows follow the vertex order (the first vertex is in the first row that
    has one), columns increase with x.
    """
    if isinstance(mesh, (str, bytes)) or hasattr(mesh, "__fspath__"):
        return load_rangemap(mesh, camera=camera, fill=fill, tol=tol)
    src_faces = None
    if hasattr(mesh, "vertex_matrix"):
        pts = np.asarray(mesh.vertex_matrix(), dtype=np.float64)
        src_faces = np.asarray(mesh.face_matrix(), dtype=np.int32)
    else:
        pts = np.asarray(mesh, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 4:
        raise ValueError(f"a range map needs (n >= 4, 3) vertices, got shape {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise ValueError("the range map has NaN or infinite vertex coordinates")
    u, v = _image_coords(pts, camera)
    col, ru = _lattice(u)
    row, rv = _lattice(v)
    residual = max(ru, rv)
    if residual > tol:
        raise ValueError(
            f"the vertices are not on a regular grid: a vertex lies "
            f"{residual:.2f} spacings from the nearest lattice point (tol={tol})"
        )
    if row[0] > row[-1]:  # rows follow the vertex order
        row = -row
    r0, c0 = int(row.min()), int(col.min())
    row, col = row - r0, col - c0
    shape = (int(row.max()) + 1, int(col.max()) + 1)
    cell = row * shape[1] + col
    if np.unique(cell).size != cell.size:
        raise ValueError("two vertices fall into the same grid cell; not a range map")
    index = -np.ones(shape, dtype=np.int64)
    index.ravel()[cell] = np.arange(pts.shape[0])
    mask = index >= 0
    xyz = np.full(shape + (3,), np.nan)
    xyz.reshape(-1, 3)[cell] = pts
    if fill:
        xyz = fill_missing(xyz, mask)
    return RangeGrid(xyz, mask, index, (r0, c0), residual, camera, src_faces)


def load_rangemap(path, *, camera=None, fill=True, tol=0.3):
    """``rangemap_grid`` of a mesh file (the PLY camera is used if the
    file has one and ``camera`` is not given)."""
    pymeshlab = require("pymeshlab", "meshlab")

    from ..filecheck import MeshFileError, check_mesh_file

    path = str(path)
    try:
        check_mesh_file(path)  # what pymeshlab's importers would crash on
    except MeshFileError as exc:
        raise ValueError(f"cannot read mesh {path}: {exc}") from None
    if camera is None and path.lower().endswith(".ply"):
        camera = read_ply_camera(path)
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(path)
    return rangemap_grid(ms.current_mesh(), camera=camera, fill=fill, tol=tol)
