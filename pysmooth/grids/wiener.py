"""Least-squares 'Wiener splines' and the ideal low-pass (Gross & Kleiner,
*Wiener Splines*, eqs. 25-26 and 29-36).

Both work in Fourier space on the data, extended symmetrically along
non-periodic axes first (a plain FFT of open data would see a jump at the
seam, which leaks into the whole spectrum and into the noise estimate):

    D(f) = F(f) W(f) / Phi_D(f)            control points (eq. 32)
    W(f) = S(f) / (S(f) + N(f))            Wiener gain (eq. 31)

with ``S + N`` the power spectrum of the data.  The paper forms W bin by bin
from the raw periodogram, whose bins scatter like chi-squared variables with
two degrees of freedom; that gain is far from optimal.  Here the power
spectrum is averaged first (``smoothing="radial"`` over rings of equal
frequency magnitude, ``"box"`` over neighbouring bins, ``"none"`` for the
paper's raw gain), which brings the result close to the best ideal low-pass.
"""

import math
from collections import namedtuple

import numpy as np
from scipy import ndimage

from . import fft as _fft
from .args import axes_of, boundary_rules, real_array, spline_degree
from .spline import symbol

__all__ = ["WienerFit", "fit", "ideal_lowpass", "noise_spectrum"]

WienerFit = namedtuple("WienerFit", "coeffs fitted noise gain boundary")
WienerFit.__doc__ = """Result of ``fit``.

coeffs    control points (shape of the data); evaluate with ``boundary``.
fitted    the fitted spline at the data knots (shape of the data).
noise     estimated noise standard deviation per sample, one per channel
          (a float for single-channel data).
gain      the Wiener gain W(f) of the last channel on the (extended) FFT grid.
boundary  the boundary rules of the coefficients, one per spline axis.
"""

NOISE_MODES = ("regression", "zeros")
SMOOTHING = ("auto", "radial", "box", "none")


def _prepare(data, axes, boundary, default):
    a = real_array(data)
    axes = axes_of(a.ndim, axes)
    rules = boundary_rules(boundary if boundary is not None else default, len(axes))
    rules = tuple("mirror" if r == "open" else r for r in rules)
    for ax in axes:
        if a.shape[ax] < 2:
            raise ValueError(f"axis {ax} has {a.shape[ax]} sample(s); need at least 2")
    # spline axes first, channels flattened last
    moved = np.moveaxis(a, axes, range(len(axes)))
    sshape = moved.shape[: len(axes)]
    chans = moved.shape[len(axes) :]
    flat = moved.reshape(sshape + (math.prod(chans),))
    return a, axes, rules, flat, sshape, chans


def _extend(x, rules):
    """Whole-sample symmetric extension (period 2N - 2) of mirror axes."""
    for d, r in enumerate(rules):
        n = x.shape[d]
        if r == "mirror" and n > 2:
            tail = np.flip(np.take(x, np.arange(1, n - 1), axis=d), axis=d)
            x = np.concatenate([x, tail], axis=d)
    return x


def _freqs(shape):
    return [np.fft.fftfreq(n) for n in shape]


def _radius(shape):
    grids = np.meshgrid(*_freqs(shape), indexing="ij")
    return np.sqrt(sum(g * g for g in grids))


def _symbol_nd(degree, shape):
    out = np.ones(shape)
    for d, f in enumerate(_freqs(shape)):
        s = symbol(degree, f)
        out = out * s.reshape((-1,) + (1,) * (len(shape) - d - 1))
    return out


def _smooth(power, rho, mode, shape, width):
    if mode == "none":
        return power
    if mode == "box":
        return ndimage.uniform_filter(power, size=2 * width + 1, mode="wrap")
    step = 1.0 / min(shape)
    ring = np.floor(rho / step + 0.5).astype(np.int64).ravel()
    sums = np.bincount(ring, weights=power.ravel())
    counts = np.bincount(ring)
    return (sums / np.maximum(counts, 1))[ring].reshape(power.shape)


def noise_spectrum(power, shape, *, noise="regression", rho_fit=0.3, knot_spacing=None, rules=None):
    """Noise power N(f) on the FFT grid of ``shape`` from the normalised
    power spectrum ``power`` (|F|^2 / number of samples, so white noise of
    variance s^2 has N = s^2).

    noise="regression": least-squares line N = a + b |f| through the bins
        with |f| >= rho_fit (cycles per sample), extrapolated as the constant
        N(rho_fit) below (Fig. 7).
    noise="zeros": the mean power on the zero crossings of the B-spline
        spectrum, frequencies j / knot_spacing along any axis (eq. 36); for
        periodic data oversampled ``knot_spacing`` times (each axis length a
        multiple of it).
    noise=<float>: a known noise standard deviation.
    """
    rho = _radius(shape)
    if isinstance(noise, str):
        if noise == "regression":
            # robust per-ring level: periodogram bins of noise scatter as
            # chi-squared with 2 degrees of freedom (1 when every axis is
            # mirrored: the spectrum of an even sequence is real), so a
            # scaled median estimates the mean without the few bins that
            # carry leaked signal (edges, axis lines)
            real = rules is not None and all(r == "mirror" for r in rules)
            med = 0.45493642311957283 if real else np.log(2.0)
            band = rho >= rho_fit
            if band.sum() < 32:
                raise ValueError(f"too few frequencies above rho_fit={rho_fit}; lower it")
            order = np.argsort(rho[band], kind="stable")
            pb, rb = power[band][order], rho[band][order]
            size = max(32, pb.size // 32)
            rr, lv, wt = [], [], []
            for start in range(0, pb.size - size // 2, size):
                sel = slice(start, start + size)
                rr.append(rb[sel].mean())
                lv.append(np.median(pb[sel]) / med)
                wt.append(np.sqrt(pb[sel].size))
            rr, lv, wt = map(np.asarray, (rr, lv, wt))
            A = np.column_stack([np.ones_like(rr), rr]) * wt[:, None]
            (a, b), *_ = np.linalg.lstsq(A, lv * wt, rcond=None)
            level = a + b * np.maximum(rho, rho_fit)
            return np.maximum(level, 0.0)
        if noise == "zeros":
            if knot_spacing is None or int(knot_spacing) < 2:
                raise ValueError("noise='zeros' needs knot_spacing, an integer >= 2 (samples per knot)")
            if rules is not None and any(r != "periodic" for r in rules):
                raise ValueError(
                    "noise='zeros' needs periodic axes: truncation cancels the "
                    "zero crossings (section 4.3); use noise='regression'"
                )
            r = int(knot_spacing)
            mask = np.zeros(shape, dtype=bool)
            for d, n in enumerate(shape):
                if n % r:
                    raise ValueError(f"axis of length {n} is not a multiple of knot_spacing={r}")
                p = np.arange(n)
                hit = (p % (n // r) == 0) & (p != 0)
                mask |= hit.reshape((-1,) + (1,) * (len(shape) - d - 1))
            return np.full(shape, power[mask].mean())
        raise ValueError(
            f"unknown noise estimate {noise!r}; accepted: "
            f"{', '.join(NOISE_MODES)} or a float standard deviation"
        )
    sigma = float(noise)
    if not np.isfinite(sigma) or sigma < 0:
        raise ValueError(f"a known noise level must be a finite float >= 0, got {noise!r}")
    return np.full(shape, sigma * sigma)


def fit(
    data,
    *,
    degree=3,
    noise="regression",
    boundary="mirror",
    axes=None,
    smoothing="auto",
    width=2,
    rho_fit=0.3,
    knot_spacing=None,
):
    """Least-squares spline fit by Wiener filtering (eqs. 29-36).

    data : samples on a regular grid; the spline runs along ``axes`` (default
        all), other axes are channels filtered separately (as the paper does
        for x, y, z).
    noise : "regression", "zeros" or a known standard deviation; see
        ``noise_spectrum``.
    boundary : "mirror" (or "open", the same here) extends the data
        symmetrically before the FFT; "periodic" uses it as it is.  One rule
        or one per axis.  The coefficients follow this rule.
    smoothing : how the power spectrum is averaged before the gain is formed:
        "radial" (default for 2+ axes), "box" of ``2 width + 1`` bins per axis
        (default for 1 axis) or "none" (the paper's bin-by-bin gain).
    Returns a ``WienerFit``.
    """
    degree = spline_degree(degree)
    if smoothing not in SMOOTHING:
        raise ValueError(f"unknown smoothing {smoothing!r}; accepted: {', '.join(SMOOTHING)}")
    a, axes, rules, flat, sshape, chans = _prepare(data, axes, boundary, "mirror")
    if smoothing == "auto":
        smoothing = "radial" if len(axes) > 1 else "box"
    nd = len(axes)
    coeffs = np.empty_like(flat)
    fitted = np.empty_like(flat)
    sigmas = []
    gain = None
    crop = tuple(slice(0, n) for n in sshape)
    for c in range(flat.shape[-1]):
        x = _extend(flat[..., c], rules)
        ext_shape = x.shape
        F = _fft.fftn(x)
        power = (F.real**2 + F.imag**2) / x.size
        N = noise_spectrum(
            power, ext_shape, noise=noise, rho_fit=rho_fit, knot_spacing=knot_spacing, rules=rules
        )
        rho = _radius(ext_shape)
        P = _smooth(power, rho, smoothing, ext_shape, width)
        with np.errstate(divide="ignore", invalid="ignore"):
            W = np.where(P > 0, np.clip(1.0 - N / P, 0.0, 1.0), 0.0)
        W[(0,) * nd] = 1.0
        G = F * W
        fitted[..., c] = _fft.ifftn(G).real[crop]
        coeffs[..., c] = _fft.ifftn(G / _symbol_nd(degree, ext_shape)).real[crop]
        sigmas.append(float(np.sqrt(N.mean())))
        gain = W
    out_c = np.moveaxis(coeffs.reshape(sshape + chans), range(nd), axes)
    out_f = np.moveaxis(fitted.reshape(sshape + chans), range(nd), axes)
    noise_out = sigmas[0] if not chans else np.array(sigmas).reshape(chans)
    return WienerFit(np.ascontiguousarray(out_c), np.ascontiguousarray(out_f), noise_out, gain, rules)


def ideal_lowpass(data, *, cutoff, degree=3, boundary="mirror", axes=None, fitted=False):
    """Control points of the ideally low-passed spline (eqs. 25-26): all
    frequencies with |f| > cutoff (cycles per sample, radial over the axes)
    are set to zero before the inverse filter.  With ``fitted=True`` returns
    ``(coeffs, values at the knots)``."""
    degree = spline_degree(degree)
    cutoff = float(cutoff)
    if not np.isfinite(cutoff) or cutoff <= 0:
        raise ValueError(f"cutoff must be a positive frequency in cycles per sample, got {cutoff}")
    a, axes, rules, flat, sshape, chans = _prepare(data, axes, boundary, "mirror")
    nd = len(axes)
    coeffs = np.empty_like(flat)
    vals = np.empty_like(flat)
    crop = tuple(slice(0, n) for n in sshape)
    for c in range(flat.shape[-1]):
        x = _extend(flat[..., c], rules)
        G = _fft.fftn(x) * (_radius(x.shape) <= cutoff)
        vals[..., c] = _fft.ifftn(G).real[crop]
        coeffs[..., c] = _fft.ifftn(G / _symbol_nd(degree, x.shape)).real[crop]
    out_c = np.ascontiguousarray(np.moveaxis(coeffs.reshape(sshape + chans), range(nd), axes))
    if not fitted:
        return out_c
    return out_c, np.ascontiguousarray(np.moveaxis(vals.reshape(sshape + chans), range(nd), axes))


def __getattr__(name):
    # the 0.2 names of fit and ideal_lowpass, kept for one release
    renamed = {"wiener": "fit", "lowpass": "ideal_lowpass"}
    if name in renamed:
        import warnings

        warnings.warn(
            f"pysmooth.grids.wiener.{name} is deprecated; use pysmooth.grids.wiener.{renamed[name]}",
            DeprecationWarning,
            stacklevel=2,
        )
        return globals()[renamed[name]]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
