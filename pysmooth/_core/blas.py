"""One BLAS thread for the library's own dense linear algebra.

Some analysis functions mix C kernel sweeps (OpenMP threads) with small
dense numpy work, such as the tridiagonal eigenproblem of
``estimate_kmax`` or the Gram matrices and fits of ``denoise``.  A threaded OpenBLAS call there wakes OpenBLAS's own
threads, which then spin for about a tenth of a second waiting for more
work, on the cores the kernels' threads need.  On 2 cores a lambda|mu pass
of the 10^6-vertex bunny took 6.9-7.3 ms right after one ``np.linalg.eigh``
of a 31 x 31 matrix, against 4.4-4.5 ms otherwise (docs/core.md, "BLAS
threads").

``one_blas_thread()`` (a context manager; ``@one_blas_thread()`` as a
decorator) sets the OpenBLAS libraries numpy and scipy load (those threaded
by pthreads, as in their wheels) to one thread, through threadpoolctl (the
extra ``blas``), while the outermost such block runs, then restores their
setting.  It acts in the main thread only: OpenBLAS does not reliably
honour a setting made from another thread (recent builds ignore it once the
main thread has made one), so there the block does nothing, as it does
without threadpoolctl.  While it holds, BLAS calls made by other threads run
on one thread too.

Only functions whose results do not depend on BLAS's thread count use it
(checked by ``tests/test_blas_threads.py``), so the block changes their
speed, never their bits.
"""

import contextlib
import threading

_lock = threading.Lock()
_state: dict = {"libraries": None, "depth": 0, "saved": []}


def _blas_libraries():
    """threadpoolctl's controllers of the loaded OpenBLAS libraries, found
    once (after scipy.linalg is loaded: scipy brings its own OpenBLAS); none
    without threadpoolctl."""
    if _state["libraries"] is None:
        import scipy.linalg  # noqa: F401  (loads scipy's BLAS before the scan)

        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:
            _state["libraries"] = []
        else:
            # OpenBLAS on its own pthreads only: an OpenMP build would set
            # the OpenMP thread count, which the kernels may share
            libs = ThreadpoolController().select(internal_api="openblas").lib_controllers
            _state["libraries"] = [lib for lib in libs if lib.threading_layer == "pthreads"]
    return _state["libraries"]


def _in_main_thread():
    return threading.current_thread() is threading.main_thread()


class one_blas_thread(contextlib.ContextDecorator):
    """``with one_blas_thread(): ...``, or ``@one_blas_thread()`` on a
    function (see the module docstring)."""

    # no state on the instance: a decorator's one instance serves every call
    def __enter__(self):
        if _in_main_thread():
            with _lock:
                if _state["depth"] == 0:
                    saved = [(lib, lib.get_num_threads()) for lib in _blas_libraries()]
                    for lib, _ in saved:
                        lib.set_num_threads(1)
                    _state["saved"] = saved
                _state["depth"] += 1
        return self

    def __exit__(self, *exc):
        if _in_main_thread():  # the thread that entered
            with _lock:
                _state["depth"] -= 1
                if _state["depth"] == 0:
                    saved, _state["saved"] = _state["saved"], []
                    for lib, threads in saved:
                        lib.set_num_threads(threads)
        return False
