"""The analysis layer: power spectrum estimates of per-vertex signals
(paper sections 7-8; docs/design.md, "spectrum by moments").

The energy of a signal ``x`` at the eigenvalues of K in a band ``[a, b)`` is
``sum_{a <= k_i < b} xhat_i^2`` with ``xhat`` the coordinates of ``x`` in an
M-orthonormal eigenbasis, ``M = L.mass`` (Parseval: the energies of a
partition of the spectrum add up to ``x^T M x``).  Two estimators:

``method="moments"`` (default, the kernel polynomial method)
    ``N`` mat-vecs of the recurrence ``v_{j+1} = 2 t(K) v_j - v_{j-1}``,
    ``t(K) = I - 2 K / kmax``, give the ``2N + 1`` Chebyshev moments
    ``mu_j = <x, T_j(t(K)) x>_M`` (``T_m T_n = (T_{m+n} + T_{|m-n|}) / 2``).
    The energy of a band is ``sum_j g_j c_j mu_j`` with ``c_j`` the Chebyshev
    coefficients of the band's indicator and ``g_j`` the Jackson damping
    factors (no Gibbs ripples: the damped indicator lies in [0, 1]).  Any
    number of bands for O(n d) memory; a partition of ``[0, kmax]`` sums to
    ``mu_0 = ||x||_M^2`` exactly.
``method="bank"``
    the paper's filter bank: one band-pass filter per band, all of degree
    ``N``, evaluated together on one shared recurrence; the energy of band j
    is ``||f_j(K) x||_M^2``.  Needs one (n, d) accumulator per band.  The
    default filters are power complementary (their squares sum to 1, so the
    bank keeps Parseval up to the polynomial fit); the paper's windowed
    band-pass filters sum to 1, their squares only approximately (section 8).

Operators without a mass (``L.mass is None``: fixed vertices, or the MeshLab
boundary rule on an open mesh) are not self-adjoint in any diagonal inner
product.  Then every function here uses the ``mass=`` you pass (for fixed
vertices the mass of the same mesh without constraints is a good choice;
the free block is self-adjoint in it) and otherwise the Euclidean inner
product ``x^T y``.  The moments remain exact quadratic forms
``<x, T_j(t(K)) x>`` and the moment energies still add up to ``||x||^2``,
but a band's estimate is no longer the energy of an orthogonal projection
(it may even be slightly negative).
"""

import numpy as np

from .._core import validate as check
from .._core.blas import one_blas_thread
from ..design import window as window_design
from .common import as_laplacian, mass_of
from .moments import (
    band_edges,
    band_energies,
    chebyshev_interval,
    chebyshev_moments,
    chebyshev_node_fit,
    jackson,
    theta,
)

METHODS = ("moments", "bank")
MAX_TABLE = 1 << 26  # entries of the bands x moments table (512 MB of doubles)

BANK_WINDOWS = ("complementary", "rectangular", "hanning", "hamming", "blackman")


def _smoothstep(u):
    u = np.clip(u, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def _complementary_bank(edges, kint, N, alpha=3.0):
    """Power-complementary bank: in the angle theta = arccos(1 - 2k/kmax)
    the filter of band [a, b) is ``sin(pi/2 p_a) cos(pi/2 p_b)``, p a
    smooth ramp of width ``w = alpha pi / N`` centred on each edge, so
    neighbouring filters satisfy ``f_j^2 + f_{j+1}^2 = 1`` and their squares
    sum to one (Parseval for the bank).  Each is fitted by Chebyshev
    least squares of degree N on 4N + 4 Chebyshev nodes
    (``chebyshev_node_fit``)."""
    th = theta(edges, kint)
    nb = th.size - 1
    widths = np.diff(th)
    w = np.empty(th.size)
    for i in range(th.size):
        adj = [widths[j] for j in (i - 1, i) if 0 <= j < nb]
        w[i] = min(alpha * np.pi / max(N, 1), 0.999 * min(adj))
    M = 4 * N + 4
    nodes = np.pi * (np.arange(M) + 0.5) / M
    C = np.empty((nb, N + 1))
    for j in range(nb):
        lo = np.ones(M) if th[j] <= 0 else np.sin(0.5 * np.pi * _smoothstep((nodes - th[j]) / w[j] + 0.5))
        hi = (
            np.ones(M)
            if th[j + 1] >= np.pi
            else np.cos(0.5 * np.pi * _smoothstep((nodes - th[j + 1]) / w[j + 1] + 0.5))
        )
        C[j] = chebyshev_node_fit(lo * hi, N)
    return C


def _bank_coefficients(edges, kint, N, window):
    check.choice(window, "window", BANK_WINDOWS)
    if window == "complementary":
        return _complementary_bank(edges, kint, N)

    def lowpass(k):
        if k <= 0:
            return np.zeros(N + 1)
        if k >= kint:
            c = np.zeros(N + 1)
            c[0] = 1.0
            return c
        return window_design(k_pb=k, degree=N, window=window, sigma=0.0, kmax=kint).coeffs

    lows = [lowpass(e) for e in edges]
    return np.array([hi - lo for lo, hi in zip(lows[:-1], lows[1:])])


def bank_coefficients(edges, *, kmax, degree, window="complementary"):
    """(bands, degree + 1) Chebyshev coefficients (in t = 1 - 2k/kmax) of
    the filter bank.  "complementary": power-complementary filters (their
    squares sum to one).  A paper window ("rectangular", "hanning",
    "hamming", "blackman"): band j is ``lowpass(edges[j+1]) -
    lowpass(edges[j])`` with windowed, normalised low-pass designs of one
    degree (``lowpass(0) = 0``, ``lowpass(kmax) = 1``); these filters sum to
    one, their squares do not."""
    return _bank_coefficients(np.asarray(edges, float), float(kmax), int(degree), window)


@one_blas_thread()
def spectrum(
    L,
    X,
    *,
    bands=16,
    degree=None,
    method="moments",
    per_column=False,
    kmax=None,
    mass=None,
    window="complementary",
):
    """Energy of X per band of eigenvalues of K (sections 7-8).

    L : ``pysmooth.Laplacian``.
    X : (n,) or (n, d) signal.
    bands : number of bands (a uniform partition of ``[0, kmax]``) or an
        increasing array of band edges.
    degree : mat-vecs to spend (default ``10 * number of bands``, the
        paper's advice for the bank); the moment method gets ``2 * degree``
        moments from them.
    method : "moments" (default) or "bank" (see the module docstring).
    per_column : energies per column, shape (bands, d), instead of summed.
    kmax : the Chebyshev interval ``[0, kmax]``: default ``L.kmax`` (the
        Gershgorin bound); a number, or "lanczos" for ``estimate_kmax``.
        It must bound the spectrum.
    mass : the inner product when ``L.mass`` is None (default: Euclidean).
    window : the bank's filters.  The bank measures ``||f_j(K) x||^2``, so
        where two neighbouring filters overlap an eigenvalue counts with
        weight ``f_j^2 + f_{j+1}^2``.  With the paper's windowed band-pass
        filters ("hanning", "hamming", "blackman", "rectangular": differences
        of low-pass designs) that is 1/2 at a band edge, and a white signal
        loses 2-3 % of its energy per band at degree 10 x bands (Hanning /
        Hamming; rectangular: about 1 %).  The default "complementary" bank
        has ``f_j^2 + f_{j+1}^2 = 1`` (see ``bank_coefficients``), so the
        bank's energies add up to the total, and stays within 1 % of the
        exact band energies at degree 10 x bands.

    Returns ``(edges, energy)``: ``edges`` has ``bands + 1`` entries and
    ``energy[j]`` is the energy with eigenvalues in ``[edges[j], edges[j+1])``
    (the last band includes its upper edge).
    """
    check.choice(method, "method", METHODS)
    kint = chebyshev_interval(L, kmax)
    edges = band_edges(bands, kint)
    nb = edges.size - 1
    N = 10 * nb if degree is None else check.count(degree, "degree", minimum=1)
    if nb * (2 * N + 1) > MAX_TABLE:
        # the band-by-moment table (or the bank's coefficients) would need
        # more than 512 MB: refuse before any mat-vec
        raise ValueError(
            f"{nb} bands with {N} mat-vecs need a table of {nb} x {2 * N + 1} "
            f"coefficients; at most {MAX_TABLE} entries (e.g. 1024 bands at the "
            "default degree) are supported"
        )
    if method == "moments":
        mu, _ = chebyshev_moments(L, X, N, kmax=kint, mass=mass, per_column=True)
        energy = band_energies(mu, edges, kint)
    else:
        energy = _bank(L, X, edges, kint, N, mass, window)
    if not per_column:
        energy = energy.sum(axis=1)
    return edges, energy


def _bank(L, X, edges, kint, N, mass, window):
    K = as_laplacian(L).to_scipy(copy=False)  # built once per operator
    m = mass_of(L, mass)[:, None]
    x, _ = check.signal(X, L.n, name="X")
    C = _bank_coefficients(edges, kint, N, window)
    a = 2.0 / kint
    Y = np.multiply.outer(C[:, 0], x)
    v0, v1 = x, x - a * (K @ x)
    if N >= 1:
        Y += np.multiply.outer(C[:, 1], v1)
    for j in range(2, N + 1):
        v2 = 2.0 * (v1 - a * (K @ v1)) - v0
        Y += np.multiply.outer(C[:, j], v2)
        v0, v1 = v1, v2
    return np.einsum("bij,bij->bj", Y * m[None], Y)


@one_blas_thread()
def spectral_density(L, X, *, k=None, degree=200, kmax=None, mass=None, per_column=False):
    """A smooth spectral density of X (energy per unit of k) from the
    Jackson-damped moment expansion: returns ``(k, rho)`` on a grid of 512
    points of ``[0, kmax]`` (or the given ``k``); ``rho`` integrates to
    ``||x||_M^2``.  Jackson damping keeps it non-negative in the
    self-adjoint case; the eigenvalues are smeared over about
    ``pi / (2 degree)`` in the angle ``arccos(1 - 2k/kmax)``."""
    mu, kint = chebyshev_moments(L, X, degree, kmax=kmax, mass=mass, per_column=True)
    if k is None:
        # interior Chebyshev-like grid: avoids the endpoint singularities
        k = 0.5 * kint * (1.0 - np.cos(np.pi * (np.arange(512) + 0.5) / 512))
    k = np.asarray(k, dtype=np.float64)
    g = jackson(mu.shape[0])
    gm = g[:, None] * mu
    gm[1:] *= 2.0
    t = np.clip(1.0 - 2.0 * k / kint, -1 + 1e-15, 1 - 1e-15)
    series = np.polynomial.chebyshev.chebval(t, gm)  # shape (d, len(k))
    rho = (series / (np.pi * np.sqrt(1.0 - t * t))) * (2.0 / kint)
    rho = rho.T
    return k, (rho if per_column else rho.sum(axis=1))


# ---------------------------------------------------------------- kmax
