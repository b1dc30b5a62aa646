"""Exact discrete Fourier transforms of any length, from the C kernels.

``fft``, ``ifft``, ``rfft``, ``irfft`` (and the n-D ``fftn``, ``ifftn``,
``rfftn``, ``irfftn``) follow the conventions of ``numpy.fft``: the forward
transform is ``X_k = sum_j x_j exp(-2 pi i j k / n)``, the inverse carries the
``1/n`` (``norm="backward"``; ``"ortho"`` and ``"forward"`` are accepted too).
Any length works: mixed radix 2/3/4/5/odd, and Bluestein's chirp-z for large
prime factors, never a zero padding that would change the period.

Plans (twiddle tables) are made once per length and kept in a small cache;
they are read-only, so the functions are thread-safe.
"""

import functools
import math

import numpy as np

from .._core import check, dptr, ffi, lib

__all__ = ["fft", "ifft", "rfft", "irfft", "fftn", "ifftn", "rfftn", "irfftn"]

_NORMS = ("backward", "ortho", "forward")


class _Plan:
    """Owns one C plan; freed with the object."""

    def __init__(self, n, kind):
        out = ffi.new("ps_fft_plan **")
        check(lib.ps_fft_plan_create(n, kind, out), f"FFT plan of length {n}")
        self.ptr = ffi.gc(out[0], lib.ps_fft_plan_destroy)
        self.n = n
        self.work_size = int(lib.ps_fft_work_size(self.ptr))  # bytes

    def work(self):
        return np.empty(max(-(-self.work_size // 8), 1))


@functools.lru_cache(maxsize=64)
def plan(n, real=False):
    """The cached plan of length ``n`` (complex, or real with ``real=True``)."""
    return _Plan(int(n), lib.PS_FFT_REAL if real else lib.PS_FFT_COMPLEX)


def _axis(a, axis):
    if a.ndim == 0:
        raise ValueError("a 0-d array has no axis to transform; pass an array with ndim >= 1")
    if not -a.ndim <= axis < a.ndim:
        raise ValueError(f"axis {axis} is out of range for an array with {a.ndim} dimensions")
    return axis % a.ndim


def _scale(norm, n, inverse):
    if norm not in _NORMS:
        raise ValueError(f"norm must be one of {_NORMS}, got {norm!r}")
    if norm == "ortho":
        return 1.0 / np.sqrt(n)
    if (norm == "backward") == inverse:
        return 1.0 / n
    return 1.0


def _split(shape, axis):
    outer = math.prod(shape[:axis])
    inner = math.prod(shape[axis + 1 :])
    return outer, inner


def _finite(a, what):
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what}: the input contains NaN or infinite values")


def _c2c(x, axis, sign, norm):
    a = np.ascontiguousarray(x, dtype=np.complex128)
    axis = _axis(a, axis)
    n = a.shape[axis]
    if n < 1:
        raise ValueError(f"cannot transform an empty axis (length 0, shape {a.shape})")
    if a.size == 0:
        return a.copy()
    p = plan(n)
    outer, inner = _split(a.shape, axis)
    w = p.work()
    scale = _scale(norm, n, sign > 0)
    if a is x or not a.flags.writeable or (isinstance(x, np.ndarray) and np.may_share_memory(a, x)):
        # out of place: the input is the caller's array (or a view of it)
        out = np.empty_like(a)
        check(
            lib.ps_fft_c2c_out(
                p.ptr, outer, inner, n * inner, inner, 1, dptr(a), dptr(out), sign, scale, dptr(w), w.nbytes
            ),
            "fft",
        )
        return out
    # a is a fresh conversion of x: transform it in place
    check(
        lib.ps_fft_c2c(p.ptr, outer, inner, n * inner, inner, 1, dptr(a), sign, scale, dptr(w), w.nbytes),
        "fft",
    )
    return a


def fft(x, axis=-1, norm="backward"):
    """Forward DFT of ``x`` along ``axis`` (as ``numpy.fft.fft``)."""
    return _c2c(x, axis, -1, norm)


def ifft(x, axis=-1, norm="backward"):
    """Inverse DFT of ``x`` along ``axis`` (as ``numpy.fft.ifft``)."""
    return _c2c(x, axis, +1, norm)


def rfft(x, axis=-1, norm="backward"):
    """DFT of real ``x`` along ``axis``: the ``n//2 + 1`` non-negative
    frequencies (as ``numpy.fft.rfft``).  Complex input is rejected."""
    if np.iscomplexobj(x):
        raise TypeError("rfft needs real input; use fft for complex arrays")
    a = np.ascontiguousarray(x, dtype=np.float64)
    axis = _axis(a, axis)
    n = a.shape[axis]
    if n < 1:
        raise ValueError(f"cannot transform an empty axis (length 0, shape {a.shape})")
    shape = list(a.shape)
    shape[axis] = n // 2 + 1
    out = np.empty(shape, dtype=np.complex128)
    if a.size == 0:
        return out
    p = plan(n, real=True)
    outer, inner = _split(a.shape, axis)
    w = p.work()
    m = n // 2 + 1
    check(
        lib.ps_fft_r2c(
            p.ptr,
            outer,
            inner,
            n * inner,
            inner,
            1,
            dptr(a),
            m * inner,
            inner,
            1,
            dptr(out),
            _scale(norm, n, False),
            dptr(w),
            w.nbytes,
        ),
        "rfft",
    )
    return out


def irfft(x, n=None, axis=-1, norm="backward"):
    """Inverse of ``rfft``: ``n`` real values (default ``2 (m - 1)`` for
    ``m`` input coefficients) along ``axis`` (as ``numpy.fft.irfft``).
    Only the first ``n//2 + 1`` coefficients are used; the imaginary parts of
    the zero (and Nyquist) coefficient are ignored."""
    a = np.ascontiguousarray(x, dtype=np.complex128)
    axis = _axis(a, axis)
    m = a.shape[axis]
    if n is None:
        n = 2 * (m - 1)
    n = int(n)
    if n < 1:
        raise ValueError(f"irfft needs an output length n >= 1 (got n={n} from {m} coefficients)")
    need = n // 2 + 1
    if m < need:
        raise ValueError(f"irfft of length {n} needs {need} coefficients along axis {axis}, got {m}")
    if m > need:
        a = np.ascontiguousarray(np.take(a, np.arange(need), axis=axis))
    shape = list(a.shape)
    shape[axis] = n
    out = np.empty(shape)
    if out.size == 0:
        return out
    p = plan(n, real=True)
    outer, inner = _split(shape, axis)
    w = p.work()
    check(
        lib.ps_fft_c2r(
            p.ptr,
            outer,
            inner,
            need * inner,
            inner,
            1,
            dptr(a),
            n * inner,
            inner,
            1,
            dptr(out),
            _scale(norm, n, True),
            dptr(w),
            w.nbytes,
        ),
        "irfft",
    )
    return out


def _axes(a, axes):
    nd = np.ndim(a)
    if axes is None:
        return tuple(range(nd))
    return tuple(int(ax) % nd if -nd <= int(ax) < nd else _axis(np.asarray(a), int(ax)) for ax in axes)


def fftn(x, axes=None, norm="backward"):
    """n-D forward DFT over ``axes`` (default all) by separable passes."""
    a = np.asarray(x)
    for ax in _axes(a, axes):
        a = fft(a, axis=ax, norm=norm)
    return np.asarray(a, dtype=np.complex128)


def ifftn(x, axes=None, norm="backward"):
    """n-D inverse DFT over ``axes`` (default all) by separable passes."""
    a = np.asarray(x)
    for ax in _axes(a, axes):
        a = ifft(a, axis=ax, norm=norm)
    return np.asarray(a, dtype=np.complex128)


def rfftn(x, axes=None, norm="backward"):
    """n-D DFT of real input: ``rfft`` along the last of ``axes``, then
    complex passes along the others (as ``numpy.fft.rfftn``)."""
    axes = _axes(x, axes)
    if not axes:
        raise ValueError("rfftn needs at least one axis")
    a = rfft(x, axis=axes[-1], norm=norm)
    for ax in axes[:-1]:
        a = fft(a, axis=ax, norm=norm)
    return a


def irfftn(x, s=None, axes=None, norm="backward"):
    """Inverse of ``rfftn``; ``s`` gives the output lengths along
    ``axes`` (default: as the input, with ``2 (m - 1)`` on the last axis)."""
    a = np.asarray(x)
    axes = _axes(a, axes)
    if not axes:
        raise ValueError("irfftn needs at least one axis")
    if s is not None and len(s) != len(axes):
        raise ValueError(f"s has {len(s)} lengths for {len(axes)} axes")
    for ax in axes[:-1]:
        a = ifft(a, axis=ax, norm=norm)
    n = None if s is None else s[-1]
    return irfft(a, n=n, axis=axes[-1], norm=norm)
