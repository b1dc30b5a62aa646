"""``trimesh.Trimesh``: ``vertices`` (n, 3) float64 and ``faces`` (m, 3).

``rebuild`` works on ``mesh.copy()`` (vertices, faces, visuals such as
colours and texture coordinates, ``vertex_attributes``,
``face_attributes`` and ``metadata``, all deep copies, cache emptied) and
assigns the new vertices, so that trimesh recomputes every derived
quantity (vertex and face normals, bounds, ...) from them when asked.
The faces are never re-processed (no merging of vertices)."""

import numpy as np

from .base import MeshArrays, instance_of, new_coordinates, read_only

NAME = "trimesh.Trimesh"


def accepts(obj):
    return instance_of(obj, "trimesh", "Trimesh")


def to_arrays(mesh):
    V = read_only(mesh.vertices)
    F = read_only(mesh.faces)
    n = V.shape[0]

    def rebuild(V_new):
        V_new = new_coordinates(V_new, n, NAME)
        new = mesh.copy()
        new.vertices = np.array(V_new, dtype=np.float64)  # trimesh keeps float64
        return new

    return MeshArrays(V, F, rebuild)
