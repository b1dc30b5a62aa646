"""Signals and interrupted writes: SIGINT, SIGTERM or SIGHUP while
``pysmooth smooth`` filters or writes ends it with one line, a non-zero
status, no output and no temporary; what a SIGKILL leaves is removed by the
next write into that folder once it is stale (pysmooth.files,
pysmooth.cli.app, docs/files.md).

The real command line runs in a subprocess; the tests wait for its
progress output (or for its temporary to appear) before signalling, so
they do not depend on how fast the machine is."""

import os
import signal
import subprocess
import sys
import threading
import time

import pymeshlab
import pytest

from pysmooth import files
from pysmooth.cli import app

pytestmark = pytest.mark.skipif(os.name != "posix", reason="POSIX signals")

# the real CLI, with pymeshlab's save made slow: the temporary exists, its
# mesh written, for a minute (long enough to be signalled mid-write)
SLOW_SAVE = """
import sys, time, pymeshlab
save = pymeshlab.MeshSet.save_current_mesh
def slow(self, path, *args, **kw):
    save(self, path, *args, **kw)
    print("saved", path, flush=True)
    time.sleep(60)
pymeshlab.MeshSet.save_current_mesh = slow
from pysmooth.cli import main
sys.exit(main(sys.argv[1:]))
"""


class Run:
    """A ``pysmooth`` subprocess whose output is collected as it comes."""

    def __init__(self, args, cwd, *, slow_save=False):
        code = ["-c", SLOW_SAVE] if slow_save else ["-m", "pysmooth"]
        self.p = subprocess.Popen(
            [sys.executable, *code, *args],
            cwd=cwd,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            env=dict(os.environ, PYSMOOTH_PROGRESS="1"),
            # Ctrl-C must raise in the child even when this runs in the background
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        )
        self.out, self.err = [], []
        self.readers = [
            threading.Thread(target=self._read, args=(self.p.stdout, self.out), daemon=True),
            threading.Thread(target=self._read, args=(self.p.stderr, self.err), daemon=True),
        ]
        for t in self.readers:
            t.start()

    @staticmethod
    def _read(stream, into):
        for chunk in iter(lambda: stream.read1(4096), b""):
            into.append(chunk)

    def text(self, which):
        return b"".join(which).decode(errors="replace")

    def wait_until(self, ready, timeout=300):
        deadline = time.monotonic() + timeout
        while not ready():
            if self.p.poll() is not None:
                pytest.fail(f"pysmooth ended early ({self.p.returncode}): {self.text(self.err)[-2000:]}")
            if time.monotonic() > deadline:
                self.p.kill()
                pytest.fail("pysmooth never got there: " + self.text(self.err)[-2000:])
            time.sleep(0.02)

    def finish(self, timeout=120):
        try:
            self.p.wait(timeout)
        except subprocess.TimeoutExpired:
            self.p.kill()
            pytest.fail("pysmooth did not stop after the signal")
        for t in self.readers:
            t.join(10)
        return self.p.returncode


def final_lines(err):
    """stderr without the progress bar's redrawn lines."""
    return [x for x in err.replace("\r", "\n").splitlines() if x.strip() and "stages" not in x]


@pytest.fixture(scope="module")
def big_mesh(tmp_path_factory):
    """A sphere of 163842 vertices: a high-degree filter of it runs long
    enough to be interrupted between chunks."""
    path = tmp_path_factory.mktemp("mesh") / "sphere.ply"
    ms = pymeshlab.MeshSet()
    ms.create_sphere(subdiv=7)
    ms.save_current_mesh(str(path))
    return path


EXPECTED = {
    signal.SIGINT: (130, "pysmooth: interrupted"),
    signal.SIGTERM: (143, "pysmooth: terminated by SIGTERM"),
    signal.SIGHUP: (129, "pysmooth: terminated by SIGHUP"),
}


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=lambda s: s.name)
def test_signal_while_filtering(tmp_path, big_mesh, sig):
    src = tmp_path / "in.ply"
    os.link(big_mesh, src)
    run = Run(
        ["smooth", "in.ply", "out.ply", "--filter", "window", "--k-pb", "0.05", "--degree", "4000"], tmp_path
    )
    run.wait_until(lambda: "mat-vecs" in run.text(run.err))  # filtering
    run.p.send_signal(sig)
    code = run.finish()
    err = run.text(run.err)
    assert (code, final_lines(err)) == (EXPECTED[sig][0], [EXPECTED[sig][1]]), err[-2000:]
    assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.ply"]  # no output, no temporary


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGHUP], ids=lambda s: s.name)
def test_signal_while_writing(tmp_path, sig):
    run = Run(["smooth", "out.ply", "-q"], tmp_path, slow_save=True)
    run.wait_until(lambda: "saved" in run.text(run.out))
    temps = [p.name for p in tmp_path.iterdir()]
    assert len(temps) == 1 and temps[0].startswith(f".pysmooth-{run.p.pid}-"), temps
    assert (tmp_path / temps[0] / "out.ply").is_file()  # the write is under way
    run.p.send_signal(sig)
    code = run.finish()
    err = run.text(run.err)
    assert (code, final_lines(err)) == (EXPECTED[sig][0], [EXPECTED[sig][1]]), err[-2000:]
    assert list(tmp_path.iterdir()) == []  # no output, the temporary removed


def test_sigkill_leftover_is_removed_by_the_next_write(tmp_path):
    run = Run(["smooth", "out.ply", "-q"], tmp_path, slow_save=True)
    run.wait_until(lambda: "saved" in run.text(run.out))
    run.p.kill()
    assert run.finish() == -signal.SIGKILL
    (left,) = tmp_path.iterdir()
    assert left.name.startswith(f".pysmooth-{run.p.pid}-") and (left / "out.ply").exists()
    # too young to be called stale: kept
    r = subprocess.run([sys.executable, "-m", "pysmooth", "smooth", "a.ply", "-q"], cwd=tmp_path, timeout=300)
    assert r.returncode == 0 and left.exists()
    old = time.time() - files.STALE_AGE - 60
    os.utime(left, (old, old))
    r = subprocess.run([sys.executable, "-m", "pysmooth", "smooth", "b.ply", "-q"], cwd=tmp_path, timeout=300)
    assert r.returncode == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.ply", "b.ply"]


def _dead_pid():
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def test_stale_temporaries_rules(tmp_path):
    dead, host = _dead_pid(), files.temporary_name("x").split("-")[2]
    old = time.time() - files.STALE_AGE - 60

    def make(name, *, folder=False, age=old):
        path = tmp_path / name
        if folder:
            path.mkdir()
            (path / "m.ply").write_text("x")
        else:
            path.write_text("x")
        os.utime(path, (age, age))
        return path

    gone = [
        make(f".pysmooth-{dead}-{host}-0123abcd", folder=True),
        make(f".pysmooth-{dead}-{host}-89abcdef.png"),
    ]
    kept = [
        make(f".pysmooth-{dead}-{host}-00000000", folder=True, age=time.time()),  # young
        make(f".pysmooth-{os.getpid()}-{host}-11111111", folder=True),  # alive
        make(f".pysmooth-{dead}-otherhost-22222222", folder=True),  # another machine's
        make(".pysmooth-abcdefgh", folder=True),  # no process id: unknown owner
        make("notes.txt"),
    ]
    target = make("precious.ply")
    link = tmp_path / f".pysmooth-{dead}-{host}-33333333.ply"
    link.symlink_to(target)
    os.utime(link, (old, old), follow_symlinks=False)
    gone.append(link)
    removed = files.remove_stale_temporaries(tmp_path)
    assert sorted(removed) == sorted(p.name for p in gone)
    assert all(p.exists() for p in kept) and target.read_text() == "x"
    assert not any(os.path.lexists(p) for p in gone)


def test_temporary_names_carry_the_process_id(tmp_path):
    name = os.path.basename(files.temporary_name(str(tmp_path), ".ply"))
    assert name.startswith(f".pysmooth-{os.getpid()}-") and name.endswith(".ply")


class Interrupting:
    """A MeshSet stand-in whose save writes the file, then is interrupted."""

    def __init__(self, exc):
        self.exc = exc

    def save_current_mesh(self, path, **kw):
        with open(path, "w") as fh:
            fh.write("partial")
        open(os.path.join(os.path.dirname(path), "side.mtl"), "w").close()
        raise self.exc


@pytest.mark.parametrize(
    "exc", [KeyboardInterrupt(), SystemExit(3), app.Terminated(signal.SIGTERM), OSError("disk")]
)
def test_atomic_writers_remove_their_temporary_on_any_exception(tmp_path, monkeypatch, exc):
    (tmp_path / "old.ply").write_text("old")
    with pytest.raises(type(exc)):
        files.save_mesh_atomic(Interrupting(exc), tmp_path / "old.ply")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.ply"]
    assert (tmp_path / "old.ply").read_text() == "old"

    def replace(src, dst):
        raise exc

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(type(exc)):
        files.write_atomic(tmp_path / "old.ply", b"new")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.ply"]
    assert (tmp_path / "old.ply").read_text() == "old"


def test_ignored_signals_stay_ignored():
    """Under nohup (SIGHUP ignored) main leaves SIGHUP alone; the others
    get its handler for the run and their old one back after."""
    before = signal.signal(signal.SIGHUP, signal.SIG_IGN)
    term = signal.getsignal(signal.SIGTERM)
    try:
        with app._signals_unwind():
            assert signal.getsignal(signal.SIGHUP) == signal.SIG_IGN
            assert signal.getsignal(signal.SIGTERM) not in (term, signal.SIG_DFL, signal.SIG_IGN)
        assert signal.getsignal(signal.SIGTERM) == term
    finally:
        signal.signal(signal.SIGHUP, before)


def test_signals_deferred_holds_a_signal_until_the_block_ends():
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    reached_end = False
    try:
        with pytest.raises(KeyboardInterrupt):
            with files.signals_deferred():
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.05)
                reached_end = True  # held: no KeyboardInterrupt inside
    finally:
        signal.signal(signal.SIGINT, old)
    assert reached_end
