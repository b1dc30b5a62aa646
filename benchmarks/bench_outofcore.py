"""Out-of-core smoothing end to end, file to file (not a test).

    python benchmarks/bench_outofcore.py                    # 10^7 vertices, 4 GB budget
    python benchmarks/bench_outofcore.py --vertices 1e8 --max-memory 4GB

Writes a binary PLY torus of the given size once (in --dir, default a
temporary folder), smooths it with `pysmooth smooth --max-memory` (10
lambda|mu steps, MeshLab's boundary rule), and prints the time, the peak
memory of the smoothing process (VmHWM), the nanoseconds per vertex per
mat-vec against the in-memory figure of a 1M-vertex torus measured in the
same run, and the halo overhead.  MeshLab (pymeshlab: load, Taubin, save) runs
on the same file as the peer while the file is under --meshlab-limit
vertices.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

STEPS = 10  # lambda|mu pairs: 20 mat-vecs


def torus(n):
    """A torus grid of about n vertices: (V float32, F int32 triangles)."""
    rows = max(8, int(np.sqrt(n / 4)))
    cols = max(8, n // rows)
    u = np.linspace(0, 2 * np.pi, cols, endpoint=False, dtype=np.float64)
    v = np.linspace(0, 2 * np.pi, rows, endpoint=False, dtype=np.float64)
    return rows, cols, u, v


def write_torus(path, n):
    """Stream the torus to a binary PLY without holding it whole."""
    rows, cols, u, v = torus(n)
    nv, nf = rows * cols, 2 * rows * cols
    rng = np.random.default_rng(0)
    with open(path, "wb") as f:
        f.write(
            (
                "ply\nformat binary_little_endian 1.0\n"
                f"element vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n"
                f"element face {nf}\nproperty list uchar int vertex_indices\nend_header\n"
            ).encode()
        )
        for r in range(rows):
            ring = np.empty((cols, 3), dtype=np.float32)
            rad = 2 + 0.5 * np.cos(v[r])
            ring[:, 0] = rad * np.cos(u)
            ring[:, 1] = rad * np.sin(u)
            ring[:, 2] = 0.5 * np.sin(v[r])
            ring += (0.002 * rng.standard_normal(ring.shape)).astype(np.float32)
            f.write(ring.tobytes())
        rec = np.dtype([("n", "u1"), ("v", "<i4", (3,))])
        c = np.arange(cols)
        for r in range(rows):
            a = r * cols + c
            b = r * cols + (c + 1) % cols
            d = ((r + 1) % rows) * cols + c
            e = ((r + 1) % rows) * cols + (c + 1) % cols
            faces = np.empty(2 * cols, dtype=rec)
            faces["n"] = 3
            faces["v"][0::2] = np.stack([a, b, e], axis=1)
            faces["v"][1::2] = np.stack([a, e, d], axis=1)
            f.write(faces.tobytes())
    return nv


CHILD_PYSMOOTH = r"""
import json, sys, time
sys.argv = ["pysmooth"] + json.loads(sys.argv[1])
from pysmooth.cli import main
t = time.perf_counter()
code = main(sys.argv[1:])
dt = time.perf_counter() - t
hwm = [l for l in open("/proc/self/status") if l.startswith("VmHWM")][0].split()[1]
print(json.dumps({"code": code, "time": dt, "vmhwm_kb": int(hwm)}))
"""

CHILD_MESHLAB = r"""
import json, sys, time
import pymeshlab
src, dst, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
t = time.perf_counter()
ms = pymeshlab.MeshSet()
ms.load_new_mesh(src)
ms.apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=steps)
ms.save_current_mesh(dst, binary=True)
dt = time.perf_counter() - t
hwm = [l for l in open("/proc/self/status") if l.startswith("VmHWM")][0].split()[1]
print(json.dumps({"time": dt, "vmhwm_kb": int(hwm)}))
"""

CHILD_INMEMORY = r"""
import json, sys, time
import numpy as np, plyfile, pysmooth
p = plyfile.PlyData.read(sys.argv[1])
V = np.stack([p["vertex"][k] for k in "xyz"], axis=1).astype(np.float64)
F = np.vstack(p["face"]["vertex_indices"]).astype(np.int64)
d = pysmooth.taubin(lam=0.5, mu=-0.53, steps=int(sys.argv[2]))
t = time.perf_counter()
L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
t1 = time.perf_counter()
pysmooth.filter(L, V, d)
t2 = time.perf_counter()
print(json.dumps({"n": len(V), "build": t1 - t, "filter": t2 - t1}))
"""


def child(code, *args):
    # run outside any checkout: "-c" puts the working folder first on sys.path,
    # and the installed pysmooth is the one measured
    r = subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=tempfile.gettempdir()
    )
    if r.returncode != 0:
        return {"error": r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"exit {r.returncode}"}
    return json.loads(r.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vertices", type=float, default=1e7)
    ap.add_argument("--max-memory", default="4GB")
    ap.add_argument("--dir", default=None, help="where the big files go (default: a temporary folder)")
    ap.add_argument("--meshlab-limit", type=float, default=2e7, help="run MeshLab up to this many vertices")
    args = ap.parse_args()
    folder = os.path.abspath(args.dir or tempfile.mkdtemp(prefix="pysmooth-ooc-"))
    n = int(args.vertices)
    big = os.path.join(folder, f"torus_{n}.ply")
    small = os.path.join(folder, "torus_1000000.ply")
    for path, size in ((small, 10**6), (big, n)):
        if not os.path.exists(path):
            t = time.perf_counter()
            write_torus(path, size)
            print(f"wrote {path} ({os.path.getsize(path) / 1e9:.2f} GB) in {time.perf_counter() - t:.1f} s")
    mem = child(CHILD_INMEMORY, small, str(STEPS))
    passes = 2 * STEPS
    ns_1m = (mem["build"] + mem["filter"]) / (mem["n"] * passes) * 1e9
    out = os.path.join(folder, "out.ply")
    argv = ["smooth", big, out, "--max-memory", args.max_memory, "--steps", str(STEPS), "-q"]
    run = child(CHILD_PYSMOOTH, json.dumps(argv))
    import plyfile

    nv = plyfile.PlyData.read(big, mmap="r", known_list_len={"face": {"vertex_indices": 3}})["vertex"].count
    rows = [
        ("in memory, 1M torus (build + filter)", f"{mem['build'] + mem['filter']:.2f} s", "", f"{ns_1m:.1f}"),
    ]
    if "error" in run:
        rows.append((f"out of core, {nv} vertices", "failed", run["error"], ""))
    else:
        ns = run["time"] / (nv * passes) * 1e9
        rows.append(
            (
                f"out of core, {nv} vertices, file to file",
                f"{run['time']:.1f} s",
                f"{run['vmhwm_kb'] / 2**20:.2f} GiB",
                f"{ns:.1f} ({ns / ns_1m:.2f}x the 1M figure)",
            )
        )
    if nv <= args.meshlab_limit:
        ml = child(CHILD_MESHLAB, big, os.path.join(folder, "meshlab.ply"), str(STEPS))
        if "error" in ml:
            rows.append(("MeshLab (pymeshlab), same file", "failed", ml["error"][:60], ""))
        else:
            rows.append(
                (
                    "MeshLab (pymeshlab) load + Taubin + save",
                    f"{ml['time']:.1f} s",
                    f"{ml['vmhwm_kb'] / 2**20:.2f} GiB",
                    f"{ml['time'] / (nv * passes) * 1e9:.1f}",
                )
            )
    else:
        rows.append(("MeshLab (pymeshlab)", "not run", f"above --meshlab-limit {args.meshlab_limit:.0e}", ""))
    print(f"\n10 lambda|mu steps (20 mat-vecs), budget {args.max_memory}")
    print(f"{'run':48s} {'time':>10s} {'peak memory':>16s} {'ns / vertex / mat-vec':>28s}")
    for r in rows:
        print(f"{r[0]:48s} {r[1]:>10s} {r[2]:>16s} {r[3]:>28s}")


if __name__ == "__main__":
    main()
