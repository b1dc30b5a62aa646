"""pysmooth: signal processing on meshes, graphs and grids.

Meshes and graphs (Taubin, Zhang, Golub, *Optimal surface smoothing as
filter design*), one layer per subpackage, data flowing one way:

    operator  ->  design  ->  apply  ->  analysis  ->  report
    (K of a mesh)  (f(k))     (f(K) x)    (spectra)     (vs MeshLab)

Everyday calls, at the top level:

    Laplacian             the operator K = diag(s) - W of a mesh or graph:
                          Laplacian.from_mesh(V, F), .from_edges, .from_matrix
    taubin, taubin_schedule, window, bandpass, highpass, lowpass, chebyshev
                          filter designs (transfer functions f(k))
    filter(L, X, design)  y = f(K) X with the C kernels, for (n, d) signals
    smooth(mesh, design=None)
                          smooth a trimesh, PyVista, Open3D, meshio or pymeshlab
                          mesh (or a (V, F) tuple) in one call; returns a new
                          mesh of the same type
    spectrum(L, X)        energy per band of eigenvalues
    choose_passband(L, X) the pass band that keeps a share of the energy
    estimate_kmax(L)      an upper bound of the spectrum (Lanczos)
    denoise(L, X)         parameter-free spectral Wiener denoising
    interpolate, evaluate, resample, condition_number
                          cardinal B-splines on grids (Gross, Kleiner,
                          *Wiener Splines*)
    snr_db, l2_error, linf_error
                          error norms
    num_threads, get_num_threads, set_num_threads
                          threads of the C kernels (results do not depend
                          on them)

Subpackages for the rest:

    pysmooth.operator     the operator, its builders and memory order
    pysmooth.design       every design, their base classes, minimax lowpass
    pysmooth.analysis     spectra, moments, kmax, pass band, denoising,
                          geometric measures
    pysmooth.grids        fft (numpy.fft conventions, any length), spline,
                          wiener (Wiener fitting), metrics, gridmesh
    pysmooth.interop      other libraries' mesh objects as arrays and back
    pysmooth.scale        partitioned smoothing with N-ring halos (threads, Dask)
    pysmooth.meshlab      filters for pymeshlab scripts (extra: meshlab)
    pysmooth.report       comparison reports against MeshLab (extras:
                          meshlab, plot)
    pysmooth.cli          the ``pysmooth`` command line

Errors: bad arguments raise ValueError or TypeError saying what is
accepted; PysmoothError for a C-side failure, CancelledError when a
progress callback stops a computation.

Example:

    >>> import numpy as np, pysmooth
    >>> V = np.random.default_rng(0).random((4, 3))
    >>> L = pysmooth.Laplacian.from_mesh(V, [[0, 1, 2], [0, 2, 3]])
    >>> Y = pysmooth.filter(L, V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=10))
    >>> Y.shape
    (4, 3)
"""

from . import analysis, design, grids, operator
from ._core import CancelledError, PysmoothError
from ._core import deprecation as _deprecation
from ._core.threads import get_num_threads, num_threads, set_num_threads
from ._version import __version__
from .analysis import choose_passband, denoise, estimate_kmax, spectrum
from .apply import filter
from .design import (
    SpecificationError,
    UnstableDesignWarning,
    bandpass,
    chebyshev,
    highpass,
    lowpass,
    taubin,
    taubin_schedule,
    window,
)
from .grids import condition_number, evaluate, interpolate, l2_error, linf_error, resample, snr_db
from .operator import Laplacian
from .smoothing import smooth

__all__ = [
    "CancelledError",
    "Laplacian",
    "PysmoothError",
    "SpecificationError",
    "UnstableDesignWarning",
    "__version__",
    "analysis",
    "bandpass",
    "chebyshev",
    "choose_passband",
    "condition_number",
    "denoise",
    "design",
    "estimate_kmax",
    "evaluate",
    "filter",
    "get_num_threads",
    "grids",
    "highpass",
    "interpolate",
    "l2_error",
    "linf_error",
    "lowpass",
    "num_threads",
    "operator",
    "resample",
    "set_num_threads",
    "smooth",
    "snr_db",
    "spectrum",
    "taubin",
    "taubin_schedule",
    "window",
]

# The flat modules of version 0.2, kept for one release (DeprecationWarning).
_M = _deprecation.MovedModule
_MOVED = _deprecation.install(
    __name__,
    {
        "laplacian": _M("pysmooth.laplacian", ["pysmooth.operator.laplacian", "pysmooth.operator.build"]),
        "lowpass": _M("pysmooth.lowpass", ["pysmooth.design.minimax"]),
        "spectrum": _M(
            "pysmooth.spectrum",
            [
                "pysmooth.analysis.power_spectrum",
                "pysmooth.analysis.kmax",
                "pysmooth.analysis.moments",
                "pysmooth.analysis.passband",
                "pysmooth.report.plots",
            ],
        ),
        "denoise": _M("pysmooth.denoise", ["pysmooth.analysis.denoising"]),
        "fft": _M("pysmooth.fft", ["pysmooth.grids.fft"]),
        "spline": _M("pysmooth.spline", ["pysmooth.grids.spline", "pysmooth.grids.args"]),
        "wiener": _M(
            "pysmooth.wiener",
            ["pysmooth.grids.wiener"],
            renamed={
                "wiener": ("pysmooth.grids.wiener", "fit"),
                "lowpass": ("pysmooth.grids.wiener", "ideal_lowpass"),
            },
        ),
        "metrics": _M("pysmooth.metrics", ["pysmooth.grids.metrics"]),
        "gridmesh": _M("pysmooth.gridmesh", ["pysmooth.grids.gridmesh"]),
        "meshes": _M("pysmooth.meshes", ["pysmooth.files", "pysmooth.analysis.geometry"]),
        "render": _M("pysmooth.render", ["pysmooth.report.render"]),
        "threads": _M("pysmooth.threads", ["pysmooth._core.threads"]),
        "demo": _M("pysmooth.demo", ["pysmooth.cli.demo"]),
        "cli_spline": _M(
            "pysmooth.cli_spline", ["pysmooth.cli.spline_fit", "pysmooth.cli.warp", "pysmooth.cli.app"]
        ),
        "cli_spectrum": _M(
            "pysmooth.cli_spectrum",
            ["pysmooth.cli.spectrum", "pysmooth.cli.denoise", "pysmooth.files", "pysmooth.cli.app"],
        ),
    },
)
del _M


def __getattr__(name):
    return _deprecation.moved_attribute(__name__, _MOVED, name)
