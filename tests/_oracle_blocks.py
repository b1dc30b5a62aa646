"""Independent oracle for operators that are block triangular rather than
self-adjoint: the "surface" rule of volume meshes and the crease rule.
Dense, from L.to_scipy(), without the C kernels (docs/design.md, "oracles
for tests").

Rows fall into three sets: Z, the empty rows; S, rows that read only S and
Z; U, the rest.  In the order (U, S, Z)

    K = [[A, B, E], [0, C, G], [0, 0, 0]]

with A self-adjoint in a diagonal mass m_U and C in m_S (the caller gives
them; their symmetry is checked).  For a polynomial p (a design's
response, interpolated exactly at its degree) and the eigendecompositions
A = P diag(a) P^-1, C = Q diag(c) Q^-1 (Daleckii-Krein),

    p(K') = [[p(A), P (p[a_i, c_j] o (P^-1 B Q)) Q^-1], [0, p(C)]]

on K' = [[A, B], [0, C]], with p[a, c] the divided difference, evaluated
without division by the Chebyshev recurrence
D_{n+1} = 2 x D_n + 2 T_n(y) - D_{n-1}, so equal or close eigenvalues of A
and C (symmetric meshes) cost no accuracy.  The empty rows are handled as
in tests/_oracle.py: p(K) x = [p(K') x' + g(K') K_{.Z} x_Z ; p(0) x_Z] with
g(k) = p[k, 0].
"""

import numpy as np
from numpy.polynomial import Chebyshev

DOMAIN = (0.0, 2.0)  # every operator tested here has its spectrum in [0, 2]


def divided_differences(coef, x, y):
    """p[x_i, y_j] for p = sum_n coef_n T_n(t), t = k - 1 (domain [0, 2])."""
    tx = np.asarray(x, dtype=float)[:, None] - 1.0
    ty = np.asarray(y, dtype=float)[None, :] - 1.0
    d_prev = np.zeros((tx.shape[0], ty.shape[1]))
    d_cur = np.ones_like(d_prev)  # D_1 = 1
    t_prev, t_cur = np.ones_like(ty), ty  # T_0(y), T_1(y)
    out = coef[1] * d_cur if len(coef) > 1 else np.zeros_like(d_prev)
    for n in range(1, len(coef) - 1):
        d_prev, d_cur = d_cur, 2 * tx * d_cur + 2 * t_cur - d_prev
        t_prev, t_cur = t_cur, 2 * ty * t_cur - t_prev
        out = out + coef[n + 1] * d_cur
    return out  # dt/dk = 1 on this domain


class BlockSpectrum:
    def __init__(self, K, upper, mass_upper, mass_lower):
        """K: the operator (sparse or dense); upper: mask of the rows U
        (the rest of the non-empty rows are S and must read only S and the
        empty rows); mass_*: the masses of U and S (n arrays, read on their
        rows)."""
        K = K.toarray() if hasattr(K, "toarray") else np.asarray(K)
        n = K.shape[0]
        empty = ~np.any(K != 0, axis=1)
        upper = np.asarray(upper, dtype=bool) & ~empty
        lower = ~upper & ~empty
        self.U, self.S, self.Z = np.flatnonzero(upper), np.flatnonzero(lower), np.flatnonzero(empty)
        assert not np.any(K[np.ix_(self.S, self.U)]), "S rows must not read U"
        self.K = K
        self.n = n
        self.asymmetry = 0.0
        self.blocks = []
        for rows, mass in ((self.U, mass_upper), (self.S, mass_lower)):
            r = np.sqrt(np.asarray(mass, dtype=float)[rows])
            Sym = r[:, None] * K[np.ix_(rows, rows)] / r[None, :]
            if rows.size:
                self.asymmetry = max(self.asymmetry, np.abs(Sym - Sym.T).max() / np.abs(Sym).max())
            k, Q = np.linalg.eigh(0.5 * (Sym + Sym.T))
            self.blocks.append((k, Q / r[:, None], Q.T * r[None, :]))  # eigenvalues, P, P^-1
        (a, P, Pi), (c, Q, Qi) = self.blocks
        self.k = np.concatenate([a, c])
        self.coupling = Pi @ K[np.ix_(self.U, self.S)] @ Q  # P^-1 B Q

    def _apply_free(self, coef, y):
        """p(K') y on the non-empty rows (U then S order in y's rows)."""
        (a, P, Pi), (c, Q, Qi) = self.blocks
        p = lambda k: Chebyshev(coef, domain=DOMAIN)(k)
        nu = len(self.U)
        yu, ys = y[:nu], y[nu:]
        qs = Qi @ ys
        top = P @ (p(a)[:, None] * (Pi @ yu))
        if len(c) and len(a):
            top += P @ ((divided_differences(coef, a, c) * self.coupling) @ qs)
        return np.vstack([top, Q @ (p(c)[:, None] * qs)])

    def apply(self, f, X, degree):
        """f(K) X for a design response f of polynomial degree ``degree``."""
        X = np.asarray(X, dtype=float).reshape(self.n, -1)
        coef = Chebyshev.interpolate(f, max(degree, 1), domain=DOMAIN).coef
        free = np.concatenate([self.U, self.S])
        out = np.empty_like(X)
        out[self.Z] = f(np.zeros(1))[0] * X[self.Z]
        y = self._apply_free(coef, X[free])
        if len(self.Z):
            # g(k) = p[k, 0], a polynomial of degree - 1
            g = lambda k: divided_differences(coef, np.atleast_1d(k), [0.0])[:, 0]
            gcoef = Chebyshev.interpolate(g, max(degree - 1, 1), domain=DOMAIN).coef
            y += self._apply_free(gcoef, self.K[np.ix_(free, self.Z)] @ X[self.Z])
        out[free] = y
        return out
