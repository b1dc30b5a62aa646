"""--features ANGLE on the real command line (``python -m pysmooth`` in a
subprocess): smooth, denoise and batch write what the Python API computes
with ``features=`` on the same mesh; bad values are one-line errors."""

import os
import subprocess
import sys

import numpy as np
import pymeshlab
import pytest

import pysmooth
from pysmooth import design as D

ANGLE = 40.0


def run(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "pysmooth", *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
    )


def noisy_box(path):
    """A subdivided unit cube with Gaussian noise (6 % of its edge length),
    written to ``path``; returns the arrays as read back from the file."""
    ms = pymeshlab.MeshSet()
    ms.create_cube(size=1.0)
    ms.meshing_surface_subdivision_midpoint(iterations=3, threshold=pymeshlab.PercentageValue(0))
    m = ms.current_mesh()
    V, F = m.vertex_matrix(), m.face_matrix()
    X = V + np.random.default_rng(5).normal(scale=0.06 / 8, size=V.shape)
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=X, face_matrix=F))
    ms.save_current_mesh(str(path), binary=True)
    return read(path)


def read(path):
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(str(path))
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().copy()


def assert_one_line_error(r, text):
    assert r.returncode == 2 or r.returncode == 1, r
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pysmooth: error: "), r.stderr
    assert text in lines[0], lines[0]


@pytest.mark.parametrize(
    "options,design",
    [
        (["--steps", "6"], D.taubin(lam=0.5, mu=-0.53, steps=6)),
        (["--filter", "window", "--k-pb", "0.08", "--degree", "24"], D.window(k_pb=0.08, degree=24)),
        (["--filter", "lowpass", "--k-pb", "0.1"], D.lowpass(k_pb=0.1, k_stop=0.2)),
    ],
    ids=["taubin", "window", "lowpass"],
)
def test_smooth_features_equals_the_python_api(tmp_path, options, design):
    X, F = noisy_box(tmp_path / "box.ply")
    r = run("smooth", "box.ply", "out.ply", "--features", ANGLE, *options, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert f"features={ANGLE:g}" in r.stderr
    Y, F2 = read(tmp_path / "out.ply")
    assert np.array_equal(F2, F)
    L = pysmooth.Laplacian.from_mesh(X, F, features=ANGLE)
    assert L.fixed_vertices.sum() == 8  # the box's corners were found
    assert np.array_equal(Y, pysmooth.filter(L, X, design))
    plain = pysmooth.filter(pysmooth.Laplacian.from_mesh(X, F, boundary="meshlab"), X, design)
    assert not np.allclose(Y, plain)


def test_denoise_features_equals_the_python_api(tmp_path):
    X, F = noisy_box(tmp_path / "box.ply")
    r = run("denoise", "box.ply", "out.ply", "--features", ANGLE, "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    Y, _ = read(tmp_path / "out.ply")
    L = pysmooth.Laplacian.from_mesh(X, F, features=ANGLE)
    want, sigma = pysmooth.denoise(L, X)
    assert np.array_equal(Y, want)
    assert f"{sigma:.6g}" in r.stdout


def test_batch_features_equals_smooth(tmp_path):
    X, F = noisy_box(tmp_path / "box.ply")
    opts = ["--features", ANGLE, "--filter", "window", "--degree", "16"]
    r = run("batch", "box.ply", "--out", "out", "--workers", "1", "--quiet", *opts, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    Y, _ = read(tmp_path / "out" / "box.ply")
    L = pysmooth.Laplacian.from_mesh(X, F, features=ANGLE)
    assert np.array_equal(Y, pysmooth.filter(L, X, D.window(k_pb=0.1, degree=16)))


@pytest.mark.parametrize(
    "args,text",
    [
        (["smooth", "box.ply", "out.ply", "--features", "200"], "expected an angle in [0, 180) degrees"),
        (["smooth", "box.ply", "out.ply", "--features", "sharp"], "expected an angle in degrees"),
        (
            ["smooth", "box.ply", "out.ply", "--features", "45", "--weights", "cotangent"],
            "--features is the uniform crease rule",
        ),
        (
            ["smooth", "box.ply", "out.ply", "--features", "45", "--boundary", "fixed"],
            "--boundary fixed cannot apply",
        ),
        (
            ["smooth", "box.ply", "out.ply", "--features", "45", "--max-memory", "1GB"],
            "--max-memory smooths without --features",
        ),
        (["denoise", "box.ply", "out.ply", "--features", "-3"], "expected an angle in [0, 180) degrees"),
        (
            ["denoise", "box.ply", "out.ply", "--features", "45", "--weights", "cotangent"],
            "--features is the uniform crease rule",
        ),
    ],
)
def test_bad_features_are_one_line_errors(tmp_path, args, text):
    noisy_box(tmp_path / "box.ply")
    r = run(*args, cwd=tmp_path)
    assert_one_line_error(r, text)
    assert not os.path.exists(tmp_path / "out.ply")


def test_a_point_cloud_is_refused(tmp_path):
    V = np.random.default_rng(0).normal(size=(200, 3))
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V))
    ms.save_current_mesh(str(tmp_path / "cloud.ply"), binary=True)
    r = run("smooth", "cloud.ply", "out.ply", "--features", "45", cwd=tmp_path)
    assert_one_line_error(r, "features= needs a mesh with faces")
    assert not os.path.exists(tmp_path / "out.ply")
