"""The design layer: transfer functions f(k) of one variable, no mesh in sight.

A design is applied as ``y = f(K) x`` by ``pysmooth.filter``.  Every design
reports ``.response(k)`` (exactly what ``filter`` applies), ``.degree`` (the
number of mat-vecs it costs) and its coefficients; ``a * b`` applies ``b``
then ``a`` (the responses multiply).

- ``base``: the two primitive forms, ``ProductDesign`` (``prod_j (1 - s_j k)``,
  the lambda-mu algorithm) and ``ChebyshevDesign`` (a Chebyshev series on
  ``[0, kmax]``, the three-term recurrence), and their composition;
- ``lambda_mu``: ``taubin``, ``taubin_schedule``, ``lam_mu``,
  ``taubin_limit_lambda`` (section 4);
- ``windowed``: ``window``, ``bandpass``, ``highpass``, ``chebyshev``
  (section 5);
- ``minimax``: ``lowpass``, the lowest-degree design meeting a ripple and
  attenuation specification, and ``meets``.

Examples
--------
>>> import pysmooth
>>> d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=10)
>>> d.degree, round(float(d.response(0.0)), 12)
(20, 1.0)
>>> w = pysmooth.window(k_pb=0.1, degree=20, sigma="auto")
>>> round(float(w.response(0.1)), 9)
1.0
"""

from .base import (
    ChebyshevDesign,
    CompositeDesign,
    Design,
    ProductDesign,
    UnstableDesignWarning,
    chebyshev_values,
)
from .lambda_mu import TaubinDesign, lam_mu, taubin, taubin_limit_lambda, taubin_schedule
from .minimax import METHODS, LowpassDesign, SpecificationError, lowpass, meets
from .windowed import WINDOWS, WindowDesign, bandpass, chebyshev, highpass, window, window_weights

__all__ = [
    "METHODS",
    "WINDOWS",
    "ChebyshevDesign",
    "CompositeDesign",
    "Design",
    "LowpassDesign",
    "ProductDesign",
    "SpecificationError",
    "TaubinDesign",
    "UnstableDesignWarning",
    "WindowDesign",
    "bandpass",
    "chebyshev",
    "chebyshev_values",
    "highpass",
    "lam_mu",
    "lowpass",
    "meets",
    "taubin",
    "taubin_limit_lambda",
    "taubin_schedule",
    "window",
    "window_weights",
]
