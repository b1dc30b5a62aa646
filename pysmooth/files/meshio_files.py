"""Mesh files through meshio, for the formats pymeshlab neither reads nor
writes (.vtu, .vtk, .msh, .mesh, .inp, ...): reading with one-line errors,
telling a triangle surface from a volume mesh, and writing a result with
the input's cells and point data (docs/files.md, "Formats").

meshio is optional (the ``interop`` extra) and imported where it is used.
"""

import contextlib
import copy
import io
import os

from .._core.optional import require
from ..filecheck import MeshFileError, check_file_name, printable_name
from . import layout
from .atomic import one_line, write_into_folder

# extensions meshio 5 reads that pymeshlab does not (.ply, .obj, .off and
# .stl stay pymeshlab's); some need h5py or netCDF4, and say so
MESHIO_READ_FORMATS = (
    "vtu",
    "vtk",
    "msh",
    "mesh",
    "meshb",
    "xdmf",
    "xmf",
    "inp",
    "avs",
    "bdf",
    "fem",
    "nas",
    "mdpa",
    "tec",
    "dat",
    "vol",
    "su2",
    "f3grid",
    "ugrid",
    "xml",
    "post",
    "dato",
    "med",
    "h5m",
    "hmf",
    "cgns",
    "e",
    "exo",
    "ex2",
    "node",
    "ele",
    "wkt",
)
# formats meshio 5.3 writes and reads back, both for a triangle surface and
# a tetrahedral mesh, without h5py or netCDF4 (measured;
# tests/test_cli_files.py writes each through the command line).  Not here:
# Nastran (.nas, .bdf, .fem: its writer fails on a coordinate such as
# -1.23e-10), .su2 and .f3grid (fail on triangles), .xdmf, .med, .h5m, .cgns
# (need h5py), .exo (netCDF4)
MESHIO_SAVE_FORMATS = ("vtu", "vtk", "msh", "mesh", "meshb", "inp", "avs", "mdpa", "tec", "vol")
# meshio's name for the writer when an extension has several
_WRITER = {"msh": "gmsh", "tec": "tecplot", "vol": "netgen", "mesh": "medit", "meshb": "medit"}
# the writers with a text / binary choice (their keyword is binary=)
_BINARY_KEYWORD = ("vtk", "vtu", "msh")

VOLUME_CELLS = {"tetra": 4, "hexahedron": 8}
SURFACE_CELLS = ("triangle",)


def existing_file(path):
    """``path`` as a str, or a one-line FileNotFoundError / ValueError when it
    is not an existing regular file."""
    path = os.fsdecode(os.fspath(path))
    name = printable_name(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"no such mesh file: {name}")
    if not os.path.isfile(path):
        raise ValueError(f"not a mesh file: {name}")
    return path


def check_volume_output(out, name):
    """A volume mesh (tetrahedra, hexahedra) is written through meshio:
    ``out`` must have one of ``MESHIO_SAVE_FORMATS``; ``name`` is the input's
    name for the message."""
    ext = os.path.splitext(out)[1].lower().lstrip(".")
    if ext not in MESHIO_SAVE_FORMATS:
        raise ValueError(
            f"{name} is a volume mesh, written through meshio: use .{', .'.join(MESHIO_SAVE_FORMATS)}, "
            f"not .{ext}"
        )


def reads_with_meshio(path):
    """Whether ``path`` is read through meshio (by its extension)."""
    return layout.extension(path) in MESHIO_READ_FORMATS


def read_meshio(path):
    """The ``meshio.Mesh`` in ``path``, or a one-line FileNotFoundError /
    ValueError: the name as for every input (``check_file_name``), meshio's
    own failure on one line (it prints and exits on some; both are caught),
    points of shape (n, 2) or (n, 3) and finite, every cell's vertex indices
    within the points."""
    import numpy as np

    meshio = require("meshio", "interop")

    path = existing_file(path)
    name = printable_name(path)
    try:
        check_file_name(path)
    except MeshFileError as exc:
        raise ValueError(f"cannot read mesh {name}: {exc.detail}") from None
    ext = "." + layout.extension(path)
    kinds = list(meshio.extension_to_filetypes.get(ext, []))
    if ext == ".msh":
        kinds.sort(key=lambda k: k != "gmsh")  # Gmsh's files are the common ones
    errors = []
    mesh = None
    for kind in kinds:
        out = io.StringIO()
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
                mesh = meshio.read(path, file_format=kind)
            break
        except ImportError as exc:
            raise ValueError(
                f"cannot read mesh {name}: meshio needs {exc.name or exc} for {ext} files"
            ) from None
        except (Exception, SystemExit) as exc:  # meshio exits on some failures
            errors.append(
                f"as {kind}: {one_line(exc) if not isinstance(exc, SystemExit) else one_line(out.getvalue())}"
            )
    if mesh is None:
        raise ValueError(f"cannot read mesh {name}: {'; '.join(errors) or 'no reader'}")
    points = np.asarray(mesh.points)
    if points.ndim != 2 or points.shape[1] not in (2, 3) or points.shape[0] == 0:
        raise ValueError(f"cannot read mesh {name}: points of shape {points.shape}, not (n, 2) or (n, 3)")
    if not np.issubdtype(points.dtype, np.number) or not np.isfinite(points).all():
        raise ValueError(f"cannot read mesh {name}: a point coordinate is not a finite number")
    n = points.shape[0]
    for block in mesh.cells:
        data = np.asarray(block.data)
        if data.size == 0:
            continue
        if not np.issubdtype(data.dtype, np.integer):
            raise ValueError(f"cannot read mesh {name}: {block.type} cells hold non-integer vertex indices")
        lo, hi = int(data.min()), int(data.max())
        if lo < 0 or hi >= n:
            raise ValueError(
                f"cannot read mesh {name}: a {block.type} cell names vertex {lo if lo < 0 else hi}, "
                f"not among the {n} points"
            )
    return mesh


def mesh_kind(mesh, path=""):
    """ "volume" if the mesh has tetrahedra or hexahedra (its other cells are
    carried along), else "surface" if it has triangles; anything else is a
    one-line ValueError."""
    types = {block.type for block in mesh.cells if len(block.data)}
    if types & set(VOLUME_CELLS):
        return "volume"
    if types & set(SURFACE_CELLS):
        return "surface"
    raise ValueError(
        f"cannot smooth {printable_name(path) if path else 'this mesh'}: it has "
        f"{', '.join(sorted(types)) or 'no'} cells; pysmooth reads triangle surfaces and "
        "tetra or hexahedron volumes from meshio's formats"
    )


def coordinates(mesh):
    """The points as (n, 3) float64 (a zero third coordinate for 2-D points)."""
    import numpy as np

    points = np.asarray(mesh.points, dtype=np.float64)
    if points.shape[1] == 2:
        points = np.column_stack([points, np.zeros(len(points))])
    return points


def surface_arrays(mesh):
    """(V (n, 3) float64, F (m, 3) int32) of the triangle cells, in order."""
    import numpy as np

    F = np.concatenate([np.asarray(b.data) for b in mesh.cells if b.type in SURFACE_CELLS])
    return coordinates(mesh), F.astype(np.int32)


def volume_cells(mesh):
    """The tetrahedra and hexahedra for ``Laplacian.from_cells``: one
    (m, 4) or (m, 8) array, or a list of index lists when both occur."""
    import numpy as np

    blocks = [
        np.asarray(b.data, dtype=np.int64) for b in mesh.cells if b.type in VOLUME_CELLS and len(b.data)
    ]
    if len({b.shape[1] for b in blocks}) == 1:
        return np.concatenate(blocks)
    return [list(row) for b in blocks for row in b]


def replace_points(mesh, V, *, normals=None):
    """A deep copy of ``mesh`` (cells, point and cell data, sets, field
    data) with points V, in the mesh's own precision and dimension; a point
    data array named ``normals`` (any case) of shape (n, 3) is replaced by
    ``normals`` when given."""
    import numpy as np

    new = copy.deepcopy(mesh)
    old = np.asarray(mesh.points)
    dtype = old.dtype if np.issubdtype(old.dtype, np.floating) else np.float64
    new.points = np.array(np.asarray(V)[:, : old.shape[1]], dtype=dtype)
    if normals is not None:
        for key, value in list(new.point_data.items()):
            if key.lower() == "normals" and np.shape(value) == (len(V), 3):
                new.point_data[key] = np.asarray(normals, dtype=np.asarray(value).dtype)
    return new


def mesh_from_arrays(V, F, *, normals=None):
    """A ``meshio.Mesh`` of the triangles F on V (point data "Normals")."""
    import numpy as np

    meshio = require("meshio", "interop")
    point_data = {} if normals is None else {"Normals": np.asarray(normals, dtype=np.float64)}
    return meshio.Mesh(np.asarray(V, dtype=np.float64), [("triangle", np.asarray(F))], point_data=point_data)


def _gmsh_tags(mesh):
    """meshio's Gmsh writer needs both "gmsh:physical" and
    "gmsh:geometrical" cell data or neither, but its reader gives a file
    without physical groups only the second: the missing one is added as
    zeros (Gmsh's "no tag"), on a copy."""
    import numpy as np

    tags = ("gmsh:physical", "gmsh:geometrical")
    have = [t for t in tags if t in mesh.cell_data]
    if len(have) != 1:
        return mesh
    new = copy.copy(mesh)
    new.cell_data = dict(mesh.cell_data)
    missing = tags[1 - tags.index(have[0])]
    new.cell_data[missing] = [np.zeros(len(b.data), dtype=np.int64) for b in mesh.cells]
    return new


def write_meshio(mesh, out, *, encoding=None):
    """Write ``mesh`` to ``out`` through meshio, atomically
    (``write_into_folder``); ``encoding`` "ascii" or "binary" for .vtk,
    .vtu and .msh (default binary).  meshio's failure is one line."""
    meshio = require("meshio", "interop")

    ext = layout.extension(out)
    kind = _WRITER.get(ext) or meshio.extension_to_filetypes["." + ext][0]
    kw = {"binary": encoding != "ascii"} if ext in _BINARY_KEYWORD else {}
    if kind == "gmsh":
        mesh = _gmsh_tags(mesh)
        if len({b.type for b in mesh.cells}) > 1 and "gmsh:dim_tags" not in mesh.point_data:
            kind = "gmsh22"  # Gmsh 4 needs entities for several cell types; 2.2 does not

    def write(tmp):
        try:
            with contextlib.redirect_stdout(io.StringIO()):
                meshio.write(tmp, mesh, file_format=kind, **kw)
        except Exception as exc:
            raise OSError(f"cannot write {printable_name(out)}: {one_line(exc)}") from exc

    return write_into_folder(out, write)
