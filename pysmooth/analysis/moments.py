"""Chebyshev moments of a signal on an operator (the kernel polynomial
method) and the band energies they give.

``N`` mat-vecs of the recurrence ``v_{j+1} = 2 t(K) v_j - v_{j-1}``,
``t(K) = I - 2 K / kmax``, give the ``2N + 1`` moments
``mu_j = <x, T_j(t(K)) x>_M`` (``T_m T_n = (T_{m+n} + T_{|m-n|}) / 2``); the
energy in a band of eigenvalues is ``sum_j g_j c_j mu_j`` with ``c_j`` the
Chebyshev coefficients of the band's indicator and ``g_j`` the Jackson
damping factors (docs/design.md, "spectrum by moments").
"""

import numpy as np

from .._core import check as check_code
from .._core import lib, ptr
from .._core import validate as check
from .common import as_laplacian, check_kmax, mass_of
from .kmax import estimate_kmax


def chebyshev_interval(L, kmax):
    """The right end of the Chebyshev interval: ``L.kmax`` (Gershgorin) for
    None or "gershgorin", ``estimate_kmax`` for "lanczos", else the
    number given."""
    as_laplacian(L)
    if kmax is None:
        return float(L.kmax)
    kmax = check_kmax(kmax)
    if isinstance(kmax, str):
        return float(L.kmax) if kmax == "gershgorin" else estimate_kmax(L)
    return kmax


def jackson(n):
    """Jackson damping factors g_0..g_{n-1} for a series of n Chebyshev
    terms (g_0 = 1; the damped kernel is positive)."""
    n = check.count(n, "n", minimum=1)
    j = np.arange(n, dtype=np.float64)
    q = np.pi / (n + 1)
    return ((n - j + 1) * np.cos(q * j) + np.sin(q * j) / np.tan(q)) / (n + 1)


def theta(k, kmax):
    """The Chebyshev angle ``arccos(1 - 2 k / kmax)`` of k (clipped)."""
    t = np.clip(1.0 - 2.0 * np.asarray(k, dtype=np.float64) / kmax, -1.0, 1.0)
    return np.arccos(t)


def indicator_coefficients(a, b, kmax, n):
    """Chebyshev coefficients c_0..c_{n-1} (in t = 1 - 2k/kmax) of the
    indicator of the band ``a <= k < b`` (clipped to [0, kmax])."""
    ta, tb = theta(a, kmax), theta(b, kmax)
    j = np.arange(1, n)
    c = np.empty(n)
    c[0] = (tb - ta) / np.pi
    c[1:] = 2.0 * (np.sin(j * tb) - np.sin(j * ta)) / (j * np.pi)
    return c


def band_edges(bands, kmax):
    """Edges of ``bands`` uniform bands on ``[0, kmax]``, or the increasing
    edges given (validated)."""
    if np.ndim(bands) == 0:
        m = check.count(bands, "bands", minimum=1)
        return np.linspace(0.0, kmax, m + 1)
    e = np.asarray(bands, dtype=np.float64).ravel()
    if e.size < 2 or not np.all(np.isfinite(e)) or np.any(np.diff(e) <= 0) or e[0] < 0:
        raise ValueError("bands must be a count or an increasing array of >= 2 edges, starting at 0 or above")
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
    kint = chebyshev_interval(L, kmax)
    m = mass_of(L, mass)
    N = check.count(degree, "degree", minimum=1)
    kernel = L.kernel
    x, _ = check.signal(X, L.n, name="X", reorder=kernel.reorder_hook())
    if kernel.reordered:
        m = m[kernel.order]
    m = np.ascontiguousarray(m)
    a = 2.0 / kint
    d = x.shape[1]
    mu = np.empty((2 * N + 1, d))

    def dot(u, v):
        return np.einsum("ij,ij->j", m[:, None] * u, v)

    v0 = x  # our own copy: the recurrence overwrites it
    v1 = np.empty_like(x)
    check_code(lib.ps_matvec(kernel.op, d, ptr(v0), ptr(v1)), "moments")
    v1 *= -a
    v1 += v0
    mu[0] = dot(v0, v0)
    mu[1] = dot(v1, v0)
    mu[2] = 2.0 * dot(v1, v1) - mu[0]
    dots = np.empty(2 * d)
    work_bytes = int(lib.ps_moment_work_size(L.n, d))
    work = np.empty(max(-(-work_bytes // 8), 1))
    for j in range(1, N):
        # v0 <- v2 = 2 (v1 - a K v1) - v0, dots = (<v2, v1>_M, <v2, v2>_M)
        check_code(
            lib.ps_chebyshev_moment_step(
                kernel.op, d, a, ptr(v1), ptr(v0), ptr(m), ptr(dots), ptr(work), work_bytes
            ),
            "moments",
        )
        mu[2 * j + 1] = 2.0 * dots[:d] - mu[1]
        mu[2 * j + 2] = 2.0 * dots[d:] - mu[0]
        v0, v1 = v1, v0
    return (mu if per_column else mu.sum(axis=1)), kint


def chebyshev_terms(L, X, degree, *, kmax, internal=False):
    """Yield ``(j, T_j(I - 2K/kmax) X)`` for j = 0..degree: one mat-vec a
    term (the moment kernel's recurrence).  The terms are in the operator's
    internal vertex order (``L.kernel.to_external`` maps them back) and
    their arrays are reused: copy what you keep.  ``internal=True``: X is
    in that order already (``L.kernel.to_internal``)."""
    kernel = L.kernel
    x, _ = check.signal(X, L.n, name="X", reorder=None if internal else kernel.reorder_hook())
    a = 2.0 / float(kmax)
    d = x.shape[1]
    v0 = x  # our own copy: the recurrence overwrites it
    yield 0, v0
    if degree < 1:
        return
    v1 = np.empty_like(v0)
    check_code(lib.ps_matvec(kernel.op, d, ptr(v0), ptr(v1)), "chebyshev_terms")
    v1 *= -a
    v1 += v0
    yield 1, v1
    dots = np.empty(2 * d)  # the step's dot products, not needed here
    work_bytes = int(lib.ps_moment_work_size(L.n, d))
    work = np.empty(max(-(-work_bytes // 8), 1))
    for j in range(2, degree + 1):
        check_code(
            lib.ps_chebyshev_moment_step(
                kernel.op, d, a, ptr(v1), ptr(v0), ptr(None), ptr(dots), ptr(work), work_bytes
            ),
            "chebyshev_terms",
        )
        v0, v1 = v1, v0
        yield j, v1


def chebyshev_node_fit(values, degree):
    """Chebyshev coefficients (in t = cos theta) of the least-squares fit of
    ``degree`` < M to ``values`` at the M = len(values) Gauss-Chebyshev
    nodes ``theta_m = pi (m + 1/2) / M``.  The polynomials are orthogonal
    on these nodes, so the fit is the truncated DCT-II ``y`` of the values:
    ``c_0 = y_0 / 2M``, ``c_j = y_j / M`` (scipy.fft).  numpy's ``chebfit``
    finds the same coefficients (within 4e-15 up to degree 256) by a BLAS least-squares
    solve, whose bits depend on BLAS's thread count from about degree 128
    on; these do not."""
    import scipy.fft

    values = np.asarray(values, dtype=np.float64)
    M = values.size
    if not 0 <= degree < M:
        raise ValueError(f"degree {degree} needs more than {degree} nodes, got {M}")
    c = scipy.fft.dct(values, type=2)[: degree + 1] / M
    c[0] *= 0.5
    return c


def band_energies(mu, edges, kint):
    """Energy per band ``[edges[j], edges[j+1])`` from moments ``mu`` (shape
    (2N+1,) or (2N+1, d)), Jackson-damped; a last edge at or above ``kint``
    closes the interval (its band includes its upper end)."""
    g = jackson(mu.shape[0])
    hi = np.asarray(edges[1:], dtype=np.float64).copy()
    if hi[-1] >= kint:
        hi[-1] = np.inf
    C = np.array([indicator_coefficients(a, b, kint, mu.shape[0]) for a, b in zip(edges[:-1], hi)])
    return (C * g) @ mu
