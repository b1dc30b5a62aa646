"""One BLAS thread for the library's own dense linear algebra.

The analysis functions mix C kernel sweeps (OpenMP threads) with small dense
numpy and scipy work: a tridiagonal eigenproblem, Gram matrices, least
squares.  A threaded OpenBLAS call there wakes OpenBLAS's own threads, which
then spin for about a tenth of a second waiting for more work, on the cores
the kernels' threads need.  On 2 cores a lambda|mu pass of the 10^6-vertex
bunny took 6.9-7.3 ms right after one ``np.linalg.eigh`` of a 31 x 31
matrix, against 4.4-4.5 ms otherwise, and repeated ``estimate_kmax`` calls
164-173 ms against 221-236 ms with OpenBLAS on one thread
(docs/core.md, "BLAS threads").

``one_blas_thread()`` (a context manager; ``@one_blas_thread()`` as a
decorator) sets the BLAS libraries numpy and scipy load to one thread
(through threadpoolctl, the extra ``blas``; without it the block does
nothing) while the outermost such block in the process runs, then restores
their setting.  Nested blocks and blocks in several Python threads share
one limit: it is set when the first enters and restored when the last
leaves.  While it holds, BLAS calls made by other threads of the process
run on one thread too.  (Recent OpenBLAS builds ignore a setting made from
a thread other than the main one once the main thread has made one: called
from such a thread, the block then leaves BLAS as it is.)  Results then no
longer depend on how many threads BLAS would have used.
"""

import contextlib
import threading

_lock = threading.Lock()
_state: dict = {"controller": None, "depth": 0, "saved": []}


def _blas_libraries():
    """threadpoolctl's controllers of the loaded BLAS libraries, found once
    (after scipy.linalg is loaded: scipy brings its own OpenBLAS); none
    without threadpoolctl (the extra ``blas``)."""
    if _state["controller"] is None:
        import scipy.linalg  # noqa: F401  (loads scipy's BLAS before the scan)

        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:
            _state["controller"] = []
        else:
            _state["controller"] = ThreadpoolController().select(user_api="blas").lib_controllers
    return _state["controller"]


def _enter():
    with _lock:
        if _state["depth"] == 0:
            libs = _blas_libraries()
            saved = [(lib, lib.get_num_threads()) for lib in libs]
            for lib, _ in saved:
                lib.set_num_threads(1)
            _state["saved"] = saved
        _state["depth"] += 1


def _leave():
    with _lock:
        _state["depth"] -= 1
        if _state["depth"] == 0:
            saved, _state["saved"] = _state["saved"], []
            for lib, threads in saved:
                lib.set_num_threads(threads)


class one_blas_thread(contextlib.ContextDecorator):
    """``with one_blas_thread(): ...``, or ``@one_blas_thread()`` on a
    function (see the module docstring)."""

    def __enter__(self):
        _enter()
        return self

    def __exit__(self, *exc):
        _leave()
        return False
