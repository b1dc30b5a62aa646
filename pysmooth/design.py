"""Filter designs: transfer functions f(k) of one variable, no mesh in sight.

A design is applied as ``y = f(K) x`` by :func:`pysmooth.filter`.  Every
design reports ``.response(k)`` (what filter applies, exactly), ``.degree``
(the number of mat-vecs it costs) and its coefficients; ``a * b`` applies
``b`` then ``a`` (the responses multiply).

Two primitive forms, matching the two C kernels:

- :class:`ProductDesign`: ``f(k) = prod_j (1 - s_j k)`` -- the lambda-mu
  algorithm (paper section 4, Fig. 3).
- :class:`ChebyshevDesign`: ``f(k) = (sum_j c_j T_j(1 - 2 k / kmax))^power``
  -- a Chebyshev series on the interval ``[0, kmax]`` evaluated with the
  three-term recurrence (section 6, Fig. 9).  ``kmax = 4`` is the paper's
  own variable ``T_j(1 - k/2)``; the default ``kmax = 2`` (the spectrum bound
  of any stochastic W) needs a lower degree for the same sharpness.
"""
import warnings

import numpy as np

from . import _validate as check


class UnstableDesignWarning(UserWarning):
    """A design amplifies some frequency of the operator's spectrum (|f| > 1
    in the stop band), so repeated application diverges."""


class Design:
    """Base class: a polynomial transfer function f(k)."""

    kmax = 2.0  # the interval [0, kmax] the design is meant for

    def response(self, k):  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def degree(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def stages(self):
        """The primitive designs, in the order they are applied."""
        return [self]

    def __mul__(self, other):
        if not isinstance(other, Design):
            return NotImplemented
        return CompositeDesign(other.stages() + self.stages())

    def __call__(self, k):
        return self.response(k)


def _as_k(k):
    return np.asarray(k, dtype=np.float64)


class ProductDesign(Design):
    """``f(k) = prod_j (1 - s_j k)``; one mat-vec per factor.

    factors : the scale factors s_j in the order they are applied (for
        Taubin: lambda, mu, lambda, mu, ...).
    """

    def __init__(self, factors, *, kmax=2.0, k_pb=None, name="product"):
        s = np.array(factors, dtype=np.float64).ravel()
        if not np.all(np.isfinite(s)):
            raise ValueError("factors must be finite")
        self.factors = s
        self.kmax = float(kmax)
        self.k_pb = k_pb
        self.name = name

    @property
    def degree(self):
        return int(self.factors.size)

    @property
    def coefficients(self):
        return self.factors

    def response(self, k):
        k = _as_k(k)
        out = np.ones_like(k)
        for s in self.factors:
            out = out * (1.0 - s * k)
        return out

    def __repr__(self):
        return f"ProductDesign({self.name}, degree={self.degree})"


def chebyshev_values(coeffs, t):
    """``sum_j c_j T_j(t)`` by the three-term recurrence (t array-like)."""
    t = _as_k(t)
    c = np.asarray(coeffs, dtype=np.float64)
    return np.polynomial.chebyshev.chebval(t, c)


class ChebyshevDesign(Design):
    """``f(k) = (sum_j c_j T_j(1 - 2 k / kmax))^power``.

    coeffs : c_0 .. c_N; ``degree = N * power`` mat-vecs.
    kmax : the right end of the design interval (2: stochastic W; 4: the
        paper's ``T_j(1 - k/2)``).  The same polynomial is applied whatever
        the operator, so ``response`` is exactly what ``filter`` does.
    """

    def __init__(self, coeffs, *, kmax=2.0, power=1, k_pb=None, name="chebyshev"):
        c = np.array(coeffs, dtype=np.float64).ravel()
        if c.size == 0:
            raise ValueError("a Chebyshev design needs at least one coefficient")
        if not np.all(np.isfinite(c)):
            raise ValueError("Chebyshev coefficients must be finite")
        self.coeffs = c
        self.kmax = check.positive_number(kmax, "kmax")
        self.power = check.count(power, "power", minimum=1)
        self.k_pb = k_pb
        self.name = name

    @property
    def degree(self):
        return (self.coeffs.size - 1) * self.power

    @property
    def coefficients(self):
        return self.coeffs

    @property
    def alpha(self):
        """The C kernel's scale: t = 1 - alpha k."""
        return 2.0 / self.kmax

    def response(self, k):
        return chebyshev_values(self.coeffs, 1.0 - self.alpha * _as_k(k)) ** self.power

    def __repr__(self):
        return (f"ChebyshevDesign({self.name}, degree={self.degree}, kmax={self.kmax:g}, "
                f"power={self.power})")


class CompositeDesign(Design):
    """Designs applied one after the other; the responses multiply."""

    def __init__(self, parts):
        self.parts = list(parts)

    def stages(self):
        return list(self.parts)

    @property
    def degree(self):
        return sum(p.degree for p in self.parts)

    @property
    def coefficients(self):
        return [p.coefficients for p in self.parts]

    @property
    def kmax(self):
        return min(p.kmax for p in self.parts)

    @property
    def k_pb(self):
        pbs = [p.k_pb for p in self.parts if getattr(p, "k_pb", None) is not None]
        return min(pbs) if pbs else None

    def response(self, k):
        out = np.ones_like(_as_k(k))
        for p in self.parts:
            out = out * p.response(k)
        return out

    def __repr__(self):
        return f"CompositeDesign({self.parts!r})"


# ---------------------------------------------------------------- lambda-mu
def taubin_limit_lambda(k_pb, kmax=2.0):
    """Largest lambda for which ``(1 - lam k)(1 - mu k)`` with
    ``1/lam + 1/mu = k_pb`` stays >= -1 on ``[0, kmax]`` (eq. 4.1 for
    kmax = 2): ``2 / (k_pb + sqrt(k_pb^2 + 2 kmax (kmax - k_pb)))``."""
    k_pb = check.positive_number(k_pb, "k_pb")
    kmax = check.positive_number(kmax, "kmax")
    return 2.0 / (k_pb + np.sqrt(k_pb * k_pb + 2.0 * kmax * (kmax - k_pb)))


def lam_mu(*, lam=None, mu=None, k_pb=None):
    """(lam, mu, k_pb) from any two of them (``k_pb = 1/lam + 1/mu``),
    validated: lam > 0, mu < 0, 0 < lam < -mu."""
    given = sum(v is not None for v in (lam, mu, k_pb))
    if given != 2:
        raise ValueError("give exactly two of lam, mu and k_pb (k_pb = 1/lam + 1/mu)")
    if lam is not None:
        lam = check.positive_number(lam, "lam")
    if k_pb is not None:
        k_pb = check.positive_number(k_pb, "k_pb")
    if mu is not None:
        if isinstance(mu, bool) or not np.isfinite(float(mu)) or float(mu) >= 0:
            raise ValueError(f"mu must be negative and finite, got {mu}")
        mu = float(mu)
    if mu is None:
        if k_pb >= 1.0 / lam:
            raise ValueError(f"k_pb = {k_pb} must be smaller than 1/lam = {1.0 / lam:g} for mu < 0")
        mu = 1.0 / (k_pb - 1.0 / lam)
    elif lam is None:
        if k_pb <= 1.0 / mu:
            raise ValueError("no positive lam gives this k_pb and mu")
        lam = 1.0 / (k_pb - 1.0 / mu)
    else:
        k_pb = 1.0 / lam + 1.0 / mu
        if not k_pb > 0:
            raise ValueError(f"lam = {lam} and mu = {mu} give k_pb = 1/lam + 1/mu = {k_pb:g}; "
                             "a low-pass filter needs 0 < lam < -mu")
    return lam, mu, k_pb


def _warn_if_unstable(design, k_pb, kmax, what):
    k = np.linspace(k_pb, kmax, 2001)
    peak = float(np.max(np.abs(design.response(k))))
    if peak > 1.0 + 1e-9:
        warnings.warn(
            f"{what} is unstable on [0, {kmax:g}]: |f(k)| reaches {peak:.4g} > 1 in the stop band "
            f"[{k_pb:g}, {kmax:g}] (eq. 4.1: for k_pb = {k_pb:g} keep lam below "
            f"{taubin_limit_lambda(k_pb, kmax):.4f})",
            UnstableDesignWarning, stacklevel=3)


def taubin(*, lam=None, mu=None, k_pb=None, steps=10, kmax=2.0):
    """The lambda-mu filter ``((1 - lam k)(1 - mu k))^steps`` (section 4).

    Give any two of ``lam`` (> 0), ``mu`` (< 0) and ``k_pb = 1/lam + 1/mu``.
    ``steps`` counts lambda|mu pairs, as MeshLab's ``stepsmoothnum`` does, so
    ``degree == 2 * steps``.  A choice with ``|f| > 1`` somewhere in
    ``[k_pb, kmax]`` (lambda beyond eq. 4.1) issues an
    :class:`UnstableDesignWarning`; k_pb outside ``(0, kmax]`` is a
    ValueError.
    """
    lam, mu, k_pb = lam_mu(lam=lam, mu=mu, k_pb=k_pb)
    steps = check.count(steps, "steps", minimum=0)
    kmax = check.positive_number(kmax, "kmax")
    if k_pb > kmax:
        raise ValueError(f"k_pb = {k_pb:g} is outside (0, kmax] = (0, {kmax:g}]")
    design = ProductDesign(np.tile([lam, mu], steps), kmax=kmax, k_pb=k_pb,
                           name=f"taubin(lam={lam:g}, mu={mu:g}, steps={steps})")
    design.lam, design.mu, design.steps = lam, mu, steps
    if steps:
        _warn_if_unstable(design, k_pb, kmax, f"taubin(lam={lam:g}, mu={mu:g})")
    return design


def taubin_schedule(*, k_pb, lams, steps, kmax=2.0):
    """Staged lambda-mu smoothing at one pass-band (section 4, Fig. 5).

    ``lams`` (increasing) and ``steps`` (pairs per stage) give the stages:
    a small, stable lambda first makes the signal band-limited, then larger
    lambdas (faster roll-off, possibly unstable on their own) run at the same
    ``k_pb``.  Only the whole schedule's response is checked for stability.
    """
    k_pb = check.positive_number(k_pb, "k_pb")
    lams = [check.positive_number(l, "lams[i]") for l in np.atleast_1d(lams)]
    steps = np.atleast_1d(steps)
    if steps.size == 1:
        steps = np.repeat(steps, len(lams))
    if len(steps) != len(lams):
        raise ValueError("steps must be one number or one per stage")
    factors = []
    for lam, st in zip(lams, steps):
        lam, mu, _ = lam_mu(lam=lam, k_pb=k_pb)
        factors += [lam, mu] * check.count(int(st), "steps[i]")
    design = ProductDesign(factors, kmax=kmax, k_pb=k_pb,
                           name=f"taubin_schedule(k_pb={k_pb:g}, lams={lams}, steps={list(map(int, steps))})")
    if factors:
        _warn_if_unstable(design, k_pb, kmax, "the schedule")
    return design


# ---------------------------------------------------------------- windows
WINDOWS = ("rectangular", "hanning", "hamming", "blackman")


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
    vals = np.array([g(s) for s in grid])
    if vals[0] >= 0:
        return 0.0
    crossing = np.nonzero(vals >= 0)[0]
    if crossing.size == 0:
        raise ValueError("sigma='auto' found no sigma with f(k_pb) = 1; give sigma as a number")
    i = crossing[0]
    return float(brentq(g, grid[i - 1], grid[i], xtol=1e-15, rtol=4 * np.finfo(float).eps))


def _interval(interval, kmax):
    check.choice(interval, "interval", ("spectrum", "paper"))
    if interval == "paper":
        return 4.0
    return check.positive_number(kmax, "kmax")


def window(*, k_pb, degree, window="hamming", sigma=0.0, power=1, interval="spectrum",
           kmax=2.0, normalize=True):
    """A windowed Fourier-series low-pass design (section 5, eqs. 5.1-5.4).

    k_pb : pass-band frequency, in ``(0, kmax]``.
    degree : N, the order of the Chebyshev series (``power * N`` mat-vecs).
    window : "rectangular", "hanning", "hamming" or "blackman" (eq. 5.3).
    sigma : a shift of the cut-off angle (eq. 5.4), or "auto": solved so
        that ``f(k_pb) = 1`` (after normalisation when ``normalize``).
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
    degree = check.count(degree, "degree", minimum=0)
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
    d = ChebyshevDesign(c, kmax=ikmax, power=power, k_pb=k_pb,
                        name=f"window({window}, k_pb={k_pb:g}, N={degree}, sigma={sigma:.4g})")
    d.sigma, d.window = sigma, window
    return d


def chebyshev(coeffs, *, kmax=2.0, power=1):
    """A design from Chebyshev coefficients on ``[0, kmax]`` given directly."""
    return ChebyshevDesign(coeffs, kmax=kmax, power=power)


def _linear_design(window_kw, k_values, signs, constant, name):
    parts = [window(k_pb=k, sigma=0.0, power=1, **window_kw) for k in k_values]
    c = sum(s * p.coeffs for s, p in zip(signs, parts))
    c = c.copy()
    c[0] += constant
    return ChebyshevDesign(c, kmax=parts[0].kmax, k_pb=None, name=name)


def bandpass(*, k_low, k_high, degree, window="hamming", interval="spectrum", kmax=2.0,
             normalize=True):
    """Band-pass as the difference of two low-pass designs of one degree:
    ``f = lowpass(k_high) - lowpass(k_low)`` (section 5); ``f(0) = 0``
    exactly when normalised."""
    k_low = check.positive_number(k_low, "k_low")
    k_high = check.positive_number(k_high, "k_high")
    if not k_low < k_high:
        raise ValueError(f"k_low = {k_low:g} must be below k_high = {k_high:g}")
    kw = dict(degree=degree, window=window, interval=interval, kmax=kmax, normalize=normalize)
    return _linear_design(kw, (k_high, k_low), (1.0, -1.0), 0.0,
                          f"bandpass({window}, [{k_low:g}, {k_high:g}], N={degree})")


def highpass(*, k_pb, degree, window="hamming", interval="spectrum", kmax=2.0, normalize=True):
    """High-pass as ``1 - lowpass(k_pb)``; ``f(0) = 0`` exactly when
    normalised."""
    kw = dict(degree=degree, window=window, interval=interval, kmax=kmax, normalize=normalize)
    return _linear_design(kw, (k_pb,), (-1.0,), 1.0, f"highpass({window}, k_pb={k_pb:g}, N={degree})")


# Specification-driven designs live in their own module; imported last because
# lowpass.py builds on ChebyshevDesign and window above.
from .lowpass import SpecificationError, lowpass  # noqa: E402
