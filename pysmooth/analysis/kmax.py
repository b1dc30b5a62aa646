"""An upper bound of the spectrum of an operator: a Lanczos estimate with a
safety margin, capped by the Gershgorin bound ``L.kmax``."""

import math

import numpy as np

from .._core import check as check_code
from .._core import lib, ptr
from .._core import validate as check
from .._core.blas import one_blas_thread
from .common import as_laplacian, mass_of


@one_blas_thread()
def estimate_kmax(L, *, steps=24, mass=None, seed=0, margin=0.01, return_ritz=False, reorthogonalize=False):
    """A Lanczos estimate of the largest eigenvalue of K with a safety
    margin, meant as an upper bound (capped by the Gershgorin bound L.kmax).

    ``steps`` Lanczos iterations on the symmetric form ``M^1/2 K M^-1/2``
    from a seeded random start (``M^1/2 v``, v uniform in [-1/2, 1/2) on
    the operator's internal rows, from ``numpy.random.default_rng(seed)``)
    give the largest Ritz value theta and its residual ``r = beta_m |s_m|``
    (``s_m``: last entry of the Ritz vector).
    Returned: ``theta + r + margin * theta``.  By default the plain
    three-term recurrence runs, each step one fused sweep of the C kernel
    ``ps_lanczos_step`` (the mat-vec, the recurrence and both dot products;
    about the time of one three-column mat-vec, and the same bits for any
    thread count), plus one streaming sweep for the last residual's norm.
    In floating point it loses orthogonality and repeats converged Ritz
    values ("ghosts"), but every Ritz value still lies within its residual
    (plus a rounding term far below the margin) of an eigenvalue (Paige), so
    the bound is the same.  ``reorthogonalize=True`` orthogonalises against
    all earlier vectors (numpy, O(steps^2 n) work: the 0.2 behaviour).

    When the bound holds: for a self-adjoint K some eigenvalue lies in
    ``[theta - r, theta + r]`` (Kahan's residual bound) and theta never
    exceeds the largest eigenvalue.  The largest eigenvalue is that one
    (so the bound holds, before the margin is even added) unless the Krylov
    space has not yet found the top of the spectrum, i.e. the start vector
    is nearly orthogonal to the top eigenvectors; extreme Ritz values
    converge first and a random start rules this out in practice.  The
    relative ``margin`` (default 1 %) covers the remaining slack.  The
    default 24 steps give bounds 1.0-2.0 % above the top eigenvalue on
    pymeshlab's sample meshes, spheres and a torus (30 steps: 0.9-2.0 %;
    ``benchmarks/kmax_bounds.py``),
    1.31 % on a 10^6-vertex uniform Laplacian (1.5162 against 1.4966, the
    largest Ritz value of 120 steps; 30 steps: 1.25 %; Gershgorin says 2):
    the margin, not the steps, sets the slack.
    When the Krylov space is exhausted (beta ~ 0) the Ritz values are exact.
    Without a mass (not self-adjoint, no ``mass=`` given) the Gershgorin
    bound ``L.kmax`` is returned unchanged.
    """
    as_laplacian(L)
    if L.mass is None and mass is None:
        return float(L.kmax) if not return_ritz else (float(L.kmax), None)
    m = mass_of(L, mass)
    steps = check.count(steps, "steps", minimum=1)
    steps = min(steps, L.n)
    # symmetric form S = R K R^-1 (R = sqrt(M)): same eigenvalues.  The
    # start is drawn in v-space (v = q / R, where <q, S q> = <v, K v>_M) and
    # in the operator's internal numbering (the spectrum depends on
    # neither): uniform in [-1/2, 1/2), any random start does, and drawing it
    # needs no normal deviates, no gather and no division by R
    v = np.random.default_rng(seed).random(L.n)
    v -= 0.5
    kernel = L.kernel
    m = np.ascontiguousarray(kernel.to_internal(m))
    if reorthogonalize:
        r = np.sqrt(m)
        q = r * v
        q /= np.sqrt(np.einsum("i,i", q, q))
        alpha, beta = _lanczos_reorthogonalized(kernel.op, r, q, steps)
    else:
        # mat-vecs are plain calls of the C kernel and there is no numpy
        # vector work at all (a threaded BLAS call would also leave its
        # threads spinning on the cores the C kernel's threads need); v
        # need not be a unit vector (its norm is the first sum of the first
        # sweep)
        alpha, beta = _lanczos(kernel.op, m, v, steps)
    T = np.diag(alpha) + np.diag(beta[:-1], 1) + np.diag(beta[:-1], -1)
    ritz, Z = np.linalg.eigh(T)
    # residual of the top Ritz pair: ||S z - theta z|| = beta_m |s_m|
    resid = abs(beta[-1] * Z[-1, -1])
    bound = min(float(ritz[-1] + max(resid, 1e-12 * abs(ritz[-1])) + margin * abs(ritz[-1])), float(L.kmax))
    return (bound, ritz) if return_ritz else bound


def _lanczos(op, m, start, steps):
    """``steps`` plain Lanczos steps in v-space (``v = q / sqrt(m)``: <q, S q>
    is <v, K v>_M) from ``start``, one fused C sweep each
    (``ps_lanczos_step``, the vectors normalised a step late so that no
    sweep waits for a norm; pysmooth.h gives the recurrence).  Returns the
    lists alpha and beta (``beta[-1]``: the norm of the last residual).
    start (n values, C-contiguous) is overwritten: it is one of the five
    vectors the recurrence needs."""
    n = start.shape[0]
    bufs = [np.empty(n) for _ in range(4)]
    zs = bufs[2:]
    dots = np.empty(2)
    work_bytes = int(lib.ps_moment_work_size(n, 1))
    work = np.empty(max(-(-work_bytes // 8), 1))
    coef = np.array([1.0, 0.0, 0.0])

    def sweep(z, r, r_prev, r_next, z_next):
        err = lib.ps_lanczos_step(
            op, ptr(m), ptr(coef), ptr(z), ptr(r), ptr(r_prev), ptr(r_next), ptr(z_next),
            ptr(dots), ptr(work), work_bytes,
        )  # fmt: skip
        check_code(err, "estimate_kmax")
        return float(dots[0]), float(dots[1])

    s2, rz = sweep(start, None, None, bufs[0], zs[0])  # r_0, K r_0
    r, r_prev, r_next = bufs[0], bufs[1], start  # r_j, r_{j-1}, r_{j+1}: rotated
    alpha, beta = [], []
    s_prev = 0.0
    for j in range(steps):
        s = math.sqrt(s2)
        a = rz / s2
        alpha.append(a)
        coef[:] = (1.0 / s, -a / s, -s / s_prev if j else 0.0)
        z_next = zs[(j + 1) % 2] if j + 1 < steps else None  # the last: its norm only
        s2, rz = sweep(zs[j % 2], r, r_prev if j else None, r_next, z_next)
        b = math.sqrt(s2)
        beta.append(b)
        if b < 1e-12 * max(abs(a), 1.0):
            break
        r_prev, r, r_next = r, r_next, r_prev
        s_prev = s
    return alpha, beta


def _lanczos_reorthogonalized(op, r, q, steps):
    """Lanczos on S = R K R^-1 from the unit vector q, each new vector
    orthogonalised twice against all earlier ones (numpy)."""
    n = q.shape[0]
    Kv = np.empty(n)

    def S_times(q):
        v = np.ascontiguousarray(q / r)
        check_code(lib.ps_matvec(op, 1, ptr(v), ptr(Kv)), "estimate_kmax")
        return r * Kv

    alpha, beta = [], []
    b = 0.0
    Q = np.zeros((steps, n))
    for j in range(steps):
        Q[j] = q
        w = S_times(q)
        a = float(q @ w)
        w = w - a * q - (b * Q[j - 1] if j else 0.0)
        w -= Q[: j + 1].T @ (Q[: j + 1] @ w)  # full reorthogonalisation
        w -= Q[: j + 1].T @ (Q[: j + 1] @ w)
        alpha.append(a)
        b = float(np.linalg.norm(w))
        beta.append(b)
        if b < 1e-12 * max(abs(a), 1.0):
            break
        q = w / b
    return alpha, beta
