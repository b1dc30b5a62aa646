"""pysmooth.grids.fft against numpy.fft as the oracle.

The first part follows the structure and the cases of numpy's own tests
(``numpy/fft/tests/test_pocketfft.py`` and ``test_helper.py``), rewritten to
check pysmooth and to compare with numpy wherever numpy only checked an
identity.  The second part adds what those tests leave out: every length
1..64 and prime lengths for every 1-D transform, n-D with ``s`` and
``axes`` (negative and repeated), the norm modes, ``out=``, the dtype rules
of numpy 2, the error cases (the same exception classes as numpy), and the
signatures.

Tolerances are relative to the input norm: ``|ours - numpy|_2 <= ULPS *
eps * log2(N + 1) * |x|_2 * gain``, with ``gain`` the operator norm of the
scaled transform (sqrt(N) times its factor, sqrt(2) more for the Hermitian
extension of the real transforms) and ``eps`` that of the result's precision.
"""

import inspect
import math
import queue
import threading
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_almost_equal, assert_array_equal

from pysmooth.grids import fft as pf

ULPS = 8
NORMS = (None, "backward", "ortho", "forward")
FUNCS_1D = ("fft", "ifft", "rfft", "irfft", "hfft", "ihfft")
FUNCS_ND = ("fftn", "ifftn", "rfftn", "irfftn", "fft2", "ifft2", "rfft2", "irfft2")
INVERSE = {"ifft", "irfft", "ihfft", "ifftn", "irfftn", "ifft2", "irfft2"}
HAS_LONGDOUBLE = np.finfo(np.longdouble).eps < np.finfo(np.float64).eps


def rng(seed=0):
    return np.random.default_rng(seed)


def crandom(shape, seed=0, dtype=np.complex128):
    g = rng(seed)
    return (g.random(shape) + 1j * g.random(shape)).astype(dtype)


def gain(lengths, norm, inverse):
    """Operator norm bound of the scaled transform with these pass lengths."""
    g = math.sqrt(2.0)  # the Hermitian extension of the real transforms
    for n in lengths:
        if norm in (None, "backward"):
            f = 1.0 / n if inverse else 1.0
        elif norm == "ortho":
            f = 1.0 / math.sqrt(n)
        else:
            f = 1.0 if inverse else 1.0 / n
        g *= f * math.sqrt(n)
    return g


def assert_fft_close(actual, desired, x, N, norm=None, inverse=False, ulps=ULPS, eps=None):
    """``actual`` agrees with ``desired`` to ``ulps`` eps log2(N+1) of the
    input norm times the gain, in the precision of the result; ``N`` is the
    length of the transform, or the list of the lengths of its passes."""
    actual, desired = np.asarray(actual), np.asarray(desired)
    assert actual.shape == desired.shape
    lengths = [N] if np.ndim(N) == 0 else list(N)
    eps = np.finfo(desired.dtype).eps if eps is None else eps
    err = np.linalg.norm((actual.astype(np.clongdouble) - desired.astype(np.clongdouble)).ravel())
    xnorm = np.linalg.norm(np.asarray(x, dtype=np.complex128).ravel())
    tol = ulps * eps * math.log2(math.prod(lengths) + 1) * xnorm * gain(lengths, norm, inverse)
    assert err <= max(tol, np.finfo(np.float64).tiny), f"error {float(err):.3g} > tolerance {tol:.3g}"


def nd_lengths(name, x, s=None, axes=None):
    """The lengths of the 1-D passes of an n-D transform (numpy's rules)."""
    if axes is None:
        axes = (-2, -1) if name.endswith("2") else (range(x.ndim) if s is None else range(-len(s), 0))
    axes = list(axes)
    irfft = name.startswith("irfft")
    if s is None:
        s = [x.shape[a] for a in axes]
        if irfft:
            s[-1] = 2 * (x.shape[axes[-1]] - 1)
    s = list(s)
    for i, (v, a) in enumerate(zip(s, axes)):
        if v is None:
            v = 2 * (x.shape[a] - 1) if irfft and i == len(s) - 1 else x.shape[a]
        s[i] = x.shape[a] if v == -1 else v
    return s


def both(name, *args, **kwargs):
    """(pysmooth result, numpy result) of the same call."""
    return getattr(pf, name)(*args, **kwargs), getattr(np.fft, name)(*args, **kwargs)


def direct_dft(x):
    """The O(n^2) DFT along the last axis, in long double."""
    n = x.shape[-1]
    k = np.arange(n)
    w = np.exp(-2j * np.pi * (np.outer(k, k) % n).astype(np.longdouble) / n)
    return (x.astype(np.clongdouble) @ w.T).astype(np.complex128)


# ===================================================== test_pocketfft.py


class TestFFTShift:
    def test_fft_n(self):
        # fft's second positional argument is n (not axis): n = 0 is refused
        with pytest.raises(ValueError, match="Invalid number of FFT data points"):
            pf.fft([1, 2, 3], 0)


class TestFFT1D:
    def test_identity(self):
        maxlen = 512
        x = crandom(maxlen, 1)
        xr = rng(2).random(maxlen)
        for i in range(1, maxlen):
            assert_allclose(pf.ifft(pf.fft(x[:i])), x[:i], atol=1e-12)
            assert_allclose(pf.irfft(pf.rfft(xr[:i]), i), xr[:i], atol=1e-12)

    @pytest.mark.parametrize("dtype", [np.single, np.double, np.longdouble])
    def test_identity_long_short(self, dtype):
        # n shorter and longer than the input: cropping and zero padding
        maxlen = 16
        if dtype is np.longdouble and HAS_LONGDOUBLE:
            with pytest.raises(TypeError, match="long double"):
                pf.fft(np.ones(maxlen, dtype), n=4)
            return
        atol = 5 * np.spacing(np.array(1.0, dtype=dtype))
        x = crandom(maxlen, 3, np.complex64 if dtype is np.single else np.complex128)
        xr = rng(4).random(maxlen).astype(dtype)
        xx = np.concatenate([x, np.zeros_like(x)])
        xxr = np.concatenate([xr, np.zeros_like(xr)])
        for i in range(1, 2 * maxlen):
            c = pf.ifft(pf.fft(x, n=i), n=i)
            assert c.real.dtype == dtype
            assert_allclose(c, xx[:i], atol=atol, rtol=0)
            assert_fft_close(pf.fft(x, n=i), np.fft.fft(x, n=i), x, i)
            r = pf.irfft(pf.rfft(xr, n=i), n=i)
            assert r.dtype == dtype
            assert_allclose(r, xxr[:i], atol=atol, rtol=0)
            assert_fft_close(pf.rfft(xr, n=i), np.fft.rfft(xr, n=i), xr, i)

    @pytest.mark.parametrize("dtype", [np.single, np.double])
    def test_identity_long_short_reversed(self, dtype):
        maxlen = 16
        atol = 6 * np.spacing(np.array(1.0, dtype=dtype))
        cdt = np.complex64 if dtype is np.single else np.complex128
        x = crandom(maxlen, 5, cdt)
        xx = np.concatenate([x, np.zeros_like(x)])
        for i in range(1, 2 * maxlen):
            c = pf.fft(pf.ifft(x, n=i), n=i)
            assert c.dtype == x.dtype
            assert_allclose(c, xx[:i], atol=atol, rtol=0)
            # irfft cannot keep Im X_0, nor Im X_{i/2} for even i
            y = x.copy()
            h = i // 2 + 1
            y.imag[0] = 0
            if i % 2 == 0:
                y.imag[h - 1 :] = 0
            yy = np.concatenate([y, np.zeros_like(y)])
            r = pf.rfft(pf.irfft(x, n=i), n=i)
            assert r.dtype == x.dtype
            assert_allclose(r, yy[:h], atol=atol, rtol=0)
            assert_fft_close(pf.irfft(x, n=i), np.fft.irfft(x, n=i), x, i, inverse=True)

    def test_fft(self):
        x = crandom(30, 6)
        ref = direct_dft(x)
        assert_allclose(pf.fft(x), ref, atol=1e-12)
        assert_allclose(pf.fft(x, norm="backward"), ref, atol=1e-12)
        assert_allclose(pf.fft(x, norm="ortho"), ref / np.sqrt(30), atol=1e-12)
        assert_allclose(pf.fft(x, norm="forward"), ref / 30.0, atol=1e-12)
        for norm in NORMS:
            ours, theirs = both("fft", x, norm=norm)
            assert_fft_close(ours, theirs, x, 30, norm)

    @pytest.mark.parametrize("axis", (0, 1))
    @pytest.mark.parametrize("dtype", (complex, float))
    @pytest.mark.parametrize("transpose", (True, False))
    def test_fft_out_argument(self, dtype, transpose, axis):
        def zeros_like(x):
            return np.zeros_like(x.T).T if transpose else np.zeros_like(x)

        if dtype is complex:
            y = crandom((10, 20), 7)
            fwd, inv = pf.fft, pf.ifft
        else:
            y = rng(7).random((10, 20))
            fwd, inv = pf.rfft, pf.irfft
        expected = fwd(y, axis=axis)
        out = zeros_like(expected)
        result = fwd(y, out=out, axis=axis)
        assert result is out
        assert_array_equal(result, expected)
        expected2 = inv(expected, axis=axis)
        out2 = out if dtype is complex else zeros_like(expected2)
        result2 = inv(out, out=out2, axis=axis)
        assert result2 is out2
        assert_array_equal(result2, expected2)
        ref = (np.fft.fft if dtype is complex else np.fft.rfft)(y, axis=axis)
        assert_fft_close(expected, ref, y, y.shape[axis])

    @pytest.mark.parametrize("axis", [0, 1])
    def test_fft_inplace_out(self, axis):
        y = crandom((20, 20), 8)

        def part(a, start, stop):
            return a[start:stop] if axis == 0 else a[:, start:stop]

        # fully in place
        y1 = y.copy()
        expected1 = np.fft.fft(y1, axis=axis)
        result1 = pf.fft(y1, axis=axis, out=y1)
        assert result1 is y1
        assert_fft_close(result1, expected1, y, 20)
        # into a part of the input; the rest is kept
        y2 = y.copy()
        out2 = part(y2, 0, 10)
        expected2 = np.fft.fft(y2, n=10, axis=axis)
        result2 = pf.fft(y2, n=10, axis=axis, out=out2)
        assert result2 is out2
        assert_fft_close(result2, expected2, y, 10)
        assert_array_equal(part(y2, 10, None), part(y, 10, None))
        # from one part into another, overlapping part
        y3 = y.copy()
        sel3, out3 = part(y3, 5, None), part(y3, 5, 15)
        expected3 = np.fft.fft(sel3, n=10, axis=axis)
        result3 = pf.fft(sel3, n=10, axis=axis, out=out3)
        assert result3 is out3
        assert_fft_close(result3, expected3, y, 10)
        assert_array_equal(part(y3, 0, 5), part(y, 0, 5))
        assert_array_equal(part(y3, 15, None), part(y, 15, None))
        # zero-padded (n > input length) into an overlapping part
        y4 = y.copy()
        sel4, out4 = part(y4, 0, 10), part(y4, 0, 15)
        expected4 = np.fft.fft(sel4, n=15, axis=axis)
        result4 = pf.fft(sel4, n=15, axis=axis, out=out4)
        assert result4 is out4
        assert_fft_close(result4, expected4, y, 15)
        assert_array_equal(part(y4, 15, None), part(y, 15, None))
        # into the transpose of the input
        y5 = y.copy()
        out5 = y5.T
        result5 = pf.fft(y5, axis=axis, out=out5)
        assert result5 is out5
        assert_fft_close(result5, expected1, y, 20)
        # into the reversed input (negative strides)
        y6 = y.copy()
        out6 = y6[::-1] if axis == 0 else y6[:, ::-1]
        result6 = pf.fft(y6, axis=axis, out=out6)
        assert result6 is out6
        assert_fft_close(result6, expected1, y, 20)

    def test_fft_bad_out(self):
        x = np.arange(30.0)
        with pytest.raises(TypeError, match="must be of ArrayType"):
            pf.fft(x, out="")
        with pytest.raises(ValueError, match="has wrong shape"):
            pf.fft(x, out=np.zeros_like(x).reshape(5, -1))
        with pytest.raises(TypeError, match="Cannot cast"):
            pf.fft(x, out=np.zeros_like(x, dtype=float))

    @pytest.mark.parametrize("norm", NORMS)
    def test_ifft(self, norm):
        x = crandom(30, 9)
        assert_allclose(x, pf.ifft(pf.fft(x, norm=norm), norm=norm), atol=1e-12)
        ours, theirs = both("ifft", x, norm=norm)
        assert_fft_close(ours, theirs, x, 30, norm, inverse=True)
        with pytest.raises(ValueError, match="Invalid number of FFT data points"):
            pf.ifft([], norm=norm)

    @pytest.mark.parametrize(
        "name, one, shape",
        [
            ("fft2", "fft", (30, 20)),
            ("ifft2", "ifft", (30, 20)),
            ("fftn", "fft", (30, 20, 10)),
            ("ifftn", "ifft", (30, 20, 10)),
        ],
    )
    def test_fft2_ifft2_fftn_ifftn(self, name, one, shape):
        x = crandom(shape, 10)
        N = math.prod(shape)
        passes = x
        for ax in reversed(range(len(shape))):
            passes = getattr(pf, one)(passes, axis=ax)
        plain = getattr(pf, name)(x)
        assert_allclose(passes, plain, atol=1e-12 * N)
        inverse = name in INVERSE
        # the norm modes change the factor only: 1/sqrt(N), 1/N (the inverses: sqrt(N), N)
        assert_array_equal(getattr(pf, name)(x, norm="backward"), plain)
        for norm, f in (("ortho", np.sqrt(N)), ("forward", float(N))):
            factor = f if inverse else 1.0 / f
            assert_allclose(getattr(pf, name)(x, norm=norm), plain * factor, rtol=1e-12, atol=1e-13 * N)
        for norm in NORMS:
            ours, theirs = both(name, x, norm=norm)
            assert_fft_close(ours, theirs, x, N, norm, inverse)

    def test_rfft(self):
        x = rng(11).random(30)
        for n in [x.size, 2 * x.size]:
            for norm in NORMS:
                assert_allclose(
                    pf.fft(x, n=n, norm=norm)[: n // 2 + 1], pf.rfft(x, n=n, norm=norm), atol=1e-12
                )
                ours, theirs = both("rfft", x, n=n, norm=norm)
                assert_fft_close(ours, theirs, x, n, norm)
            assert_allclose(pf.rfft(x, n=n) / np.sqrt(n), pf.rfft(x, n=n, norm="ortho"), atol=1e-12)
            assert_allclose(pf.rfft(x, n=n) / n, pf.rfft(x, n=n, norm="forward"), atol=1e-12)

    def test_rfft_even(self):
        x = np.arange(8)
        y = pf.rfft(x, 4)  # n = 4: the first 4 samples
        assert_allclose(y, np.fft.fft(x[:4])[:3], rtol=1e-14)
        assert_allclose(y, np.fft.rfft(x, 4), rtol=1e-14)

    def test_rfft_odd(self):
        x = np.array([1, 0, 2, 3, -3])
        assert_allclose(pf.rfft(x), np.fft.fft(x)[:3], rtol=1e-14)

    @pytest.mark.parametrize("norm", NORMS)
    def test_irfft(self, norm):
        x = rng(12).random(30)
        assert_allclose(x, pf.irfft(pf.rfft(x, norm=norm), norm=norm), atol=1e-12)
        X = np.fft.rfft(x)
        ours, theirs = both("irfft", X, norm=norm)
        assert_fft_close(ours, theirs, X, 30, norm, inverse=True)

    @pytest.mark.parametrize("name, shape, keep", [("rfft2", (30, 20), 11), ("rfftn", (30, 20, 10), 6)])
    def test_rfft2_rfftn(self, name, shape, keep):
        x = rng(13).random(shape)
        N = math.prod(shape)
        assert_allclose(pf.fftn(x)[..., :keep], getattr(pf, name)(x), atol=1e-12 * N)
        for norm in NORMS:
            ours, theirs = both(name, x, norm=norm)
            assert_fft_close(ours, theirs, x, N, norm)

    def test_rfftn_repeated_axes_regression(self):
        # numpy gh-27159: repeated axes with s transform again along them
        x = np.ones((2, 3))
        result = pf.rfftn(x, axes=(0, 0, 1), s=(10, 20, 40))
        assert result.shape == (10, 21)
        expected = pf.fft(pf.fft(pf.rfft(x, axis=1, n=40), axis=0, n=20), axis=0, n=10)
        assert_allclose(result, expected, atol=1e-12)
        assert_fft_close(result, np.fft.rfftn(x, axes=(0, 0, 1), s=(10, 20, 40)), x, [10, 20, 40])

    @pytest.mark.parametrize(
        "name, fwd, shape", [("irfft2", "rfft2", (30, 20)), ("irfftn", "rfftn", (30, 20, 10))]
    )
    @pytest.mark.parametrize("norm", NORMS)
    def test_irfft2_irfftn(self, name, fwd, shape, norm):
        x = rng(14).random(shape)
        X = getattr(pf, fwd)(x, norm=norm)
        assert_allclose(x, getattr(pf, name)(X, norm=norm), atol=1e-12)
        ours, theirs = both(name, X, norm=norm)
        assert_fft_close(ours, theirs, X, math.prod(shape), norm, inverse=True)

    @staticmethod
    def _hermitian():
        g = rng(15)
        half = g.random(14) + 1j * g.random(14)
        x_herm = np.concatenate((g.random(1), half, g.random(1)))
        full = np.concatenate((x_herm, half[::-1].conj()))
        return x_herm, full

    @pytest.mark.parametrize("norm", NORMS)
    def test_hfft(self, norm):
        x_herm, full = self._hermitian()
        scale = {None: 1.0, "backward": 1.0, "ortho": 1 / np.sqrt(30), "forward": 1 / 30.0}[norm]
        assert_allclose(np.fft.fft(full).real * scale, pf.hfft(x_herm, norm=norm), atol=1e-12)
        ours, theirs = both("hfft", x_herm, norm=norm)
        assert_fft_close(ours, theirs, x_herm, 30, norm)

    @pytest.mark.parametrize("norm", NORMS)
    def test_ihfft(self, norm):
        x_herm, _ = self._hermitian()
        assert_allclose(x_herm, pf.ihfft(pf.hfft(x_herm, norm=norm), norm=norm), atol=1e-12)
        h = np.fft.hfft(x_herm, norm=norm)
        ours, theirs = both("ihfft", h, norm=norm)
        assert_fft_close(ours, theirs, h, 30, norm, inverse=True)

    @pytest.mark.parametrize("name", ["fftn", "ifftn", "rfftn", "irfftn"])
    def test_axes(self, name):
        x = rng(16).random((30, 20, 10))
        op = getattr(pf, name)
        for perm in [(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]:
            op_tr = op(np.transpose(x, perm))
            tr_op = np.transpose(op(x, axes=perm), perm)
            assert_allclose(op_tr, tr_op, atol=1e-10)
            ours, theirs = both(name, x, axes=perm)
            assert_fft_close(ours, theirs, x, x.size, inverse=name in INVERSE)

    @pytest.mark.parametrize("name", ["fftn", "ifftn", "fft2", "ifft2"])
    def test_s_negative_1(self, name):
        x = np.arange(100).reshape(10, 10)
        # -1: the whole input along that axis
        ours, theirs = both(name, x, s=(-1, 5), axes=(0, 1))
        assert ours.shape == (10, 5)
        assert_fft_close(ours, theirs, x, 50, inverse=name in INVERSE)

    @pytest.mark.parametrize("name", ["fftn", "ifftn", "rfftn", "irfftn"])
    def test_s_axes_none(self, name):
        x = np.arange(100).reshape(10, 10)
        with pytest.warns(DeprecationWarning, match="`axes` should not be `None` if `s`"):
            getattr(pf, name)(x, s=(-1, 5))

    @pytest.mark.parametrize("name", ["fft2", "ifft2"])
    def test_s_axes_none_2D(self, name):
        x = np.arange(100).reshape(10, 10)
        with pytest.warns(DeprecationWarning, match="`axes` should not be `None` if `s`"):
            getattr(pf, name)(x, s=(-1, 5), axes=None)

    @pytest.mark.parametrize("name", FUNCS_ND)
    def test_s_contains_none(self, name):
        x = rng(17).random((30, 20, 10))
        with pytest.warns(DeprecationWarning, match="array containing `None` values to `s`"):
            ours = getattr(pf, name)(x, s=(10, None, 10), axes=(0, 1, 2))
        with pytest.warns(DeprecationWarning):
            theirs = getattr(np.fft, name)(x, s=(10, None, 10), axes=(0, 1, 2))
        assert_fft_close(ours, theirs, x, 2000, inverse=name in INVERSE)

    def test_all_1d_norm_preserving(self):
        x = rng(18).random(30)
        x_norm = np.linalg.norm(x)
        # ihfft first so that the first transform takes x.size samples
        for forw, back in ((pf.fft, pf.ifft), (pf.rfft, pf.irfft), (pf.ihfft, pf.hfft)):
            for n in [x.size, 2 * x.size]:
                for norm in NORMS:
                    tmp = back(forw(x, n=n, norm=norm), n=n, norm=norm)
                    assert_allclose(x_norm, np.linalg.norm(tmp), atol=1e-12)

    @pytest.mark.parametrize("axes", [(0, 1), (0, 2), None])
    @pytest.mark.parametrize("dtype", (complex, float))
    @pytest.mark.parametrize("transpose", (True, False))
    def test_fftn_out_argument(self, dtype, transpose, axes):
        def zeros_like(x):
            return np.zeros_like(x.T).T if transpose else np.zeros_like(x)

        if dtype is complex:
            x = crandom((10, 5, 6), 19)
            fwd, inv = pf.fftn, pf.ifftn
        else:
            x = rng(19).random((10, 5, 6))
            fwd, inv = pf.rfftn, pf.irfftn
        expected = fwd(x, axes=axes)
        out = zeros_like(expected)
        result = fwd(x, out=out, axes=axes)
        assert result is out
        assert_array_equal(result, expected)
        expected2 = inv(expected, axes=axes)
        out2 = out if dtype is complex else zeros_like(expected2)
        result2 = inv(out, out=out2, axes=axes)
        assert result2 is out2
        assert_array_equal(result2, expected2)

    @pytest.mark.parametrize("name", ["fftn", "ifftn", "rfftn"])
    def test_fftn_out_and_s_interaction(self, name):
        fn = getattr(pf, name)
        x = rng(20).random((10, 5, 6)) if name == "rfftn" else crandom((10, 5, 6), 20)
        # every pass writes into out: the lengths must be the output's from the first pass
        with pytest.raises(ValueError, match="has wrong shape"):
            fn(x, out=np.zeros_like(x), s=(3, 3, 3), axes=(0, 1, 2))
        s = (10, 5, 5)  # only the last of axes (the first pass) changes length
        expected = fn(x, s=s, axes=(0, 1, 2))
        out = np.zeros_like(expected)
        result = fn(x, s=s, axes=(0, 1, 2), out=out)
        assert result is out
        assert_array_equal(result, expected)
        assert_fft_close(
            result, getattr(np.fft, name)(x, s=s, axes=(0, 1, 2)), x, 250, inverse=name in INVERSE
        )

    @pytest.mark.parametrize("s", [(9, 5, 5), (3, 3, 3)])
    def test_irfftn_out_and_s_interaction(self, s):
        # the real output is only written by the last pass: any s works
        x = crandom((9, 5, 6, 2), 21)
        expected = pf.irfftn(x, s=s, axes=(0, 1, 2))
        out = np.zeros_like(expected)
        result = pf.irfftn(x, s=s, axes=(0, 1, 2), out=out)
        assert result is out
        assert_array_equal(result, expected)
        assert_fft_close(result, np.fft.irfftn(x, s=s, axes=(0, 1, 2)), x, math.prod(s), inverse=True)


@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.complex64, np.complex128])
@pytest.mark.parametrize("order", ["F", "non-contiguous"])
@pytest.mark.parametrize("name", ["fft", "fft2", "fftn", "ifft", "ifft2", "ifftn"])
def test_fft_with_order(dtype, order, name):
    # C, Fortran and non-contiguous inputs give the same results
    X = np.random.RandomState(42).rand(8, 7, 13).astype(dtype, copy=False)
    tol = 8.0 * np.sqrt(np.log2(X.size)) * np.finfo(X.dtype).eps
    if order == "F":
        Y = np.asfortranarray(X)
    else:
        Y = X[::-1]
        X = np.ascontiguousarray(X[::-1])
    fn = getattr(pf, name)
    if name in ("fft", "ifft"):
        calls = [{"axis": ax} for ax in range(3)]
    else:
        axes = [(0, 1), (1, 2), (0, 2)]
        if name.endswith("n"):
            axes += [(0,), (1,), (2,), None]
        calls = [{"axes": ax} for ax in axes]
    for kw in calls:
        x_res, y_res = fn(X, **kw), fn(Y, **kw)
        assert x_res.dtype == y_res.dtype == getattr(np.fft, name)(X, **kw).dtype
        assert_allclose(x_res, y_res, atol=tol, rtol=tol)


@pytest.mark.parametrize("order", ["F", "C"])
@pytest.mark.parametrize("n", [None, 7, 12])
def test_fft_output_order(order, n):
    x = np.asarray(np.random.RandomState(42).rand(10), dtype=np.complex64, order=order)
    res = pf.fft(x, n=n)
    assert res.flags.c_contiguous == x.flags.c_contiguous
    assert res.flags.f_contiguous == x.flags.f_contiguous


@pytest.mark.parametrize("order", ["C", "F"])
@pytest.mark.parametrize("name", ["fft", "rfft", "irfft", "fftn"])
def test_nd_output_layout_follows_input(order, name):
    # numpy allocates the result like the input (empty_like, order "K")
    x = np.asarray(rng(22).random((6, 5, 4)), order=order)
    ours, theirs = both(name, x)
    assert ours.flags.c_contiguous == theirs.flags.c_contiguous
    assert ours.flags.f_contiguous == theirs.flags.f_contiguous


class TestFFTThreadSafe:
    threads = 8
    input_shape = (200, 100)

    def _test_mtsame(self, func, *args):
        expected = func(*args)
        q = queue.Queue()
        workers = [threading.Thread(target=lambda: q.put(func(*args))) for _ in range(self.threads)]
        for t in workers:
            t.start()
        for t in workers:
            t.join()
        for _ in range(self.threads):
            assert_array_equal(q.get(timeout=5), expected, "different result in a thread")

    def test_fft(self):
        self._test_mtsame(pf.fft, np.ones(self.input_shape) + 0j)

    def test_ifft(self):
        self._test_mtsame(pf.ifft, np.ones(self.input_shape) + 0j)

    def test_rfft(self):
        self._test_mtsame(pf.rfft, np.ones(self.input_shape))

    def test_irfft(self):
        self._test_mtsame(pf.irfft, np.ones(self.input_shape) + 0j)


def test_irfft_with_n_1_regression():
    # numpy gh-25661: n = 1 with more coefficients, and n > coefficients
    x = np.arange(10)
    for name, args in (("irfft", (x,)), ("hfft", (x,)), ("irfft", (np.array([0], complex),))):
        n = 1 if args[0] is x else 10
        ours, theirs = both(name, *args, n=n)
        assert_fft_close(ours, theirs, args[0], n, inverse=name == "irfft")


def test_irfft_with_n_large_regression():
    # numpy gh-25679: hfft zero-pads when n > 2 (m - 1)
    x = np.arange(5) * (1 + 1j)
    expected = np.array(
        [
            20.0,
            9.91628173,
            -11.8819096,
            7.1048486,
            -6.62459848,
            4.0,
            -3.37540152,
            -0.16057669,
            1.8819096,
            -20.86055364,
        ]
    )
    assert_allclose(pf.hfft(x, n=10), expected)
    assert_fft_close(pf.hfft(x, n=10), np.fft.hfft(x, n=10), x, 10)


@pytest.mark.parametrize("name", ["fft", "ifft", "rfft", "irfft"])
@pytest.mark.parametrize(
    "data",
    [np.array([False, True, False]), np.arange(10, dtype=np.uint8), np.arange(5, dtype=np.int16)],
    ids=["bool", "uint8", "int16"],
)
def test_fft_with_integer_or_bool_input(data, name):
    # numpy gh-25819: transformed as their float conversion (float64)
    fn = getattr(pf, name)
    result = fn(data)
    assert_array_equal(result, fn(data.astype(np.result_type(data, 1.0))))
    ref = getattr(np.fft, name)(data)
    assert result.dtype == ref.dtype
    assert_fft_close(result, ref, data, result.shape[-1], inverse=name in INVERSE)


# ======================================================== test_helper.py


class TestHelperFFTShift:
    def test_definition(self):
        for x, y in (
            ([0, 1, 2, 3, 4, -4, -3, -2, -1], [-4, -3, -2, -1, 0, 1, 2, 3, 4]),
            ([0, 1, 2, 3, 4, -5, -4, -3, -2, -1], [-5, -4, -3, -2, -1, 0, 1, 2, 3, 4]),
        ):
            assert_array_almost_equal(pf.fftshift(x), y)
            assert_array_almost_equal(pf.ifftshift(y), x)

    def test_inverse(self):
        for n in [1, 4, 9, 100, 211]:
            x = rng(n).random(n)
            assert_array_almost_equal(pf.ifftshift(pf.fftshift(x)), x)

    def test_axes_keyword(self):
        freqs = [[0, 1, 2], [3, 4, -4], [-3, -2, -1]]
        shifted = [[-1, -3, -2], [2, 0, 1], [-4, 3, 4]]
        assert_array_almost_equal(pf.fftshift(freqs, axes=(0, 1)), shifted)
        assert_array_almost_equal(pf.fftshift(freqs, axes=0), pf.fftshift(freqs, axes=(0,)))
        assert_array_almost_equal(pf.ifftshift(shifted, axes=(0, 1)), freqs)
        assert_array_almost_equal(pf.ifftshift(shifted, axes=0), pf.ifftshift(shifted, axes=(0,)))
        assert_array_almost_equal(pf.fftshift(freqs), shifted)
        assert_array_almost_equal(pf.ifftshift(shifted), freqs)

    def test_uneven_dims(self):
        freqs = [[0, 1], [2, 3], [4, 5]]
        shift_dim0 = [[4, 5], [0, 1], [2, 3]]
        shift_dim1 = [[1, 0], [3, 2], [5, 4]]
        shift_both = [[5, 4], [1, 0], [3, 2]]
        for axes, shifted in (
            (0, shift_dim0),
            ((0,), shift_dim0),
            ([0], shift_dim0),
            (1, shift_dim1),
            ((0, 1), shift_both),
            ([0, 1], shift_both),
            (None, shift_both),
        ):
            assert_array_almost_equal(pf.fftshift(freqs, axes=axes), shifted)
            assert_array_almost_equal(pf.ifftshift(shifted, axes=axes), freqs)
        assert_array_almost_equal(pf.fftshift(freqs), shift_both)
        assert_array_almost_equal(pf.ifftshift(shift_both), freqs)

    def test_equal_to_original(self):
        # against the v1.14 definition (index arrays through take), and numpy
        def by_take(x, axes, inverse):
            x = np.asarray(x)
            axes = range(x.ndim) if axes is None else ((axes,) if isinstance(axes, int) else axes)
            for k in axes:
                n = x.shape[k]
                p2 = n - (n + 1) // 2 if inverse else (n + 1) // 2
                x = np.take(x, np.concatenate((np.arange(p2, n), np.arange(p2))), k)
            return x

        g = rng(23)
        for i in range(16):
            for j in range(16):
                inp = g.random((i, j))
                for axes in [0, 1, None, (0,), (0, 1)]:
                    assert_array_equal(pf.fftshift(inp, axes), by_take(inp, axes, False))
                    assert_array_equal(pf.ifftshift(inp, axes), by_take(inp, axes, True))
                    assert_array_equal(pf.fftshift(inp, axes), np.fft.fftshift(inp, axes))
                    assert_array_equal(pf.ifftshift(inp, axes), np.fft.ifftshift(inp, axes))


class TestFFTFreq:
    def test_definition(self):
        x = [0, 1, 2, 3, 4, -4, -3, -2, -1]
        assert_array_almost_equal(9 * pf.fftfreq(9), x)
        assert_array_almost_equal(9 * np.pi * pf.fftfreq(9, np.pi), x)
        x = [0, 1, 2, 3, 4, -5, -4, -3, -2, -1]
        assert_array_almost_equal(10 * pf.fftfreq(10), x)
        assert_array_almost_equal(10 * np.pi * pf.fftfreq(10, np.pi), x)

    @pytest.mark.parametrize("n", [1, 2, 3, 8, 9, 64, 101, np.int64(12)])
    @pytest.mark.parametrize("d", [1.0, 0.1, np.pi, 3, np.float32(0.5)])
    def test_against_numpy(self, n, d):
        for name in ("fftfreq", "rfftfreq"):
            ours, theirs = both(name, n, d)
            assert ours.dtype == theirs.dtype
            assert_array_equal(ours, theirs)
        assert_array_equal(pf.fftfreq(n, d, device="cpu"), np.fft.fftfreq(n, d))


class TestRFFTFreq:
    def test_definition(self):
        x = [0, 1, 2, 3, 4]
        assert_array_almost_equal(9 * pf.rfftfreq(9), x)
        assert_array_almost_equal(9 * np.pi * pf.rfftfreq(9, np.pi), x)
        x = [0, 1, 2, 3, 4, 5]
        assert_array_almost_equal(10 * pf.rfftfreq(10), x)
        assert_array_almost_equal(10 * np.pi * pf.rfftfreq(10, np.pi), x)


class TestIRFFTN:
    def test_not_last_axis_success(self):
        ar, ai = rng(24).random((2, 16, 8, 32))
        a = ar + 1j * ai
        ours, theirs = both("irfftn", a, axes=(-2,))
        assert ours.shape == (16, 14, 32)
        assert_fft_close(ours, theirs, a, 14, inverse=True)


# ================================================ beyond numpy's tests

PRIMES = [2, 3, 5, 7, 11, 13, 17, 31, 61, 67, 97, 101, 127, 211, 257, 1009, 4099, 65537]


def _input_for(name, n, seed):
    """A 1-D input of ``n`` values for the transform ``name``."""
    if name in ("rfft", "ihfft"):
        return rng(seed).standard_normal(n)
    g = rng(seed)
    return g.standard_normal(n) + 1j * g.standard_normal(n)


def _points(name, x, n):
    """The transform length of a call with input ``x`` and ``n``."""
    if n is not None:
        return n
    return 2 * (x.shape[-1] - 1) if name in ("irfft", "hfft") else x.shape[-1]


@pytest.mark.parametrize("name", FUNCS_1D)
def test_all_lengths_1_to_64(name):
    for m in range(1, 65):
        x = _input_for(name, m, m)
        for n in (None, m, max(1, m // 2), m + 3, 2 * m + 1):
            if n is None and name in ("irfft", "hfft") and m == 1:
                continue  # 2 (m - 1) = 0 points: an error (tested below)
            for norm in NORMS:
                ours, theirs = both(name, x, n=n, norm=norm)
                assert ours.dtype == theirs.dtype and ours.shape == theirs.shape
                assert_fft_close(ours, theirs, x, _points(name, x, n), norm, name in INVERSE)


@pytest.mark.parametrize("name", FUNCS_1D)
@pytest.mark.parametrize("p", PRIMES)
def test_prime_lengths(name, p):
    x = _input_for(name, p, p)
    for n in (None, p) if name not in ("irfft", "hfft") else (p, 2 * p - 1, p + 2):
        ours, theirs = both(name, x, n=n)
        assert_fft_close(ours, theirs, x, _points(name, x, n), None, name in INVERSE)


@pytest.mark.parametrize("n", [1000003, 2**20, 3 * 2**16])
def test_large_lengths(n):
    x = _input_for("fft", n, 25)
    assert_fft_close(pf.fft(x), np.fft.fft(x), x, n)
    assert_fft_close(pf.rfft(x.real), np.fft.rfft(x.real), x.real, n)
    X = np.fft.rfft(x.real)
    assert_fft_close(pf.irfft(X, n), np.fft.irfft(X, n), X, n, inverse=True)


def test_direct_dft_at_awkward_lengths():
    # the oracle's oracle: a long-double O(n^2) DFT
    for n in (1, 2, 6, 23, 49, 120, 127, 210, 343):
        x = _input_for("fft", n, n)
        assert_fft_close(pf.fft(x), direct_dft(x), x, n)


@pytest.mark.parametrize("name", FUNCS_1D)
@pytest.mark.parametrize("axis", [0, 1, 2, -1, -2, -3])
def test_1d_along_every_axis_of_3d(name, axis):
    shape = (6, 7, 10)
    g = rng(26)
    x = (
        g.standard_normal(shape)
        if name in ("rfft", "ihfft")
        else g.standard_normal(shape) + 1j * g.standard_normal(shape)
    )
    for n in (None, 5, 12):
        for norm in ("backward", "ortho", "forward"):
            ours, theirs = both(name, x, n, axis, norm)  # numpy's positional order
            N = _points(name, np.moveaxis(x, axis, -1), n)
            assert_fft_close(ours, theirs, x, N, norm, name in INVERSE)


ND_CASES = [
    (None, None),
    (None, (0,)),
    (None, (-1, 0)),
    (None, (2, 0, 1)),
    ((4, 6), (0, 1)),
    ((5, 3, 8), (0, 1, 2)),
    ((3, 9), (-1, -3)),
    ((-1, 7), (1, 2)),
    ((7,), (-2,)),
    (None, (1, 1)),
    ((3, 5), (0, 0)),
    ((6, 4, 9), (2, 0, 2)),
]


@pytest.mark.parametrize(
    "name, s, axes",
    [
        (name, s, axes)
        for name in FUNCS_ND
        for s, axes in ND_CASES
        if not name.endswith("2") or len(axes if axes is not None else (-2, -1)) == 2
    ],
)
def test_nd_with_s_and_axes(name, s, axes):
    shape = (5, 6, 7)
    g = rng(27)
    x = (
        g.standard_normal(shape)
        if name.startswith("rfft")
        else g.standard_normal(shape) + 1j * g.standard_normal(shape)
    )
    kwargs = {}
    if s is not None:
        kwargs["s"] = s
    if axes is not None:
        kwargs["axes"] = axes
    lengths = nd_lengths(name, x, s, axes)
    for norm in NORMS:
        ours, theirs = both(name, x, norm=norm, **kwargs)
        assert ours.dtype == theirs.dtype and ours.shape == theirs.shape
        assert_fft_close(ours, theirs, x, lengths, norm, name in INVERSE)


def test_irfftn_uses_every_length_of_s():
    # the bug this module had: only s[-1] was used
    x = crandom((8, 4), 28)
    ours, theirs = both("irfftn", x, s=(4, 6), axes=(0, 1))
    assert ours.shape == theirs.shape == (4, 6)
    assert_fft_close(ours, theirs, x, 24, inverse=True)
    ours, theirs = both("irfftn", x, s=(11, 3), axes=(0, 1))
    assert ours.shape == (11, 3)
    assert_fft_close(ours, theirs, x, 33, inverse=True)


def test_positional_arguments_are_numpys():
    x = crandom((4, 6), 29)
    # fft(a, n, axis, norm, out): the second argument is n
    assert pf.fft(x, 3).shape == np.fft.fft(x, 3).shape == (4, 3)
    ours, theirs = both("fft", x, 8, 0, "ortho")
    assert_fft_close(ours, theirs, x, 8, "ortho")
    ours, theirs = both("fftn", x, (3, 5), (1, 0), "forward")
    assert ours.shape == (5, 3)
    assert_fft_close(ours, theirs, x, 15, "forward")
    ours, theirs = both("irfft2", x, (6, 6), (0, 1), None)
    assert_fft_close(ours, theirs, x, 36, None, True)


@pytest.mark.parametrize("name", list(pf.__all__))
def test_signature_matches_numpy(name):
    assert inspect.signature(getattr(pf, name)) == inspect.signature(getattr(np.fft, name))


def test_module_offers_what_numpy_fft_offers():
    assert sorted(pf.__all__) == sorted(np.fft.__all__)


DTYPES = [
    np.bool_,
    np.int8,
    np.uint8,
    np.int16,
    np.int32,
    np.int64,
    np.uint64,
    np.float16,
    np.float32,
    np.float64,
    np.complex64,
    np.complex128,
]


@pytest.mark.parametrize("dtype", DTYPES, ids=lambda d: np.dtype(d).name)
@pytest.mark.parametrize("name", FUNCS_1D + FUNCS_ND)
def test_dtype_rules_are_numpy_2s(name, dtype):
    x = (np.arange(24).reshape(4, 6) % 5).astype(dtype)
    if dtype in (np.complex64, np.complex128):
        x = x + 1j * (np.arange(24).reshape(4, 6) % 3).astype(dtype)
    try:
        theirs = getattr(np.fft, name)(x)
    except TypeError:  # rfft of complex input
        with pytest.raises(TypeError):
            getattr(pf, name)(x)
        return
    ours = getattr(pf, name)(x)
    assert ours.dtype == theirs.dtype
    lengths = [_points(name, x, None)] if name in FUNCS_1D else nd_lengths(name, x)
    inverse = name in INVERSE
    # numpy scales float16 input by a float16 factor (its real_dtype is float16)
    eps = np.finfo(np.float16).eps if dtype is np.float16 else None
    assert_fft_close(ours, theirs, x, lengths, None, inverse, eps=eps)
    # pysmooth: the double transform of the same values, rounded once
    exact = getattr(pf, name)(x.astype(np.complex128 if x.dtype.kind == "c" else np.float64))
    assert_fft_close(ours, exact.astype(ours.dtype), x, lengths, None, inverse, ulps=1)


def test_single_precision_is_rounded_double():
    # what pysmooth does for float32 / complex64: double in C, rounded once
    x = crandom(1000, 30, np.complex64)
    ours = pf.fft(x)
    assert ours.dtype == np.complex64
    assert_array_equal(ours, pf.fft(x.astype(np.complex128)).astype(np.complex64))
    r = rng(31).standard_normal(1000).astype(np.float32)
    X = pf.rfft(r)
    assert X.dtype == np.complex64 and pf.irfft(X).dtype == np.float32
    assert_array_equal(X, pf.rfft(r.astype(np.float64)).astype(np.complex64))
    assert_array_equal(pf.irfft(X), pf.irfft(X.astype(np.complex128)).astype(np.float32))


@pytest.mark.skipif(not HAS_LONGDOUBLE, reason="long double is double here")
@pytest.mark.parametrize("dtype", [np.longdouble, np.clongdouble])
@pytest.mark.parametrize("name", FUNCS_1D + FUNCS_ND)
def test_long_double_raises_a_clear_type_error(name, dtype):
    with pytest.raises(TypeError, match="long double"):
        getattr(pf, name)(np.ones((4, 4), dtype))


def test_byte_swapped_and_unaligned_input():
    x = rng(32).standard_normal(64)
    swapped = x.astype(">f8")
    assert_fft_close(pf.fft(swapped), np.fft.fft(x), x, 64)
    buf = np.zeros(64 * 8 + 1, np.uint8)[1:].view(np.float64)  # unaligned
    buf[:] = x
    assert not buf.flags.aligned
    assert_fft_close(pf.rfft(buf), np.fft.rfft(x), x, 64)
    c = np.zeros(64 * 16 + 8, np.uint8)[8:].view(np.complex128)
    c[:] = x
    assert_fft_close(pf.irfft(c, 64), np.fft.irfft(x.astype(complex), 64), x, 64, inverse=True)


@pytest.mark.parametrize("name", FUNCS_1D + FUNCS_ND)
def test_inputs_are_left_untouched(name):
    g = rng(33)
    x = g.standard_normal((6, 8)) if name in ("rfft", "ihfft", "rfftn", "rfft2") else crandom((6, 8), 33)
    for view in (x, x.T, x[::-1, ::2]):
        keep = view.copy()
        getattr(pf, name)(view)
        assert_array_equal(view, keep)


@pytest.mark.parametrize(
    "out_dtype, ok",
    [(np.complex128, True), (np.complex64, True), (np.clongdouble, True), (np.float64, False)],
)
@pytest.mark.parametrize("name", ["fft", "ifft", "rfft", "ihfft", "fftn", "ifft2", "rfftn"])
def test_out_dtype_casting(name, out_dtype, ok):
    x = rng(34).standard_normal((6, 8))
    expected = getattr(pf, name)(x)
    out = np.zeros(expected.shape, out_dtype)
    if not ok:
        with pytest.raises(TypeError, match="Cannot cast"):
            getattr(pf, name)(x, out=out)
        if name != "ifft2":  # numpy 2.0 - 2.4 ignore out= in ifft2
            with pytest.raises(TypeError):
                getattr(np.fft, name)(x, out=out)
        return
    assert getattr(pf, name)(x, out=out) is out
    theirs = getattr(np.fft, name)(x, out=np.zeros_like(out))
    # computed in double, cast to out: long double out has double accuracy
    eps = max(np.finfo(out_dtype).eps, np.finfo(np.float64).eps)
    lengths = [8] if name in FUNCS_1D else [6, 8]
    assert_fft_close(out, theirs.astype(out_dtype), x, lengths, None, name in INVERSE, eps=eps)


@pytest.mark.parametrize("out_dtype", [np.float64, np.float32, np.longdouble, np.complex128])
@pytest.mark.parametrize("name", ["irfft", "hfft", "irfftn", "irfft2"])
def test_out_of_the_real_results(name, out_dtype):
    x = crandom((6, 5), 35)
    expected = getattr(pf, name)(x)
    out = np.zeros(expected.shape, out_dtype)
    assert getattr(pf, name)(x, out=out) is out
    assert_fft_close(
        out, expected.astype(out_dtype), x, math.prod(expected.shape), None, name in INVERSE, ulps=2
    )
    with pytest.raises(TypeError, match="Cannot cast"):
        getattr(pf, name)(x, out=np.zeros(expected.shape, np.int64))


@pytest.mark.parametrize("name", ["hfft", "ifft2", "irfft2"])
def test_out_is_used_where_numpy_2_4_drops_it(name):
    # numpy 2.0 - 2.4 ignore out= in these three (numpy/numpy#30909); pysmooth writes it
    x = crandom((4, 5), 36)
    expected = getattr(pf, name)(x)
    out = np.zeros_like(expected)
    assert getattr(pf, name)(x, out=out) is out
    assert_array_equal(out, expected)
    assert_fft_close(out, getattr(np.fft, name)(x), x, math.prod(expected.shape), None, name in INVERSE)


def test_out_read_only_and_strided():
    x = crandom((6, 8), 37)
    ro = np.zeros((6, 8), complex)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        pf.fft(x, out=ro)
    big = np.zeros((12, 16, 2), complex)
    out = big[::2, ::2, 1]  # strided, not contiguous
    assert pf.fft(x, axis=0, out=out) is out
    assert_fft_close(out, np.fft.fft(x, axis=0), x, 6)
    assert_array_equal(big[1::2], 0)
    out = np.zeros((6, 5), complex, order="F")
    assert pf.rfft(x.real, out=out) is out
    assert_fft_close(out, np.fft.rfft(x.real), x, 8)


@pytest.mark.parametrize("name", ["fft", "ifft", "rfft", "irfft", "hfft", "ihfft"])
@pytest.mark.parametrize("axis", [0, 2, 3])
def test_4d_strided_input_and_out(name, axis):
    # batch dimensions that merge into no two strides: the general path
    g = rng(41)
    big = g.standard_normal((6, 8, 10, 12))
    if name not in ("rfft", "ihfft"):
        big = big + 1j * g.standard_normal(big.shape)
    x = big[::2, ::2, ::2, :]
    expected = getattr(np.fft, name)(x, axis=axis)
    res = getattr(pf, name)(x, axis=axis)
    lengths = [expected.shape[axis] if name in ("irfft", "hfft") else x.shape[axis]]
    assert_fft_close(res, expected, x, lengths, None, name in INVERSE)
    shape = list(expected.shape)
    shape[1] *= 2
    shape[2] *= 2
    shape[3] *= 3
    holder = np.zeros(shape, expected.dtype)
    out = holder[:, ::2, ::2, ::3]
    assert getattr(pf, name)(x, axis=axis, out=out) is out
    assert_fft_close(out, expected, x, lengths, None, name in INVERSE)
    assert_array_equal(holder[:, 1::2], 0)
    assert_array_equal(holder[:, :, 1::2], 0)


def test_real_input_overlapping_complex_out():
    # rfft into the memory of its own input (numpy resolves the overlap)
    buf = np.zeros(9, complex)
    x = buf.view(np.float64)[:16]
    x[:] = rng(42).standard_normal(16)
    expected = np.fft.rfft(x.copy())
    res = pf.rfft(x, out=buf)
    assert res is buf
    assert_fft_close(buf, expected, expected, 16)
    # irfft into the memory of its coefficients
    c = np.zeros(8, complex)
    c[:5] = rng(43).standard_normal(5)
    coeffs = c[:5]
    expected = np.fft.irfft(coeffs.copy(), 8)
    out = c.view(np.float64)[:8]
    assert pf.irfft(coeffs, 8, out=out) is out
    assert_fft_close(out, expected, expected, 8, inverse=True)


def test_numpy_integer_axis_and_n():
    x = crandom((4, 6), 44)
    ours, theirs = both("fft", x, np.int64(5), np.int32(0))
    assert_fft_close(ours, theirs, x, 5)
    ours, theirs = both("irfftn", x, [np.int64(3), np.int16(4)], np.array([0, 1]))
    assert_fft_close(ours, theirs, x, [3, 4], inverse=True)


def test_repeated_axes_and_shift_axes_like_numpy():
    x = crandom((4, 6), 38)
    for name, kw in (
        ("fftn", {"axes": (0, 0)}),
        ("fftn", {"s": (3, 5), "axes": (0, 0)}),
        ("ifftn", {"s": (7, 2, 5), "axes": (1, 0, 1)}),
        ("irfftn", {"axes": (1, 1)}),
        ("irfftn", {"s": (4, 6), "axes": (1, 1)}),
        ("rfftn", {"axes": (1, 1)}),
        ("fft2", {"axes": (1, 1)}),
    ):
        xin = x.real if name.startswith("rfft") else x
        ours, theirs = both(name, xin, **kw)
        assert ours.shape == theirs.shape
        lengths = nd_lengths(name, xin, kw.get("s"), kw.get("axes"))
        assert_fft_close(ours, theirs, x, lengths, None, name in INVERSE)
    a = np.arange(10).reshape(2, 5)
    for axes in ((1, 1), (0, 1, 1), [1]):
        assert_array_equal(pf.fftshift(a, axes), np.fft.fftshift(a, axes))
        assert_array_equal(pf.ifftshift(a, axes), np.fft.ifftshift(a, axes))


def test_empty_axes_and_zero_size_batches():
    x = rng(39).standard_normal((3, 4))
    assert pf.fftn(x, axes=()) is np.fft.fftn(x, axes=()) is x  # numpy returns its input
    for name, args in (
        ("fft", (np.zeros((0, 4)),)),
        ("rfft", (np.zeros((3, 0, 4)),)),
        ("irfft", (np.zeros((0, 3)),)),
    ):
        ours, theirs = both(name, *args)
        assert ours.shape == theirs.shape and ours.dtype == theirs.dtype


def test_wiener_style_real_input_nd_round_trip():
    # the caller in pysmooth.grids.wiener: fftn of real data, ifftn back
    x = rng(40).standard_normal((34, 18))
    F = pf.fftn(x)
    assert F.dtype == np.complex128
    assert_fft_close(F, np.fft.fftn(x), x, x.size)
    assert_allclose(pf.ifftn(F).real, x, atol=1e-13)


# ------------------------------------------------------- error cases

ERROR_CASES = {
    "n=0 positional": lambda m: m.fft([1, 2, 3], 0),
    "empty axis": lambda m: m.fft(np.zeros(0)),
    "ifft of []": lambda m: m.ifft([]),
    "irfft of 1 coefficient": lambda m: m.irfft(np.ones(1)),
    "hfft of empty": lambda m: m.hfft(np.ones(0)),
    "negative n": lambda m: m.rfft(np.ones(4), n=-1),
    "float n": lambda m: m.fft(np.ones(4), n=4.0),
    "axis out of range": lambda m: m.fft(np.ones(4), axis=1),
    "negative axis out of range": lambda m: m.ifft(np.ones(4), axis=-2),
    "float axis": lambda m: m.fft(np.ones(4), axis=0.0),
    "0-d input": lambda m: m.fft(np.float64(1.0)),
    "bad norm fft": lambda m: m.fft(np.ones(4), norm="bogus"),
    "bad norm irfft": lambda m: m.irfft(np.ones(4), norm="ORTHO"),
    "bad norm hfft": lambda m: m.hfft(np.ones(4), norm="x"),
    "bad norm ihfft": lambda m: m.ihfft(np.ones(4), norm=1),
    "bad norm fftn": lambda m: m.fftn(np.ones((2, 2)), norm="x"),
    "rfft of complex": lambda m: m.rfft(np.ones(4, complex)),
    "ihfft of complex": lambda m: m.ihfft(np.ones(4, np.complex64)),
    "rfftn of complex": lambda m: m.rfftn(np.ones((2, 4), complex)),
    "object input": lambda m: m.fft(np.array([1, 2], dtype=object)),
    "string input": lambda m: m.fft(np.array(["a", "b"])),
    "out not an array": lambda m: m.fft(np.ones(4), out=""),
    "out a list": lambda m: m.fft(np.ones(4), out=[0j] * 4),
    "out wrong length": lambda m: m.fft(np.ones(4), out=np.zeros(5, complex)),
    "out wrong other dim": lambda m: m.fft(np.ones((3, 4)), out=np.zeros((2, 4), complex)),
    "out broadcastable dim": lambda m: m.fft(np.ones((3, 4)), out=np.zeros((1, 4), complex)),
    "out wrong ndim": lambda m: m.rfft(np.ones((3, 4)), out=np.zeros(3, complex)),
    "out real for fft": lambda m: m.fft(np.ones(4), out=np.zeros(4)),
    "out real for rfft": lambda m: m.rfft(np.ones(4), out=np.zeros(3)),
    "out int for irfft": lambda m: m.irfft(np.ones(3), out=np.zeros(4, int)),
    "s and axes lengths": lambda m: m.fftn(np.ones((4, 4)), s=(3,), axes=(0, 1)),
    "fft2 with 3 lengths": lambda m: m.fft2(np.ones((4, 4)), s=(3, 3, 3)),
    "axes out of range": lambda m: m.fftn(np.ones((4, 4)), axes=(0, 2)),
    "axes out of range with s": lambda m: m.ifftn(np.ones((4, 4)), s=(2, 2), axes=(0, 2)),
    "axes an int": lambda m: m.fftn(np.ones((4, 4)), axes=0),
    "s an int": lambda m: m.fftn(np.ones((4, 4)), s=3, axes=(0,)),
    "s with a zero": lambda m: m.fftn(np.ones((4, 4)), s=(0, 4), axes=(0, 1)),
    "s with -2": lambda m: m.rfftn(np.ones((4, 4)), s=(4, -2), axes=(0, 1)),
    "s with a float": lambda m: m.fftn(np.ones((4, 4)), s=(2.0, 4), axes=(0, 1)),
    "fft2 of 1-D": lambda m: m.fft2(np.ones(4)),
    "irfft2 of 1-D": lambda m: m.irfft2(np.ones(4)),
    "rfftn with no axes": lambda m: m.rfftn(np.ones((4, 4)), axes=()),
    "irfftn with no axes": lambda m: m.irfftn(np.ones((4, 4)), axes=()),
    "irfftn with no axes and s": lambda m: m.irfftn(np.ones((4, 4)), s=(), axes=()),
    "rfftn of 0-d": lambda m: m.rfftn(np.float64(1.0)),
    "irfftn of 0-d": lambda m: m.irfftn(np.float64(1.0)),
    "fftn out and s": lambda m: m.fftn(np.ones((4, 4)), s=(3, 3), axes=(0, 1), out=np.zeros((3, 3), complex)),
    "fftn repeated axes out": lambda m: m.fftn(
        np.ones((4, 4)), s=(3, 4), axes=(0, 0), out=np.zeros((3, 4), complex)
    ),
    "rfftn out shape": lambda m: m.rfftn(np.ones((4, 4)), out=np.zeros((4, 4), complex)),
    "irfftn out shape": lambda m: m.irfftn(np.ones((4, 4)), out=np.zeros((4, 4))),
    "fftfreq float n": lambda m: m.fftfreq(4.0),
    "rfftfreq float n": lambda m: m.rfftfreq(2.5),
    "fftfreq n=0": lambda m: m.fftfreq(0),
    "rfftfreq n=0": lambda m: m.rfftfreq(0),
    "fftfreq d=0": lambda m: m.fftfreq(4, 0),
    "fftfreq negative n": lambda m: m.fftfreq(-1),
    "fftfreq device": lambda m: m.fftfreq(4, device="gpu"),
    "fftshift axis out of range": lambda m: m.fftshift(np.arange(5), axes=1),
    "ifftshift axes out of range": lambda m: m.ifftshift(np.arange(6).reshape(2, 3), axes=(0, 2)),
}


def _read_only_out(m):
    out = np.zeros(4, complex)
    out.flags.writeable = False
    return m.fft(np.ones(4), out=out)


ERROR_CASES["out read-only"] = _read_only_out


@pytest.mark.parametrize("case", list(ERROR_CASES))
def test_errors_as_numpy_raises_them(case):
    call = ERROR_CASES[case]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        with pytest.raises(Exception) as theirs:
            call(np.fft)
        base = next(
            c for c in (IndexError, ValueError, TypeError, ZeroDivisionError) if isinstance(theirs.value, c)
        )
        with pytest.raises(base):
            call(pf)


def test_error_messages():
    with pytest.raises(ValueError, match=r"Invalid number of FFT data points \(0\).*empty"):
        pf.fft(np.zeros(0))
    with pytest.raises(ValueError, match=r"Invalid number of FFT data points \(0\).*2 \(m - 1\)"):
        pf.irfft(np.ones(1))
    with pytest.raises(ValueError, match="Invalid norm value"):
        pf.fft(np.ones(4), norm="bogus")
    with pytest.raises(ValueError, match="axis 3 is out of bounds"):
        pf.fft(np.ones(4), axis=3)
    with pytest.raises(ValueError, match="Shape and axes have different lengths"):
        pf.fftn(np.ones((4, 4)), s=(3,), axes=(0, 1))
    with pytest.raises(TypeError, match="needs real input"):
        pf.rfft(np.ones(4, complex))
    with pytest.raises(ValueError, match="n should be an integer"):
        pf.fftfreq(4.0)
