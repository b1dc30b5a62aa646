"""The main job: smooth a mesh (default: the Stanford bunny that ships with
pymeshlab) with pysmooth and with MeshLab's own Taubin filter, and print what
each did: time, volume change, distance moved, and how far apart they are."""

import time

import numpy as np

from .. import design
from ..analysis import bbox_diagonal, signed_volume
from ..apply import filter as apply_filter
from ..files import load_mesh, sample_mesh_path
from ..operator import Laplacian


def run(path=None, *, lam=0.5, mu=-0.53, steps=10, out=print):
    path = path or sample_mesh_path("bunny.obj")
    ms, V, F = load_mesh(path)
    diag = bbox_diagonal(V)
    vol0 = signed_volume(V, F)
    rows = []

    t0 = time.perf_counter()
    ms.apply_coord_taubin_smoothing(lambda_=lam, mu=mu, stepsmoothnum=steps)
    t_meshlab = time.perf_counter() - t0
    V_meshlab = ms.current_mesh().vertex_matrix()
    rows.append(("MeshLab Taubin (pymeshlab)", t_meshlab, V_meshlab))

    t0 = time.perf_counter()
    L = Laplacian.from_mesh(V, F, boundary="meshlab")
    t_build = time.perf_counter() - t0
    d = design.taubin(lam=lam, mu=mu, steps=steps)
    t1 = time.perf_counter()
    V_ps = apply_filter(L, V, d)
    t_filter = time.perf_counter() - t1
    rows.append(("pysmooth lambda|mu, MeshLab rule", t_build + t_filter, V_ps))

    Lg = Laplacian.from_mesh(V, F)
    w = design.window(k_pb=d.k_pb, degree=2 * steps, window="hamming", sigma="auto")
    t0 = time.perf_counter()
    V_w = apply_filter(Lg, V, w)
    rows.append((f"pysmooth Hamming window N={2 * steps}", time.perf_counter() - t0, V_w))

    out(f"mesh: {path}")
    out(f"  {len(V)} vertices, {len(F)} faces, bounding-box diagonal {diag:.4g}")
    out(f"  Taubin lambda={lam} mu={mu} steps={steps} (k_pb={d.k_pb:.4f}, {d.degree} mat-vecs)")
    out("")
    out(f"{'method':36s} {'time [s]':>9s} {'volume %':>9s} {'mean move':>10s} {'max move':>10s}")
    for name, t, Y in rows:
        moved = np.linalg.norm(Y - V, axis=1) / diag
        dvol = 100.0 * (signed_volume(Y, F) - vol0) / abs(vol0) if vol0 else float("nan")
        out(f"{name:36s} {t:9.4f} {dvol:+9.4f} {moved.mean():10.3e} {moved.max():10.3e}")
    out("")
    out("(moves are fractions of the bounding-box diagonal)")
    gap = np.abs(V_ps - V_meshlab).max() / diag
    out(
        f"pysmooth vs MeshLab Taubin: max difference {gap:.2e} of the diagonal; "
        f"pysmooth took {t_build * 1e3:.1f} ms to build the operator and "
        f"{t_filter * 1e3:.1f} ms for {d.degree} mat-vecs: {t_meshlab / (t_build + t_filter):.1f}x faster"
    )
    return 0


def _demo(args):
    return run(args.mesh, lam=args.lam, mu=args.mu, steps=args.steps)


def register(subparsers):
    """Add ``pysmooth demo``."""
    sub = subparsers
    demo = sub.add_parser(
        "demo",
        help="smooth a mesh (default: pymeshlab's bunny) with pysmooth "
        "and MeshLab's Taubin filter and compare",
    )
    demo.add_argument("mesh", nargs="?", help="mesh file (default: the bunny shipped with pymeshlab)")
    demo.add_argument("--lam", type=float, default=0.5)
    demo.add_argument("--mu", type=float, default=-0.53)
    demo.add_argument("--steps", type=int, default=10)
    demo.set_defaults(func=_demo)
