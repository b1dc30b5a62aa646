"""The analysis layer: what a signal holds at each frequency of an operator,
and what to do with it.

- ``power_spectrum``: energy per band of eigenvalues (moments or filter bank),
  the spectral density, the filter bank's coefficients;
- ``moments``: Chebyshev moments, Jackson damping, band indicators;
- ``kmax``: ``estimate_kmax``, a Lanczos bound of the spectrum;
- ``passband``: ``choose_passband`` and the cumulative energy;
- ``denoising``: parameter-free spectral Wiener denoising;
- ``noise``: noise level estimates (from the spectrum, from local surface fits);
- ``risk``: Stein's unbiased risk estimate of polynomial filters from moments;
- ``geometry``: bounding-box diagonal, signed volume, surface area.
"""

from .denoising import denoise, estimate_noise, gain_design, monotone_gain, noise_shape, wiener_gain
from .geometry import bbox_diagonal, signed_volume, surface_area
from .kmax import estimate_kmax
from .moments import (
    band_energies,
    chebyshev_moments,
    indicator_coefficients,
    jackson,
    theta_edges,
)
from .passband import choose_passband, cumulative_energy
from .power_spectrum import BANK_WINDOWS, METHODS, bank_coefficients, spectral_density, spectrum

__all__ = [
    "BANK_WINDOWS",
    "METHODS",
    "band_energies",
    "bank_coefficients",
    "bbox_diagonal",
    "chebyshev_moments",
    "choose_passband",
    "cumulative_energy",
    "denoise",
    "estimate_kmax",
    "estimate_noise",
    "gain_design",
    "indicator_coefficients",
    "jackson",
    "monotone_gain",
    "noise_shape",
    "signed_volume",
    "spectral_density",
    "spectrum",
    "surface_area",
    "theta_edges",
    "wiener_gain",
]
