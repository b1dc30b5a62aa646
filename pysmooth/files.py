"""Mesh files and output files, shared by the command line, the demo and
the reports: pymeshlab's sample meshes, loading meshes as numpy arrays
(every file checked by ``pysmooth.filecheck`` before pymeshlab reads it),
and writing outputs atomically (a target is complete or untouched; what an
interrupted or killed write can leave is in docs/files.md)."""

import contextlib
import os
import re
import signal
import threading
import time

from ._core.optional import require
from .filecheck import MeshFileError, check_file_name, check_mesh_file, printable_name

# temporaries of the atomic writers: .pysmooth-<pid>-<host>-<8 hex>[.ext],
# a file or a folder beside the target
TEMP_PREFIX = ".pysmooth-"
_TEMP_NAME = re.compile(r"\.pysmooth-(\d+)-([A-Za-z0-9_.]+)-[0-9a-f]{8}(?:\.[^/]*)?\Z")
# a temporary older than this whose process is gone is removed by the next
# write into its folder (seconds)
STALE_AGE = 3600.0
# folders this process looked for stale temporaries in, and when: a folder
# receiving many outputs is looked at again only after a while
_SWEPT: dict = {}
_SWEEP_EVERY = 600.0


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
    _check_output_name(path)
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


@contextlib.contextmanager
def signals_deferred():
    """Hold SIGINT, SIGTERM and SIGHUP back while the block runs (in the
    main thread, where Python runs its signal handlers): a signal arriving
    meanwhile takes effect when it ends.  The atomic writers commit their
    renames and remove their temporaries inside it, so an interrupt cannot
    stop either half-way.

    The handlers are swapped for ones that only note the signal, rather than
    the signal being masked: a process-directed signal goes to any thread
    that does not mask it (OpenMP's, a thread pool's), and Python would still
    run its handler in the main thread.  At the end the first noted signal is
    raised again, to the handlers that were in place."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held = [signal.SIGINT, signal.SIGTERM] + ([signal.SIGHUP] if hasattr(signal, "SIGHUP") else [])
    pending = []

    def note(signum, frame):
        pending.append(signum)

    before = {}
    for signum in held:
        if signal.getsignal(signum) is signal.SIG_IGN:
            continue  # ignored (e.g. under nohup): stays ignored
        before[signum] = signal.signal(signum, note)
    try:
        yield
    finally:
        for signum, handler in before.items():
            signal.signal(signum, handler)
        if pending:
            signal.raise_signal(pending[0])


def _host():
    import socket

    return re.sub(r"[^A-Za-z0-9_.]", "_", socket.gethostname())[:64] or "host"


def temporary_name(parent, suffix=""):
    """A new name for a temporary in ``parent``: it carries this process's
    id and host, so that ``remove_stale_temporaries`` can tell a dead
    writer's leftovers from a running one's."""
    import secrets

    return os.path.join(parent, f"{TEMP_PREFIX}{os.getpid()}-{_host()}-{secrets.token_hex(4)}{suffix}")


def _alive(pid):
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # EPERM: it exists, another user's
        return True
    return True


def _sweep_due(parent):
    """Whether the writers should look for stale temporaries in ``parent``
    now (once per folder every few minutes, not before every write)."""
    key, now = os.path.abspath(parent), time.monotonic()
    last = _SWEPT.get(key)
    if last is not None and now - last < _SWEEP_EVERY:
        return False
    _SWEPT[key] = now
    return True


def remove_stale_temporaries(parent, *, age=STALE_AGE, now=None):
    """Remove the temporaries a killed pysmooth left in ``parent``: names
    ``.pysmooth-<pid>-<host>-<hex>`` of this host, owned by this user,
    untouched for ``age`` seconds, whose process no longer exists.
    Returns the names removed (POSIX only; elsewhere nothing is removed).
    The atomic writers call it before writing into a folder (at most once
    every few minutes per folder)."""
    import shutil

    if os.name != "posix":
        return []
    now = time.time() if now is None else now
    host, uid, removed = _host(), os.getuid(), []
    try:
        entries = list(os.scandir(parent))
    except OSError:
        return []
    for entry in entries:
        m = _TEMP_NAME.match(entry.name) if entry.name.startswith(TEMP_PREFIX) else None
        if not m or m.group(2) != host:
            continue
        try:
            st = entry.stat(follow_symlinks=False)
        except OSError:
            continue
        if st.st_uid != uid or now - st.st_mtime < age or _alive(int(m.group(1))):
            continue
        try:
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path)
            else:
                os.unlink(entry.path)
            removed.append(entry.name)
        except OSError:
            continue
    return removed


def save_mesh_atomic(ms, path, **save_kw):
    """Save the current mesh of ``ms`` to ``path`` atomically: it is written
    in a temporary folder beside the target (so side files such as an
    OBJ's .mtl keep their names), then renamed into place, main file last.
    A failure or an interrupt (any exception, KeyboardInterrupt and
    SystemExit included) leaves no partial file at ``path`` and removes
    the folder."""
    import shutil

    pymeshlab = require("pymeshlab", "meshlab")

    full = os.path.abspath(path)
    parent, name = os.path.split(full)
    _check_output_name(path)
    if _sweep_due(parent):
        remove_stale_temporaries(parent)
    tmpdir = temporary_name(parent)
    try:
        try:
            os.mkdir(tmpdir, 0o700)
        except OSError as exc:
            raise OSError(f"cannot write {printable_name(path)}: {exc.strerror or exc}") from exc
        try:
            ms.save_current_mesh(os.path.join(tmpdir, name), **save_kw)
        except pymeshlab.PyMeshLabException as exc:
            raise OSError(f"cannot write {printable_name(path)}: {one_line(exc)}") from exc
        with signals_deferred():
            _replace_from(tmpdir, parent, name)
    finally:
        with signals_deferred():
            shutil.rmtree(tmpdir, ignore_errors=True)
    return full


def write_atomic(path, data):
    """Write bytes or text to ``path`` through a temporary file in the same
    directory and ``os.replace``; on any exception (interrupts included)
    the temporary is removed and ``path`` is untouched."""
    full = os.path.abspath(path)
    parent = os.path.dirname(full)
    binary = isinstance(data, (bytes, bytearray, memoryview))
    if _sweep_due(parent):
        remove_stale_temporaries(parent)
    tmp = temporary_name(parent, os.path.splitext(full)[1])
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o600)
        with os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"encoding": "utf-8"})) as fh:
            fh.write(data)
        os.chmod(tmp, 0o666 & ~_umask())  # created 0600; give the usual permissions
        with signals_deferred():
            os.replace(tmp, full)
    except BaseException:
        with signals_deferred():
            with contextlib.suppress(FileNotFoundError):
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


def _check_output_name(path):
    try:
        check_file_name(path)
    except MeshFileError as exc:
        raise ValueError(f"cannot write {printable_name(path)}: {exc.detail}") from None


def load_meshset(path):
    """A MeshSet with the mesh at ``path`` loaded, or a one-line
    FileNotFoundError / OSError / ValueError saying why not.  This is the
    one way pysmooth reads a mesh file: the file is checked first
    (``pysmooth.filecheck``), because pymeshlab's importers crash the
    process on files whose counts or indices lie (docs/files.md)."""
    pymeshlab = require("pymeshlab", "meshlab")

    path = os.fsdecode(os.fspath(path))
    name = printable_name(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"no such mesh file: {name}")
    if not os.path.isfile(path):
        raise ValueError(f"not a mesh file: {name}")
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
