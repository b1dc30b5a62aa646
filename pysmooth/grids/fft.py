"""Exact discrete Fourier transforms of any length, from the C kernels, with
the signatures and semantics of ``numpy.fft`` (numpy >= 2.0).

``fft, ifft, rfft, irfft, hfft, ihfft, fft2, ifft2, rfft2, irfft2, fftn,
ifftn, rfftn, irfftn, fftfreq, rfftfreq, fftshift, ifftshift`` take the
arguments of their numpy namesakes: ``n`` (crop or zero-pad the input along
the axis), ``axis``, ``s`` and ``axes`` for the n-D transforms (``-1`` in
``s`` keeps the input length, repeated axes are transformed again as numpy
does), ``norm`` (``None`` = ``"backward"``, ``"ortho"``, ``"forward"``) and
``out``.  The forward transform is ``X_k = sum_j x_j exp(-2 pi i j k / n)``.
Any length works: mixed radix 2/3/4/5/odd, and Bluestein's chirp-z for large
prime factors, never a zero padding that would change the period.

Dtypes follow numpy 2: bool and integer input is transformed as float64;
float16, float32 and complex64 give complex64 (``irfft``/``hfft``: float32,
float16 stays float16 as in numpy), float64 and complex128 give complex128
(float64).  The C kernels compute in double precision in every case and the
result is rounded to the single-precision type at the end, so single
precision results are correctly rounded double results (at least as
accurate as numpy's single-precision transform).  Long double input raises
``TypeError``.

``out`` (numpy >= 2.0): the result is written to ``out``, which is returned.
It must have the result's shape and a dtype the result casts to under the
``"same_kind"`` rule; it may overlap the input (``fft(x, out=x)`` works in
place).  The n-D transforms write every pass into ``out`` as numpy does, so
with ``s`` the lengths along the axes other than the last of ``axes`` must
already be the output lengths.  ``hfft``, ``ifft2`` and ``irfft2`` honour
``out`` too (numpy 2.0 - 2.4 ignore it there, numpy/numpy#30909).

Plans (twiddle tables) are made once per length and kept in a small cache;
they are read-only, so the functions are thread-safe.
"""

import functools
import math
import operator
import threading
import warnings

import numpy as np

from .._core import check, dptr, ffi, lib

# numpy's AxisError (a ValueError and an IndexError): numpy.exceptions from 1.25
_AxisError = getattr(getattr(np, "exceptions", np), "AxisError")  # noqa: B009

__all__ = [
    "fft",
    "fft2",
    "fftfreq",
    "fftn",
    "fftshift",
    "hfft",
    "ifft",
    "ifft2",
    "ifftn",
    "ifftshift",
    "ihfft",
    "irfft",
    "irfft2",
    "irfftn",
    "rfft",
    "rfft2",
    "rfftfreq",
    "rfftn",
]

_F16 = np.dtype(np.float16)
_F32 = np.dtype(np.float32)
_F64 = np.dtype(np.float64)
_C64 = np.dtype(np.complex64)
_C128 = np.dtype(np.complex128)

_NORM_ERROR = 'Invalid norm value {!r}; should be "backward", "ortho" or "forward".'


class _Plan:
    """Owns one C plan; freed with the object."""

    def __init__(self, n, kind):
        out = ffi.new("ps_fft_plan **")
        check(lib.ps_fft_plan_create(n, kind, out), f"FFT plan of length {n}")
        self.ptr = ffi.gc(out[0], lib.ps_fft_plan_destroy)
        self.n = n
        self.work_size = int(lib.ps_fft_work_size(self.ptr))  # bytes
        self._words = max(-(-self.work_size // 8), 1)

    def work(self):
        return np.empty(self._words)


@functools.lru_cache(maxsize=64)
def plan(n, real=False):
    """The cached plan of length ``n`` (complex, or real with ``real=True``)."""
    return _Plan(int(n), lib.PS_FFT_REAL if real else lib.PS_FFT_COMPLEX)


# ------------------------------------------------------------ arguments


def _axis_index(axis, ndim):
    """``axis`` in ``0 .. ndim-1``; numpy's AxisError (a ValueError and an
    IndexError) when it is out of range, TypeError when not an integer."""
    if type(axis) is int and -ndim <= axis < ndim:
        return axis % ndim
    try:
        ax = operator.index(axis)
    except TypeError:
        raise TypeError(f"axis must be an integer, got {axis!r}") from None
    if not -ndim <= ax < ndim:
        raise _AxisError(ax, ndim)
    return ax % ndim


def _npoints(n, default, why):
    """The transform length: ``n`` (an integer >= 1) or ``default``;
    ``why()`` explains a default below 1."""
    if n is None:
        n = default
        if n < 1:
            raise ValueError(f"Invalid number of FFT data points ({n}) specified: {why()}.")
        return n
    n = operator.index(n)
    if n < 1:
        raise ValueError(f"Invalid number of FFT data points ({n}) specified: n must be at least 1.")
    return n


def _scale(norm, n, inverse):
    """The factor of a transform of length ``n`` (numpy's ``norm``)."""
    if norm is None or (isinstance(norm, str) and norm == "backward"):
        return 1.0 / n if inverse else 1.0
    if isinstance(norm, str) and norm == "ortho":
        return 1.0 / math.sqrt(n)
    if isinstance(norm, str) and norm == "forward":
        return 1.0 if inverse else 1.0 / n
    raise ValueError(_NORM_ERROR.format(norm))


_SWAP = {None: "forward", "backward": "forward", "ortho": "ortho", "forward": "backward"}


def _swap_norm(norm):
    """The norm of the opposite direction (hfft is an irfft of the conjugate)."""
    try:
        return _SWAP[norm]
    except (KeyError, TypeError):
        raise ValueError(_NORM_ERROR.format(norm)) from None


def _check_dtype(dt, name):
    if dt.kind not in "biufc":
        raise TypeError(
            f"{name}: unsupported input dtype {dt}; bool, integer, float or complex values are needed"
        )
    if (dt.kind == "f" and dt.itemsize > 8) or (dt.kind == "c" and dt.itemsize > 16):
        raise TypeError(
            f"{name}: long double input ({dt}) is not supported: pysmooth computes in double "
            "precision; convert it with .astype(np.float64) or .astype(np.complex128)"
        )


def _complex_of(dt):
    """numpy 2's complex result type of a transform of ``dt`` (result_type(dt, 1j))."""
    if (dt.kind == "f" and dt.itemsize <= 4) or (dt.kind == "c" and dt.itemsize <= 8):
        return _C64
    if dt.kind in "fc" and dt.itemsize > (8 if dt.kind == "f" else 16):
        return np.dtype(np.clongdouble)  # only an out= dtype of fftn/rfftn reaches here
    return _C128


def _real_of(dt):
    """numpy 2's real result type of irfft/hfft of ``dt`` (result_type(dt.real, 1.0))."""
    if dt.kind == "f" and dt.itemsize == 2:
        return _F16
    if (dt.kind == "f" and dt.itemsize == 4) or (dt.kind == "c" and dt.itemsize == 8):
        return _F32
    return _F64


def _check_out(out, shape, axis, n_out, result, name):
    """numpy 2's checks of ``out`` for one 1-D pass on an input of ``shape``."""
    if not isinstance(out, np.ndarray):
        raise TypeError(
            f"return arrays must be of ArrayType (out must be a numpy array, got {type(out).__name__})"
        )
    want = shape[:axis] + (n_out,) + shape[axis + 1 :]
    if out.shape != want:
        raise ValueError(
            f"output array has wrong shape: {name} gives shape {want}, out has shape {out.shape}"
        )
    if not np.can_cast(result, out.dtype, casting="same_kind"):
        raise TypeError(
            f"Cannot cast ufunc '{name}' output from {result!r} to {out.dtype!r} with casting rule 'same_kind'"
        )
    if not out.flags.writeable:
        raise ValueError("output array is read-only")


# ------------------------------------------------------------ C calls


def _usable(arr, dtype):
    """Whether C can address ``arr`` as it is: that dtype (native byte
    order), aligned, strides whole elements."""
    return (
        arr.dtype == dtype
        and arr.flags.aligned
        and all(s % arr.itemsize == 0 for s in arr.strides)
        and all(s != 0 for s, d in zip(arr.strides, arr.shape) if d > 1)
    )


def _ptr(arr):
    """A ``double *`` to element 0 of an array of doubles or complex values."""
    if arr.flags.c_contiguous:
        return dptr(arr)
    if arr.flags.f_contiguous:
        return dptr(arr.T)
    return ffi.cast("double *", arr.ctypes.data)


def _batch(arrays, axis):
    """The lines along ``axis`` of arrays that agree in every other
    dimension, as at most two strided batch dimensions per array:
    ``(outer, inner, [(s_outer, s_axis, s_inner) per array])`` in
    elements, or None when the other dimensions do not merge into two."""
    first = arrays[0]
    shape = first.shape
    el = [[s // a.itemsize for s in a.strides] for a in arrays]
    dims = sorted((d for d in range(len(shape)) if d != axis and shape[d] != 1), key=lambda d: -abs(el[0][d]))
    groups = []  # [size, [stride per array]], slowest first
    for d in dims:
        st = [e[d] for e in el]
        if groups and all(g == s * shape[d] for g, s in zip(groups[-1][1], st)):
            groups[-1] = [groups[-1][0] * shape[d], st]
        else:
            groups.append([shape[d], st])
    if len(groups) > 2:
        return None
    while len(groups) < 2:
        groups.insert(0, [1, [0] * len(arrays)])
    (outer, so), (inner, si) = groups
    return outer, inner, [(so[k], el[k][axis], si[k]) for k in range(len(arrays))]


def _split(shape, axis):
    """(outer, inner): the products of the lengths before and after ``axis``."""
    if len(shape) == 1:
        return 1, 1
    return math.prod(shape[:axis]), math.prod(shape[axis + 1 :])


def _along(axis, start, stop):
    return (slice(None),) * axis + (slice(start, stop),)


def _fill(target, a, axis, n):
    """``target`` (length ``n`` along ``axis``) = ``a`` cropped or
    zero-padded to ``n``, converted; numpy resolves any overlap."""
    m = a.shape[axis]
    if m == n:
        np.copyto(target, a, casting="unsafe")
        return
    k = min(m, n)
    np.copyto(target[_along(axis, 0, k)], a[_along(axis, 0, k)], casting="unsafe")
    if n > m:
        target[_along(axis, m, None)] = 0


def _same_view(a, b):
    return (
        a.dtype == b.dtype
        and a.shape == b.shape
        and a.strides == b.strides
        and a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
    )


def _source(a, axis, n, dtype):
    """``a`` with length ``n`` along ``axis`` and ``dtype``: a view of ``a``
    when that is possible (cropping), else a converted, zero-padded copy laid
    out like ``a``."""
    if n <= a.shape[axis] and _usable(a, dtype):
        return a if n == a.shape[axis] else a[_along(axis, 0, n)]
    shape = a.shape[:axis] + (n,) + a.shape[axis + 1 :]
    src = np.empty_like(a, shape=shape, dtype=dtype)
    _fill(src, a, axis, n)
    return src


def _c2c(a, n, axis, sign, scale, dst=None):
    """Complex transform of length ``n`` along ``axis`` of ``a`` (cropped or
    zero-padded), into ``dst`` (complex128, the output shape) or a new array."""
    if dst is a and a.dtype == _C128 and a.size and a.flags.c_contiguous and a.flags.aligned:
        # in place on a C-contiguous array (the later passes of fftn)
        outer, inner = _split(a.shape, axis)
        p = plan(n)
        w = p.work()
        check(
            lib.ps_fft_c2c(p.ptr, outer, inner, n * inner, inner, 1, dptr(a), sign, scale, dptr(w), w.nbytes),
            "fft",
        )
        return a
    if dst is None and n == a.shape[axis] and a.size and a.flags.c_contiguous and a.flags.aligned:
        # the common case, without the layout analysis: (outer, n, inner)
        outer, inner = _split(a.shape, axis)
        p = plan(n)
        w = p.work()
        if a.dtype == _C128:
            dst = np.empty(a.shape, _C128)
            check(
                lib.ps_fft_c2c_out(
                    p.ptr,
                    outer,
                    inner,
                    n * inner,
                    inner,
                    1,
                    dptr(a),
                    dptr(dst),
                    sign,
                    scale,
                    dptr(w),
                    w.nbytes,
                ),
                "fft",
            )
            return dst
        dst = a.astype(_C128)  # a fresh conversion: transformed in place
        check(
            lib.ps_fft_c2c(
                p.ptr, outer, inner, n * inner, inner, 1, dptr(dst), sign, scale, dptr(w), w.nbytes
            ),
            "fft",
        )
        return dst
    if dst is None:
        dst = np.empty_like(a, shape=a.shape[:axis] + (n,) + a.shape[axis + 1 :], dtype=_C128)
    if dst.size == 0:
        return dst
    p = plan(n)
    w = p.work()
    if (
        n == a.shape[axis]
        and _usable(a, _C128)
        and a.strides == dst.strides
        and not np.may_share_memory(a, dst)
    ):
        lay = _batch([dst], axis)
        if lay is not None:
            # out of place: the first stage reads the caller's array
            outer, inner, ((so, sa, si),) = lay
            check(
                lib.ps_fft_c2c_out(
                    p.ptr, outer, inner, so, sa, si, _ptr(a), _ptr(dst), sign, scale, dptr(w), w.nbytes
                ),
                "fft",
            )
            return dst
    lay = _batch([dst], axis) if _usable(dst, _C128) else None
    target = dst if lay is not None else np.empty(dst.shape, _C128)
    if target is not dst:
        lay = _batch([target], axis)
    if not _same_view(a, target):
        _fill(target, a, axis, n)
    outer, inner, ((so, sa, si),) = lay
    check(
        lib.ps_fft_c2c(p.ptr, outer, inner, so, sa, si, _ptr(target), sign, scale, dptr(w), w.nbytes),
        "fft",
    )
    if target is not dst:
        np.copyto(dst, target)
    return dst


def _real_pass(kind, a, n, axis, scale, dst=None):
    """``"r2c"``: rfft of length ``n`` of real ``a`` (complex128 result with
    n//2 + 1 values along ``axis``); ``"c2r"``: irfft to ``n`` real values
    of the first n//2 + 1 coefficients of ``a`` (float64 result)."""
    h = n // 2 + 1
    m = a.shape[axis]
    if (
        dst is None
        and a.size
        and a.flags.c_contiguous
        and a.flags.aligned
        and (
            (kind == "r2c" and a.dtype == _F64 and n <= m) or (kind == "c2r" and a.dtype == _C128 and h <= m)
        )
    ):
        # the common case, without the layout analysis: (outer, m, inner)
        # lines of the input, the first n (or h) values of each used
        outer, inner = _split(a.shape, axis)
        n_out = h if kind == "r2c" else n
        dst = np.empty(a.shape[:axis] + (n_out,) + a.shape[axis + 1 :], _C128 if kind == "r2c" else _F64)
        p = plan(n, real=True)
        w = p.work()
        fn = lib.ps_fft_r2c if kind == "r2c" else lib.ps_fft_c2r
        check(
            fn(
                p.ptr,
                outer,
                inner,
                m * inner,
                inner,
                1,
                dptr(a),
                n_out * inner,
                inner,
                1,
                dptr(dst),
                scale,
                dptr(w),
                w.nbytes,
            ),
            "rfft" if kind == "r2c" else "irfft",
        )
        return dst
    if kind == "r2c":
        src = _source(a, axis, n, _F64)
        rdt, n_out = _C128, h
    else:
        src = _source(a, axis, h, _C128)
        rdt, n_out = _F64, n
    if dst is None:
        dst = np.empty_like(a, shape=a.shape[:axis] + (n_out,) + a.shape[axis + 1 :], dtype=rdt)
    if dst.size == 0:
        return dst
    target = dst if _usable(dst, rdt) else np.empty(dst.shape, rdt)
    if np.may_share_memory(src, target):
        src = src.copy()
    lay = _batch([src, target], axis)
    if lay is None:
        src = np.ascontiguousarray(src)
        if not target.flags.c_contiguous:
            target = np.empty(dst.shape, rdt)
        lay = _batch([src, target], axis)
    outer, inner, ((iso, isa, isi), (oso, osa, osi)) = lay
    p = plan(n, real=True)
    w = p.work()
    fn = lib.ps_fft_r2c if kind == "r2c" else lib.ps_fft_c2r
    check(
        fn(
            p.ptr,
            outer,
            inner,
            iso,
            isa,
            isi,
            _ptr(src),
            oso,
            osa,
            osi,
            _ptr(target),
            scale,
            dptr(w),
            w.nbytes,
        ),
        "rfft" if kind == "r2c" else "irfft",
    )
    if target is not dst:
        np.copyto(dst, target)
    return dst


def _run(kind, a, n, axis, scale, inverse, dst=None):
    if kind == "c2c":
        return _c2c(a, n, axis, 1 if inverse else -1, scale, dst)
    return _real_pass(kind, a, n, axis, scale, dst)


# ------------------------------------------------------------ 1-D


def _pass_spec(kind, name, shape, n, axis, norm, inverse):
    """numpy's argument handling of one 1-D transform of an array of ``shape``:
    ``(axis, n, n_out, scale)``."""
    ax = _axis_index(axis, len(shape))
    m = shape[ax]
    if kind == "c2r":
        n = _npoints(
            n, 2 * (m - 1), lambda: f"{name} of {m} coefficient(s) gives 2 (m - 1) points by default; pass n"
        )
    else:
        n = _npoints(n, m, lambda: f"the axis to transform is empty (shape {tuple(shape)}, axis {ax})")
    scale = _scale(norm, n, inverse)
    return ax, n, (n // 2 + 1 if kind == "r2c" else n), scale


_RULES: dict = {}


def _result_type(kind, name, dt):
    """The result dtype of a pass of ``kind`` on ``dt`` (numpy 2's rules)."""
    try:
        return _RULES[kind, dt]
    except KeyError:
        pass
    if kind == "r2c" and dt.kind == "c":
        raise TypeError(f"{name} needs real input, got {dt}; use fft for complex arrays")
    res = _real_of(dt) if kind == "c2r" else _complex_of(dt)
    _RULES[kind, dt] = res
    return res


_CHECKED: set = set()


def _check_input(dt, name):
    """Refuses what the double-precision kernels cannot take exactly."""
    if dt in _CHECKED:
        return
    _check_dtype(dt, name)
    _CHECKED.add(dt)


# A short transform's own scratch and its C pointer, kept for the calling
# thread (threading.local: plans are shared, scratch may not be): a fresh
# buffer and pointer cost about a tenth of a 1024-point transform.  Kept
# only up to _KEPT_WORK_BYTES (the blocked paths' buffers make every plan
# of up to 16384 points want about 512 KiB).
_KEPT_WORK_BYTES = 1 << 20
_kept = threading.local()


def _kept_work(p):
    """``(pointer, bytes)`` of scratch for plan ``p``: this thread's kept
    buffer when ``p``'s fits in ``_KEPT_WORK_BYTES``, else a fresh one."""
    need = p.work_size
    if need > _KEPT_WORK_BYTES:
        w = p.work()
        return dptr(w), w.nbytes
    got = getattr(_kept, "work", None)
    if got is None or got[1] < need:
        w = np.empty(max(-(-need // 8), 1))
        got = _kept.work = (dptr(w), w.nbytes, w)
    return got[0], got[1]


def _line(a, axis, inverse):
    """fft or ifft (n, norm and out None) of ``a`` when it is one aligned,
    contiguous complex128 line of at least one value, else None: the
    general path's C call without its argument analysis, which costs as
    much as a short transform itself (same bits)."""
    if type(a) is not np.ndarray or type(axis) is not int or (axis != -1 and axis != 0):
        return None
    if a.dtype != _C128 or a.ndim != 1 or a.shape[0] == 0:
        return None
    f = a.flags
    if not (f.c_contiguous and f.aligned):
        return None
    m = a.shape[0]
    p = plan(m)
    work, work_bytes = _kept_work(p)
    dst = np.empty(m, _C128)
    sign, scale = (1, 1.0 / m) if inverse else (-1, 1.0)
    err = lib.ps_fft_c2c_out(p.ptr, 1, 1, m, 1, 1, dptr(a), dptr(dst), sign, scale, work, work_bytes)
    if err:
        check(err, "fft")
    return dst


def _one(kind, name, a, n, axis, norm, out, inverse):
    a = np.asarray(a)
    ax, n, n_out, scale = _pass_spec(kind, name, a.shape, n, axis, norm, inverse)
    _check_input(a.dtype, name)
    result = _result_type(kind, name, a.dtype)
    if out is None:
        res = _run(kind, a, n, ax, scale, inverse)
        return res if res.dtype == result else res.astype(result)
    _check_out(out, a.shape, ax, n_out, result, name)
    compute = _F64 if kind == "c2r" else _C128
    res = _run(kind, a, n, ax, scale, inverse, out if out.dtype == compute else None)
    if res is not out:
        np.copyto(out, res, casting="unsafe")
    return out


def fft(a, n=None, axis=-1, norm=None, out=None):
    """1-D discrete Fourier transform (as ``numpy.fft.fft``).

    ``n``: length of the transform (the input is cropped or zero-padded
    along ``axis``; default its length).  ``norm``: None/"backward" (no
    factor), "ortho" (1/sqrt(n)) or "forward" (1/n).  ``out``: array for the
    result, returned."""
    if n is None and norm is None and out is None:
        res = _line(a, axis, False)
        if res is not None:
            return res
    return _one("c2c", "fft", a, n, axis, norm, out, False)


def ifft(a, n=None, axis=-1, norm=None, out=None):
    """1-D inverse DFT (as ``numpy.fft.ifft``): 1/n with norm None/"backward"."""
    if n is None and norm is None and out is None:
        res = _line(a, axis, True)
        if res is not None:
            return res
    return _one("c2c", "ifft", a, n, axis, norm, out, True)


def rfft(a, n=None, axis=-1, norm=None, out=None):
    """DFT of real input: the ``n//2 + 1`` non-negative frequencies (as
    ``numpy.fft.rfft``).  Complex input raises TypeError, as in numpy 2."""
    return _one("r2c", "rfft", a, n, axis, norm, out, False)


def irfft(a, n=None, axis=-1, norm=None, out=None):
    """Inverse of ``rfft``: ``n`` real values (default ``2 (m - 1)`` for
    ``m`` input coefficients) along ``axis`` (as ``numpy.fft.irfft``).  The
    first ``n//2 + 1`` coefficients are used, zero-padded when there are
    fewer; the imaginary parts of the zero (and, for even n, Nyquist)
    coefficient are ignored."""
    return _one("c2r", "irfft", a, n, axis, norm, out, True)


def hfft(a, n=None, axis=-1, norm=None, out=None):
    """DFT of a Hermitian-symmetric signal given by its first half: ``n``
    real values, default ``2 (m - 1)`` (as ``numpy.fft.hfft``)."""
    a = np.asarray(a)
    if n is None:
        n = 2 * (a.shape[_axis_index(axis, a.ndim)] - 1)
    if a.dtype.kind == "c":
        _check_input(a.dtype, "hfft")
        a = np.conjugate(a)
    return _one("c2r", "hfft", a, n, axis, _swap_norm(norm), out, True)


def ihfft(a, n=None, axis=-1, norm=None, out=None):
    """Inverse of ``hfft``: the ``n//2 + 1`` first values of the inverse DFT
    of real input (as ``numpy.fft.ihfft``)."""
    res = _one("r2c", "ihfft", a, n, axis, _swap_norm(norm), out, False)
    return np.conjugate(res, out=res)


# ------------------------------------------------------------ n-D

_S_AXES_NONE = (
    "`axes` should not be `None` if `s` is not `None` (Deprecated in NumPy 2.0). In a future "
    "version of NumPy, this will raise an error and `s[i]` will correspond to the size along the "
    "transformed axis specified by `axes[i]`. To retain current behaviour, pass a sequence "
    "[0, ..., k-1] to `axes` for an array of dimension k."
)
_S_NONE = (
    "Passing an array containing `None` values to `s` is deprecated in NumPy 2.0 and will raise "
    "an error in a future version of NumPy. To use the default behaviour of the corresponding 1-D "
    "transform, pass the value matching the default for its `n` parameter. To use the default "
    "behaviour for every axis, the `s` argument can be omitted."
)


def _sequence(v, what):
    try:
        return list(v)
    except TypeError:
        raise TypeError(f"{what} must be a sequence of integers, got {v!r}") from None


def _cook(a, s, axes, invreal, name):
    """numpy's ``_cook_nd_args``: the lengths and axes of the passes (with
    its DeprecationWarnings, pointed at the caller)."""
    shapeless = s is None
    if shapeless and axes is None:  # every axis, the input's lengths: nothing to check
        s = list(a.shape)
        if invreal:
            if not s:
                raise IndexError(f"{name} needs at least one axis to transform (a 0-d input)")
            s[-1] = (s[-1] - 1) * 2
        return s, list(range(-a.ndim, 0))
    if axes is not None:
        axes = [operator.index(ax) for ax in _sequence(axes, "axes")]
    if shapeless:
        s = list(a.shape) if axes is None else [a.shape[_axis_index(ax, a.ndim)] for ax in axes]
    else:
        s = _sequence(s, "s")
    if axes is None:
        if not shapeless:
            warnings.warn(_S_AXES_NONE, DeprecationWarning, stacklevel=4)
        axes = list(range(-len(s), 0))
    if len(s) != len(axes):
        raise ValueError(f"Shape and axes have different lengths ({len(s)} lengths for {len(axes)} axes).")
    if invreal and shapeless:
        if not axes:
            raise IndexError(f"{name} needs at least one axis to transform (axes is empty)")
        s[-1] = (a.shape[_axis_index(axes[-1], a.ndim)] - 1) * 2
    if any(v is None for v in s):
        warnings.warn(_S_NONE, DeprecationWarning, stacklevel=4)
    s = [a.shape[_axis_index(ax, a.ndim)] if v is not None and v == -1 else v for v, ax in zip(s, axes)]
    return s, axes


_PASS_NAMES = {False: {"c2c": "fft", "r2c": "rfft"}, True: {"c2c": "ifft", "c2r": "irfft"}}


def _nd(kind, name, a, s, axes, norm, out, inverse):
    """numpy's n-D transforms as the same sequence of 1-D passes (the same
    checks, errors and results, repeated axes included), computed in double
    precision: intermediate arrays are ours and transformed in place."""
    a = np.asarray(a)
    s, axes = _cook(a, s, axes, kind == "c2r", name)
    if kind == "c2c":  # fftn: the last axis first
        passes = [("c2c", s[i], axes[i], True) for i in reversed(range(len(axes)))]
    elif kind == "r2c":  # rfftn: rfft on the last axis, then fft
        if not axes:
            raise IndexError(f"{name} needs at least one axis to transform (axes is empty)")
        passes = [("r2c", s[-1], axes[-1], True)]
        passes += [("c2c", s[i], axes[i], True) for i in reversed(range(len(axes) - 1))]
    else:  # irfftn: ifft on all but the last axis (first to last), then irfft
        if not axes:
            raise IndexError(f"{name} needs at least one axis to transform (axes is empty)")
        passes = [("c2c", s[i], axes[i], False) for i in range(len(axes) - 1)]
        passes.append(("c2r", s[-1], axes[-1], True))
    if not passes:
        return a  # numpy returns the input unchanged
    _check_input(a.dtype, name)
    names = _PASS_NAMES[inverse]
    if out is None:
        # each pass checked as it comes (an error leaves nothing half written)
        cur, owned, dt = a, False, a.dtype
        for pkind, n, axis, _ in passes:
            ax, n, _, scale = _pass_spec(pkind, names[pkind], cur.shape, n, axis, norm, inverse)
            dt = _result_type(pkind, name, dt)
            dst = cur if owned and pkind == "c2c" and cur.shape[ax] == n else None
            cur = _run(pkind, cur, n, ax, scale, inverse, dst)
            owned = True
        return cur if cur.dtype == dt else cur.astype(dt)
    # with out: every check before any work, as the passes would raise them
    dt, shape, specs = a.dtype, a.shape, []
    for pkind, n, axis, writes_out in passes:
        pname = names[pkind]
        ax, n, n_out, scale = _pass_spec(pkind, pname, shape, n, axis, norm, inverse)
        dt = _result_type(pkind, name, dt)
        if writes_out:
            _check_out(out, shape, ax, n_out, dt, pname)
            dt = out.dtype  # numpy's next pass reads out
        shape = shape[:ax] + (n_out,) + shape[ax + 1 :]
        specs.append((pkind, n, ax, scale, writes_out))
    cur, owned = a, False
    for pkind, n, ax, scale, writes_out in specs:
        compute = _F64 if pkind == "c2r" else _C128
        dst = None
        if writes_out and out.dtype == compute:
            dst = out
        elif owned and pkind == "c2c" and cur.dtype == _C128 and cur.shape[ax] == n:
            dst = cur
        cur = _run(pkind, cur, n, ax, scale, inverse, dst)
        owned = cur is not out
    if cur is not out:
        np.copyto(out, cur, casting="unsafe")
    return out


def fftn(a, s=None, axes=None, norm=None, out=None):
    """n-D DFT over ``axes`` (default all, or the last ``len(s)``) with
    lengths ``s`` (as ``numpy.fft.fftn``)."""
    return _nd("c2c", "fftn", a, s, axes, norm, out, False)


def ifftn(a, s=None, axes=None, norm=None, out=None):
    """n-D inverse DFT (as ``numpy.fft.ifftn``)."""
    return _nd("c2c", "ifftn", a, s, axes, norm, out, True)


def fft2(a, s=None, axes=(-2, -1), norm=None, out=None):
    """2-D DFT over the last two axes (as ``numpy.fft.fft2``)."""
    return _nd("c2c", "fft2", a, s, axes, norm, out, False)


def ifft2(a, s=None, axes=(-2, -1), norm=None, out=None):
    """2-D inverse DFT over the last two axes (as ``numpy.fft.ifft2``)."""
    return _nd("c2c", "ifft2", a, s, axes, norm, out, True)


def rfftn(a, s=None, axes=None, norm=None, out=None):
    """n-D DFT of real input: ``rfft`` along the last of ``axes``, then
    ``fft`` along the others (as ``numpy.fft.rfftn``)."""
    return _nd("r2c", "rfftn", a, s, axes, norm, out, False)


def rfft2(a, s=None, axes=(-2, -1), norm=None, out=None):
    """2-D DFT of real input (as ``numpy.fft.rfft2``)."""
    return _nd("r2c", "rfft2", a, s, axes, norm, out, False)


def irfftn(a, s=None, axes=None, norm=None, out=None):
    """Inverse of ``rfftn``: ``s`` gives the output lengths along ``axes``
    (default: the input's, with ``2 (m - 1)`` on the last axis); the input is
    cropped or zero-padded to them (as ``numpy.fft.irfftn``)."""
    return _nd("c2r", "irfftn", a, s, axes, norm, out, True)


def irfft2(a, s=None, axes=(-2, -1), norm=None, out=None):
    """Inverse of ``rfft2`` (as ``numpy.fft.irfft2``)."""
    return _nd("c2r", "irfft2", a, s, axes, norm, out, True)


# ------------------------------------------------------------ helpers


def _window(n, device):
    if device not in (None, "cpu"):
        raise ValueError(f'Device not understood. Only "cpu" is allowed, but received: {device}')
    if not isinstance(n, (int, np.integer)):
        raise ValueError(f"n should be an integer, got {n!r}")


def fftfreq(n, d=1.0, device=None):
    """Sample frequencies of ``fft(x)`` for ``n`` samples spaced ``d``:
    ``[0, 1, ..., ceil(n/2) - 1, -floor(n/2), ..., -1] / (d n)``
    (as ``numpy.fft.fftfreq``)."""
    _window(n, device)
    val = 1.0 / (n * d)
    results = np.empty(n, int)
    N = (n - 1) // 2 + 1
    results[:N] = np.arange(0, N, dtype=int)
    results[N:] = np.arange(-(n // 2), 0, dtype=int)
    return results * val


def rfftfreq(n, d=1.0, device=None):
    """Sample frequencies of ``rfft(x)``: ``[0, 1, ..., n//2] / (d n)``
    (as ``numpy.fft.rfftfreq``)."""
    _window(n, device)
    val = 1.0 / (n * d)
    return np.arange(0, n // 2 + 1, dtype=int) * val


def _shifts(x, axes, sign):
    if axes is None:
        axes = tuple(range(x.ndim))
        return [sign * (d // 2) for d in x.shape], axes
    if isinstance(axes, (int, np.integer)):
        return sign * (x.shape[axes] // 2), axes
    return [sign * (x.shape[ax] // 2) for ax in axes], axes


def fftshift(x, axes=None):
    """Moves the zero frequency to the centre along ``axes`` (default all;
    as ``numpy.fft.fftshift``)."""
    x = np.asarray(x)
    shift, axes = _shifts(x, axes, 1)
    return np.roll(x, shift, axes)


def ifftshift(x, axes=None):
    """Inverse of ``fftshift`` (as ``numpy.fft.ifftshift``)."""
    x = np.asarray(x)
    shift, axes = _shifts(x, axes, -1)
    return np.roll(x, shift, axes)
