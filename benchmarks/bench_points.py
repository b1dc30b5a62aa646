"""Smoothing noisy point clouds with a known surface: pysmooth
(``Laplacian.from_points`` + a design) against the point-cloud smoothers of
Open3D and pymeshlab, each tuned on a grid.

    python benchmarks/bench_points.py [--points 10000] [--noise 0.3] [--quick]

Clouds (nothing is downloaded): points uniform on a unit sphere and on a
torus (R = 1, r = 0.35), plus isotropic Gaussian noise of standard
deviation ``--noise`` times the mean nearest-neighbour spacing h of the
clean sample (seeded).  Metric: the mean distance of the smoothed points to
the true surface, over h (exact: closed forms for the sphere and the torus).
Tangential motion is free, as it should be for a cloud.

Methods and grids (at most 20 passes over the neighbourhoods):

- pysmooth: ``Laplacian.from_points(X, k, weights)`` for k in 8, 16, 24, 32, 48 and
  uniform or Gaussian weights, with ``window(k_pb, degree)`` (degree 6, 10,
  20) and ``taubin(k_pb, lam = 0.98 x the limit, steps)`` (3, 5, 10 steps),
  k_pb on a log grid; the time is the operator build plus the filter;
- Open3D ``PointCloud.smooth_laplacian`` and ``smooth_taubin`` (iterations,
  lambda, knn; kNN recomputed every iteration, Open3D's default, or
  ``use_fixed_neighborhoods=True``), ``smooth_mls`` (kNN or hybrid radius
  neighbourhoods) and ``smooth_bilateral`` (radius, sigma_s, sigma_r);
- pymeshlab: its point-cloud smoothers are the MLS projections
  ``compute_mls_projection_apss`` / ``compute_mls_projection_rimls`` (the
  ``apply_coord_*`` smoothers need faces).  They are first tried in a
  child process on pymeshlab's own ``create_sphere``; a crash there is
  reported, not suffered.

Times are medians of 3 calls of the best setting; the machine is shared,
so read them as rough.  Nothing is asserted.
"""

import argparse
import statistics
import subprocess
import sys
import time

import numpy as np
from _peers import optional, version

import pysmooth
from pysmooth import design as D


# ---------------------------------------------------------------- clouds
def sphere(n, rng):
    X = rng.normal(size=(n, 3))
    X /= np.linalg.norm(X, axis=1)[:, None]
    return X, lambda Y: np.abs(np.linalg.norm(Y, axis=1) - 1.0)


def torus(n, rng, R=1.0, r=0.35):
    # uniform in area: accept the tube angle theta with probability
    # (R + r cos theta) / (R + r)
    theta = np.empty(0)
    while theta.size < n:
        t = rng.uniform(0, 2 * np.pi, 2 * n)
        theta = np.concatenate([theta, t[rng.uniform(size=t.size) < (R + r * np.cos(t)) / (R + r)]])
    theta = theta[:n]
    phi = rng.uniform(0, 2 * np.pi, n)
    X = np.column_stack(
        [(R + r * np.cos(theta)) * np.cos(phi), (R + r * np.cos(theta)) * np.sin(phi), r * np.sin(theta)]
    )
    return X, lambda Y: np.abs(np.hypot(np.hypot(Y[:, 0], Y[:, 1]) - R, Y[:, 2]) - r)


CLOUDS = {"sphere": sphere, "torus": torus}


def spacing(X):
    from scipy.spatial import cKDTree

    d, _ = cKDTree(X).query(X, k=2, workers=-1)
    return float(d[:, 1].mean())


def timed(fn, repeats=3):
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return out, statistics.median(times)


# ---------------------------------------------------------------- methods
def run_pysmooth(X, weights):
    designs = []
    for k_pb in np.geomspace(0.005, 0.5, 12):
        for degree in (6, 10, 20):
            designs.append(
                (f"window deg={degree} k_pb={k_pb:.3g}", D.window(k_pb=float(k_pb), degree=degree))
            )
        lam = 0.98 * D.taubin_limit_lambda(float(k_pb), 2.0)
        for steps in (3, 5, 10):
            designs.append(
                (f"taubin steps={steps} k_pb={k_pb:.3g}", D.taubin(k_pb=float(k_pb), lam=lam, steps=steps))
            )
    for k in (8, 16, 24, 32, 48):
        L = pysmooth.Laplacian.from_points(X, k=k, weights=weights)
        for label, d in designs:

            def call(k=k, d=d):
                return pysmooth.filter(pysmooth.Laplacian.from_points(X, k=k, weights=weights), X, d)

            yield f"k={k} {label}", call, pysmooth.filter(L, X, d)


def _o3d_cloud(o3d, X):
    return o3d.geometry.PointCloud(o3d.utility.Vector3dVector(X))


def run_open3d_laplacian(o3d, X, taubin):
    for fixed in (True, False):
        for knn in (8, 16, 24, 32, 48):
            for it in (3, 5, 10) if taubin else (2, 5, 10, 20):
                for lam in (0.5, 0.6307) if taubin else (0.1, 0.3, 0.6, 1.0):

                    def call(fixed=fixed, knn=knn, it=it, lam=lam):
                        pc = _o3d_cloud(o3d, X)
                        if taubin:
                            mu = -0.53 if lam == 0.5 else -0.6732
                            out = pc.smooth_taubin(
                                iterations=it, lambda_=lam, mu=mu, knn=knn, use_fixed_neighborhoods=fixed
                            )
                        else:
                            out = pc.smooth_laplacian(
                                iterations=it, lambda_=lam, knn=knn, use_fixed_neighborhoods=fixed
                            )
                        return np.asarray(out.points)

                    yield f"knn={knn} it={it} lam={lam} fixed={fixed}", call, call()


def run_open3d_mls(o3d, X, h):
    params = [(f"knn={k}", lambda k=k: o3d.geometry.KDTreeSearchParamKNN(k)) for k in (8, 16, 32, 48, 64)]
    params += [
        (f"radius={c}h", lambda c=c: o3d.geometry.KDTreeSearchParamHybrid(radius=c * h, max_nn=64))
        for c in (2, 3, 4, 6)
    ]
    for label, param in params:

        def call(param=param):
            return np.asarray(_o3d_cloud(o3d, X).smooth_mls(param()).points)

        yield label, call, call()


def run_open3d_bilateral(o3d, X, h):
    for c in (3, 5):
        for s in (1.0, 2.0, 3.0):
            for r in (0.5, 1.0, 2.0):

                def call(c=c, s=s, r=r):
                    param = o3d.geometry.KDTreeSearchParamHybrid(radius=c * h, max_nn=64)
                    return np.asarray(
                        _o3d_cloud(o3d, X).smooth_bilateral(param, sigma_s=s * h, sigma_r=r * h).points
                    )

                yield f"radius={c}h sigma_s={s}h sigma_r={r}h", call, call()


PROBE = """
import pymeshlab
ms = pymeshlab.MeshSet()
ms.create_sphere(subdiv=3)
ms.{name}()
"""


def meshlab_mls_works(name):
    """Whether pymeshlab's MLS projection runs (in a child: it may crash)."""
    r = subprocess.run([sys.executable, "-c", PROBE.format(name=name)], capture_output=True, timeout=300)
    return r.returncode == 0, r.returncode


def run_meshlab_mls(pymeshlab, X, name):
    for scale in (2.0, 4.0, 8.0):

        def call(scale=scale):
            ms = pymeshlab.MeshSet()
            ms.add_mesh(pymeshlab.Mesh(vertex_matrix=X))
            ms.compute_normal_for_point_clouds(k=10)
            getattr(ms, name)(filterscale=scale)
            return ms.current_mesh().vertex_matrix().copy()

        yield f"filterscale={scale}", call, call()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=10000)
    ap.add_argument("--noise", type=float, default=0.3, help="noise std over the mean point spacing")
    ap.add_argument("--quick", action="store_true", help="3000 points")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    n = 3000 if args.quick else args.points
    o3d, pymeshlab = optional("open3d"), optional("pymeshlab")
    if o3d is not None:
        o3d.utility.set_verbosity_level(o3d.utility.VerbosityLevel.Error)
    print(
        f"pysmooth {getattr(pysmooth, '__version__', '?')}, "
        f"open3d {version(o3d, 'open3d-cpu') if o3d else 'not installed'}, "
        f"pymeshlab {version(pymeshlab) if pymeshlab else 'not installed'}; "
        f"{n} points, noise {args.noise:g} h\n"
    )
    broken = {}
    if pymeshlab is not None:
        for name in ("compute_mls_projection_apss", "compute_mls_projection_rimls"):
            ok, code = meshlab_mls_works(name)
            if not ok:
                broken[name] = f"crashes (exit code {code}) on create_sphere: not run"
    head = f"{'cloud':7} {'method':28} {'mean dist/h':>11} {'time ms':>8}  best setting"
    print(head)
    print("-" * len(head))
    for cname, make in CLOUDS.items():
        rng = np.random.default_rng(args.seed)
        clean, distance = make(n, rng)
        h = spacing(clean)
        noisy = clean + rng.normal(scale=args.noise * h, size=clean.shape)
        print(f"{cname:7} {'noisy input':28} {np.mean(distance(noisy)) / h:11.4f}")
        methods = [
            ("pysmooth uniform", lambda: run_pysmooth(noisy, "uniform")),
            ("pysmooth gaussian", lambda: run_pysmooth(noisy, "gaussian")),
        ]
        if o3d is not None:
            methods += [
                ("Open3D smooth_laplacian", lambda: run_open3d_laplacian(o3d, noisy, taubin=False)),
                ("Open3D smooth_taubin", lambda: run_open3d_laplacian(o3d, noisy, taubin=True)),
                ("Open3D smooth_mls", lambda: run_open3d_mls(o3d, noisy, h)),
                ("Open3D smooth_bilateral", lambda: run_open3d_bilateral(o3d, noisy, h)),
            ]
        if pymeshlab is not None:
            for name in ("compute_mls_projection_apss", "compute_mls_projection_rimls"):
                if name not in broken:
                    methods.append(
                        (f"MeshLab {name[23:]}", lambda name=name: run_meshlab_mls(pymeshlab, noisy, name))
                    )
        for label, gen in methods:
            results = [(p, call, float(np.mean(distance(Y))) / h) for p, call, Y in gen()]
            p, call, err = min(results, key=lambda r: r[2])
            _, seconds = timed(call)
            print(f"{'':7} {label:28} {err:11.4f} {1e3 * seconds:8.1f}  {p}")
        if o3d is None:
            print(f"{'':7} {'Open3D':28} not installed")
        for name, why in broken.items():
            print(f"{'':7} {'MeshLab ' + name[23:]:28} {why}")
        print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
