"""pysmooth: signal processing on meshes, graphs and grids.

Layers (DESIGN.md section 2): :class:`Laplacian` (the operator), the
:mod:`pysmooth.design` module (transfer functions), :func:`filter` (apply,
in C), then analysis.
"""
from . import design
from ._lib import CancelledError, PysmoothError
from .apply import filter
from .design import UnstableDesignWarning, bandpass, highpass, taubin, taubin_schedule, window
from .laplacian import Laplacian

__version__ = "0.1.0"

__all__ = [
    "Laplacian", "filter", "design", "taubin", "taubin_schedule", "window",
    "bandpass", "highpass", "UnstableDesignWarning", "CancelledError", "PysmoothError",
]
