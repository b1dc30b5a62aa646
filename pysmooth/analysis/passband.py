"""Choosing the pass band from the spectrum (paper section 7): the
cumulative energy of a signal below k and the smallest k_pb that keeps a
given share of it."""

import numpy as np

from .moments import chebyshev_interval, chebyshev_moments, indicator_coefficients, jackson
from .power_spectrum import spectrum


def cumulative_energy(L, X, k, *, degree=200, kmax=None, mass=None):
    """Jackson-damped estimate of the energy of X with eigenvalues in
    ``[0, k]`` for each k of an array, from ``degree`` mat-vecs."""
    mu, kint = chebyshev_moments(L, X, degree, kmax=kmax, mass=mass)
    g = jackson(mu.size)
    k = np.atleast_1d(np.asarray(k, dtype=np.float64))
    C = np.array([indicator_coefficients(-1.0, kk, kint, mu.size) for kk in k])
    return (C * g) @ mu, mu[0]


def choose_passband(L, X, *, eps=1e-3, bands=None, degree=400, kmax=None, mass=None, grid=2048):
    """The smallest pass-band frequency k_pb such that the band ``[0, k_pb]``
    holds at least ``(1 - eps)`` of the energy of X (section 7).

    bands : None (default): the cumulative energy is estimated from
        ``degree`` mat-vecs (Chebyshev moments, Jackson damping) on a grid
        of ``grid`` values of k uniform in the Chebyshev angle, and the first
        grid value reaching ``1 - eps`` is returned.  The damping smears the
        strong low-frequency energy over about ``pi / (2 degree)`` in that
        angle, so the answer errs towards a slightly larger k_pb (more energy
        kept; a few per cent at the default degree).
        A count or an array of edges, as for ``spectrum``: the paper's
        rough estimate -- the upper edge of the first band at which the
        cumulative band energy reaches ``1 - eps``.
    """
    eps = float(eps)
    if not 0 < eps < 1:
        raise ValueError(f"eps must be in (0, 1), got {eps}")
    kint = chebyshev_interval(L, kmax)
    if bands is not None:
        edges, energy = spectrum(L, X, bands=bands, degree=degree, kmax=kint, mass=mass)
        cum = np.cumsum(energy)
        if cum[-1] <= 0:
            raise ValueError("X has no energy: every k_pb holds all of it")
        j = int(np.argmax(cum >= (1.0 - eps) * cum[-1]))
        return float(edges[j + 1])
    ks = 0.5 * kint * (1.0 - np.cos(np.linspace(0.0, np.pi, grid + 1)[1:]))
    F, total = cumulative_energy(L, X, ks, degree=degree, kmax=kint, mass=mass)
    if total <= 0:
        raise ValueError("X has no energy: every k_pb holds all of it")
    i = int(np.argmax(F >= (1.0 - eps) * total))
    if F[i] < (1.0 - eps) * total:
        return float(kint)
    return float(ks[i])
