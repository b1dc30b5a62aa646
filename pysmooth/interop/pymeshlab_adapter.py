"""``pymeshlab.Mesh``: ``vertex_matrix()`` (n, 3) float64 and
``face_matrix()`` (m, 3) (MeshLab keeps triangles; polygons are
triangulated with faux edges, and the Laplacian uses the triangles, as
MeshLab's own smoothing filters do).

``rebuild`` constructs a new ``pymeshlab.Mesh`` from the new coordinates,
the faces and edges and the per-vertex and per-face data the constructor
takes: quality (scalar), colours, vertex and wedge texture coordinates;
the label is kept.  MeshLab computes the normals of the new mesh.  The
constructor cannot take custom attributes, texture images or selections,
and pymeshlab cannot list custom attributes: these are not carried over
(a ``pymeshlab.MeshSet`` keeps them all: use the filters of
``pysmooth.meshlab`` there)."""

from .base import MeshArrays, instance_of, new_coordinates

NAME = "pymeshlab.Mesh"


def accepts(obj):
    return instance_of(obj, "pymeshlab", "Mesh")


def to_arrays(mesh):
    V = mesh.vertex_matrix()  # a copy, float64
    V.flags.writeable = False
    F = mesh.face_matrix()
    n = V.shape[0]

    def rebuild(V_new):
        V_new = new_coordinates(V_new, n, NAME)
        data = {"vertex_matrix": V_new, "face_matrix": mesh.face_matrix(), "edge_matrix": mesh.edge_matrix()}
        if mesh.has_vertex_scalar():
            data["v_scalar_array"] = mesh.vertex_scalar_array()
        if mesh.has_face_scalar():
            data["f_scalar_array"] = mesh.face_scalar_array()
        if mesh.has_vertex_color():
            data["v_color_matrix"] = mesh.vertex_color_matrix()
        if mesh.has_face_color():
            data["f_color_matrix"] = mesh.face_color_matrix()
        if mesh.has_vertex_tex_coord():
            data["v_tex_coords_matrix"] = mesh.vertex_tex_coord_matrix()
        if mesh.has_wedge_tex_coord():
            data["w_tex_coords_matrix"] = mesh.wedge_tex_coord_matrix()
        new = type(mesh)(**data)  # computes the normals
        new.set_label(mesh.label())
        return new

    return MeshArrays(V, F, rebuild)
