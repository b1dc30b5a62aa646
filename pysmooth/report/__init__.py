"""Comparison reports against MeshLab's own smoothing filters, and the
plots and renders they are made of (pymeshlab and matplotlib are needed:
the ``meshlab`` and ``plot`` extras).

- ``comparison``: run MeshLab's filters and pysmooth's designs on the same
  meshes and measure them (``compare``, ``compare_mesh``, ``methods``);
- ``html``: the report page, the CSV and the text table;
- ``plots``: transfer functions and spectra (``plot_spectrum``);
- ``render``: the pictures of each mesh: shaded (with a close-up of a
  detailed region) and coloured by displacement;
- ``shading``: the numpy z-buffer rasteriser and the shading behind them;
- ``viewer``: the interactive 3D view of the page (inline JavaScript).
"""

from .comparison import MESHLAB_FILTERS, MLX_PARAM_NAMES, compare, compare_mesh, methods
from .html import text_table, write_csv, write_html
from .plots import plot_spectrum, plot_transfer_functions

__all__ = [
    "MESHLAB_FILTERS",
    "MLX_PARAM_NAMES",
    "compare",
    "compare_mesh",
    "methods",
    "plot_spectrum",
    "plot_transfer_functions",
    "text_table",
    "write_csv",
    "write_html",
]
