"""Mesh files through pymeshlab: sample meshes, loading (every file checked
by ``pysmooth.filecheck`` first), the formats pymeshlab writes, and writing
a smoothed mesh so that it keeps what the input held (docs/files.md, "What
an output keeps")."""

import os

from .._core.optional import require
from ..filecheck import MeshFileError, check_mesh_file, printable_name
from . import layout
from .atomic import check_output_name, one_line, temporary_name, write_into_folder
from .meshio_files import (
    MESHIO_SAVE_FORMATS,
    existing_file,
    mesh_kind,
    read_meshio,
    reads_with_meshio,
    surface_arrays,
)
from .plytext import binary_to_text

# formats pymeshlab 2025.7 writes, measured by saving a small mesh to each
# extension (tests/test_cli_files.py saves one to every entry through the
# command line).  Not here: gltf, glb, pts, vmi, ptx, asc, apts, vtk
# ("Unknown format for save") and u3d (writes only a .tex file).
SAVE_FORMATS = (
    "ply",
    "obj",
    "off",
    "stl",
    "wrl",
    "x3d",
    "dae",
    "3ds",
    "ctm",
    "json",
    "dxf",
    "e57",
    "idtf",
    "xyz",
    "nxs",
    "nxz",
)
# what the command line writes: pymeshlab's formats, then meshio's
MESH_FORMATS = SAVE_FORMATS + tuple(f for f in MESHIO_SAVE_FORMATS if f not in SAVE_FORMATS)
# pymeshlab writers that take save_vertex_normal (measured)
NORMAL_FORMATS = ("ply", "obj", "off", "x3d", "dae", "xyz", "e57", "json", "nxs", "nxz", "idtf")
# pymeshlab writers that take binary=
BINARY_FORMATS = ("ply", "stl")


def sample_mesh_path(name="bunny.obj"):
    """Path of a mesh shipped with pymeshlab (tests/sample_meshes)."""
    pymeshlab = require("pymeshlab", "meshlab")

    path = os.path.join(os.path.dirname(pymeshlab.__file__), "tests", "sample_meshes", name)
    if not os.path.exists(path):
        raise FileNotFoundError(f"pymeshlab's sample mesh {name!r} is not installed ({path})")
    return path


def load_mesh(path):
    """(MeshSet, vertices (n, 3), faces (m, 3)) of a mesh file pymeshlab reads
    (errors as ``load_meshset``)."""
    ms = load_meshset(path)
    m = ms.current_mesh()
    return ms, m.vertex_matrix().copy(), m.face_matrix().copy()


def check_output_path(path, *, inputs=(), force=False, formats=MESH_FORMATS):
    """Check that ``path`` can be written before doing the work: a known
    extension (one of ``formats``; None: any), an existing directory this
    process can create files in, and not one of ``inputs`` (unless
    ``force``).  Returns the absolute path; a one-line ValueError or
    OSError says what is wrong."""
    if not path:
        raise ValueError("no output path given")
    check_output_name(path)
    full = os.path.abspath(path)
    ext = layout.extension(full)
    if formats is not None and ext not in formats:
        what = f".{ext} files" if ext else "files without an extension"
        raise ValueError(
            f"cannot write {printable_name(path)}: no writer for {what}; use .{', .'.join(formats)}"
        )
    if ext in MESHIO_SAVE_FORMATS and ext not in SAVE_FORMATS and formats is not None:
        require("meshio", "interop")
    parent = os.path.dirname(full)
    if not os.path.isdir(parent):
        raise OSError(
            f"cannot write {printable_name(path)}: directory {printable_name(parent)} does not exist"
        )
    if os.path.isdir(full):
        raise OSError(f"cannot write {printable_name(path)}: it is a directory")
    check_writable_dir(parent, what=printable_name(path))
    if os.path.exists(full) and not force:
        for src in inputs:
            if src and os.path.exists(src) and os.path.samefile(src, full):
                raise ValueError(f"refusing to overwrite the input file {printable_name(path)}; use --force")
    return full


def check_writable_dir(folder, *, what=None):
    """Raise a one-line OSError unless this process can create files in the
    existing directory ``folder`` (tried: a temporary folder is made and
    removed, since permission bits do not tell for root or /proc)."""
    probe = temporary_name(folder)
    try:
        os.mkdir(probe, 0o700)
    except OSError as exc:
        name = what or printable_name(folder)
        raise OSError(
            f"cannot write {name}: cannot create files in {printable_name(folder)} ({exc.strerror or exc})"
        ) from None
    os.rmdir(probe)


def check_output_dir(folder, *, create=True, parents=False):
    """Check an output directory before the work: it exists, or its parent
    does (any ancestor with ``parents``) and it is made when ``create``;
    files can be created in it (or in the parent, when it is not made).
    Returns the absolute path; a one-line OSError otherwise."""
    check_output_name(folder)
    full = os.path.abspath(folder)
    name = printable_name(folder)
    if os.path.exists(full) and not os.path.isdir(full):
        raise OSError(f"cannot write into {name}: it is not a directory")
    if not os.path.isdir(full):
        parent = os.path.dirname(full)
        while parents and not os.path.exists(parent) and os.path.dirname(parent) != parent:
            parent = os.path.dirname(parent)
        if not os.path.isdir(parent):
            raise OSError(f"cannot write into {name}: directory {printable_name(parent)} does not exist")
        check_writable_dir(parent, what=name)
        if not create:
            return full
        try:
            os.makedirs(full, exist_ok=True)
        except OSError as exc:
            raise OSError(f"cannot create the directory {name}: {exc.strerror or exc}") from None
    check_writable_dir(full, what=name)
    return full


def load_meshset(path):
    """A MeshSet with the mesh at ``path`` loaded, or a one-line
    FileNotFoundError / OSError / ValueError saying why not.  This is the
    one way pysmooth reads a mesh file: the file is checked first
    (``pysmooth.filecheck``), because pymeshlab's importers crash the
    process on files whose counts or indices lie (docs/files.md).  Formats
    pymeshlab does not read and meshio does (.vtu, .msh, ...) are read
    through meshio when they hold a triangle surface
    (``pysmooth.files.read_meshio``)."""
    pymeshlab = require("pymeshlab", "meshlab")

    path = existing_file(path)
    name = printable_name(path)
    if reads_with_meshio(path):
        mesh = read_meshio(path)
        if mesh_kind(mesh, path) != "surface":
            raise ValueError(f"cannot read mesh {name} here: it is a volume mesh (tetrahedra or hexahedra)")
        return meshset_from_arrays(*surface_arrays(mesh))
    try:
        check_mesh_file(path)
    except MeshFileError as exc:
        raise ValueError(f"cannot read mesh {name}: {exc.detail}") from None
    except OSError as exc:
        raise OSError(f"cannot read mesh {name}: {exc.strerror or exc}") from None
    ms = pymeshlab.MeshSet()
    try:
        ms.load_new_mesh(os.path.abspath(path))
    except pymeshlab.PyMeshLabException as exc:
        raise ValueError(f"cannot read mesh {name}: {one_line(exc)}") from exc
    if ms.current_mesh().vertex_number() == 0:
        raise ValueError(f"cannot read mesh {name}: it has no vertices")
    return ms


def meshset_from_arrays(V, F):
    """A MeshSet holding the triangle mesh (V, F) (indices checked by the
    caller), with its vertex and face normals computed."""
    import numpy as np

    pymeshlab = require("pymeshlab", "meshlab")

    ms = pymeshlab.MeshSet()
    ms.add_mesh(
        pymeshlab.Mesh(
            vertex_matrix=np.ascontiguousarray(V, dtype=np.float64),
            face_matrix=np.ascontiguousarray(F, dtype=np.int32),
        )
    )
    if len(F):
        ms.compute_normal_per_face()
        ms.compute_normal_per_vertex()
    return ms


def save_mesh_atomic(ms, path, **save_kw):
    """Save the current mesh of ``ms`` to ``path`` atomically
    (``write_into_folder``): a failure or an interrupt leaves no partial
    file at ``path``.  ``save_kw`` go to ``save_current_mesh``."""
    pymeshlab = require("pymeshlab", "meshlab")

    def write(tmp):
        try:
            ms.save_current_mesh(tmp, **save_kw)
        except pymeshlab.PyMeshLabException as exc:
            raise OSError(f"cannot write {printable_name(path)}: {one_line(exc)}") from exc

    return write_into_folder(path, write)


def _save_text_ply(ms, out, kw):
    """A text PLY whose numbers read back bit for bit: pymeshlab's text
    writer prints doubles with 16 significant digits and floats with 7, not
    always enough, so the mesh is saved as a binary PLY and rewritten as
    text (``plytext.binary_to_text``)."""
    pymeshlab = require("pymeshlab", "meshlab")

    def write(tmp):
        binary = tmp + ".binary.ply"  # beside tmp in its folder, removed before the renames
        try:
            ms.save_current_mesh(binary, **{**kw, "binary": True})
        except pymeshlab.PyMeshLabException as exc:
            raise OSError(f"cannot write {printable_name(out)}: {one_line(exc)}") from exc
        binary_to_text(binary, tmp)
        os.unlink(binary)

    return write_into_folder(out, write)


def set_coordinates(ms, V):
    """Replace the vertex coordinates of the current mesh of ``ms`` by V
    (n, 3), exactly (double precision through per-vertex custom attributes
    and MeshLab's coordinate function), and recompute its vertex and face
    normals from the new surface.  Everything else (colours, quality,
    texture coordinates, faces, face colours) is left as it is."""
    import numpy as np

    mesh = ms.current_mesh()
    V = np.asarray(V, dtype=np.float64)
    if V.shape != (mesh.vertex_number(), 3):
        raise ValueError(f"coordinates must have shape ({mesh.vertex_number()}, 3), got {V.shape}")
    names = _free_names(mesh, ("x", "y", "z"))
    for j, name in enumerate(names):
        mesh.add_vertex_custom_scalar_attribute(np.ascontiguousarray(V[:, j]), name)
    ms.compute_coord_by_function(x=names[0], y=names[1], z=names[2], onselected=False)
    if ms.current_mesh().face_number():
        ms.compute_normal_per_face()  # first: vertex normals average the face normals
        ms.compute_normal_per_vertex()


def _free_names(mesh, stems):
    for i in range(1000):
        names = [f"pysmooth_save_{s}{i or ''}" for s in stems]
        try:
            mesh.vertex_custom_scalar_attribute_array(names[0])
        except Exception:  # pymeshlab raises when the attribute does not exist
            return names
    raise ValueError("the mesh has too many pysmooth_save_* attributes")


def save_options(out, *, source=None, encoding=None, normals=None):
    """The ``save_current_mesh`` arguments that make ``out`` keep what
    ``source`` held: the encoding (``layout.output_encoding``), and vertex
    normals if and only if ``source`` stores them (``normals`` overrides;
    an input whose format does not tell leaves the writer's default)."""
    ext = layout.extension(out)
    kw = {}
    chosen = layout.output_encoding(out, source, encoding)
    if ext in BINARY_FORMATS and chosen is not None:
        kw["binary"] = chosen == "binary"
    if normals is None and source is not None:
        normals = layout.has_vertex_normals(source)
    if normals is not None and ext in NORMAL_FORMATS:
        kw["save_vertex_normal"] = bool(normals)  # else the writer's default
    return kw


def save_meshset(ms, out, *, source=None, encoding=None, normals=None, meshio_source=None):
    """Write the current mesh of ``ms`` to ``out`` atomically, keeping what
    ``source`` (the input file) held: its attributes, its encoding unless
    ``encoding`` says otherwise, its vertex normals (as the mesh now has
    them).  A format pymeshlab does not write goes through meshio
    (``meshio_source``, the input's meshio.Mesh if it was one, keeps its
    cells and point data)."""
    ext = layout.extension(out)
    if ext in SAVE_FORMATS:
        kw = save_options(out, source=source, encoding=encoding, normals=normals)
        if ext == "ply" and kw.get("binary") is False:
            return _save_text_ply(ms, out, kw)
        return save_mesh_atomic(ms, out, **kw)
    from .meshio_files import mesh_from_arrays, replace_points, write_meshio

    m = ms.current_mesh()
    V, N = m.vertex_matrix(), m.vertex_normal_matrix()
    if meshio_source is not None:
        mesh = replace_points(meshio_source, V, normals=N)
    else:
        mesh = mesh_from_arrays(
            V,
            m.face_matrix(),
            normals=N if normals or (source and layout.has_vertex_normals(source)) else None,
        )
    return write_meshio(mesh, out, encoding=layout.output_encoding(out, source, encoding))


def save_mesh_like(ms, V, out, *, force=False, source=None, encoding=None, meshio_source=None):
    """Write the current mesh of ``ms`` with vertices V to ``out``,
    atomically, with every attribute it holds and normals recomputed from V
    (``set_coordinates``, then ``save_meshset``; the current mesh of ``ms``
    is changed).  Refuses to overwrite ``source`` (the input) unless
    ``force``."""
    if source is not None and os.path.exists(out) and os.path.samefile(out, source) and not force:
        raise ValueError(f"refusing to overwrite the input {printable_name(source)} (use --force)")
    set_coordinates(ms, V)
    return save_meshset(ms, out, source=source, encoding=encoding, meshio_source=meshio_source)
