"""Smoothing noisy CAD-like meshes with and without feature edges: pysmooth's
plain uniform operator, pysmooth's crease operator
(``Laplacian.from_mesh_with_features``), VTK's windowed sinc with feature-edge
smoothing and MeshLab's two-step smoothing, each tuned on a grid at the same
mat-vec budget.

    python benchmarks/bench_creases.py [--budget 20] [--noise 0.06] [--quick]

Shapes, built with pymeshlab's create_* filters (nothing is downloaded):

- ``box``: ``create_cube`` + ``meshing_surface_subdivision_midpoint``
  (regular triangles, 90 degree creases, 8 corners);
- ``cylinder``: ``create_cone(r0 = r1)`` (pymeshlab has no create_cylinder),
  isotropically remeshed: two circular 90 degree rims without corners;
- ``fandisk``: a cube minus a cylinder (a round groove) minus a cube turned
  by 30 degrees (a chamfer), isotropically remeshed: creases of 60 to 150
  degrees, convex and concave, straight and curved, corners of 3 and more
  feature edges.

Noise: Gaussian, per coordinate, of standard deviation ``--noise`` times
the mean edge length h (seeded).  Metrics against the clean mesh (same
connectivity): the mean angle between face normals in degrees, and the
RMS vertex distance over h.

Methods and their grids (a budget of at most ``--budget`` B mat-vecs,
i.e. passes over the neighbourhoods: every method is tuned at B / 2 and at
B):

- pysmooth plain: ``Laplacian.from_mesh(V, F)`` (uniform) with
  ``window(k_pb, degree)`` (Hamming and Blackman windows) and
  ``taubin(k_pb, lam = 0.98 x the stability limit, steps=degree/2)``, k_pb on
  a log grid;
- pysmooth features: the same designs on
  ``Laplacian.from_mesh_with_features(V, F, features=45)``; feature detection
  (``detect_on="smoothed"``) spends 4 more mat-vecs on the plain operator
  and 5 passes of normal filtering, outside the budget, as VTK's detection
  is; "detect on input" is the same with ``detect_on="input"`` (VTK's way:
  angles of the noisy mesh);
- VTK: ``vtkWindowedSincPolyDataFilter``, B / 2 or B iterations,
  FeatureEdgeSmoothingOn, FeatureAngle 45, BoundarySmoothingOn,
  NonManifoldSmoothingOn, NormalizeCoordinatesOn, PassBand on a log grid;
- MeshLab: ``apply_coord_two_steps_smoothing`` with stepsmoothnum x
  (stepnormalnum + stepfitnum) = B / 2 or B and normalthr on a grid.

Each method is tuned twice: for the normal error and for the RMS (the two
optima differ); the table gives both optima and the parameters of each.
Times are those of the best setting's call (pysmooth: operator build and
filter; VTK: the filter's Update; MeshLab: the filter call), medians of 3;
the machine is shared, so read them as rough.  Nothing is asserted.
"""

import argparse
import itertools
import statistics
import sys
import time

import numpy as np
from _peers import optional, version, vtk_points, vtk_polydata

import pysmooth
from pysmooth import design as D

FEATURE_ANGLE = 45.0


# ---------------------------------------------------------------- shapes
def _mesh(ms):
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().copy()


def box(quick):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.create_cube(size=1.0)
    ms.meshing_surface_subdivision_midpoint(
        iterations=4 if quick else 5, threshold=pymeshlab.PercentageValue(0)
    )
    return _mesh(ms)


def cylinder(quick):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.create_cone(r0=0.5, r1=0.5, h=1.5, subdiv=48)
    ms.meshing_isotropic_explicit_remeshing(
        iterations=6, targetlen=pymeshlab.PercentageValue(3.0 if quick else 2.0), featuredeg=30
    )
    return _mesh(ms)


def fandisk(quick):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.create_cube(size=1.0)  # mesh 0
    ms.create_cone(r0=0.35, r1=0.35, h=2.0, subdiv=64)  # mesh 1, along y
    ms.compute_matrix_from_rotation(rotaxis="Z axis", angle=90)
    ms.compute_matrix_from_translation(axisx=0.0, axisy=0.5, axisz=0.0)
    ms.generate_boolean_difference(first_mesh=0, second_mesh=1)  # mesh 2: the groove
    ms.create_cube(size=1.0)  # mesh 3: the chamfer's cutter
    ms.compute_matrix_from_rotation(rotaxis="Z axis", angle=30)
    ms.compute_matrix_from_translation(axisx=0.75, axisy=-0.55, axisz=0.0)
    ms.generate_boolean_difference(first_mesh=2, second_mesh=3)
    ms.meshing_isotropic_explicit_remeshing(
        iterations=8, targetlen=pymeshlab.PercentageValue(2.5 if quick else 1.5), featuredeg=25
    )
    return _mesh(ms)


SHAPES = {"box": box, "cylinder": cylinder, "fandisk": fandisk}


# ---------------------------------------------------------------- metrics
def unit_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    return n / np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]


def mean_edge(V, F):
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    return float(np.mean(np.linalg.norm(V[e[:, 0]] - V[e[:, 1]], axis=1)))


class Metrics:
    """(normal error in degrees, RMS vertex error / h, RMS distance to the
    clean surface / h) of a smoothed copy Y of the clean mesh (V, F).  The
    last ignores tangential sliding, which the vertex RMS counts as error;
    it is pymeshlab's get_hausdorff_distance from Y's vertices to the clean
    surface."""

    def __init__(self, V, F):
        import pymeshlab

        self.V, self.F, self.N, self.h = V, F, unit_normals(V, F), mean_edge(V, F)
        self.pymeshlab = pymeshlab
        self.ms = pymeshlab.MeshSet()
        self.ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V, face_matrix=F))

    def surface_rms(self, Y):
        pm = self.pymeshlab
        self.ms.add_mesh(pm.Mesh(vertex_matrix=np.ascontiguousarray(Y, dtype=np.float64), face_matrix=self.F))
        sampled = self.ms.current_mesh_id()  # ids are not reused after a delete
        r = self.ms.get_hausdorff_distance(
            sampledmesh=sampled, targetmesh=0, samplevert=True, sampleface=False, samplenum=len(Y),
            maxdist=pm.PercentageValue(50),
        )  # fmt: skip
        self.ms.delete_current_mesh()
        return float(r["RMS"]) / self.h

    def __call__(self, Y):
        cos = np.clip(np.einsum("ij,ij->i", unit_normals(Y, self.F), self.N), -1.0, 1.0)
        angle = float(np.degrees(np.mean(np.arccos(cos))))
        rms = float(np.sqrt(np.mean(np.sum((Y - self.V) ** 2, axis=1)))) / self.h
        return angle, rms, self.surface_rms(Y)


def timed(fn, repeats=3):
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return out, statistics.median(times)


# ---------------------------------------------------------------- methods
def pysmooth_designs(budget):
    out = []
    for k_pb in np.geomspace(5e-4, 0.5, 19):
        for degree in (budget // 2, budget):
            for window in ("hamming", "blackman"):
                d = D.window(k_pb=float(k_pb), degree=degree, window=window)
                out.append((f"window {window} deg={degree} k_pb={k_pb:.3g}", d))
            lam = 0.98 * D.taubin_limit_lambda(float(k_pb), 2.0)
            d = D.taubin(k_pb=float(k_pb), lam=lam, steps=degree // 2)
            out.append((f"taubin steps={degree // 2} k_pb={k_pb:.3g}", d))
    return out


def run_pysmooth(V, F, budget, features, detect_on="smoothed"):
    def build():
        if features:
            return pysmooth.Laplacian.from_mesh_with_features(
                V, F, features=FEATURE_ANGLE, detect_on=detect_on
            )
        return pysmooth.Laplacian.from_mesh(V, F)

    L = build()
    for label, d in pysmooth_designs(budget):
        yield label, (lambda d=d: pysmooth.filter(build(), V, d)), pysmooth.filter(L, V, d)


def run_vtk(vtk, V, F, budget):
    for pb, iterations in itertools.product(np.geomspace(1e-4, 0.5, 22), (budget // 2, budget)):

        def call(pb=pb, iterations=iterations):
            f = vtk.vtkWindowedSincPolyDataFilter()
            f.SetInputData(vtk_polydata(vtk, V, F))
            f.SetNumberOfIterations(iterations)
            f.SetPassBand(float(pb))
            f.FeatureEdgeSmoothingOn()
            f.SetFeatureAngle(FEATURE_ANGLE)
            f.BoundarySmoothingOn()
            f.NonManifoldSmoothingOn()
            f.NormalizeCoordinatesOn()
            f.Update()
            return vtk_points(f)

        yield f"iterations={iterations} pass_band={pb:.3g}", call, call()


def two_step_grid(budget):
    """(stepsmoothnum, stepnormalnum, stepfitnum) with s (a + b) = budget
    or budget / 2."""
    out = set()
    for total in (budget // 2, budget):
        for s in (1, 2, 4, 5, 10):
            if total % s or total // s < 2:
                continue
            per = total // s
            for a in {max(1, per // 4), per // 2, per - max(1, per // 4)}:
                if 1 <= a < per:
                    out.add((s, a, per - a))
    return sorted(out)


def run_meshlab(pymeshlab, V, F, budget):
    for s, a, b in two_step_grid(budget):
        for thr in (10.0, 20.0, 30.0, 45.0, 60.0, 90.0):

            def call(s=s, a=a, b=b, thr=thr):
                ms = pymeshlab.MeshSet()
                ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V, face_matrix=F))
                t = time.perf_counter()
                ms.apply_coord_two_steps_smoothing(
                    stepsmoothnum=s, normalthr=thr, stepnormalnum=a, stepfitnum=b
                )
                call.seconds = time.perf_counter() - t  # the filter alone
                return ms.current_mesh().vertex_matrix().copy()

            yield f"steps={s} normal={a} fit={b} thr={thr:g}", call, call()


def best(results, metric):
    """The candidate with the smallest metric (0: angle, 1: RMS, 2: surface)."""
    return min(results, key=lambda r: r[2][metric])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--budget", type=int, default=20, help="mat-vecs per method (even)")
    ap.add_argument("--noise", type=float, default=0.06, help="noise std over the mean edge length")
    ap.add_argument("--quick", action="store_true", help="smaller meshes")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    vtk, pymeshlab = optional("vtk"), optional("pymeshlab")
    if pymeshlab is None:
        print("pymeshlab is not installed: it builds the shapes")
        return 1
    print(
        f"pysmooth {getattr(pysmooth, '__version__', '?')}, vtk {version(vtk) if vtk else 'not installed'}, "
        f"pymeshlab {version(pymeshlab)}; budget {args.budget} mat-vecs, noise {args.noise:g} h\n"
    )
    head = (
        f"{'shape':9} {'method':18} | tuned for normals: {'angle':>6} {'RMS/h':>6} {'surf/h':>6} {'ms':>6} |"
        f" best {'RMS/h':>6} | best {'surf/h':>6}"
    )
    print(head)
    print("-" * len(head))
    params = []
    for name, make in SHAPES.items():
        V, F = make(args.quick)
        m = Metrics(V, F)
        noisy = V + np.random.default_rng(args.seed).normal(scale=args.noise * m.h, size=V.shape)
        a0, r0, s0 = m(noisy)
        print(
            f"{name:9} {'noisy input':18} | {'':19}{a0:6.2f} {r0:6.3f} {s0:6.3f} {'':>6} | ({len(V)} vertices)"
        )
        methods = [
            ("pysmooth plain", lambda: run_pysmooth(noisy, F, args.budget, features=False)),
            ("pysmooth features", lambda: run_pysmooth(noisy, F, args.budget, features=True)),
            ("  detect on input", lambda: run_pysmooth(noisy, F, args.budget, True, "input")),
        ]
        if vtk is not None:
            methods.append(("VTK sinc+features", lambda: run_vtk(vtk, noisy, F, args.budget)))
        methods.append(("MeshLab two-step", lambda: run_meshlab(pymeshlab, noisy, F, args.budget)))
        for label, gen in methods:
            results = [(p, call, m(Y)) for p, call, Y in gen()]
            pa, call_a, (ang, rms, surf) = best(results, 0)
            pr, _, (_, rms_best, _) = best(results, 1)
            ps, _, (_, _, surf_best) = best(results, 2)
            _, seconds = timed(call_a)
            seconds = getattr(call_a, "seconds", seconds)
            print(
                f"{'':9} {label:18} | {'':19}{ang:6.2f} {rms:6.3f} {surf:6.3f} {1e3 * seconds:6.1f} |"
                f"      {rms_best:6.3f} |      {surf_best:6.3f}"
            )
            params.append((name, label, pa, pr, ps))
        if vtk is None:
            print(f"{'':9} {'VTK sinc+features':18} | not installed")
        print()
    print("parameters of each optimum")
    print(f"{'shape':9} {'method':18} {'normals':36} {'RMS':36} surface")
    for name, label, pa, pr, ps in params:
        print(f"{name:9} {label:18} {pa:36} {pr:36} {ps}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
