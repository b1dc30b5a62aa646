"""numpy arrays as C pointers, for the cffi calls.

The array must stay alive (be referenced) while C uses the pointer, and must
be C-contiguous: the helpers refuse anything else rather than copy silently.
"""

import numpy as np

from .kernels import ffi

_CTYPES = {
    np.dtype(np.float64): "double *",
    np.dtype(np.float32): "float *",
    np.dtype(np.int64): "int64_t *",
    np.dtype(np.int32): "int32_t *",
    np.dtype(np.uint8): "unsigned char *",
}


def ptr(array):
    """A typed C pointer to the data of a C-contiguous array (NULL for None)."""
    if array is None:
        return ffi.NULL
    if not array.flags.c_contiguous:
        raise ValueError("internal error: array passed to C is not contiguous")
    return ffi.cast(_CTYPES[array.dtype], ffi.from_buffer(array))


def ptr_or_null(array):
    """``ptr``, but NULL for an empty array (C reads no element of it)."""
    return ffi.NULL if array is None or array.size == 0 else ptr(array)


def dptr(array):
    """A ``double *`` to a C-contiguous float64 or complex128 array (complex
    values are interleaved doubles).  ``ffi.from_buffer`` with a type costs
    about a tenth of ``ffi.cast`` of the address, which matters for short
    transforms."""
    return ffi.from_buffer("double[]", array)


def bytes_ptr(array):
    """An untyped pointer to any C-contiguous array (row gathers, scratch)."""
    return ffi.from_buffer(array)
