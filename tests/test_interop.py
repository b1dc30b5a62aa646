"""pysmooth.smooth and Laplacian.from_mesh on other libraries' mesh objects
(pysmooth.interop): the type is kept, the input is untouched, faces and
attributes are carried over, normals are the library's own of the new
coordinates, and the coordinates are the array path's bit for bit.

The oracle for the coordinates is the array path run on arrays read with
each library's own API, ``filter(Laplacian.from_mesh(V, F), V, design)``;
for normals, the library's own normals of a fresh mesh built from the
result.  A library that is not installed (or whose wheel does not import)
skips its tests."""

import copy
import importlib
import subprocess
import sys

import numpy as np
import pytest

import pysmooth
from pysmooth import interop
from pysmooth.smoothing import smooth

DEFAULT = pysmooth.taubin(lam=0.5, mu=-0.53, steps=10)


def need(name):
    """The module, or a skip naming why it cannot be imported (missing, or
    a wheel whose shared libraries are missing)."""
    try:
        return importlib.import_module(name)
    except ImportError as exc:
        pytest.skip(f"{name} cannot be imported: {exc}")


def array_path(V, F, design=DEFAULT, **kw):
    V = np.asarray(V)
    return pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, **kw), V, design)


def same_operator(A, B):
    a, b = A.to_scipy(), B.to_scipy()
    return a.shape == b.shape and (a != b).nnz == 0


@pytest.fixture
def noisy(sphere, rng):
    """A closed triangle mesh with noise: (V, F)."""
    V, F = sphere
    return V + rng.normal(0.0, 0.01, V.shape), F.copy()


@pytest.fixture
def open_mesh(cap, rng):
    V, F = cap
    return V + rng.normal(0.0, 0.01, V.shape), F.copy()


def quad_grid(k=6, rng=None):
    """A (k x k)-vertex grid: quads in the left half, triangles in the right
    (a mix of polygon sizes), z noisy.  (V, list of faces)."""
    x, y = np.meshgrid(np.arange(k, dtype=float), np.arange(k, dtype=float))
    z = np.zeros_like(x) if rng is None else rng.normal(0.0, 0.1, x.shape)
    V = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    faces = []
    for i in range(k - 1):
        for j in range(k - 1):
            a, b, c, d = i * k + j, i * k + j + 1, (i + 1) * k + j + 1, (i + 1) * k + j
            if j < (k - 1) // 2:
                faces.append([a, b, c, d])
            else:
                faces += [[a, b, c], [a, c, d]]
    return V, faces


def padded(faces):
    return np.concatenate([[len(f), *f] for f in faces]).astype(np.int64)


# ------------------------------------------------------------------ no library needed
def test_tuple_round_trip_is_the_array_path(noisy):
    V, F = noisy
    V0, F0 = V.copy(), F.copy()
    Y, G = smooth((V, F))
    assert np.array_equal(Y, array_path(V, F)) and Y.dtype == np.float64
    assert np.array_equal(G, F) and G is not F
    assert np.array_equal(V, V0) and np.array_equal(F, F0)


def test_default_design_is_stated_and_options_reach_the_array_path(open_mesh):
    V, F = open_mesh
    assert np.array_equal(smooth((V, F))[0], smooth((V, F), DEFAULT)[0])
    assert "taubin(lam=0.5, mu=-0.53, steps=10)" in " ".join(smooth.__doc__.split())
    fixed = np.zeros(len(V), dtype=bool)
    fixed[:5] = True
    design = pysmooth.window(k_pb=0.1, degree=12)
    Y = smooth((V, F), design, weights="inverse_length", boundary="fixed", fixed=fixed)[0]
    assert np.array_equal(
        Y, array_path(V, F, design, weights="inverse_length", boundary="fixed", fixed=fixed)
    )
    assert np.array_equal(Y[:5], V[:5])
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    assert np.array_equal(
        smooth((V, F), boundary="meshlab", dtype=np.float32)[0],
        pysmooth.filter(L, V, DEFAULT, dtype=np.float32),
    )
    calls = []
    smooth((V, F), progress=lambda done, total: calls.append((done, total)))
    assert calls and calls[-1] == (DEFAULT.degree, DEFAULT.degree)


def test_kmax_is_for_the_default_design_only(noisy):
    V, F = noisy
    assert np.array_equal(smooth((V, F), kmax=2.5)[0], smooth((V, F))[0])  # same factors
    with pytest.raises(TypeError, match="kmax applies to the default design only"):
        smooth((V, F), DEFAULT, kmax=2.0)
    with pytest.raises(TypeError, match="design must be a pysmooth design"):
        smooth((V, F), "taubin")


def test_unsupported_objects_and_meshes_without_faces_are_refused(noisy):
    V, F = noisy
    with pytest.raises(TypeError, match=r"expected a \(V, F\) tuple, trimesh.Trimesh, .* or pymeshlab.Mesh"):
        smooth({"vertices": V})
    with pytest.raises(TypeError, match=r"pass the tuple \(V, F\)"):
        smooth(V)
    with pytest.raises(ValueError, match="has no faces"):
        smooth((V, np.zeros((0, 3), dtype=np.int64)))


def test_recognition_is_by_class_name_and_imports_nothing():
    class Trimesh:  # a class of this module, not trimesh's
        pass

    assert interop.adapter_for(Trimesh()) is None
    fake = type("Trimesh", (), {"__module__": "trimesh.base"})
    assert interop.adapter_for(fake()) is interop.trimesh_adapter
    peers = ("trimesh", "pyvista", "vtk", "open3d", "meshio", "pymeshlab")
    code = (
        "import sys, pysmooth, pysmooth.interop, pysmooth.smoothing\n"
        "pysmooth.Laplacian.from_mesh(([[0., 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]))\n"
        f"print(sorted(m for m in {peers!r} if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_from_mesh_reads_mesh_objects_and_says_what_faces_it_needs(noisy):
    V, F = noisy
    assert same_operator(pysmooth.Laplacian.from_mesh((V, F)), pysmooth.Laplacian.from_mesh(V, F))
    with pytest.raises(TypeError, match=r"needs faces: from_mesh\(V, F\), or a mesh object alone"):
        pysmooth.Laplacian.from_mesh(V)


def test_from_mesh_unpads_flat_padded_face_arrays(noisy):
    V, F = noisy
    assert same_operator(pysmooth.Laplacian.from_mesh(V, padded(F)), pysmooth.Laplacian.from_mesh(V, F))
    G, faces = quad_grid(7)
    quads = [f for f in faces if len(f) == 4]
    assert same_operator(
        pysmooth.Laplacian.from_mesh(G, padded(quads)), pysmooth.Laplacian.from_mesh(G, np.array(quads))
    )
    mixed = pysmooth.Laplacian.from_mesh(G, padded(faces))
    assert same_operator(mixed, pysmooth.Laplacian.from_mesh(G, faces))
    assert same_operator(pysmooth.Laplacian.from_mesh((G, padded(faces))), mixed)
    bad = padded(F)[:-1]  # the last count runs past the end
    with pytest.raises(
        ValueError, match=r"flat array of shape .*PyVista / VTK padded array.*runs past the end"
    ):
        pysmooth.Laplacian.from_mesh(V, bad)
    with pytest.raises(ValueError, match="is not positive"):
        pysmooth.Laplacian.from_mesh(V, np.array([3, 0, 1, 2, 0, 1]))


def test_rebuild_checks_the_new_coordinates(noisy):
    V, F = noisy
    rebuild = interop.to_arrays((V, F)).rebuild
    with pytest.raises(ValueError, match=r"shape \(642, 3\)"):
        rebuild(V[:-1])
    with pytest.raises(TypeError, match="float array"):
        rebuild(V.astype(int))


# ------------------------------------------------------------------ trimesh
def test_trimesh_round_trip(noisy, rng):
    trimesh = need("trimesh")
    V, F = noisy
    tm = trimesh.Trimesh(V, F, process=False)
    tm.visual.vertex_colors = rng.integers(0, 256, (len(V), 4), dtype=np.uint8)
    tm.vertex_attributes["quality"] = rng.random(len(V))
    tm.face_attributes["label"] = np.arange(len(F))
    tm.metadata["name"] = "noisy sphere"
    before = copy.deepcopy((tm.vertices.copy(), tm.faces.copy(), tm.visual.vertex_colors.copy()))
    normals_before = tm.vertex_normals.copy()

    out = smooth(tm)
    assert type(out) is type(tm) and out is not tm
    assert np.array_equal(out.vertices, array_path(np.asarray(tm.vertices), tm.faces))
    assert np.array_equal(out.faces, tm.faces)
    assert np.array_equal(out.visual.vertex_colors, tm.visual.vertex_colors)
    assert np.array_equal(out.vertex_attributes["quality"], tm.vertex_attributes["quality"])
    assert np.array_equal(out.face_attributes["label"], tm.face_attributes["label"])
    assert out.metadata["name"] == "noisy sphere"
    fresh = trimesh.Trimesh(np.array(out.vertices), F, process=False)
    assert np.array_equal(out.vertex_normals, fresh.vertex_normals)
    assert np.array_equal(out.face_normals, fresh.face_normals)
    # the input is untouched
    assert np.array_equal(tm.vertices, before[0]) and np.array_equal(tm.faces, before[1])
    assert np.array_equal(tm.visual.vertex_colors, before[2])
    assert np.array_equal(tm.vertex_normals, normals_before)
    assert same_operator(pysmooth.Laplacian.from_mesh(tm), pysmooth.Laplacian.from_mesh(V, F))


# ------------------------------------------------------------------ PyVista
def test_pyvista_triangles_round_trip(noisy, rng):
    pv = need("pyvista")
    V, F = noisy
    mesh = pv.PolyData(V.astype(np.float32), padded(F)).compute_normals()
    mesh.point_data["T"] = rng.random(len(V))
    mesh.cell_data["id"] = np.arange(len(F))
    mesh.field_data["note"] = ["sphere"]
    mesh.lines = np.array([2, 0, 1])  # carried, joins nothing
    before = mesh.copy(deep=True)

    out = smooth(mesh)
    assert type(out) is type(mesh) and out.points.dtype == np.float32
    P = np.asarray(mesh.points)
    assert np.array_equal(out.points, array_path(P, F).astype(np.float32))
    assert np.array_equal(out.faces, mesh.faces) and np.array_equal(out.lines, mesh.lines)
    assert np.array_equal(out.point_data["T"], mesh.point_data["T"])
    assert np.array_equal(out.cell_data["id"], mesh.cell_data["id"])
    assert list(out.field_data["note"]) == ["sphere"]
    fresh = pv.PolyData(np.array(out.points), padded(F), lines=np.array([2, 0, 1])).compute_normals()
    assert np.array_equal(out.point_data["Normals"], fresh.point_data["Normals"])
    assert np.array_equal(out.cell_data["Normals"], fresh.cell_data["Normals"])
    assert out.point_data.active_normals_name == "Normals"
    assert not np.array_equal(out.point_data["Normals"], mesh.point_data["Normals"])
    # the input is untouched
    assert np.array_equal(mesh.points, before.points) and np.array_equal(mesh.faces, before.faces)
    assert np.array_equal(mesh.point_data["Normals"], before.point_data["Normals"])
    # the flat padded faces straight from PyVista
    assert same_operator(
        pysmooth.Laplacian.from_mesh(mesh.points, mesh.faces), pysmooth.Laplacian.from_mesh(V, F)
    )
    assert same_operator(pysmooth.Laplacian.from_mesh(mesh), pysmooth.Laplacian.from_mesh(V, F))


def test_pyvista_polygons_float64(rng):
    pv = need("pyvista")
    V, faces = quad_grid(8, rng)
    mesh = pv.PolyData(V, padded(faces))
    out = smooth(mesh, boundary="fixed")
    assert out.points.dtype == np.float64
    assert np.array_equal(out.points, array_path(V, faces, boundary="fixed"))
    assert np.array_equal(out.faces, mesh.faces)
    assert "Normals" not in out.point_data  # none before: none after


def test_pyvista_strips_are_refused():
    pv = need("pyvista")
    strip = pv.PolyData(np.random.default_rng(0).random((4, 3)), strips=np.array([4, 0, 1, 2, 3]))
    with pytest.raises(ValueError, match=r"triangle strips.*triangulate\(\)"):
        smooth(strip)
    assert smooth(strip.triangulate()).n_points == 4


# ------------------------------------------------------------------ Open3D
@pytest.mark.parametrize("normals", ["vertex", "vertex only", "triangle", "none"])
def test_open3d_round_trip(noisy, rng, normals):
    o3d = need("open3d")
    V, F = noisy
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F))
    mesh.vertex_colors = o3d.utility.Vector3dVector(rng.random((len(V), 3)))
    if normals.startswith("vertex"):
        mesh.compute_vertex_normals()
        if normals == "vertex only":
            mesh.triangle_normals = o3d.utility.Vector3dVector()
    elif normals == "triangle":
        mesh.compute_triangle_normals()
    before = type(mesh)(mesh)

    out = smooth(mesh)
    assert type(out) is type(mesh)
    Y = np.asarray(out.vertices)
    assert np.array_equal(Y, array_path(np.asarray(mesh.vertices), np.asarray(mesh.triangles)))
    assert np.array_equal(np.asarray(out.triangles), F)
    assert np.array_equal(np.asarray(out.vertex_colors), np.asarray(mesh.vertex_colors))
    fresh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(Y), o3d.utility.Vector3iVector(F))
    assert out.has_vertex_normals() == normals.startswith("vertex")
    assert out.has_triangle_normals() == (normals in ("vertex", "triangle"))
    if normals.startswith("vertex"):
        fresh.compute_vertex_normals()
        assert np.array_equal(np.asarray(out.vertex_normals), np.asarray(fresh.vertex_normals))
    if normals == "triangle":
        fresh.compute_triangle_normals()
    if normals in ("vertex", "triangle"):
        assert np.array_equal(np.asarray(out.triangle_normals), np.asarray(fresh.triangle_normals))
    # the input is untouched
    assert np.array_equal(np.asarray(mesh.vertices), np.asarray(before.vertices))
    assert np.array_equal(np.asarray(mesh.vertex_normals), np.asarray(before.vertex_normals))
    assert np.array_equal(np.asarray(mesh.triangle_normals), np.asarray(before.triangle_normals))
    assert same_operator(pysmooth.Laplacian.from_mesh(mesh), pysmooth.Laplacian.from_mesh(V, F))


# ------------------------------------------------------------------ meshio
def test_meshio_round_trip(rng):
    meshio = need("meshio")
    V, faces = quad_grid(8, rng)
    tris = np.array([f for f in faces if len(f) == 3])
    quads = np.array([f for f in faces if len(f) == 4])
    mesh = meshio.Mesh(
        V,
        [("triangle", tris), ("line", np.array([[0, 1]])), ("quad", quads)],
        point_data={"T": rng.random(len(V))},
        cell_data={"id": [np.arange(len(tris)), np.array([7]), np.arange(len(quads))]},
        field_data={"f": np.array([1, 2])},
    )
    before = copy.deepcopy(mesh)

    out = smooth(mesh)
    assert type(out) is type(mesh)
    assert np.array_equal(out.points, array_path(V, [*tris, *quads]))
    assert [(b.type, b.data.tolist()) for b in out.cells] == [(b.type, b.data.tolist()) for b in mesh.cells]
    assert np.array_equal(out.point_data["T"], mesh.point_data["T"])
    assert all(np.array_equal(a, b) for a, b in zip(out.cell_data["id"], mesh.cell_data["id"]))
    assert np.array_equal(out.field_data["f"], mesh.field_data["f"])
    assert np.array_equal(mesh.points, before.points)  # the input is untouched
    assert same_operator(pysmooth.Laplacian.from_mesh(mesh), pysmooth.Laplacian.from_mesh(V, [*tris, *quads]))


def test_meshio_2d_points_and_volume_meshes(rng):
    meshio = need("meshio")
    V, faces = quad_grid(6, rng)
    quads = np.array([f for f in faces if len(f) == 4])
    flat = meshio.Mesh(V[:, :2].astype(np.float32), [("quad", quads)])
    out = smooth(flat)
    assert out.points.shape == (len(V), 2) and out.points.dtype == np.float32
    V3 = np.column_stack([V[:, :2].astype(np.float32), np.zeros(len(V), np.float32)])
    assert np.array_equal(out.points, array_path(V3, quads)[:, :2].astype(np.float32))
    tet = meshio.Mesh(rng.random((4, 3)), [("tetra", np.array([[0, 1, 2, 3]]))])
    with pytest.raises(ValueError, match="no surface cells .* only tetra"):
        smooth(tet)


# ------------------------------------------------------------------ pymeshlab
def test_pymeshlab_round_trip(open_mesh, rng):
    pymeshlab = need("pymeshlab")
    V, F = open_mesh
    colors = rng.random((len(V), 4))
    quality = rng.random(len(V))
    fcolors = rng.random((len(F), 4))
    mesh = pymeshlab.Mesh(V, F, v_color_matrix=colors, v_scalar_array=quality, f_color_matrix=fcolors)
    mesh.set_label("cap")
    normals_before = mesh.vertex_normal_matrix().copy()

    out = smooth(mesh, boundary="meshlab")
    assert type(out) is type(mesh)
    Y = out.vertex_matrix()
    assert np.array_equal(Y, array_path(mesh.vertex_matrix(), mesh.face_matrix(), boundary="meshlab"))
    assert np.array_equal(out.face_matrix(), F)
    assert np.array_equal(out.vertex_color_matrix(), mesh.vertex_color_matrix())
    assert np.array_equal(out.vertex_scalar_array(), quality)
    assert np.array_equal(out.face_color_matrix(), mesh.face_color_matrix())
    assert out.label() == "cap"
    fresh = pymeshlab.Mesh(Y, F)
    assert np.array_equal(out.vertex_normal_matrix(), fresh.vertex_normal_matrix())
    assert np.array_equal(out.face_normal_matrix(), fresh.face_normal_matrix())
    # the input is untouched
    assert np.array_equal(mesh.vertex_matrix(), V)
    assert np.array_equal(mesh.vertex_normal_matrix(), normals_before)
    assert same_operator(pysmooth.Laplacian.from_mesh(mesh), pysmooth.Laplacian.from_mesh(V, F))
    with pytest.raises(TypeError, match="pass the mesh object alone"):
        pysmooth.Laplacian.from_mesh(mesh, F)
