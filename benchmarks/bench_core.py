"""Core speed benchmark: lambda|mu smoothing of a ~1M-vertex mesh
against pymeshlab, and one fused Chebyshev degree against the
memory-bandwidth bound, side by side in one run.

    python benchmarks/bench_core.py            # ~1M vertices (subdivided bunny)
    python benchmarks/bench_core.py --quick    # the plain bunny, for a smoke test

Prints medians of several repeats and ratios; nothing here is asserted.
"""

import argparse
import statistics
import time

import numpy as np

import pysmooth
from pysmooth.analysis import bbox_diagonal
from pysmooth.files import sample_mesh_path


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def copy_bandwidth(nbytes=1 << 30, repeats=5):
    """Bytes per second of a numpy copy (read + write counted)."""
    src = np.ones(nbytes // 8)
    dst = np.empty_like(src)
    t = median_time(lambda: np.copyto(dst, src), repeats)
    return 2 * src.nbytes / t


def build_mesh(quick):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(sample_mesh_path("bunny.obj"))
    if not quick:
        # three midpoint passes over edges longer than 0.0016: ~1M vertices
        ms.meshing_surface_subdivision_midpoint(iterations=3, threshold=pymeshlab.PureValue(0.0016))
    m = ms.current_mesh()
    return ms, m.vertex_matrix().copy(), m.face_matrix().copy()


def scipy_chebyshev_degree(K, alpha, c):
    """One Chebyshev degree with scipy.sparse: the peer implementation."""

    def step(t0, t1, acc):
        t2 = 2.0 * (t1 - alpha * (K @ t1)) - t0
        acc += c * t2
        return t1, t2

    return step


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small mesh, few repeats")
    ap.add_argument("--repeats", type=int, default=None)
    args = ap.parse_args(argv)
    repeats = args.repeats or (2 if args.quick else 5)

    bw = copy_bandwidth(1 << 26 if args.quick else 1 << 30)
    print(f"copy bandwidth (numpy, read + write): {bw / 1e9:.1f} GB/s")
    ms, V, F = build_mesh(args.quick)
    n = len(V)
    print(f"mesh: bunny{'' if args.quick else ' subdivided'}, {n} vertices, {len(F)} faces")

    lam, mu, steps = 0.5, -0.53, 10
    # -- pymeshlab Taubin: end to end from the numpy arrays (MeshSet, Mesh,
    # filter, vertex_matrix), and the filter call alone on a MeshSet that
    # already holds the mesh
    import pymeshlab

    whole, call = [], []

    def meshlab():
        t0 = time.perf_counter()
        ms2 = pymeshlab.MeshSet()
        ms2.add_mesh(pymeshlab.Mesh(V, F))
        t1 = time.perf_counter()
        ms2.apply_coord_taubin_smoothing(lambda_=lam, mu=mu, stepsmoothnum=steps)
        t2 = time.perf_counter()
        out = ms2.current_mesh().vertex_matrix()
        whole.append(time.perf_counter() - t0)
        call.append(t2 - t1)
        return out

    want = meshlab()
    for _ in range(repeats - 1):
        meshlab()
    t_meshlab_e2e, t_meshlab = statistics.median(whole), statistics.median(call)

    # -- pysmooth, end to end from the same numpy arrays
    d = pysmooth.taubin(lam=lam, mu=mu, steps=steps)
    t_build = median_time(lambda: pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab"), repeats)
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    got = pysmooth.filter(L, V, d)
    t_filter = median_time(lambda: pysmooth.filter(L, V, d), repeats)
    err = np.abs(got - want).max() / bbox_diagonal(V)
    t_total = t_build + t_filter

    print()
    print(f"lambda|mu, {steps} steps (lam={lam}, mu={mu}), MeshLab boundary rule")
    print("  end to end, numpy V, F in -> smoothed numpy points out:")
    print(f"  {'  pymeshlab MeshSet + Mesh + Taubin + vertex_matrix':52s} {t_meshlab_e2e:8.3f} s")
    print(
        f"  {'  pysmooth Laplacian.from_mesh + filter':52s} {t_total:8.3f} s   "
        f"{t_meshlab_e2e / t_total:6.1f}x faster"
    )
    print(f"  {'  (pysmooth operator build)':52s} {t_build:8.3f} s")
    print("  reuses built state (pymeshlab: mesh already in a MeshSet; pysmooth: built operator):")
    print(f"  {'  pymeshlab apply_coord_taubin_smoothing':52s} {t_meshlab:8.3f} s")
    print(f"  {'  pysmooth filter':52s} {t_filter:8.3f} s   {t_meshlab / t_filter:6.1f}x faster")
    print(f"  {'  pysmooth filter, per lambda or mu pass':52s} {t_filter / d.degree * 1e3:8.2f} ms")
    print(f"  max difference to pymeshlab: {err:.1e} of the bbox diagonal")

    # -- one Chebyshev degree on (n, 3) float64 against the bandwidth bound
    Lg = pysmooth.Laplacian.from_mesh(V, F)
    N = 20
    w = pysmooth.window(k_pb=0.1, degree=N, sigma=0.0)
    t_cheb = median_time(lambda: pysmooth.filter(Lg, V, w), repeats) / N
    nnz = Lg.nnz
    # the minimal traffic of one pass: row pointers, column indices, the
    # signal read once and written once
    bytes_min = 8 * (n + 1) + 4 * nnz + 2 * 24 * n
    t_bound = bytes_min / bw
    K = Lg.to_scipy()
    step = scipy_chebyshev_degree(K, w.alpha, 0.1)
    t0s, t1s, accs = V.copy(), V.copy(), np.zeros_like(V)
    t_scipy = median_time(lambda: step(t0s, t1s, accs), repeats)
    t_spmv = median_time(lambda: K @ V, repeats)
    print()
    print(
        f"one Chebyshev degree on ({n}, 3) float64: {bytes_min / 1e6:.0f} MB must move, "
        f"bound {t_bound * 1e3:.2f} ms at {bw / 1e9:.1f} GB/s"
    )
    print(f"  {'pysmooth fused degree':44s} {t_cheb * 1e3:8.2f} ms   {t_cheb / t_bound:5.2f}x the bound")
    print(
        f"  {'scipy.sparse degree (K @ t1 + axpys)':44s} {t_scipy * 1e3:8.2f} ms   {t_scipy / t_bound:5.2f}x the bound"
    )
    print(f"  {'scipy.sparse K @ X alone':44s} {t_spmv * 1e3:8.2f} ms   {t_spmv / t_bound:5.2f}x the bound")
    print(
        f"  {'MeshLab Taubin, per pass':44s} {t_meshlab / (2 * steps) * 1e3:8.2f} ms   "
        f"{t_meshlab / (2 * steps) / t_bound:5.2f}x the bound"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
