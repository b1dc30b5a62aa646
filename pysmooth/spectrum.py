"""The analysis layer: power spectrum estimates of per-vertex signals
(paper sections 7-8, DESIGN.md section 3 "spectrum by moments").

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

from . import _validate as check
from ._lib import check as check_code
from ._lib import lib, ptr
from .laplacian import Laplacian

METHODS = ("moments", "bank")


# ---------------------------------------------------------------- helpers
def _laplacian(L):
    if not isinstance(L, Laplacian):
        raise TypeError(f"L must be a pysmooth.Laplacian, got {type(L).__name__}")
    return L


def _operator(L):
    """K as scipy.sparse CSR in vertex order (built once per operator)."""
    K = getattr(_laplacian(L), "_spectrum_csr", None)
    if K is None:
        K = L.to_scipy()
        L._spectrum_csr = K  # cached: the operator never changes
    return K


def _mass(L, mass):
    if mass is None:
        mass = L.mass
    if mass is None:
        return np.ones(L.n)
    m = np.asarray(mass, dtype=np.float64).ravel()
    if m.shape != (L.n,) or not np.all(np.isfinite(m)) or np.any(m <= 0):
        raise ValueError(f"mass must hold {L.n} positive finite numbers")
    return m


def _interval(L, kmax):
    _laplacian(L)
    if kmax is None:
        return float(L.kmax)
    if isinstance(kmax, str):
        check.choice(kmax, "kmax", ("lanczos", "gershgorin"))
        return float(L.kmax) if kmax == "gershgorin" else estimate_kmax(L)
    return check.positive_number(kmax, "kmax")


def _signal(L, X):
    x, was_1d = check.signal(X, L.n, name="X")
    return x, was_1d


def jackson(n):
    """Jackson damping factors g_0..g_{n-1} for a series of n Chebyshev
    terms (g_0 = 1; the damped kernel is positive)."""
    n = check.count(n, "n", minimum=1)
    j = np.arange(n, dtype=np.float64)
    q = np.pi / (n + 1)
    return ((n - j + 1) * np.cos(q * j) + np.sin(q * j) / np.tan(q)) / (n + 1)


def _theta(k, kmax):
    t = np.clip(1.0 - 2.0 * np.asarray(k, dtype=np.float64) / kmax, -1.0, 1.0)
    return np.arccos(t)


def indicator_coefficients(a, b, kmax, n):
    """Chebyshev coefficients c_0..c_{n-1} (in t = 1 - 2k/kmax) of the
    indicator of the band ``a <= k < b`` (clipped to [0, kmax])."""
    ta, tb = _theta(a, kmax), _theta(b, kmax)
    j = np.arange(1, n)
    c = np.empty(n)
    c[0] = (tb - ta) / np.pi
    c[1:] = 2.0 * (np.sin(j * tb) - np.sin(j * ta)) / (j * np.pi)
    return c


def _edges(bands, kmax):
    if np.ndim(bands) == 0:
        m = check.count(bands, "bands", minimum=1)
        return np.linspace(0.0, kmax, m + 1)
    e = np.asarray(bands, dtype=np.float64).ravel()
    if e.size < 2 or not np.all(np.isfinite(e)) or np.any(np.diff(e) <= 0) or e[0] < 0:
        raise ValueError("bands must be a count or an increasing array of >= 2 edges, "
                         "starting at 0 or above")
    return e


def theta_edges(bands, kmax):
    """``bands + 1`` edges uniform in the Chebyshev angle
    (``k = kmax (1 - cos theta) / 2``): finer at low and high frequency,
    matching the resolution of a Chebyshev expansion."""
    m = check.count(bands, "bands", minimum=1)
    e = 0.5 * kmax * (1.0 - np.cos(np.linspace(0.0, np.pi, m + 1)))
    e[0], e[-1] = 0.0, kmax
    return e


# ---------------------------------------------------------------- moments
def chebyshev_moments(L, X, degree, *, kmax=None, mass=None, per_column=False):
    """The ``2 degree + 1`` moments ``mu_j = <x, T_j(I - 2K/kmax) x>_M`` of
    X from ``degree`` mat-vecs, summed over the columns (shape (2N+1,)) or
    per column (shape (2N+1, d)).  Returns ``(mu, kmax)``.

    Each mat-vec and its two dot products are one fused pass of the C
    kernel ``ps_chebyshev_moment_step`` (threaded; the same sums for any
    thread count), run in the operator's internal vertex order (the
    moments do not depend on the numbering)."""
    kint = _interval(L, kmax)
    m = _mass(L, mass)
    N = check.count(degree, "degree", minimum=1)
    x, _ = check.signal(X, L.n, name="X", reorder=L._internal if L.reordered else None)
    if L.reordered:
        m = m[L._perm]
    m = np.ascontiguousarray(m)
    a = 2.0 / kint
    d = x.shape[1]
    mu = np.empty((2 * N + 1, d))

    def dot(u, v):
        return np.einsum("ij,ij->j", m[:, None] * u, v)

    v0 = x  # our own copy: the recurrence overwrites it
    v1 = np.empty_like(x)
    check_code(lib.ps_matvec(L._op, d, ptr(v0), ptr(v1)), "moments")
    v1 *= -a
    v1 += v0
    mu[0] = dot(v0, v0)
    mu[1] = dot(v1, v0)
    mu[2] = 2.0 * dot(v1, v1) - mu[0]
    dots = np.empty(2 * d)
    work = np.empty(max(int(lib.ps_moment_work_size(L.n, d)), 1))
    for j in range(1, N):
        # v0 <- v2 = 2 (v1 - a K v1) - v0, dots = (<v2, v1>_M, <v2, v2>_M)
        check_code(lib.ps_chebyshev_moment_step(L._op, d, a, ptr(v1), ptr(v0), ptr(m),
                                                ptr(dots), ptr(work)), "moments")
        mu[2 * j + 1] = 2.0 * dots[:d] - mu[1]
        mu[2 * j + 2] = 2.0 * dots[d:] - mu[0]
        v0, v1 = v1, v0
    return (mu if per_column else mu.sum(axis=1)), kint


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
    least squares of degree N on 4N + 4 Chebyshev nodes."""
    th = _theta(edges, kint)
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
        hi = np.ones(M) if th[j + 1] >= np.pi else np.cos(
            0.5 * np.pi * _smoothstep((nodes - th[j + 1]) / w[j + 1] + 0.5))
        C[j] = np.polynomial.chebyshev.chebfit(np.cos(nodes), lo * hi, N)
    return C


def _bank_coefficients(edges, kint, N, window):
    from .design import window as window_design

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
        return window_design(k_pb=k, degree=N, window=window, kmax=kint).coeffs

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


def spectrum(L, X, *, bands=16, degree=None, method="moments", per_column=False,
             kmax=None, mass=None, window="complementary"):
    """Energy of X per band of eigenvalues of K (sections 7-8).

    L : :class:`pysmooth.Laplacian`.
    X : (n,) or (n, d) signal.
    bands : number of bands (a uniform partition of ``[0, kmax]``) or an
        increasing array of band edges.
    degree : mat-vecs to spend (default ``10 * number of bands``, the
        paper's advice for the bank); the moment method gets ``2 * degree``
        moments from them.
    method : "moments" (default) or "bank" (see the module docstring).
    per_column : energies per column, shape (bands, d), instead of summed.
    kmax : the Chebyshev interval ``[0, kmax]``: default ``L.kmax`` (the
        Gershgorin bound); a number, or "lanczos" for :func:`estimate_kmax`.
        It must bound the spectrum.
    mass : the inner product when ``L.mass`` is None (default: Euclidean).
    window : the bank's filters.  The bank measures ``||f_j(K) x||^2``, so
        where two neighbouring filters overlap an eigenvalue counts with
        weight ``f_j^2 + f_{j+1}^2``.  With the paper's windowed band-pass
        filters ("hanning", "hamming", "blackman", "rectangular": differences
        of low-pass designs) that is 1/2 at a band edge, and a white signal
        loses 2-3 % of its energy per band at degree 10 x bands (Hanning /
        Hamming; rectangular: about 1 %).  The default "complementary" bank
        has ``f_j^2 + f_{j+1}^2 = 1`` (see :func:`bank_coefficients`), so the
        bank's energies add up to the total, and stays within 1 % of the
        exact band energies at degree 10 x bands.

    Returns ``(edges, energy)``: ``edges`` has ``bands + 1`` entries and
    ``energy[j]`` is the energy with eigenvalues in ``[edges[j], edges[j+1])``
    (the last band includes its upper edge).
    """
    check.choice(method, "method", METHODS)
    kint = _interval(L, kmax)
    edges = _edges(bands, kint)
    nb = edges.size - 1
    N = 10 * nb if degree is None else check.count(degree, "degree", minimum=1)
    if method == "moments":
        mu, _ = chebyshev_moments(L, X, N, kmax=kint, mass=mass, per_column=True)
        g = jackson(mu.shape[0])
        hi = edges[1:].copy()
        if hi[-1] >= kint:
            hi[-1] = np.inf  # the top band closes the interval
        C = np.array([indicator_coefficients(a, b, kint, mu.shape[0])
                      for a, b in zip(edges[:-1], hi)])
        energy = (C * g) @ mu
    else:
        energy = _bank(L, X, edges, kint, N, mass, window)
    if not per_column:
        energy = energy.sum(axis=1)
    return edges, energy


def _bank(L, X, edges, kint, N, mass, window):
    K = _operator(L)
    m = _mass(L, mass)[:, None]
    x, _ = _signal(L, X)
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
def estimate_kmax(L, *, steps=40, mass=None, seed=0, margin=0.01, return_ritz=False):
    """A Lanczos estimate of the largest eigenvalue of K with a safety
    margin, meant as an upper bound (capped by the Gershgorin bound L.kmax).

    ``steps`` Lanczos iterations (full reorthogonalisation) on the symmetric
    form ``M^1/2 K M^-1/2`` from a seeded random start give the largest Ritz
    value theta and its residual ``r = beta_m |s_m|`` (``s_m``: last entry of
    the Ritz vector).  Returned: ``theta + r + margin * theta``.

    When the bound holds: for a self-adjoint K some eigenvalue lies in
    ``[theta - r, theta + r]`` (Kahan's residual bound) and theta never
    exceeds the largest eigenvalue.  The largest eigenvalue is that one
    (so the bound holds, before the margin is even added) unless the Krylov
    space has not yet found the top of the spectrum, i.e. the start vector
    is nearly orthogonal to the top eigenvectors; extreme Ritz values
    converge first and a random start rules this out in practice.  The
    relative ``margin`` (default 1 %) covers the remaining slack.  On the
    test meshes 40 steps give bounds 1-2 % above the true value (1.51 for a
    uniform Laplacian whose top eigenvalue is 1.49, Gershgorin says 2).
    When the Krylov space is exhausted (beta ~ 0) the Ritz values are exact.
    Without a mass (not self-adjoint, no ``mass=`` given) the Gershgorin
    bound ``L.kmax`` is returned unchanged.
    """
    _laplacian(L)
    if L.mass is None and mass is None:
        return float(L.kmax) if not return_ritz else (float(L.kmax), None)
    m = _mass(L, mass)
    steps = check.count(steps, "steps", minimum=1)
    steps = min(steps, L.n)
    r = np.sqrt(m)
    # symmetric form S = R K R^-1 (R = sqrt(M)): same eigenvalues
    rng = np.random.default_rng(seed)
    q = rng.standard_normal(L.n)
    q /= np.linalg.norm(q)
    # in the operator's internal numbering (the spectrum does not depend
    # on it): mat-vecs are then plain calls of the C kernel
    if L.reordered:
        r, q = r[L._perm], q[L._perm]
    Kv = np.empty(L.n)

    def K_times(v):
        v = np.ascontiguousarray(v)
        check_code(lib.ps_matvec(L._op, 1, ptr(v), ptr(Kv)), "estimate_kmax")
        return Kv

    Q = np.zeros((steps, L.n))
    alpha, beta = [], []
    b = 0.0
    for j in range(steps):
        Q[j] = q
        w = r * K_times(q / r)
        a = float(q @ w)
        w = w - a * q - (b * Q[j - 1] if j else 0.0)
        w -= Q[:j + 1].T @ (Q[:j + 1] @ w)  # full reorthogonalisation
        w -= Q[:j + 1].T @ (Q[:j + 1] @ w)
        alpha.append(a)
        b = float(np.linalg.norm(w))
        beta.append(b)
        if b < 1e-12 * max(abs(a), 1.0):
            break
        q = w / b
    T = np.diag(alpha) + np.diag(beta[:-1], 1) + np.diag(beta[:-1], -1)
    ritz, Z = np.linalg.eigh(T)
    # residual of the top Ritz pair: ||S z - theta z|| = beta_m |s_m|
    resid = abs(beta[-1] * Z[-1, -1])
    bound = min(float(ritz[-1] + max(resid, 1e-12 * abs(ritz[-1])) + margin * abs(ritz[-1])),
                float(L.kmax))
    return (bound, ritz) if return_ritz else bound


# ---------------------------------------------------------------- pass band
def cumulative_energy(L, X, k, *, degree=200, kmax=None, mass=None):
    """Jackson-damped estimate of the energy of X with eigenvalues in
    ``[0, k]`` for each k of an array, from ``degree`` mat-vecs."""
    mu, kint = chebyshev_moments(L, X, degree, kmax=kmax, mass=mass)
    g = jackson(mu.size)
    k = np.atleast_1d(np.asarray(k, dtype=np.float64))
    C = np.array([indicator_coefficients(-1.0, kk, kint, mu.size) for kk in k])
    return (C * g) @ mu, mu[0]


def choose_passband(L, X, *, eps=1e-3, bands=None, degree=400, kmax=None, mass=None,
                    grid=2048):
    """The smallest pass-band frequency k_pb such that the band ``[0, k_pb]``
    holds at least ``(1 - eps)`` of the energy of X (section 7).

    bands : None (default): the cumulative energy is estimated from
        ``degree`` mat-vecs (Chebyshev moments, Jackson damping) on a grid
        of ``grid`` values of k uniform in the Chebyshev angle, and the first
        grid value reaching ``1 - eps`` is returned.  The damping smears the
        strong low-frequency energy over about ``pi / (2 degree)`` in that
        angle, so the answer errs towards a slightly larger k_pb (more energy
        kept; a few per cent at the default degree).
        A count or an array of edges, as for :func:`spectrum`: the paper's
        rough estimate -- the upper edge of the first band at which the
        cumulative band energy reaches ``1 - eps``.
    """
    eps = float(eps)
    if not 0 < eps < 1:
        raise ValueError(f"eps must be in (0, 1), got {eps}")
    kint = _interval(L, kmax)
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


# ---------------------------------------------------------------- plots
def plot_spectrum(edges, energy, *, ax=None, path=None, title=None, log=True):
    """Bars of energy per band on a log scale, like the paper's Fig. 10.
    Draws on ``ax`` (or a new figure) and saves to ``path`` when given;
    returns the axes."""
    import matplotlib

    if ax is None and path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    edges = np.asarray(edges, dtype=float)
    e = np.asarray(energy, dtype=float)
    if e.ndim == 2:
        e = e.sum(axis=1)
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 3.5))
    total = e.sum() if e.sum() > 0 else 1.0
    frac = np.maximum(e / total, 1e-300)
    ax.bar(edges[:-1], frac, width=np.diff(edges), align="edge", edgecolor="k", linewidth=0.4)
    if log:
        ax.set_yscale("log")
        pos = frac[frac > 1e-300]
        ax.set_ylim(max(pos.min() / 3, 1e-18) if pos.size else 1e-18, 1.5)
    ax.set_xlim(edges[0], edges[-1])
    ax.set_xlabel("k (eigenvalue of K)")
    ax.set_ylabel("fraction of energy")
    if title:
        ax.set_title(title)
    if path is not None:
        (fig or ax.figure).savefig(path, dpi=120, bbox_inches="tight")
        if fig is not None:
            plt.close(fig)
    return ax
