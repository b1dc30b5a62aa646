"""Mesh objects of other libraries in and out of pysmooth's arrays.

``to_arrays(mesh)`` returns ``MeshArrays(vertices, faces, rebuild)``
(unpacks as ``V, F, rebuild``) for any of

- a ``(V, F)`` tuple (``arrays_adapter``),
- ``trimesh.Trimesh`` (``trimesh_adapter``),
- ``pyvista.PolyData``: triangles, quads or any mix of polygons, from its
  padded ``faces`` array (``pyvista_adapter``),
- ``open3d.geometry.TriangleMesh`` (``open3d_adapter``),
- ``meshio.Mesh``: its triangle, quad and polygon cells
  (``meshio_adapter``),
- ``pymeshlab.Mesh`` (``pymeshlab_adapter``);

``rebuild(V_new)`` returns a new object of the input's type with the new
coordinates and every other attribute carried over (each adapter's
docstring says what exactly, and how normals are recomputed); the input is
never modified.  ``pysmooth.smooth`` and ``Laplacian.from_mesh(mesh)`` go
through these adapters.

Objects are recognised by their class names, so nothing here imports any of
these libraries, and none of them is a requirement of pysmooth: an adapter
touches a library only through the object it is handed.  This package
imports no other part of pysmooth, so every layer may use it.
"""

from . import (
    arrays_adapter,
    meshio_adapter,
    open3d_adapter,
    pymeshlab_adapter,
    pyvista_adapter,
    trimesh_adapter,
)
from .base import MeshArrays, instance_of
from .faces import is_padded, unpad

# tried in this order; each module has NAME, accepts(obj) and to_arrays(obj)
ADAPTERS = (
    arrays_adapter,
    trimesh_adapter,
    pyvista_adapter,
    open3d_adapter,
    meshio_adapter,
    pymeshlab_adapter,
)
SUPPORTED = ", ".join(a.NAME for a in ADAPTERS[:-1]) + " or " + ADAPTERS[-1].NAME

__all__ = [
    "ADAPTERS",
    "SUPPORTED",
    "MeshArrays",
    "adapter_for",
    "instance_of",
    "is_mesh_object",
    "mesh_arrays",
    "to_arrays",
    "unpad",
]


def adapter_for(mesh):
    """The adapter module for ``mesh``, or None."""
    for adapter in ADAPTERS:
        if adapter.accepts(mesh):
            return adapter
    return None


def is_mesh_object(obj):
    """Whether obj is one of the supported mesh objects (not a tuple)."""
    adapter = adapter_for(obj)
    return adapter is not None and adapter is not arrays_adapter


def to_arrays(mesh):
    """``MeshArrays(vertices, faces, rebuild)`` of a supported mesh object
    (see the module docstring); TypeError for anything else."""
    adapter = adapter_for(mesh)
    if adapter is None:
        cls = type(mesh)
        hint = " (a lone array: pass the tuple (V, F))" if hasattr(mesh, "shape") else ""
        raise TypeError(
            f"cannot read a mesh from {cls.__module__}.{cls.__qualname__}{hint}; expected {SUPPORTED}"
        )
    return adapter.to_arrays(mesh)


def mesh_arrays(vertices, faces):
    """The ``(vertices, faces)`` arrays ``Laplacian.from_mesh`` works on,
    from its first two arguments: ``(V, F)`` as they are, a mesh object or
    a ``(V, F)`` tuple alone (faces None), and a flat VTK / PyVista padded
    face array ``[n0, i.., n1, j.., ...]`` unpadded."""
    if faces is None:
        adapter = adapter_for(vertices)
        if adapter is None:
            raise TypeError(
                "Laplacian.from_mesh needs faces: from_mesh(V, F), or a mesh object alone "
                f"({SUPPORTED}); got {type(vertices).__name__} and no faces"
            )
        vertices, faces = adapter.to_arrays(vertices)[:2]
    elif is_mesh_object(vertices):
        raise TypeError(
            f"from_mesh got a {type(vertices).__name__} and faces: pass the mesh object alone "
            "(its faces are read from it), or arrays V and F"
        )
    if is_padded(faces):
        try:
            faces = unpad(faces)
        except ValueError as exc:
            raise ValueError(
                f"faces is a flat array of shape {faces.shape}: expected an (m, k) array (triangles: "
                f"(m, 3)), a list of index lists, or a PyVista / VTK padded array [n0, i.., n1, j.., ...] "
                f"(mesh.faces), which this is not: {exc}"
            ) from None
    return vertices, faces
