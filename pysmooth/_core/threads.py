"""How many threads the C kernels use.

With OpenMP (built in when the compiler supports it) the row loops of the
filter kernels run in parallel on operators of more than 65536 vertices, and
the operator build on meshes of more than 2^20 half-edges (smaller ones run
serially, which also keeps them fast when the cores are busy).  Each row is
computed by one thread in the serial order, so results are bitwise identical
for every thread count.  The default is OMP_NUM_THREADS,
else the number of cores.  The setting is per calling thread (OpenMP's
rule): each Python thread that calls ``set_num_threads`` changes only
its own later calls.

OpenMP's threads wait for the next pass by spinning for a while before they
sleep, which is what makes two threads twice as fast as one on an idle
machine.  When the cores are busy with other work, spinning threads steal
time from the working ones: then use ``num_threads(1)`` or set the
environment variable OMP_WAIT_POLICY=PASSIVE before Python starts.
"""

import contextlib

from .errors import check
from .kernels import lib


def get_num_threads():
    """Threads the next kernel call from this thread will use (1 without OpenMP)."""
    return int(lib.ps_get_num_threads())


def set_num_threads(n):
    """Use ``n`` >= 1 threads for the kernel calls made from this thread."""
    if isinstance(n, bool) or not isinstance(n, int):
        raise TypeError(f"the number of threads must be an integer, got {type(n).__name__}")
    check(lib.ps_set_num_threads(n), f"set_num_threads({n})")


@contextlib.contextmanager
def num_threads(n):
    """``with pysmooth.num_threads(1): ...`` runs the block on n threads."""
    before = get_num_threads()
    set_num_threads(n)
    try:
        yield
    finally:
        set_num_threads(before)
