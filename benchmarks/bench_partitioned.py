"""Partitioned smoothing on a local Dask cluster against the in-memory
filter, on bench_core.py's 1M-vertex subdivided bunny (not a test).

    python benchmarks/bench_partitioned.py [--parts 2,8] [--workers 2]

Prints each run's time, whether the result is bitwise the whole-mesh one,
and the peak memory (VmHWM) of each worker process next to that of the
in-memory run.
"""

import argparse
import time

import numpy as np
import pymeshlab

import pysmooth
from pysmooth.files import sample_mesh_path
from pysmooth.scale import smooth_partitioned


def vmhwm_mb():
    with open("/proc/self/status") as f:
        return int(next(line for line in f if line.startswith("VmHWM")).split()[1]) / 1024


def main():
    import distributed

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--parts", default="2,8")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(sample_mesh_path("bunny.obj"))
    ms.meshing_surface_subdivision_midpoint(iterations=3, threshold=pymeshlab.PureValue(0.0016))
    V, F = ms.current_mesh().vertex_matrix(), ms.current_mesh().face_matrix()
    del ms
    d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=10)
    t = time.perf_counter()
    whole = pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F), V, d)
    t_whole = time.perf_counter() - t
    print(f"{len(V)} vertices, 10 lambda|mu steps")
    print(f"{'run':34s} {'time s':>8s} {'bitwise':>8s}   peak memory")
    print(f"{'in memory (this process)':34s} {t_whole:8.2f} {'-':>8s}   {vmhwm_mb():.0f} MB")
    with distributed.LocalCluster(
        n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
    ) as lc:
        with distributed.Client(lc) as client:
            for parts in (int(p) for p in args.parts.split(",")):
                t = time.perf_counter()
                got = smooth_partitioned(V, F, d, parts=parts, client=client)
                dt = time.perf_counter() - t
                mem = sorted(round(v) for v in client.run(vmhwm_mb).values())
                same = "yes" if np.array_equal(got, whole) else "NO"
                print(
                    f"{f'{parts} parts on {args.workers} workers':34s} {dt:8.2f} {same:>8s}   "
                    f"workers {', '.join(f'{m} MB' for m in mem)}"
                )


if __name__ == "__main__":
    main()
