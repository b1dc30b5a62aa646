"""An upper bound of the spectrum of an operator: a Lanczos estimate with a
safety margin, capped by the Gershgorin bound ``L.kmax``."""

import numpy as np

from .._core import check as check_code
from .._core import lib, ptr
from .._core import validate as check
from .common import as_laplacian, mass_of


def estimate_kmax(L, *, steps=30, mass=None, seed=0, margin=0.01, return_ritz=False, reorthogonalize=False):
    """A Lanczos estimate of the largest eigenvalue of K with a safety
    margin, meant as an upper bound (capped by the Gershgorin bound L.kmax).

    ``steps`` Lanczos iterations on the symmetric form ``M^1/2 K M^-1/2``
    from a seeded random start give the largest Ritz value theta and its
    residual ``r = beta_m |s_m|`` (``s_m``: last entry of the Ritz vector).
    Returned: ``theta + r + margin * theta``.  By default the plain
    three-term recurrence runs (about ``1.5 steps`` mat-vecs' time); in
    floating point it loses orthogonality and repeats converged Ritz values
    ("ghosts"), but every Ritz value still lies within its residual (plus a
    rounding term far below the margin) of an eigenvalue (Paige), so the
    bound is the same.  ``reorthogonalize=True`` orthogonalises against all
    earlier vectors (O(steps^2 n) work: the 0.2 behaviour).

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
    as_laplacian(L)
    if L.mass is None and mass is None:
        return float(L.kmax) if not return_ritz else (float(L.kmax), None)
    m = mass_of(L, mass)
    steps = check.count(steps, "steps", minimum=1)
    steps = min(steps, L.n)
    r = np.sqrt(m)
    # symmetric form S = R K R^-1 (R = sqrt(M)): same eigenvalues
    rng = np.random.default_rng(seed)
    q = rng.standard_normal(L.n)
    # dots by einsum, not BLAS: a threaded BLAS call leaves its threads
    # spinning, and they take the cores from the C kernel's threads in the
    # mat-vec that follows (on 2 cores this doubled the mat-vec's time)
    q /= np.sqrt(np.einsum("i,i", q, q))
    # in the operator's internal numbering (the spectrum does not depend
    # on it): mat-vecs are then plain calls of the C kernel
    kernel = L.kernel
    if kernel.reordered:
        r, q = r[kernel.order], q[kernel.order]
    Kv = np.empty(L.n)

    def K_times(v):
        v = np.ascontiguousarray(v)
        check_code(lib.ps_matvec(kernel.op, 1, ptr(v), ptr(Kv)), "estimate_kmax")
        return Kv

    alpha, beta = [], []
    b = 0.0
    if reorthogonalize:
        Q = np.zeros((steps, L.n))
        for j in range(steps):
            Q[j] = q
            w = r * K_times(q / r)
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
    else:
        q_prev = np.zeros_like(q)
        u = np.empty_like(q)
        for _ in range(steps):
            np.divide(q, r, out=u)
            w = K_times(u)
            w *= r
            a = float(np.einsum("i,i", q, w))
            w -= a * q
            w -= b * q_prev
            alpha.append(a)
            b = float(np.sqrt(np.einsum("i,i", w, w)))
            beta.append(b)
            if b < 1e-12 * max(abs(a), 1.0):
                break
            q_prev, q = q, w / b
    T = np.diag(alpha) + np.diag(beta[:-1], 1) + np.diag(beta[:-1], -1)
    ritz, Z = np.linalg.eigh(T)
    # residual of the top Ritz pair: ||S z - theta z|| = beta_m |s_m|
    resid = abs(beta[-1] * Z[-1, -1])
    bound = min(float(ritz[-1] + max(resid, 1e-12 * abs(ritz[-1])) + margin * abs(ritz[-1])), float(L.kmax))
    return (bound, ritz) if return_ritz else bound
