"""Parameter-free spectral Wiener denoising of per-vertex signals
(*Wiener Splines* section 4, carried from Fourier space to the spectrum of
the mesh operator K).

``denoise(L, X)``:

1. estimates the power spectrum of X over ``bands`` (default 32) bands of
   eigenvalues uniform in the Chebyshev angle ``arccos(1 - 2k/kmax)`` --
   finer at low frequency, where a mesh's geometry lives -- from Chebyshev
   moments (``pysmooth.analysis.moments``);
2. estimates the spectral shape of white noise on this operator, ``w_j =
   E||P_j z||_M^2`` for unit white noise z (not flat unless the mass is:
   vertex degrees vary), from the moments of a few seeded random probes
   (Hutchinson's trace estimator);
3. estimates the noise level sigma from the high-frequency bands: the
   noise-normalised spectrum ``r_j = E_j / (d w_j)`` tends to sigma^2 where
   the smooth signal has died out (the asymptotic regression of section
   4.2, with the white-noise shape instead of a flat line): the robust
   minimum of ``r_j`` over the upper half of the spectrum;
4. forms the Wiener gain per band ``G_j = S_j / (S_j + N_j) = max(0, 1 -
   sigma^2 d w_j / E_j)``, interpolates it smoothly in the angle with
   ``G(0) = 1``, fits it by a Chebyshev polynomial and applies it with the C
   kernel (``pysmooth.filter``).

One gain is used for all columns (rotating the coordinates rotates the
result) unless ``per_column=True``.
"""

import numpy as np

from .._core import validate as check
from ..apply import filter as apply_filter
from ..design import ChebyshevDesign
from .common import as_laplacian
from .moments import band_energies, chebyshev_interval, chebyshev_moments, theta_edges


def noise_shape(L, edges, *, degree, kmax, probes=16, seed=0, mass=None):
    """Expected energy per band of unit-variance white noise (one column),
    estimated from ``probes`` seeded Rademacher vectors."""
    rng = np.random.default_rng(seed)
    Z = rng.choice([-1.0, 1.0], size=(L.n, probes))
    mu, _ = chebyshev_moments(L, Z, degree, kmax=kmax, mass=mass, per_column=True)
    return band_energies(mu, edges, kmax).mean(axis=1)


def estimate_noise(E, w, d):
    """sigma from band energies E (summed over d columns) and the white-noise
    shape w: the noise-normalised spectrum r_j = E_j / (d w_j) over the
    upper half of the bands holding eigenvalues; its asymptote towards high
    frequency is sigma^2.  A low quantile (not the minimum, which one noisy
    band would bias low) estimates it."""
    w = np.asarray(w, float)
    valid = w > 1e-3 * w.max()
    idx = np.flatnonzero(valid)
    upper = idx[idx.size // 2 :]
    r = E[upper] / (d * w[upper])
    r = np.sort(r)
    q = r[: max(2, r.size // 4)]
    return float(np.sqrt(max(np.median(q), 0.0)))


def wiener_gain(E, w, sigma, d):
    """G_j = max(0, 1 - sigma^2 d w_j / E_j) per band."""
    with np.errstate(divide="ignore", invalid="ignore"):
        G = 1.0 - (sigma**2) * d * np.asarray(w) / np.asarray(E)
    w = np.asarray(w, float)
    # bands holding no eigenvalues (above the top of the spectrum): cut
    G = np.where((np.asarray(E) > 0) & (w > 1e-3 * w.max()), G, 0.0)
    return np.clip(G, 0.0, 1.0)


def gain_design(edges, G, kmax, degree):
    """A Chebyshev design of ``degree`` through the band gains: G_j at the
    band centres (in angle), linear in angle between them, ``G(0) = 1``;
    fitted by interpolation at Chebyshev nodes, then ``f(0) = 1`` exactly."""
    th_e = np.arccos(np.clip(1 - 2 * np.asarray(edges) / kmax, -1, 1))
    centres = 0.5 * (th_e[:-1] + th_e[1:])
    xs = np.concatenate([[0.0], centres, [np.pi]])
    ys = np.concatenate([[1.0], G, [G[-1]]])
    M = 2 * degree + 2
    nodes = np.pi * (np.arange(M) + 0.5) / M
    vals = np.interp(nodes, xs, ys)
    c = np.polynomial.chebyshev.chebfit(np.cos(nodes), vals, degree)
    c[0] = 1.0 - c[1:].sum()
    return ChebyshevDesign(c, kmax=kmax, name=f"wiener(bands={len(G)}, N={degree})")


def denoise(
    L,
    X,
    *,
    noise=None,
    bands=32,
    degree=256,
    filter_degree=None,
    per_column=False,
    kmax=None,
    mass=None,
    probes=16,
    seed=0,
    return_info=False,
):
    """Spectral Wiener denoising of X on the operator L.

    L : pysmooth.Laplacian (build it from the noisy mesh; uniform
        weights recommended: they do not depend on the noisy geometry).
    X : (n,) or (n, d) signal: coordinates, colours, any per-vertex data.
    noise : the noise standard deviation per component (same units as X),
        or None to estimate it from the high-frequency bands.
    bands : bands of the spectrum estimate (uniform in the Chebyshev angle).
    degree : mat-vecs of the moment estimates (2 degree moments).
    filter_degree : degree of the applied gain polynomial (default degree).
    per_column : one gain per column instead of one shared gain.
    kmax : Chebyshev interval, default ``L.kmax`` (must bound the spectrum).
    mass : inner product when ``L.mass`` is None (default Euclidean).

    Returns ``(Y, sigma)``: the denoised signal (X's shape) and the noise
    level used; with ``return_info=True`` also a dict with the edges, band
    energies, white-noise shape, gains and the design.
    """
    as_laplacian(L)
    x, was_1d = check.signal(X, L.n, name="X")
    n, d = x.shape
    degree = check.count(degree, "degree", minimum=4)
    nb = check.count(bands, "bands", minimum=2)
    fdeg = degree if filter_degree is None else check.count(filter_degree, "filter_degree", minimum=1)
    kint = chebyshev_interval(L, kmax)
    edges = theta_edges(nb, kint)
    mu, _ = chebyshev_moments(L, x, degree, kmax=kint, mass=mass, per_column=True)
    E = band_energies(mu, edges, kint)  # (bands, d)
    w = noise_shape(L, edges, degree=degree, kmax=kint, probes=probes, seed=seed, mass=mass)
    if noise is None:
        sigma = estimate_noise(E.sum(axis=1), w, d)
    else:
        sigma = check.positive_number(noise, "noise", allow_zero=True)
    if per_column:
        Y = np.empty_like(x)
        designs = []
        for j in range(d):
            G = wiener_gain(E[:, j], w, sigma, 1)
            dj = gain_design(edges, G, kint, fdeg)
            Y[:, j] = apply_filter(L, x[:, j], dj)
            designs.append(dj)
        gains = None
        design = designs
    else:
        gains = wiener_gain(E.sum(axis=1), w, sigma, d)
        design = gain_design(edges, gains, kint, fdeg)
        Y = apply_filter(L, x, design)
    out = Y.reshape(n) if was_1d else Y
    if return_info:
        return out, sigma, dict(edges=edges, energy=E, noise_shape=w, gain=gains, design=design)
    return out, sigma
