"""The example program csrc/examples/ps_smooth.c as a command-line tool:
file modes, header counts that do not match the records, trailing data, and
signals during a run.  It is built here straight from csrc/ (the Makefile's
static library), without installing anything; tests/test_install.py covers
the installed builds and the agreement with the Python layer."""

import os
import shutil
import signal
import stat
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CSRC = os.path.join(ROOT, "csrc")
CC = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")

pytestmark = [
    pytest.mark.skipif(sys.platform == "win32", reason="POSIX modes and signals"),
    pytest.mark.skipif(CC is None or shutil.which("make") is None, reason="needs cc and make"),
]

FAN = "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0.5\n3 0 1 2\n3 0 2 3\n3 0 3 4\n3 0 4 1\n"
PLY_HEAD = (
    "ply\nformat ascii 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\n"
    "property float z\nelement face {nf}\nproperty list uchar int vertex_indices\n{extra}end_header\n"
)
SQUARE_V = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n"
SQUARE_F = "3 0 1 2\n3 1 3 2\n"


@pytest.fixture(scope="module")
def exe(tmp_path_factory):
    build = tmp_path_factory.mktemp("ps_smooth_build")
    proc = subprocess.run(
        ["make", "-s", "-C", CSRC, f"BUILD={build}", f"CC={CC}", "CFLAGS=-O2", f"{build}/libpysmooth.a"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    path = build / "ps_smooth"
    flags = subprocess.run(
        ["make", "-s", "-C", CSRC, "print-flags", "CFLAGS=-O2"], capture_output=True, text=True, check=True
    ).stdout.split()
    proc = subprocess.run(
        [CC, *flags, f"-I{CSRC}/include", f"{CSRC}/examples/ps_smooth.c", f"{build}/libpysmooth.a", "-lm",
         "-o", str(path)],
        capture_output=True,
        text=True,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    return str(path)


def smooth(exe, src, out, *extra, umask=None):
    def child():
        if umask is not None:
            os.umask(umask)

    return subprocess.run(
        [exe, "--coeffs", "0.5,0.5", *extra, str(src), str(out)],
        capture_output=True,
        text=True,
        preexec_fn=child,
    )


def mode(path):
    return stat.S_IMODE(os.stat(path).st_mode)


# ------------------------------------------------------------------ modes


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002, 0o027])
def test_new_output_mode_follows_the_umask(exe, tmp_path, umask):
    src = tmp_path / "fan.off"
    src.write_text(FAN)
    out = tmp_path / "out.off"
    proc = smooth(exe, src, out, umask=umask)
    assert proc.returncode == 0, proc.stderr
    assert mode(out) == 0o666 & ~umask  # not mkstemp's 0600


def test_replaced_output_keeps_its_mode(exe, tmp_path):
    src = tmp_path / "fan.off"
    src.write_text(FAN)
    out = tmp_path / "out.off"
    out.write_text("old")
    os.chmod(out, 0o640)
    proc = smooth(exe, src, out, "--force", umask=0o022)
    assert proc.returncode == 0, proc.stderr
    assert mode(out) == 0o640 and out.read_text() != "old"
    os.chmod(src, 0o604)  # in place
    assert smooth(exe, src, src, "--force", umask=0o077).returncode == 0
    assert mode(src) == 0o604


# ------------------------------------------------- counts and trailing data

BAD = {
    # the header counts 3 vertices, the file has 4: the 4th read as a face
    "ply_vertices_undercounted": ("bad.ply", PLY_HEAD.format(nv=3, nf=2, extra="") + SQUARE_V + SQUARE_F, 13),
    # one face too many for the header
    "ply_faces_undercounted": ("bad.ply", PLY_HEAD.format(nv=4, nf=1, extra="") + SQUARE_V + SQUARE_F, 15),
    "ply_trailing_garbage": (
        "bad.ply",
        PLY_HEAD.format(nv=4, nf=2, extra="") + SQUARE_V + SQUARE_F + "x\n",
        16,
    ),
    # a face property the record lacks, and one it has twice
    "ply_face_property_missing": (
        "bad.ply",
        PLY_HEAD.format(nv=4, nf=2, extra="property uchar red\n") + SQUARE_V + "3 0 1 2 7\n3 1 3 2\n",
        16,
    ),
    "ply_face_property_extra": (
        "bad.ply",
        PLY_HEAD.format(nv=4, nf=2, extra="") + SQUARE_V + "3 0 1 2\n3 1 3 2 9\n",
        15,
    ),
    "off_trailing_garbage": ("bad.off", FAN + "garbage here\n", 12),
    "off_vertices_undercounted": ("bad.off", "OFF\n3 2 0\n" + SQUARE_V + SQUARE_F, 8),
    "off_trailing_number": ("bad.off", FAN + "\n3 0 1 2\n", 13),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_mismatched_counts_and_trailing_data_are_refused(exe, tmp_path, case):
    name, text, line = BAD[case]
    src = tmp_path / name
    src.write_text(text)
    proc = smooth(exe, src, tmp_path / ("out" + src.suffix))
    assert proc.returncode == 1
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr  # one line, naming the file and line
    assert f"{src}:{line}:" in lines[0], (lines[0], line)
    assert sorted(os.listdir(tmp_path)) == [name]  # no output, no temporary


GOOD = {
    "off_blank_and_comment_after": ("ok.off", FAN + "\n# written by hand\n\n"),
    "off_face_colours": ("ok.off", FAN.replace("3 0 4 1\n", "3 0 4 1 255 0 0\n")),
    "ply_blank_after": ("ok.ply", PLY_HEAD.format(nv=4, nf=2, extra="") + SQUARE_V + SQUARE_F + "\n  \n"),
    "ply_face_property": (
        "ok.ply",
        PLY_HEAD.format(nv=4, nf=2, extra="property uchar red\n") + SQUARE_V + "3 0 1 2 7\n3 1 3 2 8\n",
    ),
}


@pytest.mark.parametrize("case", sorted(GOOD))
def test_matching_files_are_accepted(exe, tmp_path, case):
    name, text = GOOD[case]
    src = tmp_path / name
    src.write_text(text)
    out = tmp_path / ("out" + src.suffix)
    proc = smooth(exe, src, out)
    assert proc.returncode == 0, proc.stderr
    assert len(out.read_text().splitlines()) == len(text.splitlines())


# ----------------------------------------------------------------- signals


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    """A 300 x 300 grid mesh (90k vertices) as OFF: writing it takes long
    enough to be interrupted."""
    n = 300
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    V = np.column_stack([i.ravel(), j.ravel(), np.sin(i.ravel() * j.ravel())]).astype(float)
    q = (i[:-1, :-1] * n + j[:-1, :-1]).ravel()
    F = np.concatenate([np.column_stack([q, q + n, q + 1]), np.column_stack([q + 1, q + n, q + n + 1])])
    path = tmp_path_factory.mktemp("grid") / "grid.off"
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        np.savetxt(f, V, fmt="%.17g")
        np.savetxt(f, np.column_stack([np.full(len(F), 3), F]), fmt="%d")
    return path


def temporaries(d, out):
    return [x for x in os.listdir(d) if x.startswith(out.name + ".tmp.")]


@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM", "SIGHUP"])
def test_signal_while_writing_removes_the_temporary(exe, grid, tmp_path, sig):
    """The signal is sent as soon as OUTPUT.tmp.* appears, i.e. while the
    output is being written: the handler removes it and exits 128 + sig."""
    signum = getattr(signal, sig)
    out = tmp_path / "out.off"
    hits = 0
    for _ in range(5):
        proc = subprocess.Popen(
            [exe, "--k-pb", "0.1", "--degree", "10", str(grid), str(out)],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
        )
        seen = False
        while proc.poll() is None:
            if temporaries(tmp_path, out):
                seen = True
                proc.send_signal(signum)
                break
        proc.wait()
        assert temporaries(tmp_path, out) == []
        if seen and proc.returncode == 128 + signum:
            hits += 1
            assert not out.exists()
        else:  # finished (or moved the output into place) first
            assert proc.returncode in (0, 128 + signum), proc.returncode
            if out.exists():
                out.unlink()
        if hits >= 2:
            break
    assert hits >= 1


def test_signal_before_writing_exits_128_plus_sig(exe, grid, tmp_path):
    out = tmp_path / "out.off"
    proc = subprocess.Popen(
        [exe, "--k-pb", "0.1", "--degree", "2000", str(grid), str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        proc.wait(timeout=0.3)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGTERM)
    assert proc.wait() == 128 + signal.SIGTERM
    assert os.listdir(tmp_path) == []
