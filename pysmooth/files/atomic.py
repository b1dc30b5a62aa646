"""Atomic output files: a target is complete or untouched.

``write_atomic`` writes a temporary file beside the target and renames it;
``write_into_folder`` lets a writer (pymeshlab's, meshio's) write into a
temporary folder beside the target, so side files such as an OBJ's .mtl keep
their names, and renames what it wrote into place, the main file last.  The
temporaries' names, what an interrupt or a SIGKILL can leave and when the
next write removes it: docs/files.md, "Atomic writes".
"""

import contextlib
import os
import re
import signal
import threading
import time

from ..filecheck import MeshFileError, check_file_name, printable_name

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


def write_into_folder(path, write):
    """Call ``write(temporary_path)`` to write ``path`` atomically: the
    writer writes into a temporary folder beside the target (same name, so
    side files such as an OBJ's .mtl keep theirs), then every file it wrote
    is renamed into place, the main file last.  A failure or an interrupt
    (any exception, KeyboardInterrupt and SystemExit included) leaves no
    partial file at ``path`` and removes the folder.  An ``OSError`` of the
    folder's creation is re-raised as one line naming ``path``."""
    import shutil

    full = os.path.abspath(path)
    parent, name = os.path.split(full)
    check_output_name(path)
    if _sweep_due(parent):
        remove_stale_temporaries(parent)
    tmpdir = temporary_name(parent)
    try:
        try:
            os.mkdir(tmpdir, 0o700)
        except OSError as exc:
            raise OSError(f"cannot write {printable_name(path)}: {exc.strerror or exc}") from exc
        write(os.path.join(tmpdir, name))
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


def check_output_name(path):
    """Refuse an output name pymeshlab cannot take (not UTF-8, a NUL byte)
    with a one-line ValueError."""
    try:
        check_file_name(path)
    except MeshFileError as exc:
        raise ValueError(f"cannot write {printable_name(path)}: {exc.detail}") from None
