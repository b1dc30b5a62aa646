"""The real command line, run as ``python -m pysmooth`` in a temp dir."""

import json
import os
import subprocess
import sys

import numpy as np
import pymeshlab
import pytest
from conftest import sample_path

import pysmooth


def run(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "pysmooth", *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


_alive = []  # a Mesh is only valid while its MeshSet lives


def load(path):
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(path))
    _alive.append(ms)
    return ms.current_mesh()


def assert_failed(r, *, code=None):
    assert r.returncode != 0, r
    if code is not None:
        assert r.returncode == code, r
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pysmooth: error: "), r.stderr
    assert "Traceback" not in r.stderr


def test_smooth_taubin_writes_what_meshlab_filter_computes(tmp_path):
    src = sample_path("cow.obj")
    r = run("smooth", src, "out.ply", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""  # --quiet
    out = load(tmp_path / "out.ply")
    m = load(src)
    V, F = m.vertex_matrix(), m.face_matrix()
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    want = pysmooth.filter(L, V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=10))
    assert out.vertex_number() == len(V) and out.face_number() == len(F)
    assert np.allclose(out.vertex_matrix(), want, rtol=0, atol=1e-12)
    assert not np.allclose(out.vertex_matrix(), V, atol=1e-6)
    assert [p.name for p in tmp_path.iterdir()] == ["out.ply"]  # no temp files left


def test_smooth_window_with_fixed_selection(tmp_path):
    src = sample_path("bone.ply")
    r = run(
        "smooth",
        src,
        "bone_s.ply",
        "--filter",
        "window",
        "--k-pb",
        "0.05",
        "--degree",
        "24",
        "--window",
        "blackman",
        "--select",
        "x > 0.5",
        "--fixed-selected",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert "window(blackman, k_pb=0.05, N=24" in r.stderr  # the summary line
    m = load(src)
    V = m.vertex_matrix()
    out = load(tmp_path / "bone_s.ply").vertex_matrix()
    sel = V[:, 0] > 0.5
    assert 0 < sel.sum() < len(V)
    assert np.array_equal(out[sel], V[sel])
    L = pysmooth.Laplacian.from_mesh(V, m.face_matrix(), fixed=sel)
    want = pysmooth.filter(L, V, pysmooth.window(k_pb=0.05, degree=24, window="blackman", sigma="auto"))
    assert np.allclose(out[~sel], want[~sel], rtol=0, atol=1e-12)


def test_smooth_quality_and_schedule(tmp_path):
    src = sample_path("colored_airplane.ply")
    r = run(
        "smooth",
        src,
        "q.ply",
        "--signal",
        "quality",
        "--filter",
        "schedule",
        "--k-pb",
        "0.1",
        "--lams",
        "0.5,0.6",
        "--steps",
        "3",
        "-q",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    m, out = load(src), load(tmp_path / "q.ply")
    assert np.array_equal(out.vertex_matrix(), m.vertex_matrix())
    d = pysmooth.taubin_schedule(k_pb=0.1, lams=[0.5, 0.6], steps=3)
    want = pysmooth.filter(
        pysmooth.Laplacian.from_mesh(m.vertex_matrix(), m.face_matrix()), m.vertex_scalar_array(), d
    )
    # PLY stores quality as float32
    assert np.allclose(out.vertex_scalar_array(), want, rtol=1e-6, atol=1e-6 * np.abs(want).max())
    assert not np.allclose(out.vertex_scalar_array(), m.vertex_scalar_array())


def test_smooth_default_input_is_the_bunny(tmp_path):
    r = run("smooth", "bunny_s.obj", "-q", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert load(tmp_path / "bunny_s.obj").vertex_number() == load(sample_path("bunny.obj")).vertex_number()
    # a single existing path is not silently replaced by the bunny
    r = run("smooth", "bunny_s.obj", "-q", cwd=tmp_path)
    assert_failed(r)
    assert "--force" in r.stderr


def test_design_prints_and_plots(tmp_path):
    r = run(
        "design", "--filter", "window", "--k-pb", "0.1", "--degree", "20", "--plot", "tf.png", cwd=tmp_path
    )
    assert r.returncode == 0, r.stderr
    assert "degree   20 mat-vecs" in r.stdout and "k_pb     0.1" in r.stdout
    png = (tmp_path / "tf.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000
    r = run(
        "design",
        "--filter",
        "taubin",
        "--lam",
        "0.5",
        "--mu",
        "-0.53",
        "--steps",
        "10",
        "--json",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=10)
    assert s["degree"] == 20 and s["k_pb"] == pytest.approx(d.k_pb)
    assert s["response"]["1"] == pytest.approx(float(d.response(1.0)), rel=1e-12)
    assert s["response"]["0"] == 1.0
    assert s["stopband_max_abs"] == pytest.approx(
        float(np.max(np.abs(d.response(np.linspace(2 * d.k_pb, 2, 2001)))))
    )


def test_unstable_design_warns_in_one_line(tmp_path):
    r = run("design", "--filter", "taubin", "--k-pb", "0.1", "--lam", "0.9", cwd=tmp_path)
    assert r.returncode == 0
    warn = [l for l in r.stderr.splitlines() if l]
    assert len(warn) == 1 and warn[0].startswith("pysmooth: warning:") and "unstable" in warn[0]


@pytest.mark.parametrize(
    "case",
    [
        "missing",
        "corrupt",
        "unwritable",
        "bad-k-pb",
        "bad-int",
        "bad-format",
        "input-overwrite",
        "bad-select",
    ],
)
def test_errors_are_one_line_nonzero_and_leave_no_output(tmp_path, case):
    good = sample_path("bone.ply")
    (tmp_path / "corrupt.ply").write_bytes(b"ply\nformat ascii 1.0\nelement vertex 9\ngarbage\n")
    (tmp_path / "afile").write_text("x")
    out = "out.ply"
    args = {
        "missing": ["smooth", "nothere.ply", out],
        "corrupt": ["smooth", "corrupt.ply", out],
        "unwritable": ["smooth", good, "afile/out.ply"],
        "bad-k-pb": ["smooth", good, out, "--filter", "window", "--k-pb", "-1"],
        "bad-int": ["smooth", good, out, "--degree", "many"],
        "bad-format": ["smooth", good, "out.xyz123"],
        "input-overwrite": ["smooth", "corrupt.ply", "corrupt.ply"],
        "bad-select": ["smooth", good, out, "--select", "x >>> 2"],
    }[case]
    before = sorted(p.name for p in tmp_path.iterdir())
    corrupt_bytes = (tmp_path / "corrupt.ply").read_bytes()
    r = run(*args, cwd=tmp_path)
    assert_failed(r, code=2 if case == "bad-int" else 1)
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing new, no temp files
    assert (tmp_path / "corrupt.ply").read_bytes() == corrupt_bytes
    assert (tmp_path / "afile").read_text() == "x"


def test_force_allows_overwriting_the_input(tmp_path):
    src = tmp_path / "m.ply"
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(sample_path("bone.ply"))
    ms.save_current_mesh(str(src))
    V = load(src).vertex_matrix()
    r = run("smooth", src, src, "-q", cwd=tmp_path)
    assert_failed(r)
    assert np.array_equal(load(src).vertex_matrix(), V)
    r = run("smooth", src, src, "-q", "--force", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert not np.allclose(load(src).vertex_matrix(), V)


def test_demo_still_works(tmp_path):
    r = run("demo", sample_path("bone.ply"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "MeshLab Taubin" in r.stdout and "pysmooth vs MeshLab Taubin" in r.stdout


def test_every_command_module_is_registered():
    """One module per sub-command in pysmooth/cli: each one with a
    register() is wired into the parser, under its own name."""
    import pkgutil

    import pysmooth.cli as cli_pkg
    from pysmooth.cli import app as cli_main

    modules = {m.name for m in pkgutil.iter_modules(cli_pkg.__path__)}
    with_register = {
        name for name in modules if hasattr(__import__(f"pysmooth.cli.{name}", fromlist=["x"]), "register")
    }
    assert with_register == set(cli_main.COMMANDS)
    parser = cli_main.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    assert set(sub.choices) == {name.replace("_", "-") for name in cli_main.COMMANDS}


def test_no_command_prints_help(tmp_path):
    r = run(cwd=tmp_path)
    assert r.returncode == 2 and "smooth" in r.stdout and "compare" in r.stdout


def test_lowpass_designs_on_the_command_line(tmp_path):
    r = run("design", "--filter", "lowpass", "--k-pb", "0.1", "--k-stop", "0.25", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    want = pysmooth.lowpass(k_pb=0.1, k_stop=0.25, ripple=0.01, attenuation=0.01)
    assert s["degree"] == want.degree and s["passband_max_deviation"] <= 0.01 + 1e-12
    src = sample_path("bone.ply")
    r = run("smooth", src, "out.ply", "--filter", "lowpass", "--k-pb", "0.1", "-q", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    got = pymeshlab.MeshSet()
    got.load_new_mesh(str(tmp_path / "out.ply"))
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(src)
    V, F = ms.current_mesh().vertex_matrix(), ms.current_mesh().face_matrix()
    d = pysmooth.lowpass(k_pb=0.1, k_stop=0.2)
    want_V = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F), V, d)
    assert np.allclose(got.current_mesh().vertex_matrix(), want_V, atol=1e-5)  # PLY stores float32


@pytest.mark.parametrize("option", ["--degree", "--steps", "--power"])
def test_zero_mat_vecs_are_refused(tmp_path, option):
    r = run("design", "--filter", "window", option, "0", cwd=tmp_path)
    assert r.returncode == 2 and "expected an integer >= 1" in r.stderr


@pytest.mark.parametrize(
    "command, stages",
    [
        (["smooth", "bone.ply", "out.ply"], ["load", "build and filter", "save"]),
        (["denoise", "bone.ply", "out.ply"], ["load", "build", "denoise", "save"]),
        (["spectrum", "bone.ply", "--plot", "s.png"], ["load", "build", "spectrum", "pass band", "plot"]),
    ],
)
def test_long_commands_show_their_stages_and_quiet_silences_them(tmp_path, command, stages):
    argv = [sample_path(a) if a == "bone.ply" else a for a in command]
    env = dict(os.environ, PYSMOOTH_PROGRESS="1")
    r = subprocess.run(
        [sys.executable, "-m", "pysmooth", *argv],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )
    assert r.returncode == 0, r.stderr
    for name in stages:
        assert f"{command[0]}: {name}" in r.stderr
    if command[0] == "smooth":
        assert "mat-vecs" in r.stderr
    (tmp_path / "out.ply").unlink(missing_ok=True)
    r = subprocess.run(
        [sys.executable, "-m", "pysmooth", *argv, "-q"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )
    assert r.returncode == 0 and f"{command[0]}: load" not in r.stderr


def test_bad_output_paths_fail_before_any_work(tmp_path):
    for argv in (
        ["spectrum", sample_path("bone.ply"), "--plot", str(tmp_path / "missing" / "x.png")],
        ["denoise", sample_path("bone.ply"), str(tmp_path / "missing" / "x.ply")],
    ):
        r = run(*argv, cwd=tmp_path)
        assert r.returncode == 1 and r.stderr.startswith("pysmooth: error: ")
        assert "Traceback" not in r.stderr and not (tmp_path / "missing").exists()
