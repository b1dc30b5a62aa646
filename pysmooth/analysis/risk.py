"""Stein's unbiased risk estimate (SURE) of linear filters, from Chebyshev
moments (``pysmooth.denoise``; docs/spectrum.md, "Wiener denoising").

For ``y = x + n`` with white Gaussian noise n of level sigma per entry and a
filter ``f(K)`` (self-adjoint in the mass M), in the norm of M,

    E ||f(K) y - x||_M^2 = E ||f(K) y - y||_M^2 + 2 sigma^2 d tr(M f(K))
                           - sigma^2 d tr(M)

for d columns (docs/design.md, "the inner product").  The first term is a
quadratic form in y: with ``S = I - 2K/kmax`` and ``(f - 1)^2 = sum_m c_m
T_m``, ``||(f - 1) y||_M^2 = sum_m c_m mu_m``, mu the moments ``<y, T_m(S)
y>_M`` (``chebyshev_moments``: N mat-vecs give them up to m = 2N, enough
for any f of degree N).  The traces come from the same moments of
Hutchinson's Rademacher probes z: ``E <z, T_m(S) z>_M = tr(M T_m(S))``,
and ``tr(M) = <z, z>_M`` exactly.  So every member of a family of filters of
degree <= N is scored without another mat-vec.
"""

import numpy as np
from numpy.polynomial import chebyshev as C

from .._core import validate as check
from .moments import chebyshev_moments


def probe_moments(L, degree, *, kmax, probes=16, seed=0, mass=None):
    """Moments ``tau_m = mean_p <z_p, T_m(S) z_p>_M`` of ``probes`` seeded
    Rademacher vectors: unbiased estimates of ``tr(M T_m(S))``, m = 0..2N
    (tau_0 = tr(M) exactly).  Returns an array of shape (2N + 1,)."""
    Z = rademacher(L.n, probes, seed)
    mu, _ = chebyshev_moments(L, Z, degree, kmax=kmax, mass=mass, per_column=True)
    return mu.mean(axis=1)


def rademacher(n, probes, seed=0):
    """``probes`` seeded Rademacher vectors (entries +-1), shape (n, probes):
    the probes of ``probe_moments``, for callers that run their moments in
    the same pass as a signal's (``denoise``)."""
    probes = check.count(probes, "probes", minimum=1)
    return np.random.default_rng(seed).choice([-1.0, 1.0], size=(n, probes))


def quadratic(mu, coeffs):
    """``<y, p(S) y>_M`` for ``p = sum_m coeffs_m T_m`` from the moments mu
    (shape (2N + 1,) or (2N + 1, d)); p's degree must not exceed 2N."""
    c = np.asarray(coeffs, float)
    if c.size > mu.shape[0]:
        raise ValueError(f"a degree-{c.size - 1} form needs {c.size} moments, got {mu.shape[0]}")
    return c @ mu[: c.size]


def residual_energy(mu, coeffs):
    """``||f(K) y - y||_M^2`` for the filter f with Chebyshev coefficients
    ``coeffs`` (in S), from the moments of y."""
    g = np.array(coeffs, float)
    g[0] -= 1.0
    return quadratic(mu, C.chebmul(g, g))


def trace(tau, coeffs):
    """``tr(M f(K))`` estimated from the probe moments tau."""
    return quadratic(tau, coeffs)


def sure(mu, tau, coeffs, sigma, d):
    """SURE of the filter ``coeffs`` on a signal of d columns whose moments
    (summed over the columns) are mu: ``||f y - y||_M^2 + 2 sigma^2 d tr(M f)
    - sigma^2 d tr(M)``; an unbiased estimate of ``E||f y - x||_M^2`` when the
    noise is white with level sigma (and the probe traces were exact)."""
    s2 = float(sigma) ** 2
    return float(residual_energy(mu, coeffs) + 2 * s2 * d * trace(tau, coeffs) - s2 * d * tau[0])
