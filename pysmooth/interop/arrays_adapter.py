"""A plain ``(V, F)`` tuple: vertices (n, 3) and faces as
``Laplacian.from_mesh`` takes them.  ``rebuild`` returns ``(V_new, F)``
with a copy of F and V_new as it is (float64 from ``pysmooth.filter``):
the array path, unchanged."""

import copy

import numpy as np

from .base import MeshArrays, new_coordinates

NAME = "a (V, F) tuple"


def accepts(obj):
    return isinstance(obj, tuple) and len(obj) == 2


def to_arrays(mesh):
    V, F = mesh
    V = np.asarray(V)
    n = V.shape[0] if V.ndim else 0

    def rebuild(V_new):
        faces = F.copy() if isinstance(F, np.ndarray) else copy.deepcopy(F)
        return (new_coordinates(V_new, n, "mesh"), faces)

    return MeshArrays(V, F, rebuild)
