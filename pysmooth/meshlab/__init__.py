"""pysmooth filters for pymeshlab scripts (pymeshlab is needed: the
``meshlab`` extra).

- ``filters``: the filters, named and parametrised in pymeshlab's style
  (``apply_coord_lambda_mu_smoothing``, ``apply_coord_chebyshev_smoothing``,
  colour and quality versions, ``apply_coord_spectral_denoising``,
  ``apply_design``), and ``filter_list`` / ``filter_parameter_values``;
- ``layers``: signals in and out of pymeshlab layers, exactly;
- ``scripts``: MeshLab filter scripts (``.mlx``) of MeshLab's own smoothers,
  used by the comparison reports (``SCRIPTS_DIR``).
"""

import os

from .filters import (
    apply_color_chebyshev_smoothing_per_vertex,
    apply_color_lambda_mu_smoothing_per_vertex,
    apply_coord_chebyshev_smoothing,
    apply_coord_lambda_mu_smoothing,
    apply_coord_spectral_denoising,
    apply_design,
    apply_scalar_chebyshev_smoothing_per_vertex,
    apply_scalar_lambda_mu_smoothing_per_vertex,
    filter_list,
    filter_parameter_values,
    print_filter_parameter_list,
)
from .mlx import read_script, run_script, write_script
from .register import MESHLAB_NAMES, is_registered, register, unregister

SCRIPTS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scripts")

__all__ = [
    "MESHLAB_NAMES",
    "SCRIPTS_DIR",
    "apply_color_chebyshev_smoothing_per_vertex",
    "apply_color_lambda_mu_smoothing_per_vertex",
    "apply_coord_chebyshev_smoothing",
    "apply_coord_lambda_mu_smoothing",
    "apply_coord_spectral_denoising",
    "apply_design",
    "apply_scalar_chebyshev_smoothing_per_vertex",
    "apply_scalar_lambda_mu_smoothing_per_vertex",
    "filter_list",
    "filter_parameter_values",
    "is_registered",
    "print_filter_parameter_list",
    "read_script",
    "register",
    "run_script",
    "unregister",
    "write_script",
]
