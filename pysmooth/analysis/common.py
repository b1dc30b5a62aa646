"""Arguments every analysis takes: the operator, its inner product and the
Chebyshev interval ``[0, kmax]``."""

import numpy as np

from .._core import validate as check
from ..operator import Laplacian


def as_laplacian(L):
    """L itself, or TypeError when it is not a ``pysmooth.Laplacian``."""
    if not isinstance(L, Laplacian):
        raise TypeError(f"L must be a pysmooth.Laplacian, got {type(L).__name__}")
    return L


def mass_of(L, mass):
    """The diagonal inner product to use: ``mass`` when given, else
    ``L.mass``, else ones (Euclidean).  Validated: n positive finite values."""
    if mass is None:
        mass = L.mass
    if mass is None:
        return np.ones(L.n)
    m = np.asarray(mass, dtype=np.float64).ravel()
    if m.shape != (L.n,) or not np.all(np.isfinite(m)) or np.any(m <= 0):
        raise ValueError(f"mass must hold {L.n} positive finite numbers")
    return m


def check_kmax(kmax):
    """A number kmax > 0, or one of the names "lanczos" / "gershgorin"."""
    if isinstance(kmax, str):
        return check.choice(kmax, "kmax", ("lanczos", "gershgorin"))
    return check.positive_number(kmax, "kmax")
