"""What every adapter gives: the arrays of a mesh object and a way back.

``MeshArrays(vertices, faces, rebuild)`` unpacks as ``V, F, rebuild``;
``rebuild(V_new)`` returns a new object of the input's type with the new
coordinates and every other attribute carried over.  Objects are recognised
by the names of their classes (``instance_of``), so recognising one imports
nothing: a library is touched only when its own object is handed over, and
none of them is a requirement of pysmooth.
"""

from typing import Any, Callable, NamedTuple

import numpy as np


class MeshArrays(NamedTuple):
    """The arrays of a mesh object and the way back to one.

    vertices : (n, 3) float array, read-only (a view of the object's own
        coordinates where the library allows one: never write to it).
    faces : (m, k) integer array, or a list of index arrays for a mix of
        polygon sizes: what ``Laplacian.from_mesh`` takes.
    rebuild : ``rebuild(V_new)`` -> a new object of the input's type whose
        coordinates are V_new (n, 3) and whose other attributes (faces,
        colours, per-vertex and per-face data) are copies of the input's;
        normals are recomputed where the library keeps them.  The input
        object is never modified.
    """

    vertices: np.ndarray
    faces: Any
    rebuild: Callable[[np.ndarray], Any]


def instance_of(obj, library, classname):
    """Whether obj is an instance of ``library``'s class ``classname`` (or
    of a subclass), decided from the class names alone: nothing is imported,
    so asking about a library that is not installed costs nothing."""
    for cls in type(obj).__mro__:
        if cls.__name__ == classname and cls.__module__.split(".")[0] == library:
            return True
    return False


def read_only(a):
    """A read-only view of a (the owner's array stays writeable)."""
    view = np.asarray(a).view()
    view.flags.writeable = False
    return view


def new_coordinates(V_new, n, what):
    """V_new checked as the (n, 3) coordinates of ``what`` (a float64 array,
    the caller's own when it already is one: it is only read)."""
    arr = np.asarray(V_new)
    if arr.shape != (n, 3):
        raise ValueError(f"new coordinates of the {what} must have shape ({n}, 3), got {arr.shape}")
    if not np.issubdtype(arr.dtype, np.floating):
        raise TypeError(f"new coordinates must be a float array, got dtype {arr.dtype}")
    return arr


def float_dtype(dtype):
    """The dtype coordinates are written back in: the object's own when it
    is a float type, else float64."""
    dtype = np.dtype(dtype)
    return dtype if np.issubdtype(dtype, np.floating) else np.dtype(np.float64)
