"""One Taubin job, the one-call way, in pysmooth and in each peer library on
its own mesh object: the call, what it returns, and its time.

    python benchmarks/bench_interop.py [--repeats N] [--quick]

The mesh is pymeshlab's bunny (pysmooth.files.sample_mesh_path), loaded
once and handed to every library as the same vertices and faces.  The job
is lambda 0.5, mu -0.53, 10 lambda|mu pairs (20 mat-vecs), pysmooth.smooth's
default:

- pysmooth.smooth(obj) on each library's object: operator build, filter
  and a new object of the input's type (pysmooth.interop);
- trimesh.smoothing.filter_taubin(tm.copy(), lamb=0.5, nu=0.53,
  iterations=20): trimesh counts single passes and smooths in place, so the
  copy that keeps the input is part of the call;
- pv_mesh.smooth_taubin(n_iter=20, pass_band=0.1): VTK's windowed sinc, a
  different filter of the same degree and a similar pass band (0.1 against
  1/lam + 1/mu = 0.113);
- o3d_mesh.filter_smooth_taubin(number_of_iterations=10, lambda_filter=0.5,
  mu=-0.53): Open3D's own Laplacian weights;
- ms.apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, stepsmoothnum=10):
  in place on the MeshSet's current mesh (a fresh MeshSet per repeat, made
  outside the timed call).

"returns" is read from the call's result, and "input" says whether the
object handed over was changed.  "vs pysmooth" is the largest coordinate
difference from pysmooth.smooth's result, over the bounding-box diagonal
(pymeshlab also against boundary="meshlab", MeshLab's boundary rule).
Times are medians after one untimed warm-up; the machine is shared, so
read the ratios (docs/design.md, "performance").  Nothing is asserted.
A library that is not installed is reported as such.
"""

import argparse
import importlib
import statistics
import sys
import time

import numpy as np

import pysmooth
from pysmooth import interop
from pysmooth.files import load_mesh, sample_mesh_path
from pysmooth.smoothing import smooth

LAM, MU, STEPS = 0.5, -0.53, 10


def optional(name):
    try:
        return importlib.import_module(name)
    except Exception:  # not installed, or a wheel that fails to import
        return None


def median_time(call, repeats, setup=None):
    """Median seconds of call(arg) over repeats, after one untimed warm-up;
    arg = setup(), made outside the timed region (None without setup).
    Returns (seconds, the last result)."""
    times = []
    result = None
    for i in range(repeats + 1):
        arg = setup() if setup else None
        t0 = time.perf_counter()
        result = call(arg)
        elapsed = time.perf_counter() - t0
        if i:
            times.append(elapsed)
    return statistics.median(times), result


def coords(obj):
    """The coordinates of an array or of any supported mesh object (read by
    the adapters; tests/test_interop.py reads them with each library's API)."""
    if isinstance(obj, np.ndarray):
        return obj.astype(np.float64)
    return np.array(interop.to_arrays(obj).vertices, dtype=np.float64)


def rows_for(V, F, repeats):
    diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))
    ref = smooth((V, F))[0]
    ref_meshlab = smooth((V, F), boundary="meshlab")[0]
    rows = []

    def add(library, call_text, fn, obj, versus=ref, note=""):
        before = coords(obj)
        seconds, result = median_time(lambda _: fn(), repeats)
        kind = type(result).__name__
        returns = f"{kind} (the input itself)" if result is obj else f"new {kind}"
        kept = "kept" if np.array_equal(coords(obj), before) else "changed in place"
        diff = float(np.max(np.abs(coords(result) - versus))) / diag
        rows.append([library, call_text, returns, kept, f"{seconds * 1e3:.1f}", f"{diff:.1e}", note])

    add("pysmooth", "pysmooth.smooth((V, F))", lambda: smooth((V, F)), (V, F))
    # its two parts, and the reuse of a built operator (docs/design.md, "performance")
    design = pysmooth.taubin(lam=LAM, mu=MU, steps=STEPS)
    for text, fn in (
        ("  part: L = Laplacian.from_mesh(V, F)", lambda: pysmooth.Laplacian.from_mesh(V, F)),
        (
            "  part: Laplacian.from_mesh(V, F, reorder=False)",
            lambda: pysmooth.Laplacian.from_mesh(V, F, reorder=False),
        ),
    ):
        seconds, L = median_time(lambda _: fn(), repeats)
        note = "renumbered breadth-first" if L.reordered else "vertex order kept"
        rows.append(["pysmooth", text, "new Laplacian", "kept", f"{seconds * 1e3:.1f}", "", note])
    L = pysmooth.Laplacian.from_mesh(V, F)
    add("pysmooth", "  part: pysmooth.filter(L, V, design)", lambda: pysmooth.filter(L, V, design), (V, F))
    rows[-1][2], rows[-1][6] = "new ndarray", "L built once: the filter alone"

    trimesh = optional("trimesh")
    if trimesh is None:
        rows.append(["trimesh", "not installed", "", "", "", "", ""])
    else:
        tm = trimesh.Trimesh(V, F, process=False)
        add("pysmooth", "pysmooth.smooth(tm)", lambda: smooth(tm), tm)
        add(
            "trimesh",
            f"trimesh.smoothing.filter_taubin(tm.copy(), lamb={LAM}, nu={-MU}, iterations={2 * STEPS})",
            lambda: trimesh.smoothing.filter_taubin(tm.copy(), lamb=LAM, nu=-MU, iterations=2 * STEPS),
            tm,
            note="in place without the copy",
        )

    pv = optional("pyvista")
    if pv is None:
        rows.append(["pyvista", "not installed", "", "", "", "", ""])
    else:
        faces = np.column_stack([np.full(len(F), 3), F]).ravel()
        pm = pv.PolyData(V.copy(), faces)
        add("pysmooth", "pysmooth.smooth(pv_mesh)", lambda: smooth(pm), pm)
        add(
            "pyvista",
            f"pv_mesh.smooth_taubin(n_iter={2 * STEPS}, pass_band=0.1)",
            lambda: pm.smooth_taubin(n_iter=2 * STEPS, pass_band=0.1),
            pm,
            note="windowed sinc: another filter",
        )

    o3d = optional("open3d")
    if o3d is None:
        rows.append(["open3d", "not installed (or its wheel does not import)", "", "", "", "", ""])
    else:
        om = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F))
        add("pysmooth", "pysmooth.smooth(o3d_mesh)", lambda: smooth(om), om)
        add(
            "open3d",
            f"o3d_mesh.filter_smooth_taubin(number_of_iterations={STEPS}, lambda_filter={LAM}, mu={MU})",
            lambda: om.filter_smooth_taubin(number_of_iterations=STEPS, lambda_filter=LAM, mu=MU),
            om,
            note="Open3D's own Laplacian weights",
        )

    meshio = optional("meshio")
    if meshio is None:
        rows.append(["meshio", "not installed", "", "", "", "", ""])
    else:
        mm = meshio.Mesh(V, [("triangle", F)])
        add(
            "pysmooth", "pysmooth.smooth(meshio_mesh)", lambda: smooth(mm), mm, note="meshio has no smoothing"
        )

    pymeshlab = optional("pymeshlab")
    if pymeshlab is None:
        rows.append(["pymeshlab", "not installed", "", "", "", "", ""])
    else:
        mesh = pymeshlab.Mesh(V, F)
        add("pysmooth", "pysmooth.smooth(pm_mesh)", lambda: smooth(mesh), mesh)
        add(
            "pysmooth",
            'pysmooth.smooth(pm_mesh, boundary="meshlab")',
            lambda: smooth(mesh, boundary="meshlab"),
            mesh,
            versus=ref_meshlab,
            note='vs boundary="meshlab"',
        )

        def fresh_meshset():
            ms = pymeshlab.MeshSet()
            ms.add_mesh(mesh)
            return ms

        def meshlab_call(ms):
            ms.apply_coord_taubin_smoothing(lambda_=LAM, mu=MU, stepsmoothnum=STEPS)
            return ms.current_mesh()

        seconds, _ = median_time(meshlab_call, repeats, fresh_meshset)
        ms = fresh_meshset()
        returned = ms.apply_coord_taubin_smoothing(lambda_=LAM, mu=MU, stepsmoothnum=STEPS)
        Y = ms.current_mesh().vertex_matrix()
        rows.append(
            [
                "pymeshlab",
                f"ms.apply_coord_taubin_smoothing(lambda_={LAM}, mu={MU}, stepsmoothnum={STEPS})",
                type(returned).__name__,
                "current mesh changed in place",
                f"{seconds * 1e3:.1f}",
                f"{float(np.max(np.abs(Y - ref_meshlab))) / diag:.1e}",
                f'vs boundary="meshlab"; {float(np.max(np.abs(Y - ref))) / diag:.1e} vs default',
            ]
        )
    return rows


def table(rows, header):
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    line = lambda r: "| " + " | ".join(str(c).ljust(w) for c, w in zip(r, widths)) + " |"
    out = [line(header), "|" + "|".join("-" * (w + 2) for w in widths) + "|"]
    return "\n".join(out + [line(r) for r in rows])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats per call (default 5)")
    parser.add_argument("--quick", action="store_true", help="2 repeats")
    args = parser.parse_args(argv)
    repeats = 2 if args.quick else max(1, args.repeats)
    _, V, F = load_mesh(sample_mesh_path("bunny.obj"))
    V = np.ascontiguousarray(V, dtype=np.float64)
    F = np.ascontiguousarray(F)
    versions = []
    for name in ("trimesh", "pyvista", "vtk", "open3d", "meshio", "pymeshlab"):
        mod = optional(name)
        if mod is not None:
            from importlib import metadata

            for dist in (name, f"{name}-cpu"):
                try:
                    versions.append(f"{name} {metadata.version(dist)}")
                    break
                except metadata.PackageNotFoundError:
                    continue
            else:
                versions.append(f"{name} {getattr(mod, '__version__', '?')}")
    print(
        f"bunny: {len(V)} vertices, {len(F)} triangles; lambda {LAM}, mu {MU}, {STEPS} pairs; "
        f"median of {repeats}; pysmooth {pysmooth.__version__}, {pysmooth.get_num_threads()} threads; "
        f"python {sys.version.split()[0]}; " + ", ".join(versions),
        file=sys.stderr,
    )
    rows = rows_for(V, F, repeats)
    print(table(rows, ["library", "call", "returns", "input", "ms", "vs pysmooth", "note"]))


if __name__ == "__main__":
    main()
