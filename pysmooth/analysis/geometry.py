"""Simple measures of a triangle mesh used to report results: size, volume
and area."""

import numpy as np


def bbox_diagonal(V):
    """Length of the diagonal of the axis-aligned bounding box of V."""
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def signed_volume(V, F):
    """Volume enclosed by a triangle mesh (divergence theorem); meaningful
    for closed, consistently oriented meshes, a proxy otherwise."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def surface_area(V, F):
    """Total area of a triangle mesh."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum())
