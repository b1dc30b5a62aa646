"""``smooth_partitioned``: the partition-and-halo method as independent
tasks, on local threads or on a Dask ``distributed`` cluster.

Each task receives only its local mesh (the part, its halo, the faces around
them and the signal there), builds its own operator and filters it: a task
holds about ``halo_overhead`` times its part's share of the arrays.
"""

import warnings

import numpy as np

from .._core import validate as valid
from ..apply import filter as apply_filter
from ..design import Design
from ..operator import Laplacian
from .partition import halo_parts


def filter_part(vertices, faces, signal, fixed, design, operator_options):
    """One task: the filtered signal of a local mesh (all its rows; the
    caller keeps the part's own).  A plain function of arrays, so that any
    Dask worker can run it."""
    L = Laplacian.from_mesh(vertices, faces, fixed=fixed, **operator_options)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        y = apply_filter(L, signal, design)
    # warnings go back to the caller (a worker's own would end in its log)
    return y, [(w.category, str(w.message)) for w in caught]


def _local_faces(F, part):
    local = np.searchsorted(part.vertices, F[part.faces])
    return local.astype(np.int64).reshape(-1, F.shape[1])


def smooth_partitioned(
    V,
    F,
    design,
    *,
    parts,
    client=None,
    signal=None,
    fixed=None,
    workers=None,
    progress=None,
    **operator_options,
):
    """``filter(Laplacian.from_mesh(V, F, **operator_options), X, design)``
    computed part by part.

    V, F : (n, 3) vertices and (m, k) faces (an integer array).
    design : any pysmooth design (product or Chebyshev; its degree sets the
        halo: one ring per mat-vec).
    parts : the number of parts (compact runs of a breadth-first order).
    client : a ``dask.distributed.Client`` to run the parts on its workers;
        None runs them on ``workers`` local threads (the C kernels release
        the GIL).
    signal : the (n,) or (n, d) per-vertex signal X to filter (default V).
    fixed : boolean mask or indices of vertices that must not move.
    progress : optional ``progress(done, total)`` called as parts finish.
    operator_options : ``weights``, ``boundary`` as for
        ``Laplacian.from_mesh``.

    The result is bitwise equal to the whole-mesh filter: every kept row is
    computed from the same neighbours in the same order (see
    ``pysmooth.scale.partition``).
    """
    if not isinstance(design, Design):
        raise TypeError(f"design must be a pysmooth design, got {type(design).__name__}")
    v = valid.vertices(V)
    n = v.shape[0]
    F = np.asarray(F)
    X = v if signal is None else np.asarray(signal)
    x, was_1d = valid.signal(X, n, name="signal")
    mask = valid.mask(fixed, n)
    mask = None if mask is None else mask.astype(bool)
    pieces = halo_parts(n, F, parts=parts, rings=design.degree)
    jobs = []
    for part in pieces:
        jobs.append(
            (
                v[part.vertices],
                _local_faces(F, part),
                x[part.vertices],
                None if mask is None else mask[part.vertices],
                design,
                dict(operator_options),
            )
        )
    out = np.empty_like(x)
    done = 0
    seen = set()

    def keep(part, result):
        nonlocal done
        y, caught = result
        for category, message in caught:
            if category not in seen:  # once per kind, not once per part
                seen.add(category)
                warnings.warn(message, category, stacklevel=3)
        out[part.vertices[part.own]] = y[part.own]
        done += 1
        if progress is not None:
            progress(done, len(pieces))

    if client is None:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(filter_part, *job): part for job, part in zip(jobs, pieces)}
            for fut, part in futures.items():
                keep(part, fut.result())
    else:
        from distributed import as_completed

        futures = {}
        for job, part in zip(jobs, pieces):
            # the arrays go to the workers as data, not inside the task graph
            *arrays, design_, options = job
            data = client.scatter(arrays, hash=False)
            futures[client.submit(filter_part, *data, design_, options, pure=False)] = part
        for fut in as_completed(list(futures)):
            keep(futures[fut], fut.result())
    return out.reshape(n) if was_1d else out
