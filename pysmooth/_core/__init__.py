"""The glue between Python and the C library; the only importer of the
compiled extension.

- ``.kernels``: ``ffi`` and ``lib`` of the cffi extension;
- ``.errors``: the exceptions and the one C-code-to-exception mapping;
- ``.pointers``: numpy arrays as C pointers;
- ``.progress``: progress callbacks and exceptions raised in them;
- ``.validate``: argument checks at the Python boundary;
- ``.threads``: the kernels' thread count;
- ``.deprecation``: old import paths kept for one release.

Nothing here knows meshes, designs or grids: the layers above call these
helpers and never ``pysmooth._kernels`` directly.
"""

from . import validate
from .errors import CancelledError, PysmoothError, check, strerror
from .kernels import ffi, lib
from .pointers import bytes_ptr, dptr, ptr, ptr_or_null
from .progress import ProgressHook

__all__ = [
    "CancelledError",
    "ProgressHook",
    "PysmoothError",
    "bytes_ptr",
    "check",
    "dptr",
    "ffi",
    "lib",
    "ptr",
    "ptr_or_null",
    "strerror",
    "validate",
]
