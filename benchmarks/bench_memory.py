"""Peak memory of smoothing a ~1M-vertex mesh, as a multiple of the mesh's
own arrays (vertices float64 (n, 3) + faces int32 (m, 3), as pymeshlab gives
them).

Each measurement runs in a fresh child process, which loads the mesh, notes
its resident memory (/proc/self/statm), then builds the Laplacian and filters
the coordinates; the peak RSS (VmHWM of /proc/self/status) minus that baseline
is the memory pysmooth needed.  tracemalloc's peak (numpy reports its buffers to
it) is printed beside it as a cross-check that counts Python-side arrays only
(the C kernels allocate nothing).

    python benchmarks/bench_memory.py                # torus, 1000 x 1000 = 1M vertices
    python benchmarks/bench_memory.py --mesh sphere  # pymeshlab create_sphere(subdiv=8), 655k
    python benchmarks/bench_memory.py --mesh bunny   # pymeshlab's bunny, midpoint-subdivided
    python benchmarks/bench_memory.py --check        # exit 1 if a case exceeds BOUND
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

from pysmooth.grids.gridmesh import grid_faces

BOUND = 8.0  # stated bound: peak extra memory <= BOUND x the mesh's own arrays

CASES = {
    "uniform, window N=20": dict(weights="uniform", design="window"),
    "cotangent, window N=20": dict(weights="cotangent", design="window"),
    "uniform, taubin 10 steps": dict(weights="uniform", design="taubin"),
    "meshlab, taubin 10 steps": dict(weights="uniform", boundary="meshlab", design="taubin"),
}


def torus(n, m):
    u, v = np.meshgrid(2 * np.pi * np.arange(n) / n, 2 * np.pi * np.arange(m) / m, indexing="ij")
    r = 1 + 0.01 * np.sin(40 * u) * np.cos(30 * v)
    V = np.column_stack(
        [
            ((2 + r * np.cos(v)) * np.cos(u)).ravel(),
            ((2 + r * np.cos(v)) * np.sin(u)).ravel(),
            (r * np.sin(v)).ravel(),
        ]
    )
    return V, grid_faces(n, m, wrap_u=True, wrap_v=True)


def pymeshlab_mesh(kind):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    if kind == "sphere":
        ms.create_sphere(subdiv=8)
    else:
        path = os.path.join(os.path.dirname(pymeshlab.__file__), "tests", "sample_meshes", "bunny.obj")
        ms.load_new_mesh(path)
        while ms.current_mesh().vertex_number() < 500_000:
            ms.meshing_surface_subdivision_midpoint(iterations=1)
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().astype(np.int32)


CHILD = r"""
import json, resource, sys, tracemalloc
import numpy as np
V = np.load(sys.argv[1]); F = np.load(sys.argv[2]); case = json.loads(sys.argv[3])
import pysmooth
from pysmooth import design as D
d = D.window(k_pb=0.1, degree=20) if case.pop("design") == "window" else \
    D.taubin(lam=0.6307, mu=-0.6732, steps=10)
def rss():  # peak resident set of this process image, bytes
    # VmHWM, not ru_maxrss: ru_maxrss carries over the parent's resident set
    # at the time it spawned this process, which would hide our own peak
    try:
        with open("/proc/self/status") as f:
            return next(int(l.split()[1]) * 1024 for l in f if l.startswith("VmHWM:"))
    except (OSError, StopIteration):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # kB on Linux
def current():  # resident set now (Linux); else the peak so far
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * resource.getpagesize()
    except OSError:
        return rss()
base = current()  # the mesh is loaded; peaks are measured from here
tracemalloc.start()
L = pysmooth.Laplacian.from_mesh(V, F, **case)
after_build = rss()
kmax = L.kmax
if isinstance(d, D.ChebyshevDesign) and kmax > d.kmax:
    d = D.window(k_pb=0.1, degree=20, kmax=kmax)
Y = pysmooth.filter(L, V, d)
traced = tracemalloc.get_traced_memory()[1]
print(json.dumps(dict(base=base, build=after_build - base, total=rss() - base, traced=traced,
                      finite=bool(np.isfinite(Y).all()))))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", choices=("torus", "sphere", "bunny"), default="torus")
    ap.add_argument("--check", action="store_true", help=f"exit 1 if a case exceeds {BOUND}x")
    args = ap.parse_args()
    V, F = torus(1000, 1000) if args.mesh == "torus" else pymeshlab_mesh(args.mesh)
    mesh_bytes = V.nbytes + F.nbytes
    print(
        f"mesh: {args.mesh}, {len(V):,} vertices, {len(F):,} triangles; "
        f"own arrays {mesh_bytes / 2**20:.1f} MiB (V float64 + F int32)"
    )
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        vp, fp = os.path.join(tmp, "V.npy"), os.path.join(tmp, "F.npy")
        np.save(vp, V)
        np.save(fp, F)
        del V, F
        print(
            f"{'case':28s} {'build MiB':>10s} {'peak MiB':>10s} {'x mesh':>8s} "
            f"{'traced MiB':>11s} {'x mesh':>8s}"
        )
        for name, case in CASES.items():
            out = subprocess.run(
                [sys.executable, "-c", CHILD, vp, fp, json.dumps(case)],
                capture_output=True,
                text=True,
                check=True,
                cwd=tmp,  # "-c" puts the working folder first on sys.path: not a checkout
            )
            r = json.loads(out.stdout.strip().splitlines()[-1])
            assert r["finite"]
            mult = r["total"] / mesh_bytes
            worst = max(worst, mult)
            print(
                f"{name:28s} {r['build'] / 2**20:10.1f} {r['total'] / 2**20:10.1f} "
                f"{mult:8.2f} {r['traced'] / 2**20:11.1f} {r['traced'] / mesh_bytes:8.2f}"
            )
    verdict = "within" if worst <= BOUND else "EXCEEDS"
    print(
        f"peak extra memory: {worst:.2f} x the mesh's own arrays ({verdict} the stated bound of {BOUND:g} x)"
    )
    if args.check and worst > BOUND:
        sys.exit(1)


if __name__ == "__main__":
    main()
