"""Operator build speed: ``Laplacian.from_mesh(V, F)`` (uniform weights) on
the ~1M-vertex subdivided bunny of bench_core.py, phase by phase, against
scipy building the same adjacency.

    python benchmarks/bench_build.py                 # 1M vertices, best of 7
    python benchmarks/bench_build.py --repeats 15
    python benchmarks/bench_build.py --quick         # the plain bunny (28k)
    python benchmarks/bench_build.py --mesh sphere   # create_sphere(subdiv=8), 655k
    python benchmarks/bench_build.py --weights cotangent --boundary graph

Every figure is the best (minimum) of the repeats, in wall time and in
CPU time of the process (all its threads): the machine is shared, the
minimum is the least disturbed run, and CPU time moves less than wall time
when other processes compete for the cores.  Phases, each timed alone on
the same arrays (their sum is close to, not exactly, the end-to-end time):

- validate: the face array's checks and int32 view (``_core.validate``);
- C build: ``ps_laplacian_from_faces`` with its output buffers, fresh
  each call as in ``from_mesh`` (first-touch page faults included);
- Laplacian(): the operator object over those arrays (Gershgorin bound,
  C handle);
- locality test: ``poor_locality``, which decides whether to renumber;
- split: ``ps_split_vertices``, the halves the renumbering numbers one
  after the other;
- renumber: ``ps_operator_bfs_renumber_parts`` (fresh outputs), when taken,
  and for comparison the single sweep of ``ps_operator_bfs_renumber``
  that operators without coordinates get (not part of the sum);
- sort windows: ``ps_operator_sort_windows`` on the breadth-first result,
  written over arrays of the built operator's sizes (from_mesh writes over
  the built arrays themselves), when the renumbering is taken.

The peer row is scipy: ``coo_matrix((ones, (i, j))).tocsr()`` with the
half-edges of the same face array (both directions of every face edge;
the index arrays' construction is timed with it), which sums duplicates
into the same adjacency pattern, without the weights, boundary flags or
renumbering pysmooth's build adds.  Nothing is asserted.
"""

import argparse
import os
import time

import numpy as np

import pysmooth
from pysmooth._core import validate as valid
from pysmooth.operator import build
from pysmooth.operator.reorder import bfs_renumber, poor_locality, sort_windows, split_vertices


def best(fn, repeats):
    """(wall, cpu): the least wall time and the least CPU time (all threads
    of the process, time.process_time) of the repeats."""
    wall, cpu = [], []
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return min(wall), min(cpu)


def load_mesh(kind):
    import pymeshlab

    from pysmooth.files import sample_mesh_path

    ms = pymeshlab.MeshSet()
    if kind == "sphere":
        ms.create_sphere(subdiv=8)
    else:
        ms.load_new_mesh(sample_mesh_path("bunny.obj"))
        if kind == "bunny1M":  # bench_core.py's mesh
            ms.meshing_surface_subdivision_midpoint(iterations=3, threshold=pymeshlab.PureValue(0.0016))
        elif kind == "bunny4M":
            ms.meshing_surface_subdivision_midpoint(iterations=4, threshold=pymeshlab.PureValue(0.0008))
    m = ms.current_mesh()
    return m.vertex_matrix().copy(), m.face_matrix().copy()


def scipy_adjacency(F, n):
    import scipy.sparse as sp

    a = F.ravel()
    b = np.roll(F, -1, axis=1).ravel()
    i = np.concatenate([a, b])
    j = np.concatenate([b, a])
    return sp.coo_matrix((np.ones(len(i)), (i, j)), shape=(n, n)).tocsr()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mesh", choices=("bunny", "bunny1M", "bunny4M", "sphere"), default="bunny1M")
    ap.add_argument("--quick", action="store_true", help="the plain bunny, 3 repeats")
    ap.add_argument("--repeats", type=int, default=None)
    ap.add_argument("--weights", default="uniform")
    ap.add_argument("--boundary", default="graph")
    ap.add_argument("--cache", help="an .npz file to read the mesh from (written when missing)")
    args = ap.parse_args(argv)
    kind = "bunny" if args.quick else args.mesh
    repeats = args.repeats or (3 if args.quick else 7)

    if args.cache and os.path.exists(args.cache):
        d = np.load(args.cache)
        V, F = d["V"], d["F"]
    else:
        V, F = load_mesh(kind)
        if args.cache:
            np.savez(args.cache, V=V, F=F)
    n = len(V)
    w, b = args.weights, args.boundary
    print(
        f"mesh: {kind}, {n} vertices, {len(F)} faces; weights={w}, boundary={b}; "
        f"{pysmooth.get_num_threads()} threads; best of {repeats}"
    )

    def e2e():
        return pysmooth.Laplacian.from_mesh(V, F, weights=w, boundary=b)

    L = e2e()  # warm-up
    rows = []
    rows.append(("validate faces", best(lambda: valid.faces(F, n), repeats)))
    t_arrays = best(lambda: build.faces_operator(V, F, weights=w, boundary=b, fixed=None), repeats)
    rows.append(("C build (incl. validate, buffers)", t_arrays))
    a = build.faces_operator(V, F, weights=w, boundary=b, fixed=None)

    def obj():
        return pysmooth.Laplacian(
            a.n, a.rowptr, a.col, a.val, a.rowscale, a.diag, mass=a.mass,
            boundary_vertices=a.boundary_vertices, weights=a.weights, boundary=a.boundary,
            _trusted=True,
        )  # fmt: skip

    rows.append(("Laplacian() over the arrays", best(obj, repeats)))
    rows.append(("locality test", best(lambda: poor_locality(a.rowptr, a.col, a.n), repeats)))
    L0 = obj()
    taken = poor_locality(a.rowptr, a.col, a.n)
    built = (L0._rowptr, L0._col, L0._val, L0._rowscale, L0._diag)
    rows.append(("split into halves (split_vertices)", best(lambda: split_vertices(V), repeats)))
    part = split_vertices(V)
    t_ren = best(lambda: bfs_renumber(L0.kernel.op, *built, part=part), repeats)
    rows.append((f"renumber in halves ({'taken' if taken else 'not taken'} by auto)", t_ren))
    t_one = best(lambda: bfs_renumber(L0.kernel.op, *built), repeats)
    rows.append(("  for comparison: one sweep (no coordinates)", t_one))
    if taken:
        order, inverse, *bfs = bfs_renumber(L0.kernel.op, *built, part=part)
        Lb = pysmooth.Laplacian(a.n, *bfs, mass=None, _trusted=True)
        out = tuple(None if x is None else np.empty_like(x) for x in bfs)
        # order and inverse are composed in place: each call gets fresh copies
        # (about 1 ms of the figure), the outputs are written over
        o, v = order.copy(), inverse.copy()

        def sort_once():
            o[:], v[:] = order, inverse
            sort_windows(Lb.kernel.op, o, v, *bfs, out=out)

        rows.append(("sort windows (after the renumbering)", best(sort_once, repeats)))
    t_e2e = best(e2e, repeats)
    t_scipy = best(lambda: scipy_adjacency(F, n), repeats)
    print(f"  {'phase':40s} {'wall ms':>8s} {'CPU ms':>8s}")
    for name, (t, c) in rows:
        print(f"  {name:40s} {t * 1e3:8.1f} {c * 1e3:8.1f}")
    print(
        f"  {'from_mesh end to end':40s} {t_e2e[0] * 1e3:8.1f} {t_e2e[1] * 1e3:8.1f}   (reordered: {L.reordered})"
    )
    print(
        f"  {'peer: scipy coo_matrix(...).tocsr()':40s} {t_scipy[0] * 1e3:8.1f} {t_scipy[1] * 1e3:8.1f}   "
        f"scipy / pysmooth = {t_scipy[0] / t_e2e[0]:.2f} (wall)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
