"""Cardinal B-spline interpolation as an inverse filter (Gross & Kleiner,
*Wiener Splines*, sections 2-3), on curves, surfaces, volumes and images.

A spline of degree ``n`` on unit-spaced knots is
``s(u) = sum_i c_i beta^n(u - i)`` with the centred B-spline ``beta^n``;
knot ``i`` sits at parameter ``u = i``.  ``interpolate`` turns samples
``f_i`` into coefficients ``c_i`` with ``s(i) = f_i`` by inverting the
B-spline filter, either in Fourier space (``method="fft"``, eqs. 19-24, any
length, no zero padding) or by the O(N) recursive causal / anti-causal
filter of the poles of its symbol (``method="recursive"``).

Boundaries (per axis, or one for all axes):

``"periodic"``  the data repeat with period N (closed curves; scipy's
                ``mode="grid-wrap"``).
``"mirror"``    whole-sample symmetric extension ``f_{-i} = f_i`` (scipy's
                ``mode="mirror"``).
``"open"``      the paper's open curve: periodic interpolation of the data
                with the end points repeated ``end_multiplicity`` times, the
                spline being used on ``[0, N-1]`` only.  ``end_multiplicity``
                2 or 3 damps the end oscillations (Figs. 5, 6).  The
                coefficient array is ``2 (end_multiplicity - 1)`` longer than
                the data along such an axis; pass the same
                ``end_multiplicity`` to ``evaluate`` / ``resample``.

Spline axes are the first ``len(axes)`` axes for evaluation; trailing axes
are channels (coordinates, colours).
"""

import math
from fractions import Fraction

import numpy as np

from .._core import check, dptr, ffi, lib
from .args import (
    BOUNDARIES,
    axes_of,
    boundary_rules,
    end_multiplicity_of,
    real_array,
    spline_degree,
)
from .fft import plan as _fft_plan

__all__ = [
    "BOUNDARIES",
    "samples",
    "symbol",
    "condition_number",
    "poles",
    "interpolate",
    "evaluate",
    "evaluate_grid",
    "resample",
    "knot_values",
]

METHODS = ("fft", "recursive")
_CODE = {"periodic": lib.PS_SPLINE_PERIODIC, "mirror": lib.PS_SPLINE_MIRROR}


def _split(shape, axis):
    return math.prod(shape[:axis]), shape[axis], math.prod(shape[axis + 1 :])


# ---------------------------------------------------------------- the symbol


def samples(degree):
    """Exact samples ``beta^n(k)``, ``k = 0 .. degree//2``, as Fractions."""
    degree = spline_degree(degree)
    num = ffi.new("int64_t[]", degree // 2 + 1)
    den = ffi.new("int64_t *")
    check(lib.ps_bspline_samples(degree, num, den), "samples")
    return [Fraction(int(num[k]), int(den[0])) for k in range(degree // 2 + 1)]


def symbol(degree, f):
    """The symbol ``Phi_D(f) = beta(0) + 2 sum_k beta(k) cos(2 pi k f)``
    (eq. 17) at frequencies ``f`` (cycles per knot, any shape)."""
    degree = spline_degree(degree)
    f = np.ascontiguousarray(f, dtype=np.float64)
    out = np.empty_like(f)
    check(lib.ps_bspline_symbol(degree, f.size, dptr(f), dptr(out)), "symbol")
    return out


def condition_number(degree, exact=False):
    """Condition number of the periodic interpolation matrix B (Table 1):
    ``Phi_D(0) / Phi_D(1/2)``.  ``exact=True`` gives a Fraction."""
    s = samples(degree)
    low = s[0] + 2 * sum((-1) ** k * s[k] for k in range(1, len(s)))
    kappa = (s[0] + 2 * sum(s[1:])) / low
    return kappa if exact else float(kappa)


def poles(degree):
    """The ``degree//2`` poles of the inverse filter in (-1, 0)."""
    degree = spline_degree(degree)
    z = ffi.new("double[]", max(degree // 2, 1))
    np_ = ffi.new("int *")
    check(lib.ps_bspline_poles(degree, z, np_), "poles")
    return np.array([z[k] for k in range(np_[0])])


# -------------------------------------------------------------- prefilters


def _prefilter_axis(a, axis, degree, rule, method):
    """In place on C-contiguous a, rule in ("periodic", "mirror")."""
    outer, n, inner = _split(a.shape, axis)
    if n < degree + 1:
        raise ValueError(
            f"axis {axis} has {n} samples, too short for degree {degree} (needs at least {degree + 1})"
        )
    if method == "recursive" or degree == 1:
        check(lib.ps_bspline_prefilter(degree, _CODE[rule], outer, n, inner, dptr(a)), "interpolate")
        return a
    if rule == "mirror":
        # whole-sample symmetric extension to period 2n - 2, periodic, crop
        if n == 1:
            return a
        ext = np.concatenate([a, np.flip(np.take(a, np.arange(1, n - 1), axis=axis), axis)], axis=axis)
        ext = np.ascontiguousarray(ext)
        _prefilter_axis(ext, axis, degree, "periodic", "fft")
        a[...] = np.take(ext, np.arange(n), axis=axis)
        return a
    p = _fft_plan(n, real=True)
    ws = int(lib.ps_bspline_prefilter_fft_work_size(p.ptr))  # bytes
    w = np.empty(max(-(-ws // 8), 1))
    check(lib.ps_bspline_prefilter_fft(p.ptr, degree, outer, inner, dptr(a), dptr(w), ws), "interpolate")
    return a


def _pad_open(a, axis, m):
    if m == 1:
        return a
    n = a.shape[axis]
    first = np.take(a, [0] * (m - 1), axis=axis)
    last = np.take(a, [n - 1] * (m - 1), axis=axis)
    return np.ascontiguousarray(np.concatenate([first, a, last], axis=axis))


def interpolate(data, *, degree=3, boundary="periodic", end_multiplicity=1, axes=None, method="fft"):
    """Coefficients (control points) of the interpolating cardinal spline.

    data : array; the spline runs along ``axes`` (default: all axes), the
        other axes are independent channels.
    degree : 1 .. 15.
    boundary : "periodic", "mirror" or "open", or one per axis.
    end_multiplicity : for "open" axes, how often each end point is taken.
    method : "fft" (Fourier route of section 3.3) or "recursive" (O(N)).

    Returns an array of the shape of ``data``, except that "open" axes grow by
    ``2 (end_multiplicity - 1)``.  Each axis needs at least ``degree + 1``
    samples.
    """
    degree = spline_degree(degree)
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; accepted: {', '.join(METHODS)}")
    m = end_multiplicity_of(end_multiplicity)
    a = real_array(data, check_finite=False)  # the C kernels check (PS_ENONFINITE)
    axes = axes_of(a.ndim, axes)
    rules = boundary_rules(boundary, len(axes))
    for ax, rule in zip(axes, rules):
        if a.shape[ax] < degree + 1:
            raise ValueError(
                f"axis {ax} has {a.shape[ax]} samples, too short for degree "
                f"{degree} (needs at least {degree + 1})"
            )
        if rule == "open":
            a = _pad_open(a, ax, m)
            rule = "periodic"
        _prefilter_axis(a, ax, degree, rule, method)
    return a


# --------------------------------------------------------------- evaluation


def _eval_rules(coeffs_shape, ndim, degree, boundary, end_multiplicity):
    rules = boundary_rules(boundary, ndim)
    m = end_multiplicity_of(end_multiplicity)
    shifts, codes = [], []
    for d, rule in enumerate(rules):
        n = coeffs_shape[d]
        if rule == "open":
            if n - 2 * (m - 1) < degree + 1:
                raise ValueError(
                    f"axis {d}: {n} coefficients are too few for an open "
                    f"spline of degree {degree} with end_multiplicity {m}"
                )
            shifts.append(float(m - 1))
            codes.append(lib.PS_SPLINE_PERIODIC)
        else:
            if n < degree + 1:
                raise ValueError(
                    f"axis {d} has {n} coefficients, too short for degree "
                    f"{degree} (needs at least {degree + 1})"
                )
            shifts.append(0.0)
            codes.append(_CODE[rule])
    return rules, shifts, codes


def evaluate(coeffs, params, *, degree=3, boundary="periodic", end_multiplicity=1):
    """The spline at scattered parameters.

    coeffs : (N_0, .., N_{d-1}, *channels) coefficients from ``interpolate``
        (spline axes first).
    params : (npts, d) parameters (knot i at u = i), or (npts,) for d = 1.
    Returns (npts, *channels).  Parameters outside the knot range follow the
    boundary rule (periodic wrap or mirror).
    """
    degree = spline_degree(degree)
    c = real_array(coeffs, "coeffs")
    u = np.array(params, dtype=np.float64)
    if u.ndim == 1 and c.ndim >= 1:
        u = u[:, None]
    if u.ndim != 2:
        raise ValueError(f"params must be (npts, ndim) or (npts,), got shape {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ValueError("params contain NaN or infinite values")
    ndim = u.shape[1]
    if not 1 <= ndim <= min(4, c.ndim):
        raise ValueError(
            f"params give {ndim} coordinates per point; coeffs have {c.ndim} "
            "axes (1 to 4 spline axes are supported)"
        )
    _, shifts, codes = _eval_rules(c.shape, ndim, degree, boundary, end_multiplicity)
    u = np.ascontiguousarray(u + np.array(shifts))
    chan = c.shape[ndim:]
    nchan = math.prod(chan)
    out = np.empty((u.shape[0], nchan))
    shape = ffi.new("int64_t[]", list(c.shape[:ndim]))
    bcodes = ffi.new("int[]", codes)
    check(
        lib.ps_bspline_evaluate(degree, bcodes, ndim, shape, nchan, dptr(c), u.shape[0], dptr(u), dptr(out)),
        "evaluate",
    )
    return out.reshape((u.shape[0],) + chan)


def evaluate_grid(coeffs, grids, *, degree=3, boundary="periodic", end_multiplicity=1):
    """The spline on the tensor grid of 1-D parameter arrays ``grids``
    (one per leading axis of ``coeffs``), by separable passes.  Returns
    ``(len(grids[0]), .., *channels)``."""
    degree = spline_degree(degree)
    c = real_array(coeffs, "coeffs")
    grids = [np.ascontiguousarray(g, dtype=np.float64).ravel() for g in grids]
    ndim = len(grids)
    if not 1 <= ndim <= c.ndim:
        raise ValueError(f"{ndim} parameter grids for coefficients with {c.ndim} axes")
    _, shifts, codes = _eval_rules(c.shape, ndim, degree, boundary, end_multiplicity)
    for d, g in enumerate(grids):
        if not np.all(np.isfinite(g)):
            raise ValueError(f"grid {d} contains NaN or infinite values")
        g = np.ascontiguousarray(g + shifts[d])
        outer, n, inner = _split(c.shape, d)
        shape = list(c.shape)
        shape[d] = g.size
        out = np.empty(shape)
        check(
            lib.ps_bspline_eval_axis(degree, codes[d], outer, n, inner, dptr(c), g.size, dptr(g), dptr(out)),
            "evaluate_grid",
        )
        c = out
    return c


def _data_length(n, rule, m):
    return n - 2 * (m - 1) if rule == "open" else n


def resample(coeffs, shape, *, degree=3, boundary="periodic", end_multiplicity=1):
    """The spline on a dense regular grid of ``shape`` (one size per leading
    spline axis).  Periodic axes are sampled over one period,
    ``u = k N / M``; mirror and open axes over the data range,
    ``u = linspace(0, N - 1, M)`` (both ends included)."""
    c = np.asarray(coeffs)
    shape = tuple(int(s) for s in np.atleast_1d(shape))
    if any(s < 1 for s in shape):
        raise ValueError(f"resample shape must be positive, got {shape}")
    rules = boundary_rules(boundary, len(shape))
    m = end_multiplicity_of(end_multiplicity)
    grids = []
    for d, (size, rule) in enumerate(zip(shape, rules)):
        n = _data_length(c.shape[d], rule, m)
        if rule == "periodic":
            grids.append(np.arange(size) * (n / size))
        else:
            grids.append(np.linspace(0.0, n - 1.0, size))
    return evaluate_grid(c, grids, degree=degree, boundary=rules, end_multiplicity=end_multiplicity)


def knot_values(coeffs, *, degree=3, boundary="periodic", end_multiplicity=1, ndim=None):
    """The spline at its data knots ``0 .. N-1`` along the first ``ndim``
    axes (default: all): the inverse of ``interpolate``."""
    c = np.asarray(coeffs)
    ndim = c.ndim if ndim is None else int(ndim)
    rules = boundary_rules(boundary, ndim)
    m = end_multiplicity_of(end_multiplicity)
    grids = [np.arange(_data_length(c.shape[d], rules[d], m), dtype=float) for d in range(ndim)]
    return evaluate_grid(c, grids, degree=degree, boundary=rules, end_multiplicity=end_multiplicity)
