"""The analysis functions keep numpy's and scipy's BLAS on one thread while
they run (pysmooth/_core/blas.py), and give the caller's setting back."""

import threading

import numpy as np
import pytest

import pysmooth
from pysmooth._core.blas import one_blas_thread

threadpoolctl = pytest.importorskip("threadpoolctl")  # the extra "blas" (in "test")
ThreadpoolController = threadpoolctl.ThreadpoolController


@pytest.fixture
def blas_on_two_threads():
    """BLAS set to 2 threads for the test (1-core machines too)."""
    import scipy.linalg  # noqa: F401  (its BLAS is loaded and seen too)

    controller = ThreadpoolController()
    if not controller.select(user_api="blas").lib_controllers:
        pytest.skip("threadpoolctl finds no BLAS library to control")
    with controller.limit(limits=2, user_api="blas"):
        yield


def blas_threads():
    return sorted({i["num_threads"] for i in ThreadpoolController().select(user_api="blas").info()})


def test_one_thread_inside_nested_blocks_and_the_setting_restored(blas_on_two_threads):
    assert blas_threads() == [2]
    with one_blas_thread():
        assert blas_threads() == [1]
        with one_blas_thread():
            assert blas_threads() == [1]
        assert blas_threads() == [1]  # the outer block still holds
    assert blas_threads() == [2]


def test_blocks_in_several_threads_restore_the_setting_once_all_leave(blas_on_two_threads):
    """Four threads inside at once, leaving in any order: the setting is
    restored once, when the last leaves (not left at one thread).  Whether a
    setting made from a thread other than the main one takes effect is
    OpenBLAS's business (recent builds ignore it once the main thread has
    set one), so only the restoring is asserted."""
    inside, go = [], threading.Barrier(4)

    def work():
        with one_blas_thread():
            go.wait()  # all four inside at once
            inside.append(blas_threads())
            go.wait()

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(inside) == 4
    assert blas_threads() == [2]
    with one_blas_thread():  # and the next block, from the main thread, still limits
        assert blas_threads() == [1]
    assert blas_threads() == [2]


def test_analysis_runs_its_dense_algebra_on_one_blas_thread(blas_on_two_threads, monkeypatch):
    """estimate_kmax's tridiagonal eigenproblem and denoise's dense steps
    see one BLAS thread; afterwards the caller's two are back."""
    seen = []
    eigh = np.linalg.eigh

    def spy(a, *args, **kw):
        seen.append(blas_threads())
        return eigh(a, *args, **kw)

    monkeypatch.setattr(np.linalg, "eigh", spy)
    V, F = _icosphere()
    L = pysmooth.Laplacian.from_mesh(V, F)
    pysmooth.estimate_kmax(L)
    assert seen and all(s == [1] for s in seen)
    assert blas_threads() == [2]
    seen.clear()
    rng = np.random.default_rng(0)
    pysmooth.denoise(L, V + rng.normal(scale=1e-3, size=V.shape))
    assert seen and all(s == [1] for s in seen)
    assert blas_threads() == [2]


def _icosphere():
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.create_sphere(subdiv=3)
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().copy()
