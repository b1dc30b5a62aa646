"""Signals in and out of pymeshlab layers: per-vertex coordinates, colours
and quality read as numpy arrays and written back exactly, the operator of
a layer, and the vertices a filter must not move.

New values reach MeshLab through per-vertex custom scalar attributes named
``pysmooth_*`` and MeshLab's own per-vertex function filters, which copy
double precision values exactly; those attributes stay on the result layer
(MeshLab does not save them to files unless asked).
"""

import itertools

import numpy as np

from .._core import validate as valid
from ..operator import Laplacian

SIGNALS = ("coord", "color", "scalar")


def read_signal(mesh, signal):
    """A copy of the per-vertex signal of a ``pymeshlab.Mesh``: "coord"
    (n, 3), "color" (n, 4, in [0, 1]) or "scalar" (n,) (quality)."""
    if signal == "coord":
        return mesh.vertex_matrix().copy()
    if signal == "color":
        if not mesh.has_vertex_color():
            raise ValueError("the current mesh has no per-vertex colour (vertex_color_matrix)")
        return mesh.vertex_color_matrix().copy()
    if not mesh.has_vertex_scalar():
        raise ValueError("the current mesh has no per-vertex quality (vertex_scalar_array)")
    return mesh.vertex_scalar_array().copy()


def free_attribute_names(mesh, stems):
    """Custom attribute names not used yet on this mesh (MeshLab refuses to
    add an attribute twice)."""
    for i in itertools.count():
        names = [f"pysmooth_{s}" if i == 0 else f"pysmooth_{s}{i}" for s in stems]
        taken = False
        for name in names:
            try:
                mesh.vertex_custom_scalar_attribute_array(name)
                taken = True
                break
            except Exception:  # pymeshlab raises when the attribute does not exist
                pass
        if not taken:
            return names


def write_signal(ms, Y, signal):
    """Put Y into the current mesh of ms, exactly (double precision for
    coordinates and quality; colours rounded to MeshLab's 8 bits)."""
    mesh = ms.current_mesh()
    if signal == "coord":
        names = free_attribute_names(mesh, ("x", "y", "z"))
        for j, name in enumerate(names):
            mesh.add_vertex_custom_scalar_attribute(np.ascontiguousarray(Y[:, j]), name)
        ms.compute_coord_by_function(x=names[0], y=names[1], z=names[2], onselected=False)
        if ms.current_mesh().face_number():
            ms.compute_normal_per_vertex()
            ms.compute_normal_per_face()
    elif signal == "color":
        c = np.rint(np.clip(Y, 0.0, 1.0) * 255.0)  # MeshLab truncates; give it integers
        names = free_attribute_names(mesh, ("r", "g", "b", "a"))
        for j, name in enumerate(names):
            mesh.add_vertex_custom_scalar_attribute(np.ascontiguousarray(c[:, j]), name)
        ms.compute_color_by_function_per_vertex(
            x=names[0], y=names[1], z=names[2], a=names[3], onselected=False
        )
    else:
        (name,) = free_attribute_names(mesh, ("q",))
        mesh.add_vertex_custom_scalar_attribute(np.ascontiguousarray(Y, dtype=np.float64), name)
        ms.compute_scalar_by_function_per_vertex(q=name, normalize=False, map=False, onselected=False)


# neighbours of each point of a cloud (a layer with neither faces nor edges)
CLOUD_NEIGHBOURS = 16


def mesh_operator(mesh, V, weights, boundary, fixed):
    """The Laplacian of a ``pymeshlab.Mesh``: of its faces, else of its
    edges (polylines; MeshLab's boundary rule then means "graph"), else of
    its points (a cloud: the symmetric ``CLOUD_NEIGHBOURS``-nearest-neighbour
    graph, uniform or Gaussian weights; ``Laplacian.from_points``)."""
    F = mesh.face_matrix()
    if len(F):
        return Laplacian.from_mesh(V, F, weights=weights, boundary=boundary, fixed=fixed)
    E = mesh.edge_matrix()
    if len(E):
        if boundary == "meshlab":
            boundary = "graph"  # MeshLab's rule is about faces; a polyline has none
        return Laplacian.from_edges(len(V), E, weights=weights, vertices=V, boundary=boundary, fixed=fixed)
    if weights not in ("uniform", "gaussian"):
        raise ValueError(
            f'a point cloud has no edges for weights="{weights}": use weights="uniform" or "gaussian"'
        )
    if len(V) < 2:
        raise ValueError("the current layer has fewer than two points: nothing defines neighbours")
    return Laplacian.from_points(V, k=min(CLOUD_NEIGHBOURS, len(V) - 1), weights=weights, fixed=fixed)


def fixed_mask(mesh, n, selected, fixed):
    """Vertices that must not move: the unselected ones when ``selected``,
    and those of ``fixed`` (boolean mask or vertex indices)."""
    mask = np.zeros(n, dtype=bool)
    if selected:
        mask |= ~mesh.vertex_selection_array().astype(bool)
    flags = valid.mask(fixed, n)
    if flags is not None:
        mask |= flags.astype(bool)
    return mask
