"""``open3d.geometry.TriangleMesh``: ``vertices`` (n, 3) float64 and
``triangles`` (m, 3).

``rebuild`` copies the mesh with its copy constructor (colours, uvs,
textures, material ids, adjacency) and sets the new vertices.  Normals are
recomputed as Open3D computes them on a fresh mesh: vertex normals (if the
mesh has them) with ``compute_vertex_normals``, which also gives the
triangle normals, else triangle normals (if it has them) with
``compute_triangle_normals``; a mesh without normals gets none."""

import numpy as np

from .base import MeshArrays, instance_of, new_coordinates, read_only

NAME = "open3d.geometry.TriangleMesh"


def accepts(obj):
    return instance_of(obj, "open3d", "TriangleMesh")


def to_arrays(mesh):
    V = read_only(mesh.vertices)
    F = read_only(mesh.triangles)
    n = V.shape[0]

    def rebuild(V_new):
        V_new = new_coordinates(V_new, n, NAME)
        vertex_normals, triangle_normals = mesh.has_vertex_normals(), mesh.has_triangle_normals()
        vectors = type(mesh.vertices)  # Vector3dVector, from the object: nothing to import
        new = type(mesh)(mesh)  # a deep copy
        new.vertices = vectors(np.ascontiguousarray(V_new, dtype=np.float64))
        # without the stale normals, Open3D computes them as on a fresh mesh
        new.vertex_normals, new.triangle_normals = vectors(), vectors()
        if vertex_normals:
            # leaves normalised triangle normals on the way (and
            # compute_triangle_normals would renormalise the vertex normals)
            new.compute_vertex_normals()
            if not triangle_normals:
                new.triangle_normals = vectors()  # none before: none after
        elif triangle_normals:
            new.compute_triangle_normals()
        return new

    return MeshArrays(V, F, rebuild)
