"""The C library as a product: configure, build and install the CMake project
into a temporary prefix, then build the example program against the
installed library through pkg-config and through find_package(pysmooth), run
it on a real mesh and compare its output with the Python layer."""

import os
import re
import shutil
import signal
import subprocess
import time

import numpy as np
import pytest

import pysmooth
from pysmooth import _build

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CSRC = os.path.join(ROOT, "csrc")
EXAMPLE = os.path.join(CSRC, "examples", "ps_smooth.c")
CC = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")

pytestmark = [
    pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed"),
    pytest.mark.skipif(CC is None, reason="no C compiler (cc) found"),
]


def run(cmd, **kw):
    proc = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if proc.returncode != 0:
        raise AssertionError(
            f"{' '.join(map(str, cmd))} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}"
        )
    return proc


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(prefix, build dir) of a fresh install of csrc/ (shared + static)."""
    base = tmp_path_factory.mktemp("cmake")
    build, prefix = base / "build", base / "prefix"
    run(
        [
            "cmake",
            "-S",
            CSRC,
            "-B",
            str(build),
            f"-DCMAKE_INSTALL_PREFIX={prefix}",
            "-DCMAKE_BUILD_TYPE=Release",
            "-DPYSMOOTH_BUILD_TESTS=OFF",
            "-DPYSMOOTH_BUILD_EXAMPLES=OFF",
            "-DPYSMOOTH_WERROR=ON",
        ]
    )
    run(["cmake", "--build", str(build), "-j", "2"])
    run(["cmake", "--install", str(build)])
    return prefix, build


@pytest.fixture(scope="module")
def mesh_files(tmp_path_factory):
    """A sphere cap (open boundary) as ASCII PLY and as OFF, with V and F."""
    import pymeshlab

    d = tmp_path_factory.mktemp("mesh")
    ms = pymeshlab.MeshSet()
    ms.create_sphere_cap(subdiv=3)
    ply, off = d / "cap.ply", d / "cap.off"
    ms.save_current_mesh(str(ply), binary=False, save_vertex_normal=False)
    ms.save_current_mesh(str(off))
    m = ms.current_mesh()
    return ply, off, m.vertex_matrix().copy(), m.face_matrix().copy()


def read_vertices(path, nv):
    """Vertex coordinates of an ASCII PLY / OFF file written by ps_smooth."""
    lines = open(path).read().splitlines()
    if lines[0] == "ply":
        start = lines.index("end_header") + 1
    else:
        start = 2
    return np.array([[float(t) for t in ln.split()[:3]] for ln in lines[start : start + nv]])


def python_result(
    V, F, *, k_pb, degree, window="hamming", weights="uniform", boundary="graph", kmax=2.0, power=1
):
    L = pysmooth.Laplacian.from_mesh(V, F, weights=weights, boundary=boundary)
    kmax = L.kmax if kmax == "auto" else kmax
    d = pysmooth.window(k_pb=k_pb, degree=degree, window=window, kmax=kmax, power=power, sigma=0.0)
    return pysmooth.filter(L, V, d)


def pkg_config(prefix, *args):
    if shutil.which("pkg-config") is None:
        pytest.skip("pkg-config is not installed")
    env = dict(os.environ, PKG_CONFIG_PATH=str(prefix / "lib" / "pkgconfig"))
    return run(["pkg-config", *args, "pysmooth"], env=env).stdout.split()


@pytest.fixture(scope="module")
def example_pkgconfig(installed, tmp_path_factory):
    """ps_smooth compiled with `pkg-config --cflags --libs pysmooth` (shared)."""
    prefix, _ = installed
    exe = tmp_path_factory.mktemp("ex_pc") / "ps_smooth"
    cflags = pkg_config(prefix, "--cflags")
    libs = pkg_config(prefix, "--libs")
    libdir = pkg_config(prefix, "--variable=libdir")[0]
    run(
        [
            CC,
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-pedantic",
            "-Werror",
            "-O2",
            *cflags,
            EXAMPLE,
            "-o",
            str(exe),
            *libs,
            f"-Wl,-rpath,{libdir}",
            "-lm",
        ]
    )  # the example uses libm
    return exe


def test_installed_layout_and_version(installed):
    prefix, build = installed
    for rel in (
        "include/pysmooth.h",
        "lib/libpysmooth.a",
        "lib/libpysmooth.so",
        "lib/pkgconfig/pysmooth.pc",
        "lib/cmake/pysmooth/pysmoothConfig.cmake",
        "lib/cmake/pysmooth/pysmoothConfigVersion.cmake",
        "lib/cmake/pysmooth/pysmoothTargets.cmake",
    ):
        assert (prefix / rel).exists(), rel
    header = open(os.path.join(CSRC, "include", "pysmooth.h")).read()
    major = re.search(r"#define PS_VERSION_MAJOR (\d+)", header).group(1)
    minor = re.search(r"#define PS_VERSION_MINOR (\d+)", header).group(1)
    # the shared library carries the ABI (major) version in its soname
    assert (prefix / "lib" / f"libpysmooth.so.{major}").exists()
    assert pysmooth._core.lib.ps_version() == int(major) * 1000 + int(minor)
    assert pkg_config(prefix, "--modversion") == [f"{major}.{minor}"]
    # the installed header is the source header
    assert (prefix / "include" / "pysmooth.h").read_text() == header


def test_one_source_list(installed):
    """CMake, the Makefile and cffi compile the same csrc/src/*.c files."""
    _, build = installed
    cmake_sources = (build / "pysmooth_sources.txt").read_text().split()
    cffi_sources = [os.path.basename(s) for s in _build.sources()]
    on_disk = sorted(f for f in os.listdir(os.path.join(CSRC, "src")) if f.endswith(".c"))
    assert cmake_sources == cffi_sources == on_disk
    makefile = open(os.path.join(CSRC, "Makefile")).read()
    assert "$(wildcard src/*.c)" in makefile


@pytest.mark.parametrize("fmt", ["ply", "off"])
def test_pkgconfig_example_matches_python(example_pkgconfig, mesh_files, tmp_path, fmt):
    ply, off, V, F = mesh_files
    src = ply if fmt == "ply" else off
    out = tmp_path / f"out.{fmt}"
    run(
        [str(example_pkgconfig), "--k-pb", "0.1", "--degree", "20", "--window", "hamming", str(src), str(out)]
    )
    got = read_vertices(out, len(V))
    want = python_result(V, F, k_pb=0.1, degree=20)
    assert np.abs(got - want).max() < 1e-12
    assert np.abs(got - V).max() > 1e-3  # it did smooth
    # every other line is copied: faces and header are unchanged
    a, b = open(src).read().splitlines(), open(out).read().splitlines()
    assert len(a) == len(b)
    start = b.index("end_header") + 1 if fmt == "ply" else 2
    assert a[:start] == b[:start]
    assert a[start + len(V) :] == b[start + len(V) :]


def test_pkgconfig_example_options(example_pkgconfig, mesh_files, tmp_path):
    ply, _, V, F = mesh_files
    out = tmp_path / "cot.ply"
    run(
        [
            str(example_pkgconfig),
            "--k-pb",
            "0.2",
            "--degree",
            "12",
            "--window",
            "blackman",
            "--weights",
            "cotangent",
            "--kmax",
            "auto",
            "--power",
            "2",
            str(ply),
            str(out),
        ]
    )
    want = python_result(
        V, F, k_pb=0.2, degree=12, window="blackman", weights="cotangent", kmax="auto", power=2
    )
    assert np.abs(read_vertices(out, len(V)) - want).max() < 1e-11
    # coefficients given directly: c = (1/2, 1/2) is f(k) = 1 - k/2 on [0, 2]
    out2 = tmp_path / "coeffs.ply"
    run([str(example_pkgconfig), "--coeffs", "0.5,0.5", "--boundary", "fixed", str(ply), str(out2)])
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="fixed")
    want = V - 0.5 * L.matvec(V)
    assert np.abs(read_vertices(out2, len(V)) - want).max() < 1e-14


def test_static_link_via_pkgconfig(installed, mesh_files, tmp_path):
    prefix, _ = installed
    ply, _, V, F = mesh_files
    libdir = pkg_config(prefix, "--variable=libdir")[0]
    libs = [
        a if a != "-lpysmooth" else os.path.join(libdir, "libpysmooth.a")
        for a in pkg_config(prefix, "--static", "--libs")
    ]
    assert any(a.endswith("libpysmooth.a") for a in libs)
    exe = tmp_path / "ps_smooth_static"
    run([CC, "-std=c99", "-O2", *pkg_config(prefix, "--cflags"), EXAMPLE, "-o", str(exe), *libs])
    if shutil.which("readelf"):
        assert "libpysmooth" not in run(["readelf", "-d", str(exe)]).stdout
    out = tmp_path / "s.ply"
    run([str(exe), "--k-pb", "0.1", "--degree", "20", str(ply), str(out)])
    assert np.abs(read_vertices(out, len(V)) - python_result(V, F, k_pb=0.1, degree=20)).max() < 1e-12


def test_find_package_example(installed, mesh_files, tmp_path):
    prefix, _ = installed
    ply, _, V, F = mesh_files
    build = tmp_path / "build"
    run(
        [
            "cmake",
            "-S",
            os.path.join(CSRC, "examples"),
            "-B",
            str(build),
            f"-DCMAKE_PREFIX_PATH={prefix}",
            "-DCMAKE_BUILD_TYPE=Release",
        ]
    )
    run(["cmake", "--build", str(build)])
    exe = build / "ps_smooth"
    assert exe.exists()
    if shutil.which("readelf"):  # pysmooth::pysmooth is the shared library
        assert "libpysmooth.so.0" in run(["readelf", "-d", str(exe)]).stdout
    out = tmp_path / "fp.ply"
    run([str(exe), "--k-pb", "0.1", "--degree", "20", str(ply), str(out)])
    assert np.abs(read_vertices(out, len(V)) - python_result(V, F, k_pb=0.1, degree=20)).max() < 1e-12


# ----------------------------------------------------------- example errors


def _files(d):
    return sorted(os.listdir(d))


BAD_INPUTS = {
    "index": ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range"),
    "negative": ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "out of range"),
    "nan": ("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "NaN or infinite"),
    "truncated": ("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n", "file ends"),
    "binary": ("ply\nformat binary_little_endian 1.0\nelement vertex 0\nend_header\n", "only ASCII PLY"),
    "no_xyz": ("ply\nformat ascii 1.0\nelement vertex 1\nproperty float u\nend_header\n0\n", "x, y, z"),
    "garbage": ("hello world\n", "not an OFF file"),
    "word": ("OFF\n3 1 0\n0 0 zero\n1 0 0\n0 1 0\n3 0 1 2\n", "not a number"),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUTS))
def test_example_bad_input_leaves_no_output(example_pkgconfig, tmp_path, case):
    text, message = BAD_INPUTS[case]
    src = tmp_path / "bad.off"
    src.write_text(text)
    out = tmp_path / "out.off"
    proc = subprocess.run(
        [str(example_pkgconfig), "--k-pb", "0.1", "--degree", "5", str(src), str(out)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1
    assert message in proc.stderr
    assert _files(tmp_path) == ["bad.off"]  # no output, no temporary file
    assert src.read_text() == text


def test_example_usage_and_overwrite_rules(example_pkgconfig, mesh_files, tmp_path):
    ply, _, V, F = mesh_files
    exe = str(example_pkgconfig)
    src = tmp_path / "in.ply"
    shutil.copy(ply, src)
    original = src.read_bytes()
    for args in (
        [],
        ["--degree", "5", str(src), "o.ply"],
        ["--k-pb", "x", str(src), "o.ply"],
        ["--coeffs", "1", "--k-pb", "0.1", "--degree", "3", str(src), "o.ply"],
        ["--bogus", "1", str(src), "o.ply"],
    ):
        assert subprocess.run([exe, *args], capture_output=True, cwd=tmp_path).returncode == 2
    for args, msg in (
        (["--coeffs", "1,nan"], "not a finite"),
        (["--k-pb", "3", "--degree", "4"], "outside"),
        (["--k-pb", "0.1", "--degree", "4", "--window", "kaiser"], "unknown window"),
        (["--coeffs", "1", "--weights", "cot"], "unknown --weights"),
    ):
        proc = subprocess.run([exe, *args, str(src), str(tmp_path / "o.ply")], capture_output=True, text=True)
        assert proc.returncode in (1, 2) and msg in proc.stderr, (args, proc.stderr)
    assert _files(tmp_path) == ["in.ply"]
    # never overwrites the input or an existing output without --force
    args = [exe, "--k-pb", "0.1", "--degree", "8"]
    proc = subprocess.run([*args, str(src), str(src)], capture_output=True, text=True)
    assert proc.returncode == 1 and "--force" in proc.stderr
    assert src.read_bytes() == original
    out = tmp_path / "out.ply"
    out.write_text("keep me")
    proc = subprocess.run([*args, str(src), str(out)], capture_output=True, text=True)
    assert proc.returncode == 1 and "exists" in proc.stderr
    assert out.read_text() == "keep me"
    assert _files(tmp_path) == ["in.ply", "out.ply"]
    run([*args, "--force", str(src), str(out)])
    run([*args, "--force", str(src), str(src)])
    want = python_result(V, F, k_pb=0.1, degree=8)
    assert np.abs(read_vertices(out, len(V)) - want).max() < 1e-12
    assert np.abs(read_vertices(src, len(V)) - want).max() < 1e-12
    assert _files(tmp_path) == ["in.ply", "out.ply"]


def test_example_killed_mid_run_never_leaves_partial_output(example_pkgconfig, tmp_path):
    """SIGKILL at several moments: OUTPUT is either absent or complete."""
    if not hasattr(signal, "SIGKILL"):
        pytest.skip("no SIGKILL on this platform")
    n = 200  # a 200 x 200 grid: 40k vertices, a few tenths of a second of work
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    V = np.column_stack([i.ravel(), j.ravel(), np.sin(i.ravel() * j.ravel())]).astype(float)
    q = (i[:-1, :-1] * n + j[:-1, :-1]).ravel()
    F = np.concatenate([np.column_stack([q, q + n, q + 1]), np.column_stack([q + 1, q + n, q + n + 1])])
    src = tmp_path / "grid.off"
    with open(src, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        np.savetxt(f, V, fmt="%.17g")
        np.savetxt(f, np.column_stack([np.full(len(F), 3), F]), fmt="%d")
    ref = tmp_path / "ref.off"
    args = [str(example_pkgconfig), "--k-pb", "0.1", "--degree", "30"]
    t0 = time.perf_counter()
    run([*args, str(src), str(ref)])
    full = time.perf_counter() - t0
    expected = ref.read_bytes()
    out = tmp_path / "out.off"
    for frac in (0.1, 0.3, 0.5, 0.7, 0.9, 0.97):
        proc = subprocess.Popen([*args, str(src), str(out)])
        time.sleep(frac * full)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        if out.exists():
            assert out.read_bytes() == expected
            out.unlink()
        for name in os.listdir(tmp_path):  # a killed run may leave its temp file
            if name.startswith("out.off.tmp."):
                os.unlink(tmp_path / name)
