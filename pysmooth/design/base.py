"""Filter designs: transfer functions f(k) of one variable, no mesh in sight.

A design is applied as ``y = f(K) x`` by ``pysmooth.filter``.  Every
design reports ``.response(k)`` (what filter applies, exactly), ``.degree``
(the number of mat-vecs it costs) and its coefficients; ``a * b`` applies
``b`` then ``a`` (the responses multiply).

Two primitive forms, matching the two C kernels:

- ``ProductDesign``: ``f(k) = prod_j (1 - s_j k)`` -- the lambda-mu
  algorithm (paper section 4, Fig. 3).
- ``ChebyshevDesign``: ``f(k) = (sum_j c_j T_j(1 - 2 k / kmax))^power``
  -- a Chebyshev series on the interval ``[0, kmax]`` evaluated with the
  three-term recurrence (section 6, Fig. 9).  ``kmax = 4`` is the paper's
  own variable ``T_j(1 - k/2)``; the default ``kmax = 2`` (the spectrum bound
  of any stochastic W) needs a lower degree for the same sharpness.
"""

import numpy as np

from .._core import validate as check


class UnstableDesignWarning(UserWarning):
    """A design amplifies some frequency of the operator's spectrum (|f| > 1
    in the stop band), so repeated application diverges."""


class Design:
    """Base class: a polynomial transfer function f(k)."""

    kmax = 2.0  # the interval [0, kmax] the design is meant for

    def response(self, k):  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def degree(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def stages(self):
        """The primitive designs, in the order they are applied."""
        return [self]

    def __mul__(self, other):
        if not isinstance(other, Design):
            return NotImplemented
        return CompositeDesign(other.stages() + self.stages())

    def plot(self, ax=None, *, db=False, kmax=None, label=None):
        """Draw the transfer function on ``[0, kmax]`` (default: the design's
        interval) with the pass band ``k_pb`` marked, on ``ax`` or a new
        figure (matplotlib: the ``plot`` extra); returns the axes."""
        from .._core.optional import require
        from .._core.plotting import mark_frequency

        plt = require("matplotlib.pyplot", "plot")
        top = float(self.kmax if kmax is None else kmax)
        if ax is None:
            _, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
        k = np.linspace(0.0, top, 1001)
        f = np.asarray(self.response(k), dtype=float)
        y = 20 * np.log10(np.maximum(np.abs(f), 1e-12)) if db else f
        ax.plot(k, y, label=label or getattr(self, "name", repr(self)))
        k_pb = getattr(self, "k_pb", None)
        if k_pb is not None:
            mark_frequency(ax, k_pb, "k_pb", color="0.5")
        ax.set_xlim(0.0, top)
        ax.set_xlabel("k (eigenvalue of the Laplacian K)")
        ax.set_ylabel("|f(k)| [dB]" if db else "f(k)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        return ax

    def summary(self):
        """Key numbers as a dict: name, degree (mat-vecs), interval, k_pb,
        f(k_pb), and max |f| beyond 2 k_pb (the stop band)."""
        k_pb = getattr(self, "k_pb", None)
        out = {
            "name": getattr(self, "name", type(self).__name__),
            "degree": int(self.degree),
            "kmax": float(self.kmax),
            "k_pb": None if k_pb is None else float(k_pb),
        }
        if k_pb is not None:
            out["f(k_pb)"] = float(self.response(k_pb))
            lo = min(2.0 * k_pb, float(self.kmax))
            out["max |f| on [2 k_pb, kmax]"] = float(
                np.max(np.abs(self.response(np.linspace(lo, float(self.kmax), 1001))))
            )
        return out

    def _repr_html_(self):
        rows = "".join(
            f"<tr><th style='text-align:left'>{k}</th><td>{_fmt(v)}</td></tr>"
            for k, v in self.summary().items()
        )
        return f"<table><caption>{type(self).__name__}</caption>{rows}</table>"

    def __call__(self, k):
        return self.response(k)


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return "&ndash;" if v is None else str(v)


def _as_k(k):
    return np.asarray(k, dtype=np.float64)


class ProductDesign(Design):
    """``f(k) = prod_j (1 - s_j k)``; one mat-vec per factor.

    factors : the scale factors s_j in the order they are applied (for
        Taubin: lambda, mu, lambda, mu, ...).
    """

    def __init__(self, factors, *, kmax=2.0, k_pb=None, name="product"):
        s = np.array(factors, dtype=np.float64).ravel()
        if not np.all(np.isfinite(s)):
            raise ValueError("factors must be finite")
        self.factors = s
        self.kmax = float(kmax)
        self.k_pb = k_pb
        self.name = name

    @property
    def degree(self):
        return int(self.factors.size)

    @property
    def coefficients(self):
        return self.factors

    def response(self, k):
        k = _as_k(k)
        out = np.ones_like(k)
        for s in self.factors:
            out = out * (1.0 - s * k)
        return out

    def __repr__(self):
        return f"ProductDesign({self.name}, degree={self.degree})"


def chebyshev_values(coeffs, t):
    """``sum_j c_j T_j(t)`` by the three-term recurrence (t array-like)."""
    t = _as_k(t)
    c = np.asarray(coeffs, dtype=np.float64)
    return np.polynomial.chebyshev.chebval(t, c)


class ChebyshevDesign(Design):
    """``f(k) = (sum_j c_j T_j(1 - 2 k / kmax))^power``.

    coeffs : c_0 .. c_N; ``degree = N * power`` mat-vecs.
    kmax : the right end of the design interval (2: stochastic W; 4: the
        paper's ``T_j(1 - k/2)``).  The same polynomial is applied whatever
        the operator, so ``response`` is exactly what ``filter`` does.
    """

    def __init__(self, coeffs, *, kmax=2.0, power=1, k_pb=None, name="chebyshev"):
        c = np.array(coeffs, dtype=np.float64).ravel()
        if c.size == 0:
            raise ValueError("a Chebyshev design needs at least one coefficient")
        if not np.all(np.isfinite(c)):
            raise ValueError("Chebyshev coefficients must be finite")
        self.coeffs = c
        self.kmax = check.positive_number(kmax, "kmax")
        self.power = check.count(power, "power", minimum=1)
        self.k_pb = k_pb
        self.name = name

    @property
    def degree(self):
        return (self.coeffs.size - 1) * self.power

    @property
    def coefficients(self):
        return self.coeffs

    @property
    def alpha(self):
        """The C kernel's scale: t = 1 - alpha k."""
        return 2.0 / self.kmax

    def response(self, k):
        return chebyshev_values(self.coeffs, 1.0 - self.alpha * _as_k(k)) ** self.power

    def __repr__(self):
        return f"ChebyshevDesign({self.name}, degree={self.degree}, kmax={self.kmax:g}, power={self.power})"


class CompositeDesign(Design):
    """Designs applied one after the other; the responses multiply."""

    def __init__(self, parts):
        self.parts = list(parts)

    def stages(self):
        return list(self.parts)

    @property
    def degree(self):
        return sum(p.degree for p in self.parts)

    @property
    def coefficients(self):
        return [p.coefficients for p in self.parts]

    @property
    def kmax(self):
        return min(p.kmax for p in self.parts)

    @property
    def k_pb(self):
        pbs = [p.k_pb for p in self.parts if getattr(p, "k_pb", None) is not None]
        return min(pbs) if pbs else None

    def response(self, k):
        out = np.ones_like(_as_k(k))
        for p in self.parts:
            out = out * p.response(k)
        return out

    def __repr__(self):
        return f"CompositeDesign({self.parts!r})"
