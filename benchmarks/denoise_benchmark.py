"""Denoising benchmark: ``pysmooth.denoise`` with no parameters against
MeshLab's Taubin, Laplacian, HC Laplacian and two-step smoothing, each tuned
by a grid search that looks at the clean mesh, separately for every metric.

Rows: pymeshlab's sample meshes (bone, cow, bunny10k, airplane, bunny), an
irregular bunny (half of it, chosen by a smooth random field, decimated to
a tenth by quadric edge collapse: edge lengths vary fourfold) and a 1M-vertex
bunny (midpoint subdivision x3, as in ``benchmarks/run.py``), with seeded
Gaussian noise of 0.05, 0.1, 0.3, 1 and 2 % of the bounding-box diagonal per
coordinate (the 1M bunny at 0.3 and 1 %).

Metrics, each against the clean mesh:

- ``vrms``: vertex RMS error, in units of the noise sigma (the input's is
  about sqrt(3) = 1.73);
- ``dist``: mean distance from the result's vertices to the clean surface
  (exact point-triangle distances, pymeshlab's ``get_hausdorff_distance``),
  in units of sigma (the input's is about 0.80); the grid searches score it
  on 4000 sampled vertices (cKDTree over face centroids, 8 nearest faces);
- ``angle``: mean angle between the result's and the clean mesh's face
  normals, in degrees.

Columns: ``ours`` = ``pysmooth.denoise(L, X)`` (its defaults: up to 250,000
vertices the normal and tangential parts get their own SURE gains, above
one shared gain); ``plain`` = ``denoise(L, X, split=False)`` (one shared gain);
``known`` = ``denoise(L, X, noise=sigma)`` (the true sigma, a reference, not
a competitor); then MeshLab's filters, each at its best grid point for that
metric.  ``sigma est/true`` is ours.  MeshLab takes about 30 ms per Taubin
step on 28k vertices (a second on 1M) and seconds per two-step call, so the
Taubin grid runs on pysmooth's MeshLab-compatible operator
(``boundary="meshlab"``, lambda and mu rounded to float32 as pymeshlab does)
and the winning settings are run again in pymeshlab, whose results are the
ones reported (the largest difference, round-off, is printed); Laplacian,
HC and two-step run in pymeshlab.  On the 1M bunny (pymeshlab: 1.6 s per
Laplacian step, minutes per two-step call) the uniform Laplacian grid runs
VCG's rule in scipy (its winners again in pymeshlab), the cotangent one is
left out, and two-step runs once, at the setting that won on the 28k bunny
at the same noise level; the winners are not run again in pymeshlab
(thousands of steps at a second each), the fast runs are checked against it
on 3 steps instead.

Usage::

    python benchmarks/denoise_benchmark.py [--quick] [--jobs 2] [--mesh NAME ...]
        [--levels 0.001,0.01] [--no-big] [--json PATH]
"""

import argparse
import concurrent.futures
import functools
import json
import sys
import time
import warnings

import numpy as np
import pymeshlab
from scipy.spatial import cKDTree

import pysmooth
from pysmooth.analysis import bbox_diagonal
from pysmooth.analysis.denoising import denoise
from pysmooth.files import sample_mesh_path

MESHES = ["bone.ply", "cow.obj", "bunny10k_textured.obj", "airplane.obj", "bunny.obj", "irregular", "bunny1M"]
LEVELS = [0.0005, 0.001, 0.003, 0.01, 0.02]
BIG_LEVELS = [0.003, 0.01]
TAUBIN_KPB = [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1]
TAUBIN_LAM = [0.5, 0.6, 0.7]
STEPS = [1, 2, 3, 5, 8, 12, 20, 30, 50, 80, 120, 200, 300, 500]
BIG_KPB = [0.002, 0.01, 0.05]
BIG_STEPS = [10, 20, 50, 100, 200, 500, 1000, 2000]
METRICS = ("vrms", "dist", "angle")
OURS = ("ours", "plain", "known")
PEERS = ("Taubin", "Laplacian", "HC", "two-step")
# two-step settings that won on the 28k bunny (vertex RMS), used once on the 1M bunny
BIG_TWO_STEP = {0.003: (6, 60.0, 20, 20), 0.01: (6, 60.0, 20, 20)}


# ------------------------------------------------------------------ meshes
def _compact(V, F):
    """Drop vertices no face uses (MeshLab's two-step filter needs a compact mesh)."""
    used = np.zeros(len(V), bool)
    used[F.ravel()] = True
    remap = np.cumsum(used) - 1
    return np.ascontiguousarray(V[used], dtype=np.float64), np.ascontiguousarray(remap[F], dtype=np.int32)


@functools.cache
def clean_mesh(name):
    ms = pymeshlab.MeshSet()
    if name == "irregular":
        V, F = clean_mesh("bunny.obj")
        rng = np.random.default_rng(7)
        k = rng.standard_normal((4, 3)) * 4 / bbox_diagonal(V)
        phase = rng.random(4) * 2 * np.pi
        field = np.sin(V[F].mean(axis=1) @ k.T + phase).sum(axis=1)
        ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V, face_matrix=F, f_scalar_array=field))
        ms.compute_selection_by_condition_per_face(condselect="fq > 0")
        ms.meshing_decimation_quadric_edge_collapse(
            targetperc=0.1, selected=True, qualitythr=0.1, optimalplacement=False
        )
    else:
        ms.load_new_mesh(sample_mesh_path("bunny.obj" if name == "bunny1M" else name))
        if name == "bunny1M":
            ms.meshing_surface_subdivision_midpoint(iterations=3, threshold=pymeshlab.PureValue(0.0016))
    m = ms.current_mesh()
    return _compact(m.vertex_matrix(), m.face_matrix())


def label(name):
    return {"bunny10k_textured.obj": "bunny10k"}.get(name, name.split(".")[0])


# ------------------------------------------------------------------ metrics
def face_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def point_triangle_distance(P, A, B, C):
    """Distances from points P to triangles ABC (broadcast over leading
    axes): the closest point by Voronoi regions (Ericson, Real-Time
    Collision Detection 5.1.5)."""
    ab, ac, ap = B - A, C - A, P - A
    d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
    bp = P - B
    d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
    cp = P - C
    d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        den = va + vb + vc
        Q = A + ab * (vb / den)[..., None] + ac * (vc / den)[..., None]
        t_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        t_ac = d2 / (d2 - d6)
        t_ab = d1 / (d1 - d3)
    Q = np.where(((va <= 0) & (d4 >= d3) & (d5 >= d6))[..., None], B + (C - B) * t_bc[..., None], Q)
    Q = np.where(((vb <= 0) & (d2 >= 0) & (d6 <= 0))[..., None], A + ac * t_ac[..., None], Q)
    Q = np.where(((vc <= 0) & (d1 >= 0) & (d3 <= 0))[..., None], A + ab * t_ab[..., None], Q)
    Q = np.where(((d6 >= 0) & (d5 <= d6))[..., None], C, Q)
    Q = np.where(((d3 >= 0) & (d4 <= d3))[..., None], B, Q)
    Q = np.where(((d1 <= 0) & (d2 <= 0))[..., None], A, Q)
    return np.linalg.norm(P - Q, axis=-1)


class Metrics:
    """The three metrics of a result against the clean mesh (V, F)."""

    def __init__(self, V, F, sample=4000, k=8):
        self.V, self.F = V, F
        self.normals = face_normals(V, F)
        self.tri = V[F]
        self.tree = cKDTree(self.tri.mean(axis=1))
        self.sample = np.random.default_rng(0).choice(len(V), min(sample, len(V)), replace=False)
        self.k = k

    def vrms(self, Y):
        return float(np.sqrt(((Y - self.V) ** 2).sum(axis=1).mean()))

    def angle(self, Y):
        c = np.clip((face_normals(Y, self.F) * self.normals).sum(axis=1), -1.0, 1.0)
        return float(np.degrees(np.arccos(c)).mean())

    def dist_sampled(self, Y):
        P = Y[self.sample]
        _, j = self.tree.query(P, k=self.k)
        t = self.tri[j]
        return float(
            point_triangle_distance(P[:, None, :], t[..., 0, :], t[..., 1, :], t[..., 2, :]).min(1).mean()
        )

    def dist(self, Y):
        """Exact mean distance of all of Y's vertices to the clean surface."""
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(vertex_matrix=self.V, face_matrix=self.F))
        ms.add_mesh(pymeshlab.Mesh(vertex_matrix=np.ascontiguousarray(Y)))
        r = ms.get_hausdorff_distance(
            sampledmesh=1, targetmesh=0, samplevert=True, sampleface=False, samplenum=len(Y)
        )
        return float(r["mean"])

    def quick(self, Y):
        return (self.vrms(Y), self.dist_sampled(Y), self.angle(Y))

    def full(self, Y):
        return (self.vrms(Y), self.dist(Y), self.angle(Y))


def tune(runs, metrics):
    """Best grid point per metric: {metric: (score, label, Y)}."""
    best = {m: (np.inf, None, None) for m in METRICS}
    for lab, Y in runs:
        for m, v in zip(METRICS, metrics.quick(Y)):
            if v < best[m][0]:
                best[m] = (v, lab, Y.copy())
    return best


# ------------------------------------------------------------------ MeshLab grids
def meshset(X, F):
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=X, face_matrix=F))
    return ms


def hc_runs(X, F, iterations=20):
    ms = meshset(X, F)
    for s in range(1, iterations + 1):
        ms.apply_coord_hc_laplacian_smoothing()
        yield f"iterations={s}", ms.current_mesh().vertex_matrix()


def two_step_runs(X, F, quick, only=None):
    # seconds per call on 28k vertices: a small grid (its winners on these
    # meshes are the mildest settings, see the table's settings section)
    grid = (
        [only]
        if only
        else [
            (smooth, thr, 20, 20)
            for smooth in ([1, 3, 6] if not quick else [1, 3])
            for thr in ([30.0, 60.0, 90.0] if not quick else [60.0])
        ]
    )
    for smooth, thr, nn, fit in grid:
        ms = meshset(X, F)
        try:
            ms.apply_coord_two_steps_smoothing(
                stepsmoothnum=smooth, normalthr=thr, stepnormalnum=nn, stepfitnum=fit
            )
        except pymeshlab.PyMeshLabException:
            continue
        yield f"smooth={smooth} thr={thr:g} normal={nn} fit={fit}", ms.current_mesh().vertex_matrix()


# pysmooth's MeshLab-compatible operator (boundary="meshlab": VCG's rule, lambda
# and mu rounded to float32 as pymeshlab does): the Taubin grid runs on it (and
# the 1M bunny's uniform Laplacian on VCG's rule in scipy); the winners are run
# again in pymeshlab
def fast_taubin_runs(L, X, steps, kpbs, lams):
    for kpb in kpbs:
        for lam in lams:
            mu = 1.0 / (kpb - 1.0 / lam)
            Y, done = X, 0
            for s in steps:
                Y = pysmooth.filter(L, Y, pysmooth.taubin(lam=lam, mu=mu, steps=s - done))
                done = s
                yield ("taubin", kpb, lam, s), Y


def meshlab_laplacian_matrix(F, n):
    """MeshLab's (VCG's) uniform Laplacian step as ``Y = (X + A X) / (c + 1)``:
    A counts each neighbour once per face-edge (twice for interior edges) and
    the vertex itself is in the average; a vertex on a boundary averages
    itself and its boundary neighbours only."""
    import scipy.sparse as sp

    i = np.concatenate([F[:, 0], F[:, 1], F[:, 2]])
    j = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    E = sp.csr_matrix((np.ones(len(i)), (i, j)), shape=(n, n))
    A = (E + E.T).tocsr()
    B = A.copy()
    B.data = np.where(B.data == 1, 1.0, 0.0)  # boundary edges: one face
    B.eliminate_zeros()
    on_boundary = np.diff(B.indptr) > 0
    A = sp.diags((~on_boundary).astype(float)) @ A + sp.diags(on_boundary.astype(float)) @ B
    cnt = np.asarray(A.sum(axis=1)).ravel()
    return A.tocsr(), cnt


def fast_laplacian_runs(F, X, steps):
    A, cnt = meshlab_laplacian_matrix(F, len(X))
    Y, done = X.copy(), 0
    for s in steps:
        for _ in range(s - done):
            Y = (Y + A @ Y) / (cnt + 1.0)[:, None]
        done = s
        yield ("laplacian", s, False), Y


def meshlab_result(X, F, key):
    """pymeshlab's own result for a grid point found on the fast operator."""
    ms = meshset(X, F)
    if key[0] == "taubin":
        _, kpb, lam, s = key
        ms.apply_coord_taubin_smoothing(lambda_=lam, mu=1.0 / (kpb - 1.0 / lam), stepsmoothnum=s)
    else:
        ms.apply_coord_laplacian_smoothing(stepsmoothnum=key[1], cotangentweight=key[2])
    return ms.current_mesh().vertex_matrix()


def key_label(key):
    if isinstance(key, str):
        return key
    if key[0] == "taubin":
        return f"k_pb={key[1]:g} lam={key[2]:g} steps={key[3]}"
    return f"steps={key[1]} cot={key[2]}"


# ------------------------------------------------------------------ one row
def run_row(name, level, quick):
    warnings.simplefilter("ignore")
    V, F = clean_mesh(name)
    diag = bbox_diagonal(V)
    sigma = level * diag
    rng = np.random.default_rng(20240 + int(round(level * 1e5)))
    X = V + sigma * rng.standard_normal(V.shape)
    M = Metrics(V, F)
    row = dict(mesh=label(name), n=len(V), level=level, sigma=sigma, diag=diag, res={}, settings={})
    t0 = time.perf_counter()
    L = pysmooth.Laplacian.from_mesh(X, F)
    Y, s_est, info = denoise(L, X, return_info=True)
    row["time"] = time.perf_counter() - t0
    row["sigma_est"] = s_est
    row["sigma_spectral"] = info["sigma_spectral"]
    row["sigma_local"] = info["sigma_local"]
    t0 = time.perf_counter()
    Yp, _ = denoise(L, X, split=False)
    row["time_plain"] = time.perf_counter() - t0
    Yk, _ = denoise(L, X, noise=sigma)
    for col, Z in (("ours", Y), ("plain", Yp), ("known", Yk)):
        row["res"][col] = M.full(Z)
    row["res"]["input"] = M.full(X)
    big = len(V) > 500_000
    steps = STEPS if not quick else [1, 3, 10, 30, 100]
    Lm = pysmooth.Laplacian.from_mesh(X, F, boundary="meshlab")
    if big:
        kpbs, lams, steps, lsteps = BIG_KPB, [0.6], BIG_STEPS, [1, 2, 5, 10, 20, 50, 100, 200, 500]
    elif quick:
        kpbs, lams, lsteps = [0.001, 0.01, 0.1], [0.5, 0.7], steps
    else:
        kpbs, lams, lsteps = TAUBIN_KPB, TAUBIN_LAM, steps

    def laplacian():
        if big:  # VCG's rule in scipy (pymeshlab: 1.6 s per step on 1M vertices)
            yield from fast_laplacian_runs(F, X, lsteps)
            return
        for cot in (False, True):
            ms, done = meshset(X, F), 0
            for s in steps:
                ms.apply_coord_laplacian_smoothing(stepsmoothnum=s - done, cotangentweight=cot)
                done = s
                yield f"steps={s} cot={cot}", ms.current_mesh().vertex_matrix()

    two_step = BIG_TWO_STEP.get(level, (6, 60.0, 20, 20)) if big else None
    grids = (
        ("Taubin", fast_taubin_runs(Lm, X, steps, kpbs, lams)),
        ("Laplacian", laplacian()),
        ("HC", hc_runs(X, F)),
        ("two-step", two_step_runs(X, F, quick, only=two_step)),
    )
    for col, runs in grids:
        best = tune(runs, M)
        vals, labels = [], {}
        for m in METRICS:
            score, key, Y = best[m]
            if not isinstance(key, str) and not big:
                # the reported result is pymeshlab's own, at the grid point found
                # (on the 1M bunny that would take minutes: the check on 3 steps below)
                Z = meshlab_result(X, F, key)
                row["max_diff"] = max(row.get("max_diff", 0.0), float(np.abs(Z - Y).max() / diag))
                Y = Z
            vals.append({"vrms": M.vrms, "dist": M.dist, "angle": M.angle}[m](Y))
            labels[m] = key_label(key)
        row["res"][col] = tuple(vals)
        row["settings"][col] = labels
    if big:
        keys = [("taubin", BIG_KPB[0], 0.6, 3), ("laplacian", 3, False)]
        fast = [
            next(fast_taubin_runs(Lm, X, [3], BIG_KPB[:1], [0.6]))[1],
            next(fast_laplacian_runs(F, X, [3]))[1],
        ]
        row["max_diff"] = max(
            float(np.abs(meshlab_result(X, F, k) - Y).max() / diag) for k, Y in zip(keys, fast)
        )
    return row


# ------------------------------------------------------------------ report
def scaled(row, col):
    v, d, a = row["res"][col]
    return v / row["sigma"], d / row["sigma"], a


def print_tables(rows, out=sys.stdout):
    cols = OURS + PEERS
    head = f"{'mesh':10s} {'n':>8s} {'noise':>6s} {'sig est/true':>12s} |"
    for m, unit in zip(
        METRICS, ("vertex RMS / sigma", "mean distance to surface / sigma", "mean face-normal angle (deg)")
    ):
        print(f"\n## {m}: {unit}; input in the first column", file=out)
        print(head + f" {'input':>7s} " + " ".join(f"{c:>9s}" for c in cols), file=out)
        for r in rows:
            i = METRICS.index(m)
            vals = [scaled(r, c)[i] for c in ("input",) + cols]
            best_peer = min(vals[1 + len(OURS) :])
            mark = "*" if vals[1] < best_peer else " "
            print(
                f"{r['mesh']:10s} {r['n']:8d} {100 * r['level']:5.2f}% {r['sigma_est'] / r['sigma']:12.3f} |"
                + f" {vals[0]:7.3f} "
                + " ".join(f"{v:9.3f}" for v in vals[1:])
                + f" {mark}",
                file=out,
            )
    print("\n* = ours (no parameters) beats every MeshLab filter tuned for this metric", file=out)
    for m in METRICS:
        i = METRICS.index(m)
        for col in ("ours", "plain"):
            wins = sum(scaled(r, col)[i] < min(scaled(r, c)[i] for c in PEERS) for r in rows)
            print(f"{m:6s} {col:6s} beats every tuned MeshLab filter in {wins} of {len(rows)} rows", file=out)
    print(
        "\nsigma estimates (est/true): spectral, local, used; time of denoise (s), split=False (s)", file=out
    )
    for r in rows:
        sl = r["sigma_local"]
        print(
            f"{r['mesh']:10s} {100 * r['level']:5.2f}%  spectral {r['sigma_spectral'] / r['sigma']:6.3f}  "
            f"local {(sl / r['sigma']) if sl else float('nan'):6.3f}  used {r['sigma_est'] / r['sigma']:6.3f}  "
            f"time {r['time']:6.2f}  plain {r['time_plain']:6.2f}",
            file=out,
        )
    print("\nbest MeshLab settings (vrms | dist | angle)", file=out)
    for r in rows:
        for col in PEERS:
            s = r["settings"][col]
            print(
                f"{r['mesh']:10s} {100 * r['level']:5.2f}% {col:9s}: {s['vrms']} | {s['dist']} | {s['angle']}",
                file=out,
            )
    diffs = [r.get("max_diff", 0.0) for r in rows]
    print(
        "\nthe Taubin grid ran on pysmooth's boundary='meshlab' operator (and the 1M uniform Laplacian on "
        "VCG's rule in scipy); the results reported are pymeshlab's at the winning settings, on the 1M bunny "
        "the grid's own after a check against pymeshlab on 3 steps (largest difference over all rows "
        f"{max(diffs):.1e} of the diagonal)",
        file=out,
    )


def main(argv=None):
    warnings.simplefilter("ignore")  # lambda-mu grid points with |f| > 1 somewhere warn
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mesh", nargs="*", default=None, help="meshes (default all)")
    ap.add_argument("--levels", default=None, help="comma-separated noise levels (fractions of the diagonal)")
    ap.add_argument("--quick", action="store_true", help="bone and cow at 0.1 and 1 %%, small grids")
    ap.add_argument("--no-big", action="store_true", help="skip the 1M bunny")
    ap.add_argument("--jobs", type=int, default=2, help="rows run in parallel (processes)")
    ap.add_argument("--json", default=None, help="write every number to this file")
    args = ap.parse_args(argv)
    meshes = args.mesh or (["bone.ply", "cow.obj"] if args.quick else MESHES)
    if args.no_big:
        meshes = [m for m in meshes if m != "bunny1M"]
    levels = (
        [float(v) for v in args.levels.split(",")]
        if args.levels
        else ([0.001, 0.01] if args.quick else LEVELS)
    )
    jobs = []
    for name in meshes:
        for level in BIG_LEVELS if name == "bunny1M" and not args.levels else levels:
            jobs.append((name, level))
    t0 = time.perf_counter()
    rows = [None] * len(jobs)
    # the 1M rows first: they take longest
    order = sorted(range(len(jobs)), key=lambda i: jobs[i][0] != "bunny1M")
    if args.jobs > 1:
        with concurrent.futures.ProcessPoolExecutor(args.jobs) as ex:
            futs = {ex.submit(run_row, *jobs[i], args.quick): i for i in order}
            for f in concurrent.futures.as_completed(futs):
                i = futs[f]
                rows[i] = f.result()
                print(
                    f"done {jobs[i][0]} {100 * jobs[i][1]:g}% ({time.perf_counter() - t0:.0f} s)",
                    file=sys.stderr,
                )
    else:
        for i in order:
            rows[i] = run_row(*jobs[i], args.quick)
            print(
                f"done {jobs[i][0]} {100 * jobs[i][1]:g}% ({time.perf_counter() - t0:.0f} s)", file=sys.stderr
            )
    print_tables(rows)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1, default=float)
    return rows


if __name__ == "__main__":
    main()
