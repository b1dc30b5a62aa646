"""The compiled C kernels and the glue every wrapper needs: error codes to
exceptions, numpy arrays to C pointers, progress callbacks."""
import numpy as np

try:
    from ._kernels import ffi, lib
except ImportError as exc:  # pragma: no cover - only without a build
    raise ImportError(
        "pysmooth's compiled kernels (pysmooth._kernels) are missing; "
        "install the package with `pip install .` so that they are built"
    ) from exc


class PysmoothError(RuntimeError):
    """An error reported by the C library that is not a bad argument."""


class CancelledError(PysmoothError):
    """The progress callback asked a long computation to stop."""


_VALUE_ERRORS = {
    lib.PS_EINVAL, lib.PS_EINDEX, lib.PS_ENONFINITE, lib.PS_ENOTTRI,
    lib.PS_EDEGENERATE,
}


def check(code, what):
    """Raise the exception that matches a PS_E* code (no-op for PS_OK)."""
    if code == lib.PS_OK:
        return
    message = f"{what}: {ffi.string(lib.ps_strerror(code)).decode()}"
    if code in _VALUE_ERRORS:
        raise ValueError(message)
    if code == lib.PS_ECANCELLED:
        raise CancelledError(message)
    if code == lib.PS_ENOMEM:
        raise MemoryError(message)
    raise PysmoothError(message)


_CTYPES = {
    np.dtype(np.float64): "double *",
    np.dtype(np.float32): "float *",
    np.dtype(np.int64): "int64_t *",
    np.dtype(np.int32): "int32_t *",
    np.dtype(np.uint8): "unsigned char *",
}


def ptr(array):
    """A C pointer to the data of a C-contiguous numpy array (NULL for None).

    The array must stay alive while the pointer is used."""
    if array is None:
        return ffi.NULL
    if not array.flags.c_contiguous:
        raise ValueError("internal error: array passed to C is not contiguous")
    return ffi.cast(_CTYPES[array.dtype], ffi.from_buffer(array))


# --- progress callbacks -------------------------------------------------
# C calls one trampoline with an opaque handle (ctx) that leads back to the
# ProgressHook of the call in progress, so concurrent calls from several
# threads do not interfere.


@ffi.def_extern()
def _ps_progress_trampoline(ctx, done, total):
    callback = ffi.from_handle(ctx)
    try:
        return 1 if callback(int(done), int(total)) is False else 0
    except Exception:  # an exception cannot cross C: stop and re-raise later
        import sys
        callback.error = sys.exc_info()[1]
        return 1


class ProgressHook:
    """Wraps a Python ``progress(done, total)`` callable for the C kernels.

    ``progress`` may return False to cancel; an exception it raises is
    re-raised after the kernel stopped."""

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
