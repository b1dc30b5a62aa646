"""pysmooth.fft against numpy.fft (the oracle) for awkward lengths and axes."""

import numpy as np
import pytest

from pysmooth.grids import fft as pf

LENGTHS = [1, 2, 3, 1000, 1024, 4099, 2**16]


def relerr(a, b):
    den = np.linalg.norm(b)
    return np.linalg.norm(a - b) / (den if den > 0 else 1.0)


@pytest.mark.parametrize("n", LENGTHS)
def test_complex_forward_inverse(n):
    rng = np.random.default_rng(n)
    x = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    assert relerr(pf.fft(x), np.fft.fft(x)) < 1e-12
    assert relerr(pf.ifft(x), np.fft.ifft(x)) < 1e-12
    assert relerr(pf.ifft(pf.fft(x)), x) < 1e-12


@pytest.mark.parametrize("n", LENGTHS)
def test_real_forward_inverse(n):
    rng = np.random.default_rng(n + 1)
    x = rng.standard_normal(n)
    X = pf.rfft(x)
    assert X.shape == (n // 2 + 1,)
    assert relerr(X, np.fft.rfft(x)) < 1e-12
    assert relerr(pf.irfft(X, n), np.fft.irfft(np.fft.rfft(x), n)) < 1e-12
    assert relerr(pf.irfft(X, n), x) < 1e-12


@pytest.mark.parametrize(
    "shape,axis",
    [((6, 1000), 0), ((6, 1000), 1), ((5, 257, 3), 1), ((5, 257, 3), 0), ((4, 3, 4099), -1), ((12, 7, 9), 2)],
)
def test_axes(shape, axis):
    rng = np.random.default_rng(7)
    x = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    assert relerr(pf.fft(x, axis=axis), np.fft.fft(x, axis=axis)) < 1e-12
    assert relerr(pf.ifft(x, axis=axis), np.fft.ifft(x, axis=axis)) < 1e-12
    r = x.real
    assert relerr(pf.rfft(r, axis=axis), np.fft.rfft(r, axis=axis)) < 1e-12
    X = np.fft.rfft(r, axis=axis)
    n = shape[axis]
    assert relerr(pf.irfft(X, n, axis=axis), np.fft.irfft(X, n, axis=axis)) < 1e-12


def test_nd_and_norms():
    rng = np.random.default_rng(3)
    x = rng.standard_normal((17, 19, 23))
    assert relerr(pf.fftn(x), np.fft.fftn(x)) < 1e-12
    assert relerr(pf.rfftn(x), np.fft.rfftn(x)) < 1e-12
    assert relerr(pf.irfftn(pf.rfftn(x), s=x.shape, axes=range(x.ndim)), x) < 1e-12
    assert relerr(pf.ifftn(pf.fftn(x, axes=(0, 2)), axes=(0, 2)), x) < 1e-12
    for norm in ("ortho", "forward"):
        assert relerr(pf.fft(x, axis=1, norm=norm), np.fft.fft(x, axis=1, norm=norm)) < 1e-12
        assert relerr(pf.irfft(pf.rfft(x, norm=norm), 23, norm=norm), x) < 1e-12


def test_strided_and_float32_input():
    rng = np.random.default_rng(5)
    x = rng.standard_normal((40, 30))[::2, ::3]  # non-contiguous view
    assert relerr(pf.fft(x, axis=0), np.fft.fft(x, axis=0)) < 1e-12
    y = x.astype(np.float32)
    # single precision in, single precision out (numpy 2's rule), computed in
    # double and rounded once
    got = pf.rfft(y)
    assert got.dtype == np.complex64
    assert relerr(got, np.fft.rfft(y.astype(np.float64))) < 1e-7


def test_hermitian_parts_ignored_like_numpy():
    X = np.array([1 + 5j, 2 - 1j, 3 + 2j, 4 + 7j])  # Im X_0, Im X_3 ignored
    assert relerr(pf.irfft(X), np.fft.irfft(X)) < 1e-12
    assert relerr(pf.irfft(X[:3], 5), np.fft.irfft(X[:3], 5)) < 1e-12


def test_errors():
    with pytest.raises(ValueError, match="empty"):
        pf.fft(np.zeros(0))
    with pytest.raises(ValueError, match="axis"):
        pf.fft(np.zeros(4), axis=3)
    with pytest.raises(ValueError, match="norm"):
        pf.fft(np.zeros(4), norm="bogus")
    with pytest.raises(TypeError):
        pf.rfft(np.zeros(4, complex))
    # as numpy.fft: a longer output zero-pads the coefficients
    z = np.arange(3) + 1j
    assert relerr(pf.irfft(z, n=10), np.fft.irfft(z, n=10)) < 1e-12


def test_fft_leaves_input_untouched_and_matches_numpy_on_strided_axes():
    # contiguous complex input takes the out-of-place C path; columns take
    # the blocked strided path (with a partial last block)
    rng = np.random.default_rng(7)
    x = rng.standard_normal((6, 37, 48)) + 1j * rng.standard_normal((6, 37, 48))
    x0 = x.copy()
    for axis in (0, 1, 2):
        for f, g in ((pf.fft, np.fft.fft), (pf.ifft, np.fft.ifft)):
            np.testing.assert_allclose(f(x, axis=axis), g(x, axis=axis), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(x, x0)
    r = rng.standard_normal((5, 48, 19))
    for axis in (0, 1, 2):
        np.testing.assert_allclose(pf.rfft(r, axis=axis), np.fft.rfft(r, axis=axis), rtol=0, atol=1e-12)
        c = np.fft.rfft(r, axis=axis)
        np.testing.assert_allclose(pf.irfft(c, n=r.shape[axis], axis=axis), r, rtol=0, atol=1e-12)


@pytest.mark.parametrize("n", [8200, 2**14, 3 * 2**13, 2**16, 10007])
def test_long_lines_along_a_strided_axis(n):
    # lines longer than the blocked paths take (one line at a time, gathered
    # into the scratch): the line and the transform's scratch are distinct
    rng = np.random.default_rng(n)
    x = rng.standard_normal((n, 3)) + 1j * rng.standard_normal((n, 3))
    for f, g in ((pf.fft, np.fft.fft), (pf.ifft, np.fft.ifft)):
        assert relerr(f(x, axis=0), g(x, axis=0)) < 1e-13
    y = x.copy()
    assert relerr(pf.fftn(y, axes=(0, 1)), np.fft.fftn(x, axes=(0, 1))) < 1e-13


@pytest.mark.parametrize("n", LENGTHS)
def test_single_line_shortcut_gives_the_general_paths_bits(n):
    # a lone contiguous complex128 line skips the argument analysis; the
    # same line as a row of a 2-D array, as a strided view and with
    # norm="backward" spelled out takes the general path: the same bits
    rng = np.random.default_rng(n)
    x = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    x0 = x.copy()
    strided = np.empty(2 * n, dtype=np.complex128)[::2]
    strided[:] = x
    for f, g in ((pf.fft, np.fft.fft), (pf.ifft, np.fft.ifft)):
        y = f(x)
        assert y.dtype == np.complex128 and y.shape == (n,) and not np.shares_memory(y, x)
        for other in (f(x[None, :], axis=1)[0], f(strided), f(x, norm="backward"), f(x, axis=0)):
            np.testing.assert_array_equal(y.view(np.float64), other.view(np.float64))
        assert relerr(y, g(x)) < 1e-13
    np.testing.assert_array_equal(x, x0)
    read_only = x.copy()
    read_only.flags.writeable = False
    np.testing.assert_array_equal(pf.fft(read_only), pf.fft(x))
    with pytest.raises(TypeError):
        pf.fft(x, axis=0.0)  # an axis must be an integer, as in numpy


def test_lone_lines_in_threads_each_use_their_own_scratch():
    # the lone-line path keeps a scratch buffer per thread; threads that
    # transform different short lengths at once (the C call releases the
    # GIL) must each get the bits a single thread gets, and a plan whose
    # scratch exceeds the kept size still works beside them
    import threading

    lengths = (16, 960, 1024, 4096, 6000, 40000)
    rng = np.random.default_rng(5)
    lines = {n: rng.standard_normal(n) + 1j * rng.standard_normal(n) for n in lengths}
    expected = {n: (pf.fft(x[None, :], axis=1)[0], pf.ifft(x[None, :], axis=1)[0]) for n, x in lines.items()}
    assert pf.plan(40000).work_size > pf._KEPT_WORK_BYTES >= pf.plan(4096).work_size
    bad = []

    def work(k):
        for r in range(60):
            n = lengths[(k + r) % len(lengths)]
            f, b = pf.fft(lines[n]), pf.ifft(lines[n])
            if not (np.array_equal(f, expected[n][0]) and np.array_equal(b, expected[n][1])):
                bad.append((k, r, n))

    workers = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in workers:
        t.start()
    for t in workers:
        t.join()
    assert bad == []
