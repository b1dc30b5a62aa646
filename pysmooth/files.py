"""Mesh files and output files, shared by the command line, the demo and
the reports: pymeshlab's sample meshes, loading meshes as numpy arrays, and
writing outputs atomically (a target is complete or untouched)."""

import os

from ._core.optional import require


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


# formats pymeshlab writes (checked before any work is done, so a bad output
# name fails fast)
SAVE_FORMATS = (
    "ply",
    "obj",
    "off",
    "stl",
    "wrl",
    "x3d",
    "dae",
    "dxf",
    "gltf",
    "glb",
    "e57",
    "ctm",
    "u3d",
    "idtf",
    "xyz",
    "pts",
    "vmi",
    "nxs",
    "nxz",
)


def check_output_path(path, *, inputs=(), force=False, formats=SAVE_FORMATS):
    """Check that ``path`` can be written before doing the work: a known
    extension, an existing directory, and not one of ``inputs`` (unless
    ``force``).  Returns the absolute path."""
    if not path:
        raise ValueError("no output path given")
    full = os.path.abspath(path)
    ext = os.path.splitext(full)[1].lower().lstrip(".")
    if formats is not None and ext not in formats:
        raise ValueError(
            f"cannot write {path}: unknown mesh format {('.' + ext) if ext else '(no extension)'}"
            f"; use one of .{', .'.join(formats[:6])}, ..."
        )
    parent = os.path.dirname(full)
    if not os.path.isdir(parent):
        raise OSError(f"cannot write {path}: directory {parent} does not exist")
    if os.path.isdir(full):
        raise OSError(f"cannot write {path}: it is a directory")
    if os.path.exists(full) and not force:
        for src in inputs:
            if src and os.path.exists(src) and os.path.samefile(src, full):
                raise ValueError(f"refusing to overwrite the input file {path}; use --force")
    return full


def _replace_from(tmpdir, target_dir, main_name):
    """Move every file written in tmpdir into target_dir, main file last."""
    names = sorted(os.listdir(tmpdir), key=lambda n: n == main_name)
    if main_name not in names:
        raise OSError(f"nothing was written for {main_name}")
    for name in names:
        os.replace(os.path.join(tmpdir, name), os.path.join(target_dir, name))


def save_mesh_atomic(ms, path, **save_kw):
    """Save the current mesh of ``ms`` to ``path`` atomically: it is written
    in a temporary folder beside the target (so side files such as an
    OBJ's .mtl keep their names), then renamed into place, main file last.
    A failure leaves no partial file at ``path``."""
    import shutil
    import tempfile

    pymeshlab = require("pymeshlab", "meshlab")

    full = os.path.abspath(path)
    parent, name = os.path.split(full)
    try:
        tmpdir = tempfile.mkdtemp(prefix=".pysmooth-", dir=parent)
    except OSError as exc:
        raise OSError(f"cannot write {path}: {exc.strerror or exc}") from exc
    try:
        try:
            ms.save_current_mesh(os.path.join(tmpdir, name), **save_kw)
        except pymeshlab.PyMeshLabException as exc:
            raise OSError(f"cannot write {path}: {one_line(exc)}") from exc
        _replace_from(tmpdir, parent, name)
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
    return full


def write_atomic(path, data):
    """Write bytes or text to ``path`` through a temporary file in the same
    directory and ``os.replace``."""
    import tempfile

    full = os.path.abspath(path)
    parent = os.path.dirname(full)
    mode = "wb" if isinstance(data, (bytes, bytearray)) else "w"
    fd, tmp = tempfile.mkstemp(prefix=".pysmooth-", suffix=os.path.splitext(full)[1], dir=parent)
    try:
        with os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8"})) as fh:
            fh.write(data)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
        os.replace(tmp, full)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return full


def _umask():
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def savefig_atomic(fig, path, **kw):
    """``fig.savefig`` through a temporary file and ``os.replace``."""
    import io

    buf = io.BytesIO()
    fmt = os.path.splitext(path)[1].lstrip(".").lower() or "png"
    fig.savefig(buf, format=fmt, **kw)
    return write_atomic(path, buf.getvalue())


def one_line(exc):
    """An exception's message on one line."""
    text = " ".join(str(exc).split())
    return text or type(exc).__name__


def load_meshset(path):
    """A MeshSet with the mesh at ``path`` loaded, or a one-line
    FileNotFoundError / ValueError saying why not."""
    pymeshlab = require("pymeshlab", "meshlab")

    if not os.path.exists(path):
        raise FileNotFoundError(f"no such mesh file: {path}")
    if not os.path.isfile(path):
        raise ValueError(f"not a mesh file: {path}")
    ms = pymeshlab.MeshSet()
    try:
        ms.load_new_mesh(os.path.abspath(path))
    except pymeshlab.PyMeshLabException as exc:
        raise ValueError(f"cannot read mesh {path}: {one_line(exc)}") from exc
    if ms.current_mesh().vertex_number() == 0:
        raise ValueError(f"cannot read mesh {path}: it has no vertices")
    return ms


def save_mesh_like(ms, V, out, *, force=False, source=None):
    """Write the faces of the current mesh of ``ms`` with vertices V to
    ``out``, atomically (``save_mesh_atomic``); refuses to overwrite
    ``source`` (the input) unless ``force``."""
    import numpy as np

    pymeshlab = require("pymeshlab", "meshlab")

    if source is not None and os.path.exists(out) and os.path.samefile(out, source) and not force:
        raise ValueError(f"refusing to overwrite the input {source} (use --force)")
    m = ms.current_mesh()
    new = pymeshlab.Mesh(vertex_matrix=np.ascontiguousarray(V, dtype=np.float64), face_matrix=m.face_matrix())
    ms2 = pymeshlab.MeshSet()
    ms2.add_mesh(new)
    save_mesh_atomic(ms2, out)
