"""The compiled C kernels: the one place that imports the cffi extension.

Every other module reaches the C library through ``pysmooth._core``
(``ffi``, ``lib`` and the helpers beside this module), so the extension's
name and the message for a missing build live here only.
"""

try:
    from .._kernels import ffi, lib
except ImportError as exc:  # pragma: no cover - only without a build
    raise ImportError(
        "pysmooth's compiled kernels (pysmooth._kernels) are missing; "
        "install the package with `pip install .` so that they are built"
    ) from exc

__all__ = ["ffi", "lib"]
