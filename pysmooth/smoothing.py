"""Smoothing in one call on another library's mesh object:
``pysmooth.smooth(mesh)`` takes a trimesh, PyVista, Open3D, meshio or
pymeshlab mesh (or a ``(V, F)`` tuple) and returns a new one of the same
type, as the peers' own Taubin calls do.

It is the array path and nothing else, ``filter(Laplacian.from_mesh(V, F,
...), V, design)`` on the object's arrays (``pysmooth.interop``), so its
result is that path's, bit for bit, written back in the object's own
coordinate precision.
"""

import numpy as np

from . import interop
from .apply import filter
from .design import Design, taubin
from .operator import Laplacian

DEFAULT_DESIGN = "taubin(lam=0.5, mu=-0.53, steps=10)"


def smooth(
    mesh,
    design=None,
    *,
    weights="uniform",
    boundary="graph",
    fixed=None,
    progress=None,
    dtype=np.float64,
    kmax=None,
):
    """Smooth the vertex coordinates of a mesh object; returns a new object
    of the same type (the input is never modified).

    mesh : a ``(V, F)`` tuple, ``trimesh.Trimesh``, ``pyvista.PolyData``
        (triangles or any polygons), ``open3d.geometry.TriangleMesh``,
        ``meshio.Mesh`` (triangle, quad and polygon cells) or
        ``pymeshlab.Mesh``.  The result keeps the faces and every other
        attribute of the input (colours, per-vertex and per-face data);
        normals are recomputed where the library keeps them.  What each
        library's copy carries: ``pysmooth.interop``.
    design : a pysmooth design (``taubin``, ``window``, ``lowpass``, ...).
        Default: ``taubin(lam=0.5, mu=-0.53, steps=10)``, 10 lambda|mu pairs
        (20 mat-vecs, pass band k_pb = 1/lam + 1/mu = 0.113), with
        ``boundary="graph"`` and uniform weights.  These are MeshLab's
        defaults (``apply_coord_taubin_smoothing``: lambda 0.5, mu -0.53,
        10 steps; MeshLab's own boundary rule is ``boundary="meshlab"``)
        and Open3D's lambda and mu (``filter_smooth_taubin``, which runs 1
        pair by default); trimesh's ``filter_taubin`` uses lambda 0.5,
        nu 0.5 and 10 single passes, PyVista's ``smooth_taubin`` a windowed
        sinc of 20 iterations with pass band 0.1: a Taubin call of the
        strength users of those libraries expect, not their exact filters.
    weights, boundary, fixed : as in ``Laplacian.from_mesh`` ("uniform",
        "cotangent" or "inverse_length"; "graph", "fixed" or "meshlab"; a
        mask or indices of vertices that must not move).
    progress, dtype : as in ``pysmooth.filter`` (a ``progress(done,
        total)`` callable; float64, or float32 for speed).
    kmax : the spectrum bound the default design is checked against for
        stability (eq. 4.1); None takes the operator's ``L.kmax`` (2 for
        uniform weights; cotangent weights can exceed it, and an unstable
        default then warns).  A given design carries its own
        (``taubin(..., kmax=...)``), so kmax with a design is a TypeError.

    The result equals ``filter(Laplacian.from_mesh(V, F, weights=...,
    boundary=..., fixed=...), V, design, progress=..., dtype=...)`` on the
    object's coordinates V and faces F bit for bit, stored in the object's
    own precision (float32 points of a PolyData or meshio mesh get the
    float64 result rounded once; a ``(V, F)`` tuple gets it as it is).
    A mesh without faces (a point cloud, a polyline) is a ValueError.

    Examples
    --------
    >>> import numpy as np
    >>> from pysmooth.smoothing import smooth
    >>> V = np.random.default_rng(0).random((4, 3))
    >>> Y, F = smooth((V, np.array([[0, 1, 2], [0, 2, 3]])))
    >>> Y.shape, F.tolist()
    ((4, 3), [[0, 1, 2], [0, 2, 3]])
    """
    if design is not None and not isinstance(design, Design):
        raise TypeError(
            f"design must be a pysmooth design (taubin, window, ...) or None, got {type(design).__name__}"
        )
    if design is not None and kmax is not None:
        raise TypeError(
            "kmax applies to the default design only; a design carries its own: taubin(..., kmax=...)"
        )
    V, F, rebuild = interop.to_arrays(mesh)
    if len(F) == 0:
        raise ValueError(
            f"the {type(mesh).__name__} has no faces (a point cloud or a polyline): nothing defines "
            "the neighbours of its vertices; a graph's Laplacian is Laplacian.from_edges"
        )
    L = Laplacian.from_mesh(V, F, weights=weights, boundary=boundary, fixed=fixed)
    if design is None:
        design = taubin(lam=0.5, mu=-0.53, steps=10, kmax=L.kmax if kmax is None else kmax)
    return rebuild(filter(L, V, design, progress=progress, dtype=dtype))
