"""The apply layer: ``y = f(K) x`` with the C kernels.

A design's stages run one after the other: a ``ProductDesign`` as
``prod_j (I - s_j K)`` (Fig. 3), a ``ChebyshevDesign`` as its Chebyshev
series with the three-term recurrence (Fig. 9), one fused pass over memory
per degree, ``power`` times.
"""

import warnings

import numpy as np

from ._core import ProgressHook, lib, ptr
from ._core import check as check_code
from ._core import validate as check
from .design import ChebyshevDesign, Design, ProductDesign, UnstableDesignWarning
from .operator import Laplacian

_KERNELS = {
    np.dtype(np.float64): (lib.ps_filter_product, lib.ps_filter_chebyshev),
    np.dtype(np.float32): (lib.ps_filter_product_f32, lib.ps_filter_chebyshev_f32),
}


def _check_interval(L, design):
    """Warn when the operator's spectrum bound lies beyond a stage's design
    interval and the polynomial grows there."""
    for stage in design.stages():
        if L.kmax > stage.kmax * (1 + 1e-12):
            k = np.linspace(stage.kmax, L.kmax, 257)
            peak = float(np.max(np.abs(stage.response(k))))
            if peak > 1.0 + 1e-9:
                warnings.warn(
                    f"the operator's spectrum bound kmax = {L.kmax:.4g} exceeds the design "
                    f"interval [0, {stage.kmax:g}] of {stage!r}, where |f| reaches {peak:.4g}; "
                    f"design with kmax=L.kmax",
                    UnstableDesignWarning,
                    stacklevel=3,
                )


def filter(L, X, design, *, out=None, progress=None, dtype=np.float64, chunk=None):
    """Apply ``design`` to the per-vertex signal X: ``y = f(K) X``.

    L : pysmooth.Laplacian.
    X : (n,) or (n, d) array -- coordinates, colours, scalars, anything per
        vertex.  It is never modified.
    design : a pysmooth design (``taubin``, ``window``, ...).
    out : optional C-contiguous array of X's shape and ``dtype`` to write to.
    progress : optional ``progress(done, total)`` callable, called between
        chunks of mat-vecs (return False to cancel: raises CancelledError).
    dtype : float64 (default) or float32 (faster, less exact: an explicit
        speed option).
    chunk : mat-vecs between progress calls (default: about 1 % of the work).
        Between chunks a pending signal is handled too, so Ctrl-C stops a
        long filter (KeyboardInterrupt), as does any exception raised by
        ``progress``.

    With ``L.boundary == "meshlab"`` lambda-mu factors are rounded to float32
    first (in C, ``ps_round_to_float``), as pymeshlab does, so the result
    matches MeshLab's Taubin filter.  Vertices with empty rows (fixed, or in
    no face) keep their values bit for bit through every stage with f(0) = 1
    (lambda-mu stages always, Chebyshev series summing to 1): the C kernels
    copy those rows instead of summing ``c_j x``, which can miss x by an ulp.
    Returns the filtered signal, shaped like X.
    """
    if not isinstance(L, Laplacian):
        raise TypeError(f"L must be a pysmooth.Laplacian, got {type(L).__name__}")
    if not isinstance(design, Design):
        raise TypeError(
            f"design must be a pysmooth design (taubin, window, ...), got {type(design).__name__}"
        )
    dtype = np.dtype(dtype)
    if dtype not in _KERNELS:
        raise ValueError(f"dtype must be float64 or float32, got {dtype}")
    kernel = L.kernel
    x, was_1d = check.signal(X, L.n, dtype=dtype, name="X", reorder=kernel.reorder_hook())
    n, d = x.shape
    if out is not None:
        if (
            not isinstance(out, np.ndarray)
            or out.dtype != dtype
            or not out.flags.c_contiguous
            or not out.flags.writeable
            or out.shape != np.shape(X)
        ):
            raise ValueError(
                f"out must be a writeable C-contiguous {dtype} array of shape {np.shape(X)}, "
                f"got {type(out).__name__} "
                f"{getattr(out, 'shape', '')} {getattr(out, 'dtype', '')}".rstrip()
            )
    _check_interval(L, design)
    y = _run_stages(L, x, design, progress=progress, chunk=chunk)
    y = kernel.to_external(y)
    result = y.reshape(n) if was_1d else y
    if out is not None:
        out.reshape(result.shape)[...] = result
        return out
    return result


def _run_stages(L, x, design, *, progress=None, chunk=None):
    """The stages of ``design`` on x, a C-contiguous (n, d) float64 or float32
    signal in the operator's internal vertex order that the caller owns: it
    is overwritten and returned, filtered (still in internal order).  The
    loop of ``filter`` without its checks of X, for callers that keep their
    signals in that order (``filter_internal``)."""
    kernel = L.kernel
    n, d = x.shape
    product, chebyshev = _KERNELS[x.dtype]
    total = max(design.degree, 1)
    if progress is not None and not callable(progress):
        raise TypeError("progress must be a callable progress(done, total) or None")
    chunk = max(1, total // 100) if chunk is None else check.count(chunk, "chunk", minimum=1)
    done = [0]

    def report(k, _total):
        # also without a user callback: returning to Python between chunks
        # lets a pending signal (Ctrl-C) raise here and stop the kernel
        return None if progress is None else progress(done[0] + k, total)

    hook = ProgressHook(report)

    work = np.empty(
        2 * x.size if any(isinstance(s, ChebyshevDesign) for s in design.stages()) else x.size, dtype=x.dtype
    )
    y = x  # every kernel accepts y == x, so the stages run in place on our copy
    for stage in design.stages():
        if isinstance(stage, ProductDesign):
            s = np.array(stage.factors, dtype=np.float64)  # our copy, C-contiguous
            if L.factor_dtype == np.float32:  # MeshLab takes lambda and mu as C floats
                check_code(lib.ps_round_to_float(s.size, ptr(s), ptr(s)), "lambda-mu factors")
            code = product(
                kernel.op, d, s.size, ptr(s), ptr(y), ptr(y), ptr(work), hook.fn, hook.handle, chunk
            )
            hook.finish(code, "product filter")
            done[0] += s.size
        elif isinstance(stage, ChebyshevDesign):
            c = np.ascontiguousarray(stage.coeffs)
            for _ in range(stage.power):
                code = chebyshev(
                    kernel.op,
                    d,
                    c.size - 1,
                    ptr(c),
                    stage.alpha,
                    ptr(y),
                    ptr(y),
                    ptr(work),
                    hook.fn,
                    hook.handle,
                    chunk,
                )
                hook.finish(code, "Chebyshev filter")
                done[0] += c.size - 1
        else:  # pragma: no cover - every design reduces to the two forms
            raise TypeError(f"cannot apply design stage {stage!r}")
    del work  # before the result is permuted back: a lower peak of memory
    if not np.isfinite(y).all():
        raise ValueError(
            f"the filtered signal overflowed to NaN or infinity: {design!r} amplifies part of "
            f"the spectrum of this operator (|f(k)| > 1 on [0, kmax = {L.kmax:.4g}]); use a "
            f"stable design (eq. 4.1) or fewer steps"
        )
    return y


def filter_internal(L, x, design):
    """``filter`` for a signal already in the operator's internal vertex
    order (``L.kernel.to_internal``): x, a C-contiguous (n, d) float64 array,
    is overwritten with the result, which stays in that order."""
    _check_interval(L, design)
    return _run_stages(L, x, design)
