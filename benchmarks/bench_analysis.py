"""Cost of the analysis calls in lambda|mu passes, measured side by side.

The unit is the time of one lambda|mu pass (one mat-vec over the three
coordinate columns and its update, ``pysmooth.filter`` with a Taubin design
of 10 steps, divided by 20), measured in the same run on the same operator,
so the figures say how many smoothing passes each call costs on this
machine whatever its load.  Every call reuses the built operator (labelled);
the operator build is timed on its own line.

    python benchmarks/bench_analysis.py            # ~1M vertices (subdivided bunny)
    python benchmarks/bench_analysis.py --quick    # the plain bunny

Prints the best of ``--repeats`` runs of each; nothing here is asserted.
"""

import argparse
import time

import numpy as np
from bench_core import build_mesh  # the same ~1M-vertex subdivided bunny

import pysmooth
from pysmooth.analysis import bbox_diagonal


def best_time(fn, repeats):
    best = np.inf
    out = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the plain bunny (35k vertices)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument(
        "--noise", type=float, default=0.003, help="noise of the denoise input (fraction of the diagonal)"
    )
    args = ap.parse_args(argv)
    _, V, F = build_mesh(args.quick)
    n = len(V)
    X = V + args.noise * bbox_diagonal(V) * np.random.default_rng(0).standard_normal(V.shape)
    t_build, L = best_time(lambda: pysmooth.Laplacian.from_mesh(X, F), args.repeats)
    design = pysmooth.taubin(lam=0.5, mu=-0.53, steps=10)
    t_pass = best_time(lambda: pysmooth.filter(L, X, design), max(args.repeats, 5))[0] / 20
    print(f"bunny{'' if args.quick else ' subdivided'}: {n} vertices, {pysmooth.get_num_threads()} threads")
    print(f"one lambda|mu pass (3 columns): {t_pass * 1e3:.2f} ms;  operator build: {t_build * 1e3:.0f} ms")
    print(f"{'call (reuses the built operator)':44s} {'time':>9s} {'passes':>8s}")
    calls = (
        ("estimate_kmax(L)", lambda: pysmooth.estimate_kmax(L)),
        ("spectrum(L, X) (defaults)", lambda: pysmooth.spectrum(L, X)),
        ("denoise(L, X) (defaults: split gains)", lambda: pysmooth.denoise(L, X)),
        ("denoise(L, X, split=False) (one gain)", lambda: pysmooth.denoise(L, X, split=False)),
        ("denoise(L, X, split=False, noise=sigma)", lambda: pysmooth.denoise(L, X, split=False, noise=1e-3)),
        ("denoise(L, X, geometry=False) (spectral sigma)", lambda: pysmooth.denoise(L, X, geometry=False)),
    )
    for label, call in calls:
        t = best_time(call, args.repeats)[0]
        print(f"{label:44s} {t:8.2f}s {t / t_pass:8.0f}", flush=True)


if __name__ == "__main__":
    main()
