"""Point clouds: the Laplacian of a k-nearest-neighbour or radius graph
(``Laplacian.from_points``).

The graph is symmetric: with ``k``, points i and j are neighbours when
either is among the other's k nearest (so a point can have more than k
neighbours, never fewer unless there are duplicates of it); with
``radius``, when they are at most ``radius`` apart.  Neighbours are found
with ``scipy.spatial.cKDTree``, queries threaded over every core
(``workers=-1``).

Weights, both row-normalised ``W = M^-1 A`` with A symmetric, so that K is
self-adjoint in ``<x, y>_M = x^T M y`` (docs/design.md, "the inner
product"):

- ``"uniform"``: A the adjacency matrix, M the degrees (built in C, like
  ``Laplacian.from_edges``);
- ``"gaussian"``: ``a_ij = exp(-|x_i - x_j|^2 / (2 sigma^2))``, M the row
  sums of A; ``sigma`` defaults to the mean distance of a point to its k
  nearest neighbours (with ``radius``: the mean length of the graph's
  edges).

A point without neighbours (radius graphs; weights that underflow to 0) or
listed in ``fixed`` gets an empty row and stays where it is, bit for bit
(docs/design.md, "Laplacian rows with no neighbours"); isolated points get
mass 1.

The spectrum and k
------------------
Both weightings are non-negative and row-stochastic, so the spectrum of K
lies in [0, 2] and ``kmax = 2`` holds (every design's default interval).
What changes with k is where a given geometric detail sits in it: on a
surface sampled with density rho (points per unit area), a detail of
wavelength ``l`` has the eigenvalue of a plane wave under the neighbour
average, about ``(2 pi / l)^2 E[(u . d)^2] / 2`` for the neighbour offsets
d, i.e. ``k ~ pi k_nn / (2 rho l^2)`` for uniform weights and
``k_nn`` neighbours in a disc of radius ``sqrt(k_nn / (pi rho))``.  So the
pass band ``k_pb`` that keeps details longer than ``l`` grows linearly with
k and falls with the sampling density: doubling k (or halving the density)
doubles it.  Designs tuned on one cloud carry over to another only with
``k / rho`` fixed; ``pysmooth.choose_passband`` finds the band from the
signal's own spectrum either way.
"""

import numbers

import numpy as np

from .._core import validate as valid
from . import build
from .weighted import weighted_operator

WEIGHTS = ("uniform", "gaussian")


def points(x, name="X"):
    """(n, d) float64 C-contiguous, finite, n >= 1, d >= 1."""
    try:
        arr = np.asarray(x)
    except Exception as exc:  # ragged lists and the like
        raise TypeError(f"{name} must be an (n, d) numeric array, got {type(x).__name__}") from exc
    if arr.dtype == object or not (
        np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)
    ):
        raise TypeError(f"{name} must be a real numeric array, got dtype {arr.dtype}")
    if arr.ndim != 2 or arr.shape[1] == 0:
        raise ValueError(f"{name} must have shape (n, d) with d >= 1 (points as rows), got {arr.shape}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name} is empty: the cloud has no points")
    if arr.shape[0] > valid.INT32_MAX:
        raise ValueError(f"{name}: at most {valid.INT32_MAX} points are supported")
    out = np.ascontiguousarray(arr, dtype=np.float64)
    if not np.isfinite(out).all():
        row = int(np.argwhere(~np.isfinite(out))[0][0])
        raise ValueError(f"{name} holds NaN or infinite values (first at point {row})")
    return out


def neighbour_graph(x, *, k=None, radius=None):
    """The neighbour lists of the points x: ``(i, j, mean)``, directed pairs
    whose union is the symmetric graph (j among the k nearest of i, or
    within radius of it; no self pairs; a pair may come in both directions)
    and ``mean`` the mean distance of a point to its k nearest neighbours
    (with radius: the mean pair length; None without pairs)."""
    from scipy.spatial import cKDTree

    n = x.shape[0]
    if (k is None) == (radius is None):
        raise ValueError("give exactly one of k (nearest neighbours) and radius")
    tree = cKDTree(x)
    if k is not None:
        k = valid.count(k, "k", minimum=1)
        if k >= n:
            there = f"there is only {n} point" if n == 1 else f"there are only {n} points"
            raise ValueError(f"k = {k}, but {there}: k must be at most n - 1 = {n - 1}")
        dist, idx = tree.query(x, k=k + 1, workers=-1)
        dist, idx = dist.reshape(n, k + 1), idx.reshape(n, k + 1)
        # drop each point itself; with more than k duplicates of a point it
        # may be missing from its own list: then drop the farthest instead
        keep = idx != np.arange(n)[:, None]
        keep[keep.all(axis=1), -1] = False
        return np.repeat(np.arange(n), k), idx[keep], float(np.mean(dist[keep]))
    r = valid.positive_number(radius, "radius")
    lists = tree.query_ball_point(x, r, workers=-1, return_sorted=False)
    count = np.fromiter((len(p) for p in lists), dtype=np.int64, count=n)
    j = np.fromiter((q for p in lists for q in p), dtype=np.int64, count=int(count.sum()))
    i = np.repeat(np.arange(n), count)
    other = i != j
    i, j = i[other], j[other]
    mean = float(np.mean(np.linalg.norm(x[i] - x[j], axis=1))) if i.size else None
    return i, j, mean


def points_operator(X, *, k=None, radius=None, weights="uniform", sigma=None, fixed=None):
    """The CSR arrays of the Laplacian of a point cloud (the arguments of
    ``pysmooth.Laplacian.from_points``)."""
    x = points(X)
    n = x.shape[0]
    valid.choice(weights, "weights", WEIGHTS)
    if sigma is not None:
        if weights != "gaussian":
            raise ValueError('sigma is the width of the Gaussian weights: give it with weights="gaussian"')
        if not isinstance(sigma, numbers.Real):
            raise TypeError(f"sigma must be a positive number, got {type(sigma).__name__}")
        sigma = valid.positive_number(sigma, "sigma")
    if k is not None and radius is not None:
        raise ValueError("give exactly one of k (nearest neighbours) and radius, not both")
    valid.mask(fixed, n)  # checked before the neighbour search
    i, j, mean_knn = neighbour_graph(x, k=k, radius=radius)
    # the C graph builder drops repeated edges: the kNN lists go in as they are
    arrays = build.edges_operator(
        n, np.column_stack([i, j]), weights="uniform", vertices=None, boundary="graph", fixed=fixed
    )
    arrays.boundary_vertices = np.zeros(n, dtype=bool)  # a cloud has no boundary edges
    if weights == "uniform":
        return arrays
    if sigma is None:
        sigma = mean_knn if mean_knn else 1.0
    # Gaussian weights on the same entries: (x_i - x_j)^2 and (x_j - x_i)^2
    # are the same doubles, so A is symmetric bit for bit
    rows = np.repeat(np.arange(n), np.diff(arrays.rowptr))
    gap = np.take(x, rows, axis=0)
    gap -= np.take(x, arrays.col, axis=0)
    gap *= gap
    d2 = gap[:, 0].copy()
    for c in range(1, gap.shape[1]):
        d2 += gap[:, c]
    a = np.exp(d2 * (-0.5 / (sigma * sigma)))
    if np.any(a == 0):
        # weights that underflow: drop those entries (rows may become empty)
        return weighted_operator(
            n, rows, arrays.col, a, empty=None, self_adjoint=arrays.mass is not None,
            weights="gaussian", boundary="graph", boundary_vertices=arrays.boundary_vertices,
        )  # fmt: skip
    rowsum = np.bincount(rows, weights=a, minlength=n)
    arrays.val = a / rowsum[rows]
    arrays.weights = "gaussian"
    arrays.trusted = False  # values computed here: let Laplacian check them in C
    if arrays.mass is not None:
        arrays.mass = np.where(np.diff(arrays.rowptr) > 0, rowsum, 1.0)
    return arrays


__all__ = ["WEIGHTS", "neighbour_graph", "points", "points_operator"]
