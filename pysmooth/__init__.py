"""pysmooth: signal processing on meshes, graphs and grids.

Meshes and graphs (Taubin, Zhang, Golub): :class:`Laplacian` (the operator),
the :mod:`pysmooth.design` module (transfer functions), :func:`filter`
(apply, in C), :mod:`pysmooth.spectrum` (power spectrum, pass-band choice)
and :mod:`pysmooth.denoise` (parameter-free spectral Wiener denoising).  Grids (Gross, Kleiner, *Wiener Splines*): :mod:`pysmooth.spline`
(cardinal B-spline interpolation), :mod:`pysmooth.wiener` (Wiener fitting),
:mod:`pysmooth.fft` (exact FFT of any length), :mod:`pysmooth.metrics`.
"""
from . import denoise, design, fft, gridmesh, metrics, spectrum, spline, wiener
from ._lib import CancelledError, PysmoothError
from .apply import filter
from .design import UnstableDesignWarning, bandpass, highpass, taubin, taubin_schedule, window
from .laplacian import Laplacian
from .metrics import l2_error, linf_error, snr_db
from .spectrum import choose_passband, estimate_kmax
from .spline import condition_number, evaluate, interpolate, resample
from .threads import get_num_threads, num_threads, set_num_threads

__version__ = "0.2.0"

__all__ = [
    "Laplacian", "filter", "design", "taubin", "taubin_schedule", "window",
    "bandpass", "highpass", "UnstableDesignWarning", "CancelledError", "PysmoothError",
    "fft", "spline", "wiener", "metrics", "gridmesh", "spectrum", "denoise",
    "choose_passband", "estimate_kmax",
    "interpolate", "evaluate", "resample", "condition_number", "snr_db", "l2_error", "linf_error",
    "get_num_threads", "set_num_threads", "num_threads",
]
