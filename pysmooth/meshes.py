"""Mesh helpers shared by the command line, the demo and the reports:
finding pymeshlab's sample meshes, loading meshes as numpy arrays and
simple geometric measures."""
import os

import numpy as np


def sample_mesh_path(name="bunny.obj"):
    """Path of a mesh shipped with pymeshlab (tests/sample_meshes)."""
    import pymeshlab

    path = os.path.join(os.path.dirname(pymeshlab.__file__), "tests", "sample_meshes", name)
    if not os.path.exists(path):
        raise FileNotFoundError(f"pymeshlab's sample mesh {name!r} is not installed ({path})")
    return path


def load_mesh(path):
    """(MeshSet, vertices (n, 3), faces (m, 3)) of a mesh file pymeshlab reads."""
    import pymeshlab

    if not os.path.isfile(path):
        raise FileNotFoundError(f"no such mesh file: {path}")
    ms = pymeshlab.MeshSet()
    try:
        ms.load_new_mesh(path)
    except pymeshlab.PyMeshLabException as exc:
        raise ValueError(f"cannot read mesh {path}: {exc}") from exc
    m = ms.current_mesh()
    return ms, m.vertex_matrix().copy(), m.face_matrix().copy()


def bbox_diagonal(V):
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def signed_volume(V, F):
    """Volume enclosed by a triangle mesh (divergence theorem); meaningful
    for closed, consistently oriented meshes, a proxy otherwise."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def surface_area(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())
