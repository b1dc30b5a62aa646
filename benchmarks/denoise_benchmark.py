"""Denoising benchmark: pymeshlab's sample meshes with seeded
Gaussian noise of 0.1 %, 0.3 % and 1 % of the bounding-box diagonal (per
coordinate); vertex RMS error and Hausdorff RMS (vertices of the result to
the clean surface, both directions averaged) against the clean mesh for

- pysmooth.denoise with no parameters (noise level estimated) and with the
  noise level given,
- MeshLab's Taubin, Laplacian, HC Laplacian and two-step smoothing through
  pymeshlab, each tuned by a grid search that looks at the clean mesh
  (minimum vertex RMS error).

Errors are printed in units of the noise sigma (per coordinate; the input's
vertex RMS error is about sqrt(3) = 1.73).  Usage:

    python benchmarks/denoise_benchmark.py [mesh ...] [--quick]
"""

import argparse
import os
import sys
import time

import numpy as np
import pymeshlab

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import pysmooth  # noqa: E402
from pysmooth.analysis import bbox_diagonal
from pysmooth.analysis.denoising import denoise  # noqa: E402
from pysmooth.files import sample_mesh_path  # noqa: E402

MESHES = ["bone.ply", "cow.obj", "bunny10k_textured.obj", "airplane.obj", "bunny.obj"]
LEVELS = [0.001, 0.003, 0.01]
TAUBIN_KPB = [0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1]
TAUBIN_LAM = [0.5, 0.6, 0.7]
STEPS = [1, 2, 3, 5, 8, 12, 20, 30, 50, 80, 120, 200]


def clean_mesh(name):
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(sample_mesh_path(name))
    m = ms.current_mesh()
    V, F = m.vertex_matrix().copy(), m.face_matrix().copy()
    used = np.zeros(len(V), bool)
    used[F.ravel()] = True
    # drop vertices no face uses (MeshLab's two-step filter needs a compact mesh)
    remap = np.cumsum(used) - 1
    V, F = V[used].copy(), remap[F].astype(np.int32)
    return V, F, np.ones(len(V), bool)


def vertex_rms(A, B, used):
    return float(np.sqrt(((A[used] - B[used]) ** 2).sum(axis=1).mean()))


def hausdorff_rms(Y, V, F):
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=Y, face_matrix=F))
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V, face_matrix=F))
    n = len(V)
    a = ms.get_hausdorff_distance(sampledmesh=0, targetmesh=1, samplevert=True, sampleface=False, samplenum=n)
    b = ms.get_hausdorff_distance(sampledmesh=1, targetmesh=0, samplevert=True, sampleface=False, samplenum=n)
    return 0.5 * (a["RMS"] + b["RMS"])


def meshlab_set(X, F):
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=X, face_matrix=F))
    return ms


def tune(X, F, V, used, runs):
    """runs: iterable of (params, generator yielding (label, vertices));
    returns (best error, label, vertices)."""
    best = (np.inf, None, None)
    for label, Y in runs:
        e = vertex_rms(Y, V, used)
        if e < best[0]:
            best = (e, label, Y.copy())
    return best


def taubin_runs(X, F, steps):
    for kpb in TAUBIN_KPB:
        for lam in TAUBIN_LAM:
            mu = 1.0 / (kpb - 1.0 / lam)
            ms = meshlab_set(X, F)
            done = 0
            for s in steps:
                ms.apply_coord_taubin_smoothing(lambda_=lam, mu=mu, stepsmoothnum=s - done)
                done = s
                yield f"k_pb={kpb:g} lam={lam:g} steps={s}", ms.current_mesh().vertex_matrix()


def laplacian_runs(X, F, steps):
    for cot in (False, True):
        ms = meshlab_set(X, F)
        done = 0
        for s in steps:
            ms.apply_coord_laplacian_smoothing(stepsmoothnum=s - done, cotangentweight=cot)
            done = s
            yield f"steps={s} cot={cot}", ms.current_mesh().vertex_matrix()


def hc_runs(X, F, steps):
    ms = meshlab_set(X, F)
    for s in range(1, 11):
        ms.apply_coord_hc_laplacian_smoothing()
        yield f"iterations={s}", ms.current_mesh().vertex_matrix()


def two_step_runs(X, F, quick):
    for smooth in [1, 3, 6] if not quick else [1, 3]:
        for thr in [20.0, 40.0, 60.0, 90.0] if not quick else [40.0, 60.0]:
            for nn in [5, 20] if not quick else [20]:
                for fit in [5, 20, 50] if not quick else [20]:
                    ms = meshlab_set(X, F)
                    try:
                        ms.apply_coord_two_steps_smoothing(
                            stepsmoothnum=smooth, normalthr=thr, stepnormalnum=nn, stepfitnum=fit
                        )
                    except pymeshlab.PyMeshLabException:
                        continue
                    yield (
                        f"smooth={smooth} thr={thr:g} normal={nn} fit={fit}",
                        ms.current_mesh().vertex_matrix(),
                    )


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("meshes", nargs="*", default=MESHES)
    ap.add_argument("--quick", action="store_true", help="a smaller grid")
    args = ap.parse_args(argv)
    steps = STEPS if not args.quick else [1, 3, 10, 30, 100]
    cols = ["denoise", "denoise(known)", "Taubin", "Laplacian", "HC", "two-step"]
    rows = []
    print(
        f"{'mesh':24s} {'noise':>6s} {'sigma est/true':>14s} | "
        + " ".join(f"{c:>14s}" for c in cols)
        + " | best MeshLab settings"
    )
    for name in args.meshes:
        V, F, used = clean_mesh(name)
        diag = bbox_diagonal(V[used])
        for level in LEVELS:
            sigma = level * diag
            rng = np.random.default_rng(20240 + int(level * 1e4))
            X = V + sigma * rng.standard_normal(V.shape)
            X[~used] = V[~used]
            t0 = time.perf_counter()
            L = pysmooth.Laplacian.from_mesh(X, F)
            Y, s_est = denoise(L, X)
            t_dn = time.perf_counter() - t0
            Yk, _ = denoise(L, X, noise=sigma)
            res = {
                "denoise": (vertex_rms(Y, V, used), "", Y),
                "denoise(known)": (vertex_rms(Yk, V, used), "", Yk),
            }
            for col, runs in (
                ("Taubin", taubin_runs(X, F, steps)),
                ("Laplacian", laplacian_runs(X, F, steps)),
                ("HC", hc_runs(X, F, steps)),
                ("two-step", two_step_runs(X, F, args.quick)),
            ):
                res[col] = tune(X, F, V, used, runs)
            h = {c: hausdorff_rms(res[c][2], V, F) for c in cols}
            line = (
                f"{name:24s} {100 * level:5.1f}% {s_est / sigma:14.3f} | "
                + " ".join(f"{res[c][0] / sigma:6.3f}/{h[c] / sigma:6.3f} " for c in cols)
                + " | "
                + "; ".join(f"{c}: {res[c][1]}" for c in cols[2:])
            )
            print(line, flush=True)
            rows.append(
                (name, level, s_est / sigma, {c: (res[c][0] / sigma, h[c] / sigma) for c in cols}, t_dn)
            )
    print("\nentries: vertex RMS / Hausdorff RMS, in units of sigma (input vertex RMS ~ 1.73)")
    wins = sum(all(r[3]["denoise"][0] < r[3][c][0] for c in cols[2:]) for r in rows)
    print(
        f"pysmooth.denoise (no parameters) beats every tuned MeshLab filter (vertex RMS) "
        f"in {wins} of {len(rows)} cases"
    )
    return rows


if __name__ == "__main__":
    main()
