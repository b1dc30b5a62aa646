"""The analysis functions that mix kernels with dense numpy algebra keep
numpy's and scipy's BLAS on one thread while they run, in the main thread
(pysmooth/_core/blas.py), give the caller's setting back, and get the same
bits either way."""

import threading

import numpy as np
import pymeshlab
import pytest

import pysmooth
from pysmooth._core.blas import one_blas_thread
from pysmooth.analysis import denoising, kmax, passband, power_spectrum

threadpoolctl = pytest.importorskip("threadpoolctl")  # the extra "blas" (in "test")
ThreadpoolController = threadpoolctl.ThreadpoolController

LIMITED = {
    "estimate_kmax": kmax.estimate_kmax,
    "spectrum": power_spectrum.spectrum,
    "spectral_density": power_spectrum.spectral_density,
    "cumulative_energy": passband.cumulative_energy,
    "choose_passband": passband.choose_passband,
    "denoise": denoising.denoise,
}


def openblas_libraries():
    """The libraries the limit acts on: OpenBLAS threaded by pthreads."""
    libs = ThreadpoolController().select(internal_api="openblas").lib_controllers
    return [lib for lib in libs if lib.threading_layer == "pthreads"]


@pytest.fixture
def blas_on_two_threads():
    """Those libraries set to 2 threads for the test (1-core machines too)."""
    import scipy.linalg  # noqa: F401  (its BLAS is loaded and seen too)

    if not openblas_libraries():
        pytest.skip("no OpenBLAS (pthreads) library loaded")
    controller = ThreadpoolController()
    with controller.limit(limits=2, user_api="blas"):
        yield controller


def blas_threads():
    return sorted({lib.get_num_threads() for lib in openblas_libraries()})


def sphere(subdiv):
    ms = pymeshlab.MeshSet()
    ms.create_sphere(subdiv=subdiv)
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().copy()


def test_one_thread_inside_nested_blocks_and_the_setting_restored(blas_on_two_threads):
    assert blas_threads() == [2]
    with one_blas_thread():
        assert blas_threads() == [1]
        with one_blas_thread():
            assert blas_threads() == [1]
        assert blas_threads() == [1]  # the outer block still holds
    assert blas_threads() == [2]


def test_blocks_in_other_threads_leave_blas_alone(blas_on_two_threads):
    from pysmooth._core import blas

    inside, depth = [], []

    def work():
        with one_blas_thread():
            inside.append(blas_threads())
            depth.append(blas._state["depth"])  # the block did not take the limit

    threads = [threading.Thread(target=work) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert inside == [[2]] * 3
    assert depth == [0] * 3
    assert blas_threads() == [2]
    with one_blas_thread():  # the main thread's block still limits
        assert blas_threads() == [1]
    assert blas_threads() == [2]


def test_kmax_eigenproblem_on_one_blas_thread_and_the_setting_back(blas_on_two_threads, monkeypatch):
    seen = []
    eigh = np.linalg.eigh

    def spy(a, *args, **kw):
        seen.append(blas_threads())
        return eigh(a, *args, **kw)

    monkeypatch.setattr(np.linalg, "eigh", spy)
    V, F = sphere(3)
    pysmooth.estimate_kmax(pysmooth.Laplacian.from_mesh(V, F))
    assert seen == [[1]]
    assert blas_threads() == [2]


@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
def test_limited_functions_give_the_same_bits_on_one_and_two_blas_threads(blas_on_two_threads, weights):
    """Why the limit may be applied: without it (the undecorated functions),
    one BLAS thread and two give the same bits.  (Before the Chebyshev fits
    went through a DCT and denoise's Gram matrices and products through
    ps_weighted_gram and einsum, spectrum's bank and denoise failed this on
    this mesh.)"""
    V, F = sphere(4)
    X = V + np.random.default_rng(0).normal(scale=1e-2, size=V.shape)
    L = pysmooth.Laplacian.from_mesh(X, F, weights=weights)
    calls = {
        "estimate_kmax": lambda f: f(L),
        "spectrum": lambda f: (f(L, X, bands=32)[1], f(L, X, method="bank")[1]),
        "spectral_density": lambda f: f(L, X)[1],
        "cumulative_energy": lambda f: f(L, X, np.linspace(0.0, 1.0, 40)),
        "choose_passband": lambda f: (f(L, X), f(L, X, eps=0.01)),
        "denoise": lambda f: (*f(L, X), *f(L, X, split=False), *f(L, X, per_column="axes")),
    }
    for name, call in calls.items():
        raw = LIMITED[name].__wrapped__
        with blas_on_two_threads.limit(limits=1, user_api="blas"):
            one = call(raw)
        two = call(raw)
        assert np.array_equal(flat(one), flat(two)), name


def flat(result):
    """Every number of a result (arrays, floats and tuples of them) in one array."""
    if isinstance(result, tuple):
        return np.concatenate([flat(r) for r in result])
    return np.ravel(np.asarray(result, dtype=float))
