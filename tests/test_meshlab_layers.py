"""pysmooth.meshlab.layers.write_signal: values land in the layer bit for bit
and every other attribute of the layer survives bit for bit, by the fast
way (scratch layer + MeshLab's morph / attribute transfer) and by the
per-vertex function filters alike; the oracle for the normals is MeshLab's
own normal filters on a layer built from the arrays."""

import numpy as np
import pymeshlab
import pytest
from conftest import load_sample

import pysmooth
from pysmooth.meshlab.layers import free_attribute_names, write_signal


def by_function(ms, stems):
    """Whether the function-filter way wrote (it leaves pysmooth_* attributes)."""
    return free_attribute_names(ms.current_mesh(), stems) != [f"pysmooth_{s}" for s in stems]


def bits(a):
    a = np.ascontiguousarray(a)
    return a.view(np.uint8).tobytes(), a.shape, a.dtype


def rich_layer():
    """The textured bunny (wedge texture coordinates, a texture) with vertex
    and face colour and quality, vertex texture coordinates, a vertex and a
    face selection, and vertex and face custom attributes."""
    ms, V, F = load_sample("bunny10k_textured.obj")
    ms.compute_color_perlin_noise_per_vertex()
    ms.compute_color_random_per_face()
    ms.compute_scalar_by_function_per_vertex(q="x*y+z")
    ms.compute_scalar_by_function_per_face(q="x0-y1")
    ms.compute_texcoord_by_function_per_vertex(u="x", v="y")
    ms.compute_selection_by_condition_per_vertex(condselect="x > 0")
    ms.compute_selection_by_condition_per_face(condselect="y0 > 0")
    m = ms.current_mesh()
    m.add_vertex_custom_scalar_attribute(np.arange(len(V), dtype=np.float64) * 0.5, "mine")
    m.add_face_custom_scalar_attribute(np.arange(len(F), dtype=np.float64) * 0.25, "mine_f")
    ms.current_mesh().set_label("rich")
    return ms, V, F


def attributes(ms, *, coords=True, normals=True, colors=True):
    """Everything a layer holds, as comparable bit patterns."""
    m = ms.current_mesh()
    out = {
        "id": ms.current_mesh_id(),
        "layers": ms.mesh_number(),
        "label": m.label(),
        "faces": bits(m.face_matrix()),
        "v_scalar": bits(m.vertex_scalar_array()),
        "f_scalar": bits(m.face_scalar_array()),
        "f_color": bits(m.face_color_matrix()),
        "v_tex": bits(m.vertex_tex_coord_matrix()),
        "wedge_tex": bits(m.wedge_tex_coord_matrix()),
        "textures": m.texture_number(),
        "v_sel": bits(m.vertex_selection_array()),
        "f_sel": bits(m.face_selection_array()),
        "mine": bits(m.vertex_custom_scalar_attribute_array("mine")),
        "mine_f": bits(m.face_custom_scalar_attribute_array("mine_f")),
        "transform": bits(m.transform_matrix()),
    }
    if coords:
        out["coords"] = bits(m.vertex_matrix())
    if normals:
        out["v_normals"] = bits(m.vertex_normal_matrix())
        out["f_normals"] = bits(m.face_normal_matrix())
    if colors:
        out["v_color"] = bits(m.vertex_color_matrix())
    return out


def meshlab_normals(Y, F):
    """Oracle: MeshLab's normal filters (faces first, then vertices) on a
    fresh layer holding Y and F."""
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(Y, F))
    ms.compute_normal_per_face()
    ms.compute_normal_per_vertex()
    m = ms.current_mesh()
    return m.vertex_normal_matrix(), m.face_normal_matrix()


@pytest.mark.parametrize("method", ["auto", "function"])
def test_coords_exact_and_every_other_attribute_kept(method):
    ms, V, F = rich_layer()
    before = attributes(ms, coords=False, normals=False)
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    Y = pysmooth.filter(L, V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=10))
    write_signal(ms, Y, "coord", method=method)
    assert by_function(ms, ("x", "y", "z")) == (method == "function")
    after = attributes(ms, coords=False, normals=False)
    assert after == before  # id, layer count, label, colours, quality, texcoords, selection, ...
    got = ms.current_mesh().vertex_matrix()
    assert bits(got) == bits(Y)  # the array path's result, bit for bit
    assert np.abs(Y - V).max() > 1e-4  # it did move
    N, FN = meshlab_normals(Y, F)
    assert bits(ms.current_mesh().vertex_normal_matrix()) == bits(N)
    assert bits(ms.current_mesh().face_normal_matrix()) == bits(FN)


def test_fast_and_function_paths_leave_identical_layers():
    layers = []
    for method in ("auto", "function"):
        ms, V, F = rich_layer()
        Y = V * 1.25 + np.array([0.3, -0.1, 0.02])  # coordinates cross zero and move by a lot
        write_signal(ms, Y, "coord", method=method)
        layers.append(attributes(ms))
    assert layers[0] == layers[1]


def test_coords_hard_values_bit_exact():
    """Values the morph cannot reach in one pass (subnormals, zero crossings)
    or at all (-0.0) still arrive bit for bit."""
    ms, V, F = load_sample("cow.obj")
    rng = np.random.default_rng(0)
    Y = V + rng.normal(scale=0.3, size=V.shape)
    Y[:10] = 0.0
    Y[10:20] = 5e-324
    Y[20:30, 0] = -V[20:30, 0]
    Y[30:40] = V[30:40]
    Y[40:50] = 1e-300 * rng.normal(size=(10, 3))
    for with_negative_zero in (False, True):
        if with_negative_zero:
            Y[50:55] = -0.0
        write_signal(ms, Y, "coord")
        assert bits(ms.current_mesh().vertex_matrix()) == bits(Y)
        assert ms.mesh_number() == 1 and ms.current_mesh_id() == 0
        assert by_function(ms, ("x", "y", "z")) == with_negative_zero


def test_polyline_coords_written():
    t = np.linspace(0, 2 * np.pi, 40)
    P = np.c_[np.cos(t), np.sin(t), 0.1 * t]
    E = np.c_[np.arange(39), np.arange(1, 40)].astype(np.int32)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(P, edge_matrix=E))
    Y = P[::-1].copy()
    write_signal(ms, Y, "coord")
    assert bits(ms.current_mesh().vertex_matrix()) == bits(Y)
    assert np.array_equal(ms.current_mesh().edge_matrix(), E)


@pytest.mark.parametrize("method", ["auto", "function"])
def test_colors_exact_and_other_attributes_kept(method):
    ms, V, F = rich_layer()
    before = attributes(ms, colors=False)
    C = np.random.default_rng(1).random((len(V), 4))
    write_signal(ms, C, "color", method=method)
    assert by_function(ms, ("r", "g", "b", "a")) == (method == "function")
    assert attributes(ms, colors=False) == before
    got = ms.current_mesh().vertex_color_matrix()
    assert np.array_equal(np.rint(got * 255), np.rint(C * 255))


def test_colors_exact_where_vertices_share_a_position():
    """Two vertices at one position: a transfer by position cannot tell them
    apart, so the result must still be each vertex's own colour."""
    ms = pymeshlab.MeshSet()
    ms.create_sphere(subdiv=2)
    m = ms.current_mesh()
    V, F = m.vertex_matrix(), m.face_matrix()
    V2 = np.vstack([V, V[:5]])  # five duplicated positions (unreferenced copies)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(V2, F, v_color_matrix=np.ones((len(V2), 4))))
    c = np.zeros((len(V2), 4))
    c[:, 3] = 1.0
    c[len(V) :, 0] = 1.0  # the copies red, the originals black
    write_signal(ms, c, "color")
    assert by_function(ms, ("r", "g", "b", "a"))  # the transfer could not be exact
    got = np.rint(ms.current_mesh().vertex_color_matrix() * 255)
    assert np.array_equal(got, np.rint(c * 255))
    assert bits(ms.current_mesh().vertex_matrix()) == bits(V2)
    assert ms.mesh_number() == 1


def test_quality_exact_and_other_attributes_kept():
    ms, V, F = rich_layer()
    before = attributes(ms)
    before.pop("v_scalar")
    q = np.random.default_rng(2).normal(size=len(V))
    q[:3] = [-0.0, 5e-324, 1e300]
    write_signal(ms, q, "scalar")
    after = attributes(ms)
    assert bits(ms.current_mesh().vertex_scalar_array()) == bits(q)
    after.pop("v_scalar")
    assert after == before


def test_bad_method_refused():
    ms, V, _ = load_sample("cube.obj")
    with pytest.raises(ValueError, match="method"):
        write_signal(ms, V, "coord", method="fast")
