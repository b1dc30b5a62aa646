"""Grids: cardinal B-spline interpolation as an inverse filter in Fourier
space, Wiener fitting, the exact FFT of any length behind them, error
norms, and meshes made from grids (Gross, Kleiner, *Wiener Splines*).

- ``fft``: DFTs of any length with numpy.fft's conventions;
- ``spline``: interpolate, evaluate, resample, condition numbers, poles;
- ``wiener``: Wiener least-squares fitting (``fit``), the estimated noise
  spectrum, ``ideal_lowpass``;
- ``metrics``: SNR in dB, L2 and Linf errors;
- ``gridmesh``: height fields and range maps to and from meshes;
- ``args``: the argument checks they share.
"""

from . import fft, gridmesh, metrics, spline, wiener
from .metrics import l2_error, linf_error, snr_db
from .spline import condition_number, evaluate, interpolate, resample

__all__ = [
    "condition_number",
    "evaluate",
    "fft",
    "gridmesh",
    "interpolate",
    "l2_error",
    "linf_error",
    "metrics",
    "resample",
    "snr_db",
    "spline",
    "wiener",
]
