"""Argument checks shared by the grid modules (splines, Wiener fitting):
degrees, real arrays, axes and boundary rules."""

import numpy as np

from .._core import lib

BOUNDARIES = ("periodic", "mirror", "open")
MAX_DEGREE = int(lib.PS_BSPLINE_MAX_DEGREE)


def spline_degree(degree):
    if isinstance(degree, bool) or not isinstance(degree, (int, np.integer)):
        raise TypeError(f"degree must be an integer, got {degree!r}")
    if not 1 <= degree <= MAX_DEGREE:
        raise ValueError(f"degree must be in 1..{MAX_DEGREE}, got {degree}")
    return int(degree)


def real_array(data, what="data", check_finite=True):
    if np.iscomplexobj(data):
        raise TypeError(f"{what} must be real (float) values, got complex")
    a = np.array(data, dtype=np.float64, order="C", copy=True)
    if a.size == 0 or a.ndim == 0:
        raise ValueError(f"{what} is empty (shape {a.shape}); need at least one sample per axis")
    if check_finite and not np.all(np.isfinite(a)):
        raise ValueError(f"{what} contains NaN or infinite values")
    return a


def axes_of(ndim, axes):
    if axes is None:
        return tuple(range(ndim))
    if isinstance(axes, (int, np.integer)):
        axes = (axes,)
    out = []
    for ax in axes:
        if not -ndim <= ax < ndim:
            raise ValueError(f"axis {ax} is out of range for an array with {ndim} dimensions")
        out.append(int(ax) % ndim)
    if len(set(out)) != len(out):
        raise ValueError(f"axes {tuple(axes)} repeat an axis")
    return tuple(out)


def boundary_rules(boundary, count):
    if isinstance(boundary, str):
        boundary = (boundary,) * count
    boundary = tuple(boundary)
    if len(boundary) != count:
        raise ValueError(f"boundary gives {len(boundary)} rules for {count} axes")
    for b in boundary:
        if b not in BOUNDARIES:
            raise ValueError(f"unknown boundary {b!r}; accepted: {', '.join(BOUNDARIES)}")
    return boundary


def end_multiplicity_of(end_multiplicity):
    if (
        isinstance(end_multiplicity, bool)
        or not isinstance(end_multiplicity, (int, np.integer))
        or end_multiplicity < 1
    ):
        raise ValueError(f"end_multiplicity must be an integer >= 1, got {end_multiplicity!r}")
    return int(end_multiplicity)
