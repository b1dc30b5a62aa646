"""Windowed Chebyshev designs (paper section 5, eqs. 5.1-5.4): low-pass,
band-pass and high-pass filters from the windowed Fourier series of the
ideal low-pass in the angle ``theta = arccos(1 - 2 k / kmax)``."""

import numpy as np

from .._core import validate as check
from .base import ChebyshevDesign, chebyshev_values


class WindowDesign(ChebyshevDesign):
    """A windowed low-pass design: a ``ChebyshevDesign`` that keeps the
    ``window`` it was made with and the cut-off shift ``sigma`` of eq. (5.4)
    (solved, when ``sigma="auto"`` was asked for)."""

    def __init__(self, coeffs, *, kmax, power, k_pb, window, sigma, name):
        super().__init__(coeffs, kmax=kmax, power=power, k_pb=k_pb, name=name)
        self.window = window
        self.sigma = float(sigma)


WINDOWS = ("rectangular", "hanning", "hamming", "blackman")
# sigma="auto" solves f(k_pb) = 1 by root finding on the series, which takes
# seconds at this order and minutes beyond; such designs are refused early.
MAX_AUTO_DEGREE = 65536


def window_weights(window, degree):
    """The window w_0..w_N of eq. (5.3)."""
    check.choice(window, "window", WINDOWS)
    n = np.arange(degree + 1, dtype=np.float64)
    x = n * np.pi / (degree + 1)
    if window == "rectangular":
        return np.ones_like(n)
    if window == "hanning":
        return 0.5 + 0.5 * np.cos(x)
    if window == "hamming":
        return 0.54 + 0.46 * np.cos(x)
    return 0.42 + 0.5 * np.cos(x) + 0.08 * np.cos(2 * x)


def _theta(k_pb, kmax):
    # k = kmax (1 - cos theta) / 2  <=>  t = cos theta = 1 - 2 k / kmax
    return float(np.arccos(1.0 - 2.0 * k_pb / kmax))


def _window_coeffs(theta, w):
    """Windowed Fourier coefficients of the ideal low-pass (eq. 5.2/5.4)."""
    n = np.arange(1, w.size)
    c = np.empty(w.size)
    c[0] = theta / np.pi
    c[1:] = 2.0 * np.sin(n * theta) / (n * np.pi)
    return w * c


def _solve_sigma(theta_pb, w, normalize):
    """sigma > 0 with f(k_pb) = 1 (eq. 5.4), normalised or not: the first
    root of g(sigma) = f(t_pb) - target, bracketed on a grid, then refined."""
    from scipy.optimize import brentq

    t_pb = np.cos(theta_pb)

    def g(sigma):
        c = _window_coeffs(theta_pb + sigma, w)
        target = c.sum() if normalize else 1.0
        return chebyshev_values(c, t_pb) - target

    grid = np.linspace(0.0, np.pi - theta_pb, 2049)
    if g(grid[0]) >= 0:
        return 0.0
    # the bracket: g on the whole grid at once (T_n(cos a) = cos(n a)), in
    # blocks of rows; only its sign is used, and g itself checks the bracket
    n = np.arange(1, w.size)
    cos_n = np.cos(n * theta_pb)
    vals = np.empty(grid.size)
    for lo in range(0, grid.size, 256):
        th = theta_pb + grid[lo : lo + 256, None]
        c_n = w[1:] * 2.0 * np.sin(n * th) / (n * np.pi)
        c_0 = w[0] * th[:, 0] / np.pi
        f_pb = c_0 + c_n @ cos_n
        vals[lo : lo + 256] = f_pb - ((c_0 + c_n.sum(axis=1)) if normalize else 1.0)
    crossing = np.nonzero(vals >= 0)[0]
    crossing = crossing[crossing > 0]
    if crossing.size and not (g(grid[crossing[0] - 1]) < 0 <= g(grid[crossing[0]])):
        crossing = np.nonzero([g(x) >= 0 for x in grid])[0]  # rounding near a root: exact scan
    if crossing.size == 0:
        raise ValueError("sigma='auto' found no sigma with f(k_pb) = 1; give sigma as a number")
    i = crossing[0]
    return float(brentq(g, grid[i - 1], grid[i], xtol=1e-15, rtol=4 * np.finfo(float).eps))


def _interval(interval, kmax):
    check.choice(interval, "interval", ("spectrum", "paper"))
    if interval == "paper":
        return 4.0
    return check.positive_number(kmax, "kmax")


def window(
    *, k_pb, degree, window="hamming", sigma="auto", power=1, interval="spectrum", kmax=2.0, normalize=True
):
    """A windowed Fourier-series low-pass design (section 5, eqs. 5.1-5.4).

    k_pb : pass-band frequency, in ``(0, kmax]``.
    degree : N, the order of the Chebyshev series (``power * N`` mat-vecs);
        at most ``MAX_AUTO_DEGREE`` (65536) with ``sigma="auto"``.
    window : "rectangular", "hanning", "hamming" or "blackman" (eq. 5.3).
    sigma : "auto" (default): the shift of the cut-off angle (eq. 5.4)
        solved so that ``f(k_pb) = 1`` (after normalisation when
        ``normalize``), which makes ``k_pb`` the pass-band edge its name
        says -- the default of the command line and the pymeshlab filters
        too; or a number (radians; 0 is the plain windowed series, whose
        response at ``k_pb`` is about 1/2).
    power : M, the filter is iterated: ``f_N(k)^M``.
    interval : "spectrum" maps ``[0, kmax]`` onto ``[-1, 1]`` (default,
        ``kmax`` = 2); "paper" uses the paper's ``T_n(1 - k/2)`` exactly.
    normalize : scale the coefficients so that ``f(0) = 1`` exactly (the
        centroid and the DC component are kept).
    """
    ikmax = _interval(interval, kmax)
    k_pb = check.positive_number(k_pb, "k_pb")
    if k_pb > ikmax:
        raise ValueError(f"k_pb = {k_pb:g} is outside (0, kmax] = (0, {ikmax:g}]")
    auto = isinstance(sigma, str)
    degree = check.count(degree, "degree", minimum=0, maximum=MAX_AUTO_DEGREE if auto else None)
    w = window_weights(window, degree)
    theta_pb = _theta(k_pb, ikmax)
    if isinstance(sigma, str):
        check.choice(sigma, "sigma", ("auto",))
        sigma = _solve_sigma(theta_pb, w, normalize)
    else:
        sigma = check.positive_number(sigma, "sigma", allow_zero=True)
    c = _window_coeffs(theta_pb + sigma, w)
    if normalize:
        dc = c.sum()
        if dc == 0:
            raise ValueError("this design has f(0) = 0 and cannot be normalised")
        c = c / dc
    return WindowDesign(
        c,
        kmax=ikmax,
        power=power,
        k_pb=k_pb,
        window=window,
        sigma=sigma,
        name=f"window({window}, k_pb={k_pb:g}, N={degree}, sigma={sigma:.4g})",
    )


def chebyshev(coeffs, *, kmax=2.0, power=1):
    """A design from Chebyshev coefficients on ``[0, kmax]`` given directly."""
    return ChebyshevDesign(coeffs, kmax=kmax, power=power)


def _linear_design(window_kw, k_values, signs, constant, name):
    parts = [window(k_pb=k, sigma=0.0, power=1, **window_kw) for k in k_values]
    c = sum(s * p.coeffs for s, p in zip(signs, parts))
    c = c.copy()
    c[0] += constant
    return ChebyshevDesign(c, kmax=parts[0].kmax, k_pb=None, name=name)


def bandpass(*, k_low, k_high, degree, window="hamming", interval="spectrum", kmax=2.0, normalize=True):
    """Band-pass as the difference of two low-pass designs of one degree:
    ``f = lowpass(k_high) - lowpass(k_low)`` (section 5); ``f(0) = 0``
    exactly when normalised."""
    k_low = check.positive_number(k_low, "k_low")
    k_high = check.positive_number(k_high, "k_high")
    if not k_low < k_high:
        raise ValueError(f"k_low = {k_low:g} must be below k_high = {k_high:g}")
    kw = dict(degree=degree, window=window, interval=interval, kmax=kmax, normalize=normalize)
    return _linear_design(
        kw, (k_high, k_low), (1.0, -1.0), 0.0, f"bandpass({window}, [{k_low:g}, {k_high:g}], N={degree})"
    )


def highpass(*, k_pb, degree, window="hamming", interval="spectrum", kmax=2.0, normalize=True):
    """High-pass as ``1 - lowpass(k_pb)``; ``f(0) = 0`` exactly when
    normalised."""
    kw = dict(degree=degree, window=window, interval=interval, kmax=kmax, normalize=normalize)
    return _linear_design(kw, (k_pb,), (-1.0,), 1.0, f"highpass({window}, k_pb={k_pb:g}, N={degree})")
