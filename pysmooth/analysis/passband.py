"""Choosing the pass band from the spectrum (paper section 7): by default
the frequency where the signal sinks into its noise (the pass band to smooth
noise at), or the smallest k_pb that keeps a given share of the energy."""

import numpy as np

from .._core import validate as check
from .._core.blas import one_blas_thread
from .denoising import estimate_noise, noise_shape
from .moments import (
    band_energies,
    chebyshev_interval,
    chebyshev_moments,
    indicator_coefficients,
    jackson,
    theta_edges,
)
from .power_spectrum import spectrum


@one_blas_thread()
def cumulative_energy(L, X, k, *, degree=200, kmax=None, mass=None):
    """Jackson-damped estimate of the energy of X with eigenvalues in
    ``[0, k]`` for each k of an array, from ``degree`` mat-vecs."""
    mu, kint = chebyshev_moments(L, X, degree, kmax=kmax, mass=mass)
    g = jackson(mu.size)
    k = np.atleast_1d(np.asarray(k, dtype=np.float64))
    C = np.array([indicator_coefficients(-1.0, kk, kint, mu.size) for kk in k])
    return (C * g) @ mu, mu[0]


@one_blas_thread()
def choose_passband(
    L, X, *, eps=None, noise=None, snr=2.0, bands=None, degree=None, kmax=None, mass=None, grid=2048
):
    """The pass-band frequency k_pb to smooth X at.

    Default (``eps=None``): the pass band that separates signal from noise.
    The power spectrum of X is estimated over ``bands`` (default 32) bands
    uniform in the Chebyshev angle, and so is the spectrum that white noise
    of level sigma has on this operator (``sigma`` = ``noise`` when given,
    else estimated from the high-frequency bands, as ``denoise`` does).
    k_pb is the lower edge of the first band, from low frequency up, where
    the signal's power no longer exceeds ``snr`` times the noise's (band
    energy below ``(1 + snr)`` times the noise's): above it a low-pass
    filter removes more noise than signal.  ``degree`` mat-vecs (default
    256) for the moments.  Smoothing at it improves a noisy mesh (e.g. a
    noisy torus: vertex RMS 0.35 % -> 0.09 % of the diagonal with
    ``window(k_pb=k_pb, degree=40)``); on coarse meshes whose geometry has
    as much high-frequency energy as the noise, the noise estimate is high
    and so is the smoothing (see ``denoise``).

    ``eps`` given: the paper's rule, the smallest k_pb such that ``[0, k_pb]``
    holds at least ``(1 - eps)`` of the energy of X.  For coordinates this
    is small (the shape's energy sits at the lowest frequencies), so it
    answers "how band-limited is X", not "where to smooth".
    bands : None: the cumulative energy is estimated from ``degree`` (default
        400) mat-vecs (Chebyshev moments, Jackson damping) on a grid
        of ``grid`` values of k uniform in the Chebyshev angle, and the first
        grid value reaching ``1 - eps`` is returned.  The damping smears the
        strong low-frequency energy over about ``pi / (2 degree)`` in that
        angle, so the answer errs towards a slightly larger k_pb (more energy
        kept; a few per cent at the default degree).
        A count or an array of edges, as for ``spectrum``: the paper's
        rough estimate -- the upper edge of the first band at which the
        cumulative band energy reaches ``1 - eps``.
    """
    if eps is None:
        return _noise_passband(L, X, noise=noise, snr=snr, bands=bands, degree=degree, kmax=kmax, mass=mass)
    degree = 400 if degree is None else degree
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


def _noise_passband(L, X, *, noise, snr, bands, degree, kmax, mass):
    nb = 32 if bands is None else check.count(bands, "bands", minimum=2)
    degree = 256 if degree is None else check.count(degree, "degree", minimum=4)
    snr = check.positive_number(snr, "snr")
    kint = chebyshev_interval(L, kmax)
    x, _ = check.signal(X, L.n, name="X")
    d = x.shape[1]
    edges = theta_edges(nb, kint)
    mu, _ = chebyshev_moments(L, x, degree, kmax=kint, mass=mass, per_column=True)
    E = band_energies(mu, edges, kint).sum(axis=1)
    w = noise_shape(L, edges, degree=degree, kmax=kint, mass=mass)
    if noise is None:
        sigma = estimate_noise(E, w, d)
    else:
        sigma = check.positive_number(noise, "noise", allow_zero=True)
    noise_energy = d * sigma**2 * w
    holds = w > 1e-3 * w.max()  # bands with eigenvalues in them
    below = np.flatnonzero(holds & (E <= (1.0 + snr) * noise_energy))
    if below.size == 0:
        return float(kint)  # the signal stands above the noise everywhere
    return float(max(edges[below[0]], edges[1] * 1e-3))
