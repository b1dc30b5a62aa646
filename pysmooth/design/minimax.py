"""Low-pass designs from a specification: the lowest-degree polynomial on
``[0, kmax]`` with ``|f(k) - 1| <= ripple`` on the pass band ``[0, k_pb]``,
``|f(k)| <= attenuation`` on the stop band ``[k_stop, kmax]`` and
``f(0) = 1`` (DC gain, docs/design.md "DC gain").

The constraint is built into the basis: ``f(t) = 1 + sum_{j>=1} c_j
(T_j(t) - 1)`` with ``t = 1 - 2k/kmax`` (``T_j(1) = 1``), and ``c_0`` is set
to ``1 - sum_{j>=1} c_j`` so that ``f(0) = sum_j c_j = 1`` to the last bit.

Methods:
- "minimax": weighted Chebyshev (equiripple) approximation by a Remez
  exchange on the Chebyshev basis (Parks-McClellan style, on a dense grid of
  the two bands; weights ``1/ripple`` and ``1/attenuation``);
- "lsq": weighted least squares on the same grid;
- "window": the windowed Fourier series of the ideal low-pass cut at
  ``(k_pb + k_stop) / 2`` (section 5), normalised to ``f(0) = 1``.
Each method searches the smallest degree whose design meets the spec on a
grid 8 times denser than the one it was designed on.
"""

import numpy as np

from .._core import validate as check
from .base import ChebyshevDesign
from .windowed import window as window_design

METHODS = ("minimax", "lsq", "window")


class SpecificationError(ValueError):
    """No design of degree <= max_degree meets the specification."""


class LowpassDesign(ChebyshevDesign):
    """A specification-driven low-pass: a ``ChebyshevDesign`` that
    keeps its specification ``spec`` (dict of k_pb, k_stop, ripple,
    attenuation, kmax), the ``method`` that met it and its
    ``weighted_error`` (<= 1 when met)."""

    def __init__(self, coeffs, *, spec, method, weighted_error, name):
        super().__init__(coeffs, kmax=spec["kmax"], k_pb=spec["k_pb"], name=name)
        self.spec = dict(spec)
        self.method = method
        self.weighted_error = float(weighted_error)


def _grid(k_pb, k_stop, kmax, n):
    """Points dense in the Chebyshev angle on each band (t values)."""

    def band(a, b, m):
        ta, tb = np.arccos(1 - 2 * a / kmax), np.arccos(1 - 2 * b / kmax)
        return np.cos(np.linspace(ta, tb, m))

    th_pb = np.arccos(1 - 2 * k_pb / kmax)
    th_st = np.pi - np.arccos(1 - 2 * k_stop / kmax)
    share = th_pb / (th_pb + th_st)
    m_pb = max(int(n * share), 16)
    m_st = max(n - m_pb, 16)
    tp, ts = band(0.0, k_pb, m_pb), band(k_stop, kmax, m_st)
    return tp, ts


def _basis(t, N):
    V = np.polynomial.chebyshev.chebvander(t, N)  # T_0..T_N
    return V[:, 1:] - 1.0  # T_j - 1, j >= 1


def _coeffs(c1):
    c = np.concatenate([[0.0], c1])
    c[0] = 1.0 - np.sum(c[1:])
    return c


def _weighted_error(c, tp, ts, ripple, attenuation):
    fp = np.polynomial.chebyshev.chebval(tp, c)
    fs = np.polynomial.chebyshev.chebval(ts, c)
    return (fp - 1.0) / ripple, fs / attenuation


def _remez(N, tp, ts, ripple, attenuation, iters=60):
    """Weighted minimax f of degree N with f(1) = 1 (t-variable).  Returns
    the coefficients and the max weighted error on the grid."""
    t = np.concatenate([tp, ts])
    D = np.concatenate([np.ones(tp.size), np.zeros(ts.size)])
    W = np.concatenate([np.full(tp.size, 1.0 / ripple), np.full(ts.size, 1.0 / attenuation)])
    band_id = np.concatenate([np.zeros(tp.size, int), np.ones(ts.size, int)])
    B = _basis(t, N)
    # the pass-band point t = 1 (k = 0) is exact by construction: exclude it
    usable = np.ones(t.size, bool)
    usable[0] = False
    idx_all = np.flatnonzero(usable)
    # initial reference: N + 1 points spread over the usable grid in angle
    ref = idx_all[np.round(np.linspace(0, idx_all.size - 1, N + 1)).astype(int)]
    best = None
    for _ in range(iters):
        A = np.empty((N + 1, N + 1))
        A[:, :N] = B[ref] * W[ref, None]
        A[:, N] = (-1.0) ** np.arange(N + 1)
        rhs = (D[ref] - 1.0) * W[ref]
        try:
            sol = np.linalg.solve(A, rhs)
        except np.linalg.LinAlgError:
            break
        c1, delta = sol[:N], sol[N]
        e = W * (1.0 + B @ c1 - D)
        emax = float(np.abs(e[usable]).max())
        if best is None or emax < best[1]:
            best = (c1, emax)
        # local extrema of e within each band (band ends included)
        ext = []
        for b in (0, 1):
            ii = np.flatnonzero((band_id == b) & usable)
            eb = e[ii]
            for j in range(ii.size):
                left = eb[j - 1] if j > 0 else -np.inf * np.sign(eb[j])
                right = eb[j + 1] if j + 1 < ii.size else -np.inf * np.sign(eb[j])
                if (eb[j] >= 0 and eb[j] >= left and eb[j] >= right) or (
                    eb[j] < 0 and eb[j] <= left and eb[j] <= right
                ):
                    ext.append(ii[j])
        ext = np.array(sorted(set(ext)))
        # merge neighbours of one sign: keep the larger |e|
        merged = []
        for i in ext:
            if merged and np.sign(e[i]) == np.sign(e[merged[-1]]):
                if abs(e[i]) > abs(e[merged[-1]]):
                    merged[-1] = i
            else:
                merged.append(i)
        while len(merged) > N + 1:
            if abs(e[merged[0]]) < abs(e[merged[-1]]):
                merged.pop(0)
            else:
                merged.pop()
        if len(merged) < N + 1:
            break
        new_ref = np.array(merged)
        if np.array_equal(new_ref, ref) or emax <= abs(delta) * (1 + 1e-9):
            break
        ref = new_ref
    return _coeffs(best[0]), best[1]


def _lsq(N, tp, ts, ripple, attenuation):
    t = np.concatenate([tp, ts])
    D = np.concatenate([np.ones(tp.size), np.zeros(ts.size)])
    # equal weight per unit of angle: grids are uniform in angle per band
    W = np.concatenate([np.full(tp.size, 1.0 / ripple), np.full(ts.size, 1.0 / attenuation)])
    B = _basis(t, N)
    c1, *_ = np.linalg.lstsq(B * W[:, None], (D - 1.0) * W, rcond=None)
    return _coeffs(c1)


def _window(N, k_pb, k_stop, kmax, win):
    d = window_design(k_pb=0.5 * (k_pb + k_stop), degree=N, window=win, sigma=0.0, kmax=kmax)
    return _coeffs(d.coeffs[1:])


def meets(design_or_coeffs, *, k_pb, k_stop, ripple, attenuation, kmax=2.0, k=None):
    """Largest weighted error ``max(|f - 1| / ripple on [0, k_pb], |f| /
    attenuation on [k_stop, kmax])`` at the points k (default: a grid of
    20001 points uniform in the Chebyshev angle); the spec is met when it is
    <= 1."""
    if isinstance(design_or_coeffs, ChebyshevDesign):
        f = design_or_coeffs.response
    else:
        c = np.asarray(design_or_coeffs, float)
        f = lambda kk: np.polynomial.chebyshev.chebval(1 - 2 * np.asarray(kk) / kmax, c)
    if k is None:
        k = 0.5 * kmax * (1 - np.cos(np.linspace(0, np.pi, 20001)))
    k = np.asarray(k, float)
    fk = f(k)
    p = k <= k_pb
    s = k >= k_stop
    ep = np.abs(fk[p] - 1).max() / ripple if p.any() else 0.0
    es = np.abs(fk[s]).max() / attenuation if s.any() else 0.0
    return float(max(ep, es))


def lowpass(
    *,
    k_pb,
    k_stop,
    ripple=0.01,
    attenuation=0.01,
    method="minimax",
    kmax=2.0,
    window="hamming",
    max_degree=2000,
):
    """The lowest-degree low-pass polynomial meeting a specification.

    k_pb, k_stop : pass-band and stop-band frequencies, ``0 < k_pb < k_stop
        <= kmax``.
    ripple : largest ``|f - 1|`` allowed on ``[0, k_pb]``.
    attenuation : largest ``|f|`` allowed on ``[k_stop, kmax]``.
    method : "minimax" (Remez exchange, the lowest degree), "lsq" or
        "window" (see the module docstring).
    kmax : the design interval; it must bound the operator's spectrum
        (``L.kmax``, or ``pysmooth.spectrum.estimate_kmax``).
    window : the window of method "window".
    max_degree : give up (SpecificationError) beyond this degree.

    Returns a ``LowpassDesign`` with ``f(0) = 1``
    exactly and attributes ``spec`` (the dict of the specification),
    ``method`` and ``weighted_error`` (<= 1: the spec is met, checked on a
    grid of 20001 points uniform in the Chebyshev angle).
    """
    kmax = check.positive_number(kmax, "kmax")
    k_pb = check.positive_number(k_pb, "k_pb")
    k_stop = check.positive_number(k_stop, "k_stop")
    ripple = check.positive_number(ripple, "ripple")
    attenuation = check.positive_number(attenuation, "attenuation")
    check.choice(method, "method", METHODS)
    if not k_pb < k_stop <= kmax:
        raise ValueError(
            f"need 0 < k_pb < k_stop <= kmax, got k_pb={k_pb:g}, k_stop={k_stop:g}, kmax={kmax:g}"
        )
    if ripple >= 1 or attenuation >= 1:
        raise ValueError("ripple and attenuation must be below 1")
    spec = dict(k_pb=k_pb, k_stop=k_stop, ripple=ripple, attenuation=attenuation, kmax=kmax)
    cache = {}

    def design(N):
        if N not in cache:
            m = max(40 * N, 400)
            tp, ts = _grid(k_pb, k_stop, kmax, m)
            if method == "minimax":
                c, _ = _remez(N, tp, ts, ripple, attenuation)
            elif method == "lsq":
                c = _lsq(N, tp, ts, ripple, attenuation)
            else:
                c = _window(N, k_pb, k_stop, kmax, window)
            cache[N] = (c, meets(c, **spec))
        return cache[N]

    def ok(N):
        return design(N)[1] <= 1.0

    # exponential search for a feasible degree, then bisection (the best
    # error of minimax designs does not grow with N; for lsq / window the
    # bisection result is checked and walked down while still feasible)
    hi = 1
    while not ok(hi):
        if hi >= max_degree:
            raise SpecificationError(f"no {method} design of degree <= {max_degree} meets the spec {spec}")
        hi = min(2 * hi, max_degree)
    lo = hi // 2  # infeasible (or 0)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if ok(mid):
            hi = mid
        else:
            lo = mid
    while hi > 1 and ok(hi - 1):
        hi -= 1
    c, err = design(hi)
    return LowpassDesign(
        c,
        spec=spec,
        method=method,
        weighted_error=err,
        name=f"lowpass({method}, k_pb={k_pb:g}, k_stop={k_stop:g}, "
        f"ripple={ripple:g}, attenuation={attenuation:g}, N={hi})",
    )
