"""Progress callbacks from the C kernels to Python.

C calls one trampoline with an opaque handle (``ctx``) that leads back to the
``ProgressHook`` of the call in progress, so concurrent calls from
several threads do not interfere.  An exception cannot cross C: it is
stored on the hook, the kernel is asked to stop, and the wrapper re-raises
it (KeyboardInterrupt and SystemExit included).
"""

from .errors import check
from .kernels import ffi, lib


def _stop_on_error(exc_type, exc_value, tb):
    """cffi's ``onerror`` of the trampoline: an exception raised anywhere in
    it -- by the callback, or a KeyboardInterrupt delivered as the trampoline
    is entered, before any of its code runs -- is kept on the hook and the
    kernel is told to stop (return 1); the wrapper re-raises it."""
    while tb is not None and tb.tb_frame.f_code is not _ps_progress_trampoline.__code__:
        tb = tb.tb_next
    ctx = None if tb is None else tb.tb_frame.f_locals.get("ctx")
    if ctx is not None:
        ffi.from_handle(ctx).error = exc_value
    return 1


@ffi.def_extern(onerror=_stop_on_error)
def _ps_progress_trampoline(ctx, done, total):
    callback = ffi.from_handle(ctx)
    return 1 if callback(int(done), int(total)) is False else 0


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
