"""Progress callbacks from the C kernels to Python.

C calls one trampoline with an opaque handle (``ctx``) that leads back to the
``ProgressHook`` of the call in progress, so concurrent calls from
several threads do not interfere.  An exception cannot cross C: the
trampoline stores it, asks the kernel to stop, and the wrapper re-raises it.
"""

import sys

from .errors import check
from .kernels import ffi, lib


@ffi.def_extern()
def _ps_progress_trampoline(ctx, done, total):
    callback = ffi.from_handle(ctx)
    try:
        return 1 if callback(int(done), int(total)) is False else 0
    except Exception:  # stop the kernel; re-raised by ProgressHook.finish
        callback.error = sys.exc_info()[1]
        return 1


class ProgressHook:
    """Wraps a Python ``progress(done, total)`` callable for the C kernels.

    ``progress`` may return False to cancel; an exception it raises is
    re-raised after the kernel stopped.  ``fn`` and ``handle`` are the two
    arguments the C kernels take (both NULL without a callback)."""

    def __init__(self, progress):
        self.progress = progress
        self.error = None
        self.handle = ffi.new_handle(self) if progress is not None else ffi.NULL

    def __call__(self, done, total):
        return self.progress(done, total)

    @property
    def fn(self):
        return lib._ps_progress_trampoline if self.progress is not None else ffi.NULL

    def reraise(self):
        if self.error is not None:
            raise self.error

    def finish(self, code, what):
        """After a kernel returned ``code``: re-raise the callback's own
        exception first, then map the code (``check``)."""
        self.reraise()
        check(code, what)
