"""Independent oracle: f(K) x from a dense eigendecomposition of
L.to_scipy(), without the C kernels (docs/design.md, "oracles for tests")."""

import numpy as np


class DenseSpectrum:
    """Eigendecomposition of K = L.to_scipy() for small operators.

    mass : the diagonal M in which the free block of K is self-adjoint.
    free : boolean mask of vertices whose rows are not empty (None: all).

    With fixed rows, K = [[A, B], [0, 0]] in (free, fixed) order, and
    f(K) x has fixed rows f(0) x_B and free rows f(A) x_F + g(A) B x_B with
    g(k) = (f(k) - f(0)) / k, since K^n = [[A^n, A^(n-1) B], [0, 0]].
    """

    def __init__(self, K, mass, free=None):
        K = K.toarray()
        n = K.shape[0]
        free = np.ones(n, dtype=bool) if free is None else np.asarray(free, dtype=bool)
        self.F = np.flatnonzero(free)
        self.B = np.flatnonzero(~free)
        A = K[np.ix_(self.F, self.F)]
        self.KB = K[np.ix_(self.F, self.B)]
        self.r = np.sqrt(mass[self.F])
        S = (self.r[:, None] * A) / self.r[None, :]
        self.asymmetry = np.abs(S - S.T).max() / max(np.abs(S).max(), 1e-300)
        self.k, self.Q = np.linalg.eigh(0.5 * (S + S.T))

    def _apply(self, g, Y):
        r, Q = self.r, self.Q
        return (Q @ (g[:, None] * (Q.T @ (r[:, None] * Y)))) / r[:, None]

    def coefficients(self, X):
        """xhat_i: coordinates of X (free rows) in the M-orthonormal basis."""
        return self.Q.T @ (self.r[:, None] * X[self.F])

    def apply(self, f, X):
        X = np.asarray(X, dtype=float).reshape(len(self.F) + len(self.B), -1)
        out = np.empty_like(X)
        fk = f(self.k)
        f0 = f(np.zeros(1))[0]
        out[self.B] = f0 * X[self.B]
        out[self.F] = self._apply(fk, X[self.F])
        if len(self.B):
            out[self.F] += self._apply((fk - f0) / self.k, self.KB @ X[self.B])
        return out
