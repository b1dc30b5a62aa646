"""``pysmooth denoise --split / --no-split`` through the real CLI (a
subprocess): the outputs are what ``pysmooth.denoise(L, X, split=...)``
computes, the default splits on a small surface, one shared gain differs
from it, and a volume mesh refuses ``--split`` in one line."""

import numpy as np
from test_cli_creases import assert_one_line_error, read, run

import pysmooth
from pysmooth.files import sample_mesh_path


def noisy_bone(path):
    ms_path = sample_mesh_path("bone.ply")
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(ms_path)
    m = ms.current_mesh()
    V, F = m.vertex_matrix(), m.face_matrix()
    diag = float(np.linalg.norm(V.max(0) - V.min(0)))
    X = V + np.random.default_rng(11).normal(scale=0.003 * diag, size=V.shape)
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=X, face_matrix=F))
    ms.save_current_mesh(str(path), binary=True)
    return read(path)


def test_split_equals_the_python_api(tmp_path):
    X, F = noisy_bone(tmp_path / "bone.ply")
    r = run("denoise", "bone.ply", "out.ply", "--split", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    Y, _ = read(tmp_path / "out.ply")
    L = pysmooth.Laplacian.from_mesh(X, F)
    want, sigma = pysmooth.denoise(L, X, split=True)
    assert np.array_equal(Y, want)
    assert f"{sigma:.6g}" in r.stdout
    # on a mesh this size splitting is the default; --no-split gives one shared gain
    r = run("denoise", "bone.ply", "default.ply", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert np.array_equal(read(tmp_path / "default.ply")[0], want)
    r = run("denoise", "bone.ply", "plain.ply", "--no-split", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    plain, _ = pysmooth.denoise(L, X, split=False)
    assert np.array_equal(read(tmp_path / "plain.ply")[0], plain)
    assert np.abs(plain - want).max() > 1e-3 * np.abs(X).max()


def test_split_is_refused_on_a_volume_mesh(tmp_path):
    import meshio

    # one cube as five tetrahedra
    P = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
    T = np.array([[0, 1, 3, 5], [0, 3, 2, 6], [0, 5, 4, 6], [3, 5, 6, 7], [0, 3, 5, 6]])
    meshio.write(str(tmp_path / "cube.vtu"), meshio.Mesh(P, [("tetra", T)]))
    r = run("denoise", "cube.vtu", "out.vtu", "--split", "--quiet", cwd=tmp_path)
    assert_one_line_error(r, "--split")
    assert not (tmp_path / "out.vtu").exists()
