"""``meshio.Mesh``: ``points`` and its surface cells ("triangle", "quad"
and "polygon" blocks, in order; a mix of sizes gives polygon lists).

Other cells (lines, vertices, volume cells) are carried over but join no
vertices in the Laplacian; a mesh without surface cells is refused.
Points of a 2-D mesh ((n, 2)) are smoothed in their plane (a zero third
coordinate, which stays zero).  ``rebuild`` deep-copies the mesh (cells,
``point_data``, ``cell_data``, ``field_data``, point and cell sets,
``info``) and writes the new points in the mesh's own precision.  meshio
computes no normals: arrays in ``point_data`` are carried as they are,
including normals read from a file, which then describe the input."""

import copy

import numpy as np

from .base import MeshArrays, float_dtype, instance_of, new_coordinates, read_only
from .faces import from_blocks

NAME = "meshio.Mesh"
SURFACE_CELLS = ("triangle", "quad", "polygon")


def accepts(obj):
    return instance_of(obj, "meshio", "Mesh")


def to_arrays(mesh):
    points = np.asarray(mesh.points)
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise ValueError(f"meshio.Mesh points must have shape (n, 2) or (n, 3), got {points.shape}")
    n, dim = points.shape
    blocks = [block.data for block in mesh.cells if block.type in SURFACE_CELLS]
    if not blocks:
        kinds = sorted({block.type for block in mesh.cells}) or ["none"]
        raise ValueError(
            f"this meshio.Mesh has no surface cells ({', '.join(SURFACE_CELLS)}), only "
            f"{', '.join(kinds)}: nothing defines the neighbours of a surface"
        )
    V = read_only(points if dim == 3 else np.column_stack([points, np.zeros(n, dtype=points.dtype)]))
    dtype = float_dtype(points.dtype)

    def rebuild(V_new):
        V_new = new_coordinates(V_new, n, NAME)
        new = copy.deepcopy(mesh)
        new.points = np.array(V_new[:, :dim], dtype=dtype)
        return new

    return MeshArrays(V, from_blocks(blocks), rebuild)
