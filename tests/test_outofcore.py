"""Out-of-core smoothing of binary PLY files: part by part from the file,
equal to the whole-mesh filter bit for bit, the file's other contents kept."""

import subprocess
import sys

import numpy as np
import pytest

import pysmooth
from pysmooth.files import sample_mesh_path
from pysmooth.scale.outofcore import smooth_ply

plyfile = pytest.importorskip("plyfile")


def write_ply(path, V, F, *, normals=False, text=False, coord="f8"):
    fields = [("x", coord), ("y", coord), ("z", coord)]
    if normals:
        fields += [("nx", "f4"), ("ny", "f4"), ("nz", "f4")]
    fields += [("red", "u1")]
    vert = np.zeros(len(V), dtype=fields)
    vert["x"], vert["y"], vert["z"] = V.T
    vert["red"] = np.arange(len(V)) % 256
    face = np.empty(len(F), dtype=[("vertex_indices", "i4", (F.shape[1],))])
    face["vertex_indices"] = F
    elements = [
        plyfile.PlyElement.describe(vert, "vertex"),
        plyfile.PlyElement.describe(face, "face", len_types={"vertex_indices": "u1"}),
    ]
    plyfile.PlyData(elements, text=text).write(str(path))


def coords(path):
    v = plyfile.PlyData.read(str(path))["vertex"]
    return np.stack([v["x"], v["y"], v["z"]], axis=1), v


@pytest.fixture(scope="module")
def bunny():
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(sample_mesh_path("bunny.obj"))
    return ms.current_mesh().vertex_matrix(), ms.current_mesh().face_matrix()


@pytest.mark.parametrize("boundary", ["graph", "meshlab", "fixed"])
def test_equals_the_whole_mesh_filter(tmp_path, bunny, boundary):
    V, F = bunny
    src = tmp_path / "in.ply"
    write_ply(src, V, F, normals=True)
    for design in (pysmooth.taubin(lam=0.5, mu=-0.53, steps=6), pysmooth.window(k_pb=0.1, degree=10)):
        whole = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, boundary=boundary), V, design)
        for part_size in (None, 3000, 500):
            info = smooth_ply(src, tmp_path / "out.ply", design, boundary=boundary, part_size=part_size)
            got, vert = coords(tmp_path / "out.ply")
            assert np.array_equal(got, whole), part_size
    assert info["parts"] == -(-len(V) // 500)
    # other properties and the faces are kept, normals recomputed (unit length)
    assert np.array_equal(vert["red"], np.arange(len(V)) % 256)
    out = plyfile.PlyData.read(str(tmp_path / "out.ply"))
    assert np.array_equal(np.vstack(out["face"]["vertex_indices"]), F)
    n = np.stack([vert["nx"], vert["ny"], vert["nz"]], axis=1)
    assert np.allclose(np.linalg.norm(n, axis=1), 1, atol=1e-6)
    assert not list(tmp_path.glob(".pysmooth-*"))  # no temporaries left


def test_quads_and_float32_files(tmp_path):
    from pysmooth.grids.gridmesh import grid_faces

    u, v = np.meshgrid(
        np.linspace(0, 2 * np.pi, 40, endpoint=False), np.linspace(0, 2 * np.pi, 30, endpoint=False)
    )
    V = np.stack([(2 + np.cos(v)) * np.cos(u), (2 + np.cos(v)) * np.sin(u), np.sin(v)], axis=-1).reshape(
        -1, 3
    )
    tri = grid_faces(30, 40, wrap_u=True, wrap_v=True)
    quads = np.concatenate([tri[0::2], tri[1::2][:, [1]]], axis=1)  # pairs of triangles as quads
    write_ply(tmp_path / "q.ply", V, quads, coord="f4")
    V32 = V.astype(np.float32).astype(np.float64)
    d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=3)
    whole = pysmooth.filter(pysmooth.Laplacian.from_mesh(V32, quads), V32, d).astype(np.float32)
    smooth_ply(tmp_path / "q.ply", tmp_path / "o.ply", d, part_size=100)
    assert np.array_equal(coords(tmp_path / "o.ply")[0], whole)


def test_bad_files_are_one_line_errors(tmp_path, bunny):
    V, F = bunny
    d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=1)
    write_ply(tmp_path / "ascii.ply", V[:10], F[:3] % 10, text=True)
    with pytest.raises(ValueError, match="ASCII"):
        smooth_ply(tmp_path / "ascii.ply", tmp_path / "o.ply", d)
    bad = F[:50].copy()
    bad[7, 1] = 10**6
    write_ply(tmp_path / "bad.ply", V, bad)
    with pytest.raises(ValueError, match="face 7 names a vertex outside"):
        smooth_ply(tmp_path / "bad.ply", tmp_path / "o.ply", d)
    assert not (tmp_path / "o.ply").exists() and not list(tmp_path.glob(".pysmooth-*"))


def test_the_command_line_uses_it_with_max_memory(tmp_path, bunny):
    V, F = bunny
    write_ply(tmp_path / "in.ply", V, F)
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "pysmooth",
            "smooth",
            str(tmp_path / "in.ply"),
            str(tmp_path / "out.ply"),
            "--max-memory",
            "200MB",
            "--boundary",
            "graph",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    assert "parts" in r.stderr
    whole = pysmooth.filter(
        pysmooth.Laplacian.from_mesh(V, F), V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=10)
    )
    assert np.array_equal(coords(tmp_path / "out.ply")[0], whole)
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "pysmooth",
            "smooth",
            str(tmp_path / "in.ply"),
            str(tmp_path / "o2.ply"),
            "--max-memory",
            "12",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "too small" in r.stderr
