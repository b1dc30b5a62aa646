"""What the command line's mesh outputs keep (docs/files.md, "What an
output keeps", "Formats"): the input's encoding, every attribute bit for
bit, vertex normals recomputed from the smoothed surface, every listed
output format really written, meshio's formats (surfaces and volume
meshes) read and written, and output paths refused before the work.

Files are read back with independent readers (plyfile, meshio); the
smoothed coordinates are compared with the Python API on the same arrays.
"""

import os

import numpy as np
import pytest
from conftest import run_cli

import pysmooth
from pysmooth import files
from pysmooth.cli.app import main

pymeshlab = pytest.importorskip("pymeshlab")
plyfile = pytest.importorskip("plyfile")
meshio = pytest.importorskip("meshio")

TAUBIN = pysmooth.taubin(lam=0.5, mu=-0.53, steps=10)  # the CLI's default filter


def sphere(subdiv=3, noise=0.01, seed=0):
    ms = pymeshlab.MeshSet()
    ms.create_sphere(subdiv=subdiv)
    m = ms.current_mesh()
    rng = np.random.default_rng(seed)
    V = m.vertex_matrix() + noise * rng.standard_normal((m.vertex_number(), 3))
    return V, m.face_matrix().astype(np.int32)


def write_rich_ply(path, *, text, normals=True, seed=1):
    """A PLY of a noisy sphere with every attribute pymeshlab reads: vertex
    normals (deliberately wrong: the output must not copy them), colours,
    quality, per-vertex texture coordinates; per-wedge texture coordinates
    and colours of the faces.  Written with plyfile, not pymeshlab."""
    V, F = sphere()
    n, m = len(V), len(F)
    rng = np.random.default_rng(seed)
    vfields = [("x", "f8"), ("y", "f8"), ("z", "f8")]
    if normals:
        vfields += [("nx", "f8"), ("ny", "f8"), ("nz", "f8")]
    vfields += [("red", "u1"), ("green", "u1"), ("blue", "u1"), ("alpha", "u1"), ("quality", "f8")]
    vfields += [("texture_u", "f4"), ("texture_v", "f4")]
    vert = np.zeros(n, dtype=vfields)
    vert["x"], vert["y"], vert["z"] = V.T
    if normals:
        vert["nx"], vert["ny"], vert["nz"] = np.tile([0.0, 0.0, 1.0], (n, 1)).T
    for c in ("red", "green", "blue", "alpha"):
        vert[c] = rng.integers(0, 256, n)
    vert["quality"] = rng.standard_normal(n)
    vert["texture_u"], vert["texture_v"] = rng.random((2, n)).astype(np.float32)
    face = np.zeros(
        m,
        dtype=[
            ("vertex_indices", "i4", (3,)),
            ("texcoord", "f4", (6,)),
            ("red", "u1"),
            ("green", "u1"),
            ("blue", "u1"),
            ("alpha", "u1"),
        ],
    )
    face["vertex_indices"] = F
    face["texcoord"] = rng.random((m, 6)).astype(np.float32)
    for c in ("red", "green", "blue", "alpha"):
        face[c] = rng.integers(0, 256, m)
    el_v = plyfile.PlyElement.describe(vert, "vertex")
    el_f = plyfile.PlyElement.describe(
        face, "face", len_types={"vertex_indices": "u1", "texcoord": "u1"}, val_types={"vertex_indices": "i4"}
    )
    plyfile.PlyData([el_v, el_f], text=text).write(str(path))
    return path


def ply_format(path):
    with open(path, "rb") as fh:
        return fh.read(200).split(b"\n")[1].decode()


def recomputed_normals(V, F):
    """Vertex normals of (V, F) as MeshLab computes them (face normals
    first, then their average at each vertex), on a fresh mesh."""
    ms = files.meshset_from_arrays(V, F)
    return ms.current_mesh().vertex_normal_matrix()


def check_attributes(src, out, V_expected, *, normals=True):
    a, b = plyfile.PlyData.read(str(src)), plyfile.PlyData.read(str(out))
    va, vb, fa, fb = a["vertex"].data, b["vertex"].data, a["face"].data, b["face"].data
    V = np.column_stack([vb["x"], vb["y"], vb["z"]])
    assert vb["x"].dtype == np.float64
    np.testing.assert_array_equal(V, V_expected)
    for name in ("red", "green", "blue", "alpha", "quality", "texture_u", "texture_v"):
        assert vb[name].dtype == va[name].dtype, name
        np.testing.assert_array_equal(vb[name], va[name], err_msg=name)
    F = np.stack(fb["vertex_indices"])
    np.testing.assert_array_equal(F, np.stack(fa["vertex_indices"]))
    np.testing.assert_array_equal(np.stack(fb["texcoord"]), np.stack(fa["texcoord"]))
    for name in ("red", "green", "blue", "alpha"):
        np.testing.assert_array_equal(fb[name], fa[name], err_msg="face " + name)
    names = vb.dtype.names
    if normals:
        N = np.column_stack([vb["nx"], vb["ny"], vb["nz"]])
        np.testing.assert_allclose(N, recomputed_normals(V, F), rtol=0, atol=1e-12)
        assert not np.allclose(N, [0.0, 0.0, 1.0])  # not the input's stale normals
    else:
        assert "nx" not in names
    assert not any(n.startswith("pysmooth") for n in names)  # scratch attributes stay out


def api_smoothed(path):
    """The CLI's default smoothing through the Python API: pysmooth's
    lambda|mu filter for pymeshlab (MeshLab's boundary rule) on a MeshSet of
    the same file."""
    from pysmooth import meshlab as psm

    ms = files.load_meshset(path)
    psm.apply_coord_lambda_mu_smoothing(
        ms, lam=0.5, mu=-0.53, stepsmoothnum=10, boundary="meshlab", inplace=True
    )
    return ms.current_mesh().vertex_matrix()


@pytest.mark.parametrize("text", [True, False], ids=["ascii", "binary"])
def test_smooth_keeps_encoding_attributes_and_recomputes_normals(tmp_path, text):
    src = write_rich_ply(tmp_path / "in.ply", text=text)
    code, _, err = run_cli("smooth", src, tmp_path / "out.ply", "-q")
    assert code == 0, err
    assert (
        ply_format(tmp_path / "out.ply")
        == ply_format(src)
        == ("format ascii 1.0" if text else "format binary_little_endian 1.0")
    )
    check_attributes(src, tmp_path / "out.ply", api_smoothed(src))


def test_smooth_encoding_overrides_and_no_normals_when_the_input_has_none(tmp_path):
    src = write_rich_ply(tmp_path / "in.ply", text=True, normals=False)
    assert main(["smooth", str(src), str(tmp_path / "b.ply"), "--binary", "-q"]) == 0
    assert ply_format(tmp_path / "b.ply") == "format binary_little_endian 1.0"
    check_attributes(src, tmp_path / "b.ply", api_smoothed(src), normals=False)
    assert main(["smooth", str(tmp_path / "b.ply"), str(tmp_path / "a.ply"), "--ascii", "-q"]) == 0
    assert ply_format(tmp_path / "a.ply") == "format ascii 1.0"


def test_denoise_keeps_encoding_and_attributes(tmp_path):
    src = write_rich_ply(tmp_path / "in.ply", text=True)
    code, _, err = run_cli("denoise", src, tmp_path / "out.ply")
    assert code == 0, err
    assert ply_format(tmp_path / "out.ply") == "format ascii 1.0"
    _, V, F = files.load_mesh(src)
    Y, _ = pysmooth.denoise(pysmooth.Laplacian.from_mesh(V, F), V)
    check_attributes(src, tmp_path / "out.ply", Y)


def test_batch_keeps_encoding_and_attributes(tmp_path):
    src = write_rich_ply(tmp_path / "in.ply", text=True)
    code, _, err = run_cli("batch", src, "--out", tmp_path / "out", "--workers", "1", "-q")
    assert code == 0, err
    assert ply_format(tmp_path / "out" / "in.ply") == "format ascii 1.0"
    check_attributes(src, tmp_path / "out" / "in.ply", api_smoothed(src))


def test_obj_and_off_keep_their_normals(tmp_path):
    V, F = sphere(subdiv=2)
    ms = files.meshset_from_arrays(V, F)
    ms.save_current_mesh(str(tmp_path / "in.obj"), save_vertex_normal=True)
    # no colours: pymeshlab reads the NCOFF it writes with normals and
    # colours swapped (a white vertex comes back red with alpha 0)
    ms.save_current_mesh(str(tmp_path / "in.off"), save_vertex_normal=True, save_vertex_color=False)
    ms.save_current_mesh(str(tmp_path / "plain.obj"), save_vertex_normal=False)
    for name in ("in.obj", "in.off", "plain.obj"):
        assert main(["smooth", str(tmp_path / name), str(tmp_path / f"out_{name}"), "-q"]) == 0
    assert b"\nvn " in (tmp_path / "out_in.obj").read_bytes()
    assert b"\nvn " not in (tmp_path / "out_plain.obj").read_bytes()
    assert (tmp_path / "out_in.off").read_bytes().startswith(b"NOFF")
    back = files.load_meshset(tmp_path / "out_in.obj")  # OBJ: 6 decimals
    np.testing.assert_allclose(
        back.current_mesh().vertex_matrix(), api_smoothed(tmp_path / "in.obj"), atol=1e-6
    )


# ------------------------------------------------------------ formats
# what pymeshlab reads back of the formats it writes (the others are only
# checked to exist and be non-empty)
READ_BACK = ("ply", "obj", "off", "stl", "wrl", "x3d", "dae", "3ds", "ctm", "e57", "xyz")


@pytest.mark.parametrize("ext", files.MESH_FORMATS)
def test_every_listed_format_is_written(tmp_path, ext):
    V, F = sphere(subdiv=1, noise=0.0)
    files.meshset_from_arrays(V, F).save_current_mesh(str(tmp_path / "in.ply"))
    out = tmp_path / f"out.{ext}"
    assert main(["smooth", str(tmp_path / "in.ply"), str(out), "-q"]) == 0
    assert out.is_file() and out.stat().st_size > 0
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".pysmooth")] == []
    if ext in files.MESHIO_SAVE_FORMATS:
        back = meshio.read(str(out), file_format={"msh": "gmsh"}.get(ext))
        assert len(back.points) == len(V)
        assert sum(len(b.data) for b in back.cells if b.type == "triangle") == len(F)
    elif ext in READ_BACK:
        ms = pymeshlab.MeshSet()
        ms.load_new_mesh(str(out))
        assert ms.current_mesh().vertex_number() == len(V)


def test_unsupported_output_format_refused_before_the_work(tmp_path):
    code, _, err = run_cli("smooth", tmp_path / "missing.ply", tmp_path / "out.gltf")
    assert code == 1
    line = err.strip()
    assert "\n" not in line and "out.gltf" in line and "no writer for .gltf files" in line
    assert ".ply, .obj" in line and ".vtu" in line and ".gltf" not in line.split("use ")[1]
    code, _, err = run_cli("smooth", tmp_path / "missing.ply", tmp_path / "out.obj", "--ascii")
    assert code == 1 and "--ascii applies to" in err and "\n" not in err.strip()


@pytest.mark.parametrize(
    "args, named",
    [
        (("spectrum", "{tmp}/in.ply", "--plot", "{tmp}/missing/x.png"), "missing/x.png"),
        (("spectrum", "{tmp}/in.ply", "--plot", "/proc/x.png"), "/proc/x.png"),
        (("compare", "{tmp}/nothing.ply", "--out", "/proc/x"), "/proc/x"),
        (("compare", "{tmp}/nothing.ply", "--out", "{tmp}/missing/report"), "missing/report"),
        (("smooth", "{tmp}/nothing.ply", "/proc/x.ply"), "/proc/x.ply"),
        (("denoise", "{tmp}/nothing.ply", "/proc/x.ply"), "/proc/x.ply"),
        (("batch", "{tmp}/nothing.ply", "--out", "/proc/x"), "/proc/x"),
        (("design", "--plot", "/proc/x.png"), "/proc/x.png"),
    ],
    ids=[
        "spectrum-missing-dir",
        "spectrum-proc",
        "compare-proc",
        "compare-missing",
        "smooth",
        "denoise",
        "batch",
        "design",
    ],
)
def test_output_paths_fail_fast_with_one_line(tmp_path, args, named):
    """The output is checked before anything is read (the input given here
    does not even exist, and the error names the output)."""
    V, F = sphere(subdiv=1)
    files.meshset_from_arrays(V, F).save_current_mesh(str(tmp_path / "in.ply"))
    code, out, err = run_cli(*(a.format(tmp=tmp_path) for a in args))
    assert code == 1, (out, err)
    line = err.strip()
    assert line.startswith("pysmooth: error: cannot ") and "\n" not in line, err
    assert named in line and "Errno" not in line and "Traceback" not in line
    assert not os.path.exists("/proc/x")


# ------------------------------------------------------------ meshio
def cube_tetrahedra(k=3, seed=2):
    """A k x k x k grid of cubes, each split into 6 tetrahedra around its
    main diagonal, with the interior points jittered."""
    g = np.arange(k + 1)
    P = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3).astype(float)
    idx = lambda i, j, l: (i * (k + 1) + j) * (k + 1) + l
    T = []
    for i in range(k):
        for j in range(k):
            for l in range(k):
                c = [idx(i + a, j + b, l + d) for a in (0, 1) for b in (0, 1) for d in (0, 1)]
                for path in ((1, 3), (1, 5), (2, 3), (2, 6), (4, 5), (4, 6)):
                    T.append([c[0], c[path[0]], c[path[0] | path[1]], c[7]])
    inner = np.all((P > 0) & (P < k), axis=1)
    P[inner] += 0.2 * np.random.default_rng(seed).standard_normal((int(inner.sum()), 3))
    return P, np.array(T, dtype=np.int64)


@pytest.mark.parametrize("ext", ["vtu", "msh"])
def test_meshio_surface_smoothed_as_the_api_does(tmp_path, ext):
    V, F = sphere(subdiv=2)
    src = tmp_path / f"in.{ext}"
    mesh = meshio.Mesh(V, [("triangle", F)], point_data={"t": np.arange(len(V), dtype=float)})
    meshio.write(str(src), mesh, file_format={"msh": "gmsh"}.get(ext))
    code, _, err = run_cli("smooth", src, tmp_path / f"out.{ext}", "-q")
    assert code == 0, err
    back = meshio.read(str(tmp_path / f"out.{ext}"), file_format={"msh": "gmsh"}.get(ext))
    Y = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab"), V, TAUBIN)
    np.testing.assert_allclose(back.points, Y, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(back.cells_dict["triangle"], F)
    if ext == "vtu":
        np.testing.assert_array_equal(back.point_data["t"], mesh.point_data["t"])


@pytest.mark.parametrize("ext, text", [("vtu", False), ("vtu", True), ("msh", False), ("vtk", True)])
def test_meshio_volume_smoothed_with_its_cells(tmp_path, ext, text):
    P, T = cube_tetrahedra()
    src = tmp_path / f"in.{ext}"
    temperature = np.linspace(0.0, 1.0, len(P))
    meshio.write(
        str(src),
        meshio.Mesh(P, [("tetra", T)], point_data={"temperature": temperature}),
        file_format={"msh": "gmsh"}.get(ext),
        binary=not text,
    )
    assert files.encoding(src) == ("ascii" if text else "binary")
    code, _, err = run_cli("smooth", src, tmp_path / f"out.{ext}", "-q")
    assert code == 0, err
    assert files.encoding(tmp_path / f"out.{ext}") == files.encoding(src)
    back = meshio.read(str(tmp_path / f"out.{ext}"), file_format={"msh": "gmsh"}.get(ext))
    L = pysmooth.Laplacian.from_cells(P, T, boundary="surface")
    Y = pysmooth.filter(L, P, TAUBIN)
    if text:
        np.testing.assert_allclose(back.points, Y, rtol=1e-10, atol=1e-12)
    else:
        np.testing.assert_array_equal(back.points, Y)
    assert not np.allclose(Y, P)
    np.testing.assert_array_equal(back.cells_dict["tetra"], T)
    if ext != "msh":  # meshio's text writers print 12 significant digits
        np.testing.assert_allclose(back.point_data["temperature"], temperature, rtol=1e-11 if text else 0)
    # the volume cannot go to a format without cells: refused, one line
    code, _, err = run_cli("smooth", src, tmp_path / "out.ply", "-q")
    assert code == 1 and "is a volume mesh" in err and "\n" not in err.strip()


def test_meshio_volume_denoised(tmp_path):
    P, T = cube_tetrahedra()
    meshio.write(str(tmp_path / "in.vtu"), meshio.Mesh(P, [("tetra", T)]))
    code, _, err = run_cli("denoise", tmp_path / "in.vtu", tmp_path / "out.vtu")
    assert code == 0, err
    Y, _ = pysmooth.denoise(pysmooth.Laplacian.from_cells(P, T), P)
    np.testing.assert_array_equal(meshio.read(str(tmp_path / "out.vtu")).points, Y)


@pytest.mark.parametrize(
    "content, says",
    [
        (b"<VTKFile broken", "cannot read mesh"),
        (b"", "cannot read mesh"),
    ],
)
def test_meshio_unreadable_file_is_one_line(tmp_path, content, says):
    (tmp_path / "bad.vtu").write_bytes(content)
    code, out, err = run_cli("smooth", tmp_path / "bad.vtu", tmp_path / "out.vtu")
    assert code == 1 and says in err and "bad.vtu" in err and "\n" not in err.strip() and out == ""
    assert not (tmp_path / "out.vtu").exists()


def test_meshio_cells_out_of_range_refused(tmp_path):
    P, T = cube_tetrahedra(k=1)
    T[0, 0] = len(P) + 5
    meshio.write(str(tmp_path / "bad.vtu"), meshio.Mesh(P, [("tetra", T)]))
    code, _, err = run_cli("smooth", tmp_path / "bad.vtu", tmp_path / "out.vtu")
    assert code == 1 and "not among the" in err and "\n" not in err.strip()


def test_gmsh_volume_with_boundary_triangles_keeps_them(tmp_path):
    """A Gmsh file holds the boundary triangles beside the tetrahedra: the
    cells define the operator, the triangles are carried along."""
    P, T = cube_tetrahedra(k=2)
    faces = np.sort(
        np.concatenate([T[:, [1, 2, 3]], T[:, [0, 2, 3]], T[:, [0, 1, 3]], T[:, [0, 1, 2]]]), axis=1
    )
    uniq, count = np.unique(faces, axis=0, return_counts=True)
    tri = uniq[count == 1]
    meshio.write(
        str(tmp_path / "in.msh"), meshio.Mesh(P, [("triangle", tri), ("tetra", T)]), file_format="gmsh22"
    )
    assert main(["smooth", str(tmp_path / "in.msh"), str(tmp_path / "out.msh"), "-q"]) == 0
    back = meshio.read(str(tmp_path / "out.msh"), file_format="gmsh")
    Y = pysmooth.filter(pysmooth.Laplacian.from_cells(P, T, boundary="surface"), P, TAUBIN)
    np.testing.assert_array_equal(back.points, Y)
    np.testing.assert_array_equal(back.cells_dict["triangle"], tri)
    np.testing.assert_array_equal(back.cells_dict["tetra"], T)


def test_text_inputs_stay_text_across_formats(tmp_path):
    V, F = sphere(subdiv=2)
    ms = files.meshset_from_arrays(V, F)
    ms.save_current_mesh(str(tmp_path / "a.stl"), binary=False)
    assert files.encoding(tmp_path / "a.stl") == "ascii"
    assert main(["smooth", str(tmp_path / "a.stl"), str(tmp_path / "a_out.stl"), "-q"]) == 0
    assert (tmp_path / "a_out.stl").read_bytes().startswith(b"solid")
    assert files.encoding(tmp_path / "a_out.stl") == "ascii"
    assert main(["smooth", str(tmp_path / "a.stl"), str(tmp_path / "a_out.ply"), "-q"]) == 0
    assert ply_format(tmp_path / "a_out.ply") == "format ascii 1.0"
    meshio.write(str(tmp_path / "s.vtu"), meshio.Mesh(V, [("triangle", F)]), binary=False)
    assert main(["smooth", str(tmp_path / "s.vtu"), str(tmp_path / "s_out.vtu"), "-q"]) == 0
    assert files.encoding(tmp_path / "s_out.vtu") == "ascii"
    assert main(["smooth", str(tmp_path / "s.vtu"), str(tmp_path / "s_bin.vtu"), "--binary", "-q"]) == 0
    assert files.encoding(tmp_path / "s_bin.vtu") == "binary"


def test_meshio_surface_input_for_spectrum_and_pymeshlab_output(tmp_path, capsys):
    V, F = sphere(subdiv=2)
    meshio.write(str(tmp_path / "s.vtk"), meshio.Mesh(V, [("triangle", F)]))
    assert main(["spectrum", str(tmp_path / "s.vtk"), "--bands", "4", "-q"]) == 0
    assert f"n={len(V)}" in capsys.readouterr().out
    assert main(["smooth", str(tmp_path / "s.vtk"), str(tmp_path / "s.ply"), "-q"]) == 0
    got = plyfile.PlyData.read(str(tmp_path / "s.ply"))["vertex"].data
    Y = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab"), V, TAUBIN)
    np.testing.assert_allclose(np.column_stack([got["x"], got["y"], got["z"]]), Y, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "volume, extra, says",
    [
        (True, ["--signal", "color"], "is a volume mesh: its coordinates are smoothed"),
        (True, ["--weights", "cotangent"], "use --weights uniform or inverse_length"),
        (True, ["--features", "30"], "--features is a rule of surfaces"),
        (False, ["--boundary", "surface"], "--boundary surface is the rule of volume meshes"),
    ],
)
def test_volume_and_surface_options_refused_in_one_line(tmp_path, capsys, volume, extra, says):
    if volume:
        P, T = cube_tetrahedra(k=1)
        meshio.write(str(tmp_path / "in.vtu"), meshio.Mesh(P, [("tetra", T)]))
    else:
        V, F = sphere(subdiv=1)
        meshio.write(str(tmp_path / "in.vtu"), meshio.Mesh(V, [("triangle", F)]))
    assert main(["smooth", str(tmp_path / "in.vtu"), str(tmp_path / "out.vtu"), *extra]) == 1
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err
    assert not (tmp_path / "out.vtu").exists()


# coordinate precision of each format that reads back in vertex order, as
# docs/files.md's table gives it (relative to the largest coordinate)
PRECISION = {
    "obj": 1e-15,
    "off": 1e-15,
    "stl": 1e-7,
    "e57": 1e-7,
    "wrl": 1e-5,
    "dae": 1e-5,
    "xyz": 1e-6,
    "vtu": 0,
    "vtk": 0,
    "msh": 0,
    "mesh": 0,
    "inp": 0,
    "avs": 0,
    "mdpa": 0,
    "tec": 0,
    "vol": 0,
}


def test_coordinate_precision_of_the_formats(tmp_path):
    src = write_rich_ply(tmp_path / "in.ply", text=False)
    Y = api_smoothed(src)
    for ext, tol in PRECISION.items():
        out = tmp_path / f"out.{ext}"
        assert main(["smooth", str(src), str(out), "-q"]) == 0
        if ext in files.MESHIO_SAVE_FORMATS:
            V = meshio.read(str(out), file_format={"msh": "gmsh"}.get(ext)).points
        else:
            ms = pymeshlab.MeshSet()
            ms.load_new_mesh(str(out))
            V = ms.current_mesh().vertex_matrix()
        assert V.shape == Y.shape, ext
        assert np.abs(V - Y).max() <= tol * np.abs(Y).max(), ext
