"""pysmooth against its peers, in one run (the one benchmark command).

    python benchmarks/run.py                 # full run (~1M and ~4M vertices)
    python benchmarks/run.py --quick         # bunny only, tiny FFTs: a CI smoke test
    python benchmarks/run.py --only taubin,vtk --repeats 3 --json out.json

Prints tables (medians of several repeats, after a warm-up call) and writes
every number to a JSON file (default benchmarks/results.json).  Progress
goes to stderr.  A peer that is not installed is reported, never raised.
Nothing is asserted: CI checks that this runs, never its timings.
See benchmarks/README.md for the columns and the bytes-moved bound.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import traceback

import numpy as np

# The installed pysmooth is measured (pip install . first): the checkout is
# never put on sys.path.  Python puts this script's folder first, which is
# how _peers (helpers shared by the benchmarks) is found.
HERE = os.path.dirname(os.path.abspath(__file__))

import _peers  # noqa: E402
from _peers import NOT_INSTALLED, optional, version  # noqa: E402

import pysmooth  # noqa: E402
from pysmooth.analysis import bbox_diagonal  # noqa: E402
from pysmooth.files import sample_mesh_path  # noqa: E402

SECTIONS = ("taubin", "vtk", "analysis", "fft", "bound", "scaling")
LAM, MU, STEPS = 0.5, -0.53, 10
GOAL_MESH = "bunny1M"  # the mesh the performance goals are stated for
VTK_DEGREE, VTK_PASS_BAND = 20, 0.1


# ---------------------------------------------------------------- helpers
def log(msg):
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


STAT = {"name": "median", "fn": statistics.median}  # --best: the minimum


def timed(fn, repeats, setup=None, warmup=1, warm_for=0.0):
    """Median (with --best: minimum) wall time of fn (fn(setup()) when setup
    is given), after `warmup` untimed calls, and more of them until
    `warm_for` seconds have passed (calls of microseconds: the core's clock
    and caches settle first).  Returns (seconds, last result)."""
    out = None
    t_warm = time.perf_counter()
    for _ in range(warmup):
        out = fn(setup()) if setup else fn()
    while time.perf_counter() - t_warm < warm_for:
        out = fn(setup()) if setup else fn()
    times = []
    for _ in range(max(1, repeats)):
        out = arg = None  # the previous result and argument are freed here, untimed
        arg = setup() if setup else None
        t0 = time.perf_counter()
        out = fn(arg) if setup else fn()
        times.append(time.perf_counter() - t0)
    return STAT["fn"](times), out


def timed_pair(fa, fb, repeats, setup, warmup=1, settle=0.0, pairs=None):
    """Like timed for two calls, alternated (a, b, a, b, ...) on fresh
    setup() arguments (setup: one function, or one for each side), so that
    a change in the machine's load between them does not land on one side
    only.  ``settle``: seconds of idle before each timed call, so that
    threads one call leaves spinning (OpenBLAS's, after a threaded BLAS
    call: docs/core.md, "BLAS threads") do not slow the other.  ``pairs``:
    a list that gets the timed (t_a, t_b) of each round.  Returns
    ((t_a, out_a), (t_b, out_b))."""
    setups = setup if isinstance(setup, tuple) else (setup, setup)
    times, outs = ([], []), [None, None]
    for i in range(warmup + max(1, repeats)):
        for k, fn in enumerate((fa, fb)):
            outs[k] = None  # the previous result is freed here, untimed
            arg = setups[k]()
            if settle:
                time.sleep(settle)
            t0 = time.perf_counter()
            out = fn(arg)
            t = time.perf_counter() - t0
            if i >= warmup:
                times[k].append(t)
            outs[k], arg, out = out, None, None
    if pairs is not None:
        pairs.extend(zip(*times))
    return (STAT["fn"](times[0]), outs[0]), (STAT["fn"](times[1]), outs[1])


def distance(A, B, diag):
    """(max, RMS) vertex distance as fractions of the bbox diagonal."""
    d = np.linalg.norm(np.asarray(A, float) - np.asarray(B, float), axis=1)
    return float(d.max() / diag), float(np.sqrt(np.mean(d * d)) / diag)


def fmt_t(t):
    if t is None:
        return "-"
    if t >= 1:
        return f"{t:.3f} s"
    if t >= 1e-3:
        return f"{t * 1e3:.2f} ms"
    return f"{t * 1e6:.1f} us"


def fmt_x(r):
    return "-" if r is None or not np.isfinite(r) else f"{r:.2f}x"


def fmt_d(dm):
    return "-" if dm is None else f"{dm[0]:.1e} / {dm[1]:.1e}"


class Table:
    """A terminal table; rows are printed when the table is shown."""

    def __init__(self, title, columns, widths):
        self.title, self.columns, self.widths = title, columns, widths
        self.rows = []

    def add(self, *cells):
        self.rows.append([str(c) for c in cells])

    def show(self):
        print()
        print(self.title)
        line = "  " + " ".join(
            f"{c:<{w}s}" if i == 0 else f"{c:>{w}s}"
            for i, (c, w) in enumerate(zip(self.columns, self.widths))
        )
        print(line)
        print("  " + "-" * (len(line) - 2))
        for r in self.rows:
            print(
                "  "
                + " ".join(
                    f"{c:<{w}s}" if i == 0 else f"{c:>{w}s}" for i, (c, w) in enumerate(zip(r, self.widths))
                )
            )
        sys.stdout.flush()


def copy_bandwidth(nbytes, repeats):
    """Bytes per second of a numpy copy of nbytes, read + write counted."""
    src = np.ones(nbytes // 8)
    dst = np.empty_like(src)
    t, _ = timed(lambda: np.copyto(dst, src), repeats)
    return 2 * src.nbytes / t


def first_touch_rate(nbytes, repeats):
    """Bytes per second of writing nbytes of freshly allocated memory, each
    time a new mapping: (the first time, the median of the later ones).  It
    is the page faults every call that allocates pays.  A virtual machine
    whose host backs its memory on first use (and takes freed pages back)
    is slow here, the first time most."""
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        a = np.empty(nbytes // 8)
        a.fill(1.0)
        rates.append(a.nbytes / (time.perf_counter() - t0))
        del a
    return rates[0], statistics.median(rates[1:])


def pass_bound_bytes(n, nnz, d=3, itemsize=8):
    """The minimal traffic of one mat-vec pass over a uniform-weight CSR:
    row pointers (int64), column indices (int32), the (n, d) signal read
    once and written once."""
    return 8 * (n + 1) + 4 * nnz + 2 * d * itemsize * n


# ---------------------------------------------------------------- inputs
class Meshes:
    """The benchmark meshes, built with pymeshlab on first use."""

    SPECS = {
        "bunny": ("the bunny (pymeshlab sample)", None),
        "sphere655k": ("create_sphere(subdiv=8)", None),
        "bunny1M": ("bunny, midpoint subdivision x3 (threshold 0.0016)", (3, 0.0016)),
        "bunny4M": ("bunny, midpoint subdivision x4 (threshold 0.0008)", (4, 0.0008)),
    }

    def __init__(self):
        self.cache = {}

    def get(self, name):
        if name not in self.cache:
            import pymeshlab

            log(f"building mesh {name} ...")
            t0 = time.perf_counter()
            ms = pymeshlab.MeshSet()
            if name == "sphere655k":
                ms.create_sphere(subdiv=8)
            else:
                ms.load_new_mesh(sample_mesh_path("bunny.obj"))
                sub = self.SPECS[name][1]
                if sub:
                    ms.meshing_surface_subdivision_midpoint(
                        iterations=sub[0], threshold=pymeshlab.PureValue(sub[1])
                    )
            m = ms.current_mesh()
            V = np.ascontiguousarray(m.vertex_matrix(), dtype=np.float64)
            F = np.ascontiguousarray(m.face_matrix(), dtype=np.int32)
            del ms
            log(f"  {name}: {len(V)} vertices, {len(F)} faces ({time.perf_counter() - t0:.1f} s)")
            self.cache[name] = (V, F)
        return self.cache[name]

    def drop(self, name):
        self.cache.pop(name, None)


# ---------------------------------------------------------------- sections
def section_taubin(ctx):
    """lambda|mu, 10 steps: pysmooth against pymeshlab, trimesh, Open3D, scipy;
    every row end to end from numpy (V, F) to smoothed numpy points, each
    side's own setup included, then the rows that reuse built state."""
    V, F = ctx.meshes.get(ctx.main_mesh)
    n, diag, R = len(V), bbox_diagonal(V), ctx.repeats
    res = {"mesh": ctx.main_mesh, "n": n, "steps": STEPS, "lam": LAM, "mu": MU, "peers": {}}
    design = pysmooth.taubin(lam=LAM, mu=MU, steps=STEPS)
    passes = design.degree

    log("taubin: pysmooth")
    ours = {}
    rules = {
        "meshlab": dict(boundary="meshlab"),
        "graph": dict(boundary="graph"),
        "inverse_length": dict(weights="inverse_length"),
    }
    for rule, kw in rules.items():
        t_e2e, Y = timed(lambda: pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, **kw), V, design), R)
        t_build, L = timed(lambda: pysmooth.Laplacian.from_mesh(V, F, **kw), R)
        t_filt, _ = timed(lambda: pysmooth.filter(L, V, design), R)
        ours[rule] = dict(total=t_e2e, build=t_build, filter=t_filt, per_pass=t_filt / passes, result=Y)
    with pysmooth.num_threads(1):  # robust to a loaded machine; pymeshlab is single-threaded
        kw = rules["meshlab"]
        t_e2e, Y = timed(lambda: pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, **kw), V, design), R)
        L = pysmooth.Laplacian.from_mesh(V, F, **kw)
        t_filt, _ = timed(lambda: pysmooth.filter(L, V, design), R)
    ours["meshlab_1thread"] = dict(total=t_e2e, build=None, filter=t_filt, per_pass=t_filt / passes, result=Y)

    peers = {}
    pymeshlab = optional("pymeshlab")
    if pymeshlab is None:
        peers["pymeshlab"] = NOT_INSTALLED
    else:
        log("taubin: pymeshlab")

        def loaded():
            ms = pymeshlab.MeshSet()
            ms.add_mesh(pymeshlab.Mesh(V, F))
            return ms

        def taubin_pml(ms):
            ms.apply_coord_taubin_smoothing(lambda_=LAM, mu=MU, stepsmoothnum=STEPS)
            return ms.current_mesh().vertex_matrix()

        # alternated with pysmooth's own calls: the goal-setting ratio, kept
        # apart from load changes
        kw = rules["meshlab"]
        L_m = pysmooth.Laplacian.from_mesh(V, F, **kw)
        (t_ref, _), (t_e2e, Y) = timed_pair(
            lambda _: pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, **kw), V, design),
            lambda _: taubin_pml(loaded()),
            R,
            lambda: None,
        )
        (t_ref_f, _), (t_filt, _) = timed_pair(
            lambda _: pysmooth.filter(L_m, V, design), taubin_pml, R, (lambda: None, loaded)
        )
        del L_m
        peers["pymeshlab"] = dict(
            total=t_e2e,
            filter=t_filt,
            per_pass=t_filt / passes,
            paired=dict(total=t_ref, per_pass=t_ref_f / passes),
            vs="meshlab",
            diff=distance(Y, ours["meshlab"]["result"], diag),
            call="MeshSet + add_mesh(Mesh(V, F)) + apply_coord_taubin_smoothing(lambda_=0.5, mu=-0.53, "
            "stepsmoothnum=10) + vertex_matrix()",
            reuse_note="mesh already in a MeshSet",
        )
    trimesh = optional("trimesh")
    if trimesh is None:
        peers["trimesh"] = NOT_INSTALLED
    else:
        log("taubin: trimesh")
        import trimesh.smoothing as tsm

        def run_tm():  # filter_taubin builds its Laplacian when given none
            m = _peers.trimesh_mesh(trimesh, V, F)
            tsm.filter_taubin(m, lamb=LAM, nu=-MU, iterations=passes)
            return np.asarray(m.vertices)

        Lt = tsm.laplacian_calculation(_peers.trimesh_mesh(trimesh, V, F))

        def run_tm_op(m):
            tsm.filter_taubin(m, lamb=LAM, nu=-MU, iterations=passes, laplacian_operator=Lt)
            return np.asarray(m.vertices)

        t_e2e, Y = timed(run_tm, max(1, R // 2))
        t_filt, _ = timed(run_tm_op, R, setup=lambda: _peers.trimesh_mesh(trimesh, V, F))
        peers["trimesh"] = dict(
            total=t_e2e,
            filter=t_filt,
            per_pass=t_filt / passes,
            vs="graph",
            diff=distance(Y, ours["graph"]["result"], diag),
            call=f"Trimesh(V, F) + filter_taubin(lamb=0.5, nu=0.53, iterations={passes}) + vertices",
            reuse_note="laplacian_operator given",
        )
    o3d = optional("open3d")
    if o3d is None:
        peers["open3d"] = NOT_INSTALLED
    else:
        log("taubin: open3d")

        def run_o3d(m=None):
            m = _peers.open3d_mesh(o3d, V, F) if m is None else m
            out = m.filter_smooth_taubin(number_of_iterations=STEPS, lambda_filter=LAM, mu=MU)
            return np.asarray(out.vertices)

        def adjacent():
            m = _peers.open3d_mesh(o3d, V, F)
            m.compute_adjacency_list()
            return m

        t_e2e, Y = timed(run_o3d, R)
        t_filt, _ = timed(run_o3d, R, setup=adjacent)
        peers["open3d"] = dict(
            total=t_e2e,
            filter=t_filt,
            per_pass=t_filt / passes,
            vs="inverse_length",
            diff=distance(Y, ours["inverse_length"]["result"], diag),
            call="TriangleMesh(V, F) + filter_smooth_taubin(number_of_iterations=10, lambda_filter=0.5, "
            "mu=-0.53) + vertices",
            reuse_note="adjacency list computed",
        )
    if optional("scipy.sparse") is None:
        peers["scipy.sparse"] = NOT_INSTALLED
    else:
        log("taubin: scipy.sparse")
        t_e2e, Y = timed(lambda: _peers.scipy_taubin(_peers.scipy_operator(n, F), V, design.factors), R)
        W = _peers.scipy_operator(n, F)
        t_filt, _ = timed(lambda: _peers.scipy_taubin(W, V, design.factors), R)
        peers["scipy.sparse"] = dict(
            total=t_e2e,
            filter=t_filt,
            per_pass=t_filt / passes,
            vs="graph",
            diff=distance(Y, ours["graph"]["result"], diag),
            call="W = D^-1 A (csr) from F; Y += s (W @ Y - Y) per pass",
            reuse_note="W built",
        )

    tab = Table(
        f"lambda|mu, {STEPS} steps (lam {LAM}, mu {MU}, {passes} passes) on {ctx.main_mesh}, {n} vertices, "
        f"{pysmooth.get_num_threads()} threads; ratio = peer / pysmooth on the comparable operator "
        "(>1: pysmooth faster)",
        ["implementation", "time", "per pass", "ratio", "max / RMS diff (bbox)"],
        [62, 10, 10, 8, 22],
    )
    labels = {
        "meshlab": 'pysmooth boundary="meshlab"',
        "graph": 'pysmooth boundary="graph"',
        "inverse_length": 'pysmooth weights="inverse_length"',
        "meshlab_1thread": 'pysmooth boundary="meshlab", 1 thread',
    }
    tab.add("END TO END: numpy V, F in -> smoothed numpy points out", "", "", "", "")
    for rule, r in ours.items():
        tab.add(f"  {labels[rule]}", fmt_t(r["total"]), "", "", "")
    for name, p in peers.items():
        if not isinstance(p, dict):
            tab.add(f"  {name}", p, "", "", "")
            continue
        ref = p.get("paired", ours[p["vs"]])  # pymeshlab: pysmooth's calls alternated with its own
        p["ratio_total"] = p["total"] / ref["total"]
        tab.add(f"  {name} (vs {p['vs']})", fmt_t(p["total"]), "", fmt_x(p["ratio_total"]), fmt_d(p["diff"]))
        if name == "pymeshlab":
            tab.add(
                '    (its pysmooth boundary="meshlab", alternated)', fmt_t(p["paired"]["total"]), "", "", ""
            )
            p["ratio_total_1thread"] = p["total"] / ours["meshlab_1thread"]["total"]
            tab.add("  pymeshlab (vs meshlab, 1 thread)", "", "", fmt_x(p["ratio_total_1thread"]), "")
    tab.add("REUSES BUILT OPERATOR (pysmooth: Laplacian built; peers: as noted)", "", "", "", "")
    for rule, r in ours.items():
        tab.add(f"  {labels[rule]}", fmt_t(r["filter"]), fmt_t(r["per_pass"]), "", "")
    for name, p in peers.items():
        if not isinstance(p, dict):
            continue
        p["ratio_pass"] = p["per_pass"] / p.get("paired", ours[p["vs"]])["per_pass"]
        tab.add(
            f"  {name} ({p['reuse_note']}; vs {p['vs']})",
            fmt_t(p["filter"]),
            fmt_t(p["per_pass"]),
            fmt_x(p["ratio_pass"]),
            "",
        )
        if name == "pymeshlab":
            pp = p["paired"]["per_pass"]
            tab.add(
                '    (its pysmooth boundary="meshlab", alternated)', fmt_t(pp * passes), fmt_t(pp), "", ""
            )
            p["ratio_pass_1thread"] = p["per_pass"] / ours["meshlab_1thread"]["per_pass"]
            tab.add(
                "  pymeshlab (mesh already in a MeshSet; vs 1 thread)",
                "",
                "",
                fmt_x(p["ratio_pass_1thread"]),
                "",
            )
    tab.show()
    print(
        "  end to end: pysmooth = Laplacian.from_mesh + filter; pymeshlab = MeshSet + Mesh(V, F) + its filter + "
        "vertex_matrix(); trimesh, Open3D = their mesh from numpy + filter + vertices.\n  pymeshlab's ratios "
        "(default threads) divide by pysmooth calls alternated with pymeshlab's, so that load changes land "
        "on both sides.\n  Open3D's weights "
        "are inverse edge lengths recomputed from the moving vertices (nonlinear); its diff is against "
        "pysmooth's fixed inverse-length operator."
    )
    for r in ours.values():
        r.pop("result")
    res["pysmooth"] = ours
    res["peers"] = peers
    res["meshlab_filter"] = meshlab_filter_rows(ctx, V, F, design)
    return res


def meshlab_filter_rows(ctx, V, F, design):
    """pysmooth's pymeshlab filter against MeshLab's own Taubin, both on a
    MeshSet holding the mesh, everything the call does included: new layer
    (pysmooth's filter / generate_copy_of_current_mesh + Taubin) and in
    place (inplace=True / Taubin on the layer)."""
    pymeshlab = optional("pymeshlab")
    if pymeshlab is None:
        print("\n  pymeshlab filter: pymeshlab not installed")
        return NOT_INSTALLED
    from pysmooth import meshlab as psm

    log("taubin: the pymeshlab filter")
    n, R = len(V), ctx.repeats

    def loaded():
        ms = pymeshlab.MeshSet()
        ms.add_mesh(pymeshlab.Mesh(V, F))
        return ms

    def ours(inplace):
        def run(ms):
            psm.apply_coord_lambda_mu_smoothing(ms, lam=LAM, mu=MU, stepsmoothnum=STEPS, inplace=inplace)
            return ms

        return run

    def theirs(inplace):
        def run(ms):
            if not inplace:
                ms.generate_copy_of_current_mesh()
            ms.apply_coord_taubin_smoothing(lambda_=LAM, mu=MU, stepsmoothnum=STEPS)
            return ms

        return run

    rows = {}
    tab = Table(
        f"pymeshlab filters on a MeshSet holding {ctx.main_mesh} ({n} vertices), {STEPS} lambda|mu steps, "
        "everything included (operator, read, write-back, normals, layer copy); the two calls of a pair "
        "alternate; ratio = MeshLab / pysmooth",
        ["call", "time", "ratio", "max diff (bbox)"],
        [78, 10, 8, 15],
    )
    diag = bbox_diagonal(V)
    for inplace in (False, True):
        (t_o, ms_o), (t_t, ms_t) = timed_pair(ours(inplace), theirs(inplace), R, loaded)
        d = distance(ms_o.current_mesh().vertex_matrix(), ms_t.current_mesh().vertex_matrix(), diag)[0]
        key = "inplace" if inplace else "new_layer"
        rows[key] = dict(pysmooth=t_o, meshlab=t_t, ratio=t_t / t_o, max_diff=d)
        what = "inplace=True" if inplace else "new layer"
        tab.add(f"psm.apply_coord_lambda_mu_smoothing(ms, stepsmoothnum={STEPS}, {what})", fmt_t(t_o), "", "")
        mine = "" if inplace else "generate_copy_of_current_mesh + "
        tab.add(
            f"ms.{mine}apply_coord_taubin_smoothing(stepsmoothnum={STEPS})",
            fmt_t(t_t),
            fmt_x(t_t / t_o),
            f"{d:.1e}",
        )
    tab.show()
    return rows


def _vtk_threads(vtk, n):
    vtk.vtkSMPTools.SetBackend("STDThread")
    vtk.vtkSMPTools.Initialize(n)
    return int(vtk.vtkSMPTools.GetEstimatedNumberOfThreads())


def section_vtk(ctx):
    """Windowed Chebyshev smoothing against VTK's windowed sinc, and PyGSP."""
    vtk = optional("vtk")
    res = {}
    V, F = ctx.meshes.get(ctx.main_mesh)
    n, diag, R = len(V), bbox_diagonal(V), ctx.repeats
    res.update(mesh=ctx.main_mesh, n=n, degree=VTK_DEGREE, pass_band=VTK_PASS_BAND)
    if vtk is None:
        print("\nVTK windowed sinc: not installed")
        res["vtk"] = NOT_INSTALLED
        return res
    log("vtk: measuring VTK's response on a 642-vertex sphere")
    k, fv = _peers.vtk_measured_response(vtk, pysmooth, degree=VTK_DEGREE, pass_band=VTK_PASS_BAND)
    theta_c, fit_err = _peers.fit_nuttall_cutoff(k, fv, VTK_DEGREE)
    c = _peers.nuttall_sinc_coefficients(VTK_DEGREE, theta_c)
    mirror = pysmooth.design.chebyshev(c, kmax=4.0)
    kk = np.linspace(0.0, 2.0, 4001)
    fm = mirror.response(kk)
    ripple = float(max(1e-3, np.abs(fm[kk <= VTK_PASS_BAND] - 1).max()))
    attenuation = 0.01
    above = np.nonzero(np.abs(fm) > attenuation)[0]
    k_stop = float(kk[min(above[-1] + 1, kk.size - 1)])
    info = dict(
        measured_dc_gain=float(fv[0]),
        theta_c=theta_c,
        fit_max_error=fit_err,
        response_at={f"{x:g}": float(mirror.response(x)) for x in (0.1, 0.25, 0.5, 1.0, 1.5)},
        spec=dict(k_pb=VTK_PASS_BAND, ripple=ripple, k_stop=k_stop, attenuation=attenuation),
    )
    res["vtk_response"] = info
    print(
        f"\nVTK vtkWindowedSincPolyDataFilter (NumberOfIterations {VTK_DEGREE}, PassBand {VTK_PASS_BAND}, "
        f"window {vtk.vtkWindowedSincPolyDataFilter().GetWindowFunction()} = Nuttall):"
    )
    print(
        f"  measured on a sphere's eigenvectors: f(0) = {fv[0]:.7f} (not 1); matches a Nuttall-windowed "
        f"sinc in t = 1 - k/2 cut at theta = {theta_c:.5f} rad\n  (max error {fit_err:.1e}); "
        "f(k) at k = 0.1, 0.25, 0.5, 1, 1.5: " + ", ".join(f"{v:.4f}" for v in info["response_at"].values())
    )
    print(
        f"  its spec: |f - 1| <= {ripple:.2e} on [0, {VTK_PASS_BAND}], |f| <= {attenuation} on "
        f"[{k_stop:.3f}, 2]"
    )

    designs = {"mirror (same polynomial, N=20)": mirror}
    try:
        d = pysmooth.lowpass(
            k_pb=VTK_PASS_BAND, k_stop=k_stop, ripple=ripple, attenuation=attenuation, method="minimax"
        )
        designs[f"same spec, minimax N={d.degree}"] = d
    except Exception as exc:
        res["spec_design"] = f"failed: {exc}"

    # VTK with boundary smoothing off fixes boundary vertices: pysmooth boundary="fixed"
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="fixed")
    pd = _peers.vtk_polydata(vtk, V, F)
    res["vtk_polydata_from_numpy"] = timed(lambda: _peers.vtk_polydata(vtk, V, F), R)[0]
    tab = Table(
        f"windowed sinc, degree {VTK_DEGREE}, on {ctx.main_mesh} ({n} vertices; boundary vertices "
        f"fixed); ratio = VTK / pysmooth (>1: pysmooth faster), each pysmooth row alternated with the VTK row above it",
        ["implementation", "threads", "time", "ratio", "max / RMS diff to VTK (bbox)"],
        [66, 7, 10, 8, 28],
    )

    def vtk_e2e():
        f = _peers.vtk_windowed_sinc(
            vtk, _peers.vtk_polydata(vtk, V, F), degree=VTK_DEGREE, pass_band=VTK_PASS_BAND
        )
        f.Update()
        return _peers.vtk_points(f)

    def vtk_reuse():
        f = _peers.vtk_windowed_sinc(vtk, pd, degree=VTK_DEGREE, pass_band=VTK_PASS_BAND)
        f.Update()
        return _peers.vtk_points(f)

    runs = {}
    e2e_rows, reuse_rows = [], []
    for nt in (1, 2):
        log(f"vtk: {nt} thread(s)")
        got = _vtk_threads(vtk, nt)
        for name, d in designs.items():
            # each pysmooth design alternated with a VTK call: load changes land on both sides
            with pysmooth.num_threads(nt):
                (t_v, Yv), (t_p, Yp) = timed_pair(
                    lambda _: vtk_e2e(),
                    lambda _: pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F, boundary="fixed"), V, d),
                    R,
                    lambda: None,
                )
                (t_vr, _), (t_pr, _) = timed_pair(
                    lambda _: vtk_reuse(), lambda _: pysmooth.filter(L, V, d), R, lambda: None
                )
            dm = distance(Yp, Yv, diag)
            runs[f"pysmooth {name} {nt}"] = dict(
                time=t_p,
                vtk=t_v,
                ratio=t_v / t_p,
                time_operator_built=t_pr,
                vtk_polydata_built=t_vr,
                ratio_operator_built=t_vr / t_pr,
                diff=dm,
                degree=d.degree,
                vtk_threads_reported=got,
            )
            e2e_rows.append(
                ("VTK: vtkPolyData from V, F + filter Update + points", str(nt), fmt_t(t_v), "", "")
            )
            e2e_rows.append(
                (f"  pysmooth {name}: from_mesh + filter", str(nt), fmt_t(t_p), fmt_x(t_v / t_p), fmt_d(dm))
            )
            reuse_rows.append(
                ("VTK: polydata built (Update still builds its links)", str(nt), fmt_t(t_vr), "", "")
            )
            reuse_rows.append(
                (f"  pysmooth {name}: reuses built operator", str(nt), fmt_t(t_pr), fmt_x(t_vr / t_pr), "")
            )
    _vtk_threads(vtk, 2)

    pygsp = optional("pygsp")
    if pygsp is None:
        runs["pygsp"] = NOT_INSTALLED
        e2e_rows.append(("PyGSP", "", NOT_INSTALLED, "", ""))
    else:
        log("vtk: PyGSP (Graph build, then Chebyshev filtering)")
        # same filter on the same graph: uniform K = D^-1/2 Lsym D^1/2, so
        # f(K) x = D^-1/2 f(Lsym) D^1/2 x with PyGSP's normalized Laplacian

        def graph():
            A = _peers.adjacency(n, F)
            sq = np.sqrt(np.asarray(A.sum(axis=1)).ravel())
            G = pygsp.graphs.Graph(A, lap_type="normalized")
            G._lmax = 2.0  # the exact bound of a normalized Laplacian; no estimate needed
            return G, sq

        def gsp_filter(G, sq):
            filt = pygsp.filters.Filter(G, lambda x: mirror.response(x))
            Y = filt.filter(V * sq[:, None], method="chebyshev", order=VTK_DEGREE)
            return np.asarray(Y).reshape(n, 3) / sq[:, None]

        t_g, Yg = timed(lambda: gsp_filter(*graph()), max(1, R // 2), warmup=0)
        G, sq = graph()
        t_gr, _ = timed(lambda: gsp_filter(G, sq), max(1, R // 2))
        Lg = pysmooth.Laplacian.from_mesh(V, F)
        t_p, Yp = timed(lambda: pysmooth.filter(pysmooth.Laplacian.from_mesh(V, F), V, mirror), R)
        t_pr, _ = timed(lambda: pysmooth.filter(Lg, V, mirror), R)
        dm = distance(Yg, Yp, diag)
        runs["pygsp"] = dict(
            time=t_g,
            time_graph_built=t_gr,
            pysmooth=t_p,
            pysmooth_operator_built=t_pr,
            ratio=t_g / t_p,
            ratio_operator_built=t_gr / t_pr,
            diff=dm,
        )
        thr = str(pysmooth.get_num_threads())
        e2e_rows.append(
            (f"PyGSP: adjacency + Graph + chebyshev order {VTK_DEGREE}", "default", fmt_t(t_g), "", "")
        )
        e2e_rows.append(
            (
                "pysmooth mirror, boundary=graph: from_mesh + filter",
                thr,
                fmt_t(t_p),
                fmt_x(t_g / t_p),
                fmt_d(dm) + " (to PyGSP)",
            )
        )
        reuse_rows.append(("PyGSP: Graph built", "default", fmt_t(t_gr), "", ""))
        reuse_rows.append(
            (
                "pysmooth mirror, boundary=graph: reuses built operator",
                thr,
                fmt_t(t_pr),
                fmt_x(t_gr / t_pr),
                "",
            )
        )
    tab.add("END TO END: numpy V, F in -> smoothed numpy points out", "", "", "", "")
    for r in e2e_rows:
        tab.add("  " + r[0], *r[1:])
    tab.add("REUSES BUILT OPERATOR / POLYDATA", "", "", "", "")
    for r in reuse_rows:
        tab.add("  " + r[0], *r[1:])
    tab.show()
    print(
        "  mirror: pysmooth.design.chebyshev(Nuttall-windowed sinc coefficients, kmax=4), the polynomial "
        "VTK applies; same spec: pysmooth.lowpass with VTK's measured pass-band ripple and stop band."
    )
    res["runs"] = runs
    return res


def section_analysis(ctx):
    """Operator build, spectrum estimate and denoise on ~1M vertices."""
    V, F = ctx.meshes.get(ctx.main_mesh)
    n, R = len(V), max(1, ctx.repeats // 2)
    res = {"mesh": ctx.main_mesh, "n": n}
    tab = Table(
        f"analysis on {ctx.main_mesh} ({n} vertices, {pysmooth.get_num_threads()} threads)",
        ["step", "time", "per vertex", "passes"],
        [52, 10, 12, 8],
    )
    for label, kw in (
        ("Laplacian.from_mesh (uniform, graph)", {}),
        ('Laplacian.from_mesh (boundary="meshlab")', dict(boundary="meshlab")),
        ("Laplacian.from_mesh (cotangent)", dict(weights="cotangent")),
        ("Laplacian.from_mesh (uniform, reorder=False)", dict(reorder=False)),
    ):
        log(f"analysis: {label}")
        t, _ = timed(lambda: pysmooth.Laplacian.from_mesh(V, F, **kw), ctx.repeats)
        res[label] = t
        tab.add(label, fmt_t(t), f"{t / n * 1e9:.0f} ns", "")
    from pysmooth import denoise, estimate_kmax, spectrum

    L = pysmooth.Laplacian.from_mesh(V, F)
    noisy = V + np.random.default_rng(0).normal(scale=1e-3 * bbox_diagonal(V), size=V.shape)
    # the unit of the analysis rows: one lambda|mu pass on the same operator
    # and the same (n, 3) signal, timed just before each call; the passes
    # are the median over the rounds of the call's time over the pass's in
    # the same round (the machine's speed changes between spells of a few
    # seconds, and lands on both)
    taubin = pysmooth.design.taubin(lam=LAM, mu=MU, steps=STEPS)
    passes = 2 * STEPS
    res["pass"] = []
    rounds = max(3, R)
    for label, call in (
        ("spectrum(L, V) (defaults)", lambda: spectrum(L, V)),
        ("estimate_kmax(L)", lambda: estimate_kmax(L)),
        ("denoise(L, V + noise)", lambda: denoise(L, noisy)),
        ("denoise(L, V + noise, split=False)", lambda: denoise(L, noisy, split=False)),
    ):
        log(f"analysis: {label}")
        try:
            pairs = []
            (_, _), (t, _) = timed_pair(
                lambda _: pysmooth.filter(L, V, taubin), lambda _: call(), rounds, lambda: None,
                warmup=0 if n > 100_000 else 1, settle=0.25, pairs=pairs,
            )  # fmt: skip
            in_passes = statistics.median(tc / (tp / passes) for tp, tc in pairs)
            res[label] = t
            res[label + " passes"] = in_passes
            res["pass"].append(statistics.median(tp / passes for tp, _ in pairs))
            tab.add(label, fmt_t(t), f"{t / n * 1e9:.0f} ns", f"{in_passes:.0f}")
        except Exception as exc:
            res[label] = f"failed: {exc}"
            tab.add(label, "failed", "", "")
            log(f"  failed: {exc!r}")
    tab.show()
    print(
        "  passes: the call's time over one lambda|mu pass of the same operator on V timed just before it "
        f"(0.25 s idle before each), median over {rounds} rounds (the pass, median: "
        f"{', '.join(fmt_t(t) for t in res['pass'])})"
    )
    return res


def section_fft(ctx):
    """FFT against numpy.fft, scipy.fft, pyfftw; B-spline prefilter against ndimage."""
    from pysmooth.grids import fft as pf
    from pysmooth.grids import spline

    rng = np.random.default_rng(0)
    if ctx.quick:
        sizes = [2**10, 2**12, 4099]
    else:
        sizes = [2**e for e in range(10, 21, 2)] + [2**20, 1000003]
        sizes = sorted(set(sizes))
    scipy_fft = optional("scipy.fft")
    pyfftw = optional("pyfftw")
    if pyfftw is not None:
        try:
            import pyfftw.builders  # noqa: F401
        except Exception:
            pyfftw = None
    res = {"fft": [], "spline": []}
    tab = Table(
        f"FFT (complex, float64): {STAT['name']} time of single calls after 0.1 s of warm-up calls each; "
        "ratio = pysmooth / peer (<1: pysmooth faster); "
        "pyfftw 1 thread, FFTW_MEASURE (powers of 2) / FFTW_ESTIMATE (others); 'pyfftw' reuses a built plan, "
        "'/pyfftw+plan' counts the planning once (a single call)",
        [
            "n",
            "pysmooth",
            "numpy.fft",
            "scipy.fft",
            "pyfftw",
            "plan",
            "/numpy",
            "/scipy",
            "/pyfftw",
            "/pyfftw+plan",
        ],
        [9, 10, 10, 10, 10, 10, 7, 7, 8, 12],
    )
    for n in sizes:
        log(f"fft: n = {n}")
        x = rng.standard_normal(n) + 1j * rng.standard_normal(n)
        reps = max(ctx.repeats, min(2000, int(4e6 / n)))  # about 20 ms of calls a size
        warm = 0.02 if ctx.quick else 0.1  # seconds of warm-up calls for each implementation
        row = {"n": n}
        row["pysmooth"], _ = timed(lambda: pf.fft(x), reps, warm_for=warm)
        row["numpy"], _ = timed(lambda: np.fft.fft(x), reps, warm_for=warm)
        row["scipy"] = timed(lambda: scipy_fft.fft(x), reps, warm_for=warm)[0] if scipy_fft else NOT_INSTALLED
        if pyfftw is None:
            row["pyfftw"], row["pyfftw_plan"] = NOT_INSTALLED, None
        else:
            t0 = time.perf_counter()
            effort = "FFTW_MEASURE" if n & (n - 1) == 0 else "FFTW_ESTIMATE"
            plan = pyfftw.builders.fft(x.copy(), planner_effort=effort, threads=1)
            row["pyfftw_plan"] = time.perf_counter() - t0
            row["pyfftw"], _ = timed(lambda: plan(x), reps, warm_for=warm)
        res["fft"].append(row)

        def ratio(key):
            v = row[key]
            return fmt_x(row["pysmooth"] / v) if isinstance(v, float) else "-"

        tab.add(
            str(n),
            fmt_t(row["pysmooth"]),
            fmt_t(row["numpy"]),
            fmt_t(row["scipy"]) if isinstance(row["scipy"], float) else row["scipy"],
            fmt_t(row["pyfftw"]) if isinstance(row["pyfftw"], float) else row["pyfftw"],
            fmt_t(row["pyfftw_plan"]),
            ratio("numpy"),
            ratio("scipy"),
            ratio("pyfftw"),
            fmt_x(row["pysmooth"] / (row["pyfftw"] + row["pyfftw_plan"]))
            if isinstance(row["pyfftw"], float)
            else "-",
        )
    tab.show()

    ndimage = optional("scipy.ndimage")
    tab = Table(
        "periodic cubic B-spline prefilter: ratio = scipy.ndimage / pysmooth (>1: pysmooth faster)",
        ["case", "pysmooth", "ndimage", "ratio", "max diff"],
        [44, 10, 10, 8, 9],
    )
    n1 = 2**16 if ctx.quick else 2**20
    side = 256 if ctx.quick else 1024
    cases = [
        (f"1-D {n1}", rng.standard_normal(n1)),
        (f"2-D {side}x{side}", rng.standard_normal((side, side))),
    ]
    for label, x in cases:
        log(f"spline: {label}")
        for method in ("recursive", "fft"):
            t_p, yp = timed(
                lambda: spline.interpolate(x, degree=3, boundary="periodic", method=method), ctx.repeats
            )
            if ndimage is None:
                tab.add(f"{label} {method}", fmt_t(t_p), NOT_INSTALLED, "", "")
                res["spline"].append(dict(case=label, method=method, pysmooth=t_p, ndimage=NOT_INSTALLED))
                continue
            t_s, ys = timed(lambda: ndimage.spline_filter(x, order=3, mode="grid-wrap"), ctx.repeats)
            err = float(np.abs(yp - ys).max())
            res["spline"].append(
                dict(case=label, method=method, pysmooth=t_p, ndimage=t_s, ratio=t_s / t_p, max_diff=err)
            )
            tab.add(f"{label} {method}", fmt_t(t_p), fmt_t(t_s), fmt_x(t_s / t_p), f"{err:.0e}")
    tab.show()
    return res


def section_bound(ctx):
    """Each kernel's time per pass against its bytes-moved bound."""
    V0, F0 = ctx.meshes.get(ctx.main_mesh)
    n, R = len(V0), ctx.repeats
    bw = ctx.bandwidth
    taub = pysmooth.taubin(lam=LAM, mu=MU, steps=STEPS)
    cheb = pysmooth.window(k_pb=0.1, degree=20, sigma=0.0)
    res = {"mesh": ctx.main_mesh, "n": n, "copy_bandwidth": bw, "rows": []}
    orders = {"as generated": None}
    log("bound: RCM order")
    orders["RCM (scipy)"] = _peers.rcm_order(n, F0)
    orders["random"] = _peers.random_order(n)
    tab = Table(
        f"kernels on {ctx.main_mesh} ({n} vertices, (n, 3) signal): time per pass / bound "
        f"(bound = 8(n+1) + 4 nnz + 2*d*itemsize*n bytes at {bw / 1e9:.1f} GB/s copy bandwidth)",
        [
            "vertex order",
            "reorder",
            "BFS",
            "thr",
            "lambda|mu f64",
            "x bound",
            "Cheb f64",
            "x bound",
            "Cheb f32",
            "x bound",
            "matvec",
            "x bound",
        ],
        [13, 7, 4, 3, 13, 7, 9, 7, 9, 7, 9, 7],
    )
    for oname, order in orders.items():
        V, F = (V0, F0) if order is None else _peers.permute_mesh(V0, F0, order)
        for reorder in (False, "auto"):
            log(f"bound: {oname}, reorder={reorder}")
            L = pysmooth.Laplacian.from_mesh(V, F, reorder=reorder)
            b64 = pass_bound_bytes(n, L.nnz) / bw
            b32 = pass_bound_bytes(n, L.nnz, itemsize=4) / bw
            V32 = V.astype(np.float32)
            for nt in (1, 2):
                with pysmooth.num_threads(nt):
                    tp = timed(lambda: pysmooth.filter(L, V, taub), R)[0] / taub.degree
                    tc = timed(lambda: pysmooth.filter(L, V, cheb), R)[0] / cheb.degree
                    tc32 = timed(lambda: pysmooth.filter(L, V32, cheb, dtype=np.float32), R)[0] / cheb.degree
                    tm = timed(lambda: L.matvec(V), R)[0]
                row = dict(
                    order=oname,
                    reorder=str(reorder),
                    bfs=L.reordered,
                    threads=nt,
                    nnz=L.nnz,
                    bound_f64=b64,
                    bound_f32=b32,
                    product=tp,
                    chebyshev=tc,
                    chebyshev_f32=tc32,
                    matvec=tm,
                )
                res["rows"].append(row)
                tab.add(
                    oname,
                    str(reorder),
                    "yes" if L.reordered else "no",
                    str(nt),
                    fmt_t(tp),
                    f"{tp / b64:.2f}",
                    fmt_t(tc),
                    f"{tc / b64:.2f}",
                    fmt_t(tc32),
                    f"{tc32 / b32:.2f}",
                    fmt_t(tm),
                    f"{tm / b64:.2f}",
                )
    tab.show()
    print(
        "  lambda|mu / Cheb: filter time / degree (one pass); matvec: L.matvec(V), a whole call incl. "
        "the permutation in and out when BFS = yes.\n  Chebyshev degrees also read t_{j-1} and update "
        "an accumulator: their own minimum traffic is above the one-pass bound."
    )
    return res


MEM_CHILD = r"""
import sys, numpy as np
V = np.load(sys.argv[1]); F = np.load(sys.argv[2])
import pysmooth
if sys.argv[3] == "smooth":
    L = pysmooth.Laplacian.from_mesh(V, F)
    Y = pysmooth.filter(L, V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=10))
# VmHWM: this process image's own peak (ru_maxrss would carry over the
# resident set of the parent that spawned it)
with open("/proc/self/status") as f:
    print(next(int(l.split()[1]) for l in f if l.startswith("VmHWM:")))
"""


def peak_memory(V, F):
    """Peak RSS (bytes) of a child that smooths, minus a child that only
    loads the arrays (both import pysmooth)."""
    with tempfile.TemporaryDirectory() as tmp:
        pv, pf = os.path.join(tmp, "V.npy"), os.path.join(tmp, "F.npy")
        np.save(pv, V)
        np.save(pf, F)
        out = {}
        for mode in ("load", "smooth"):
            r = subprocess.run(  # in tmp: "-c" puts the working folder first on sys.path
                [sys.executable, "-c", MEM_CHILD, pv, pf, mode],
                capture_output=True,
                text=True,
                check=True,
                cwd=tmp,
            )
            out[mode] = int(r.stdout.split()[-1]) * 1024  # VmHWM is in kB
    return out["smooth"] - out["load"], out


def section_scaling(ctx):
    """Time per vertex from the bunny to 4M vertices; peak memory on 1M."""
    names = ["bunny"] if ctx.quick else ["bunny", "sphere655k", "bunny1M", "bunny4M"]
    design = pysmooth.taubin(lam=LAM, mu=MU, steps=STEPS)
    res = {"rows": []}
    tab = Table(
        f"scaling: lambda|mu {STEPS} steps, uniform weights, {pysmooth.get_num_threads()} threads; "
        "ns per vertex (per pass for the filter)",
        ["mesh", "vertices", "build", "ns/vert", "filter", "ns/vert/pass", "x bound/pass", "of copy bw"],
        [11, 9, 10, 8, 10, 12, 12, 10],
    )
    for name in names:
        V, F = ctx.meshes.get(name)
        n = len(V)
        log(f"scaling: {name}")
        R = ctx.repeats if n < 2_000_000 else max(1, ctx.repeats // 2)
        tb, L = timed(lambda: pysmooth.Laplacian.from_mesh(V, F), R)
        tf, _ = timed(lambda: pysmooth.filter(L, V, design), R)
        bound = pass_bound_bytes(n, L.nnz) / ctx.bandwidth
        per_pass = tf / design.degree
        res["rows"].append(
            dict(
                mesh=name,
                n=n,
                build=tb,
                filter=tf,
                per_vertex_pass_ns=per_pass / n * 1e9,
                build_ns_per_vertex=tb / n * 1e9,
                x_bound=per_pass / bound,
            )
        )
        tab.add(
            name,
            str(n),
            fmt_t(tb),
            f"{tb / n * 1e9:.0f}",
            fmt_t(tf),
            f"{per_pass / n * 1e9:.2f}",
            f"{per_pass / bound:.2f}",
            f"{bound / per_pass:.0%}",
        )
        if name == "bunny4M":
            ctx.meshes.drop(name)
    tab.show()
    print(
        "  of copy bw: the fraction of the measured copy bandwidth one pass reaches, counting only its "
        "minimal traffic 8(n+1) + 4 nnz + 48 n bytes (= bound / time per pass;\n  the copy is memcpy with "
        "non-temporal stores, the kernels' ordinary stores also read each output line: 100 % is out of reach)"
    )
    pv = [r["per_vertex_pass_ns"] for r in res["rows"]]
    if len(pv) > 1:
        print(f"  filter time per vertex and pass: max / min = {max(pv) / min(pv):.2f} over the meshes")
    mname = ctx.main_mesh
    V, F = ctx.meshes.get(mname)
    log(f"scaling: peak memory on {mname} (child processes)")
    try:
        extra, raw = peak_memory(V, F)
        own = V.nbytes + F.nbytes
        res["memory"] = dict(
            mesh=mname, n=len(V), mesh_arrays=own, extra_peak=extra, raw=raw, multiple=extra / own
        )
        print(
            f"  peak memory of smoothing {mname} ({len(V)} vertices, build + {STEPS} steps): "
            f"{extra / 2**20:.0f} MiB above a child that only loads the arrays = "
            f"{extra / own:.2f}x the mesh's own arrays ({own / 2**20:.0f} MiB: V float64 + F int32)"
        )
    except Exception as exc:
        res["memory"] = f"failed: {exc}"
        print(f"  peak memory: failed ({exc})")
    return res


# ---------------------------------------------------------------- main
class Context:
    pass


def run_section_child(name, args):
    """One section in a fresh interpreter (its tables go straight to our
    stdout); returns what it recorded, or a failure note."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "section.json")
        cmd = [sys.executable, os.path.abspath(__file__), "--child", "--only", name, "--json", out]
        if args.quick:
            cmd.append("--quick")
        if args.repeats:
            cmd += ["--repeats", str(args.repeats)]
        if args.best:
            cmd.append("--best")
        sys.stdout.flush()
        proc = subprocess.run(cmd)
        try:
            with open(out) as fh:
                recorded = json.load(fh)["sections"].get(name)
        except (OSError, ValueError, KeyError):
            recorded = None
        if proc.returncode != 0 or recorded is None:
            print(f"\n{name}: failed (child process exit code {proc.returncode}); see stderr")
            return recorded if recorded is not None else f"failed: child exit code {proc.returncode}"
        return recorded


def _get(d, *keys):
    """d[k0][k1]... or None where a section did not run or failed."""
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def _num(d, *keys):
    """_get as a number: None for a peer "not installed", a failed step's
    message or a missing entry."""
    v = _get(d, *keys)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def _ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def print_goals(sections):
    """One table of the figures the performance goals are stated in, read
    from the sections' results ("n/a" where a section did not run or failed,
    or a peer is not installed)."""
    rows = []

    def row(label, value, goal, met, unit="x"):
        if value is None:
            rows.append((label, "n/a", goal, ""))
            return
        shown = f"{value:.2f}x" if unit == "x" else f"{value:.0f}{unit}"
        rows.append(
            (label, shown, goal, "" if met is None or not judged else ("yes" if met(value) else "no"))
        )

    taubin, vtk, an, sc = (sections.get(k) for k in ("taubin", "vtk", "analysis", "scaling"))
    meshes = {m for m in (_get(taubin, "mesh"), _get(vtk, "mesh"), _get(an, "mesh")) if m}
    judged = meshes <= {GOAL_MESH}  # the goals are stated for that mesh
    pml = ("peers", "pymeshlab")
    e2e = _ratio(_num(taubin, *pml, "total"), _num(taubin, *pml, "paired", "total"))
    row("lambda|mu 10 steps from arrays, pymeshlab / pysmooth", e2e, ">= 25x", lambda v: v >= 25)
    reuse = _ratio(_num(taubin, *pml, "per_pass"), _num(taubin, *pml, "paired", "per_pass"))
    row("  the same, both reusing built state (labelled reuse)", reuse, "", None)
    for nt in (1, 2):
        r = _num(vtk, "runs", f"pysmooth mirror (same polynomial, N=20) {nt}", "ratio")
        row(
            f"window N=20 from arrays, VTK / pysmooth, {nt} thread{'s' * (nt > 1)}",
            r,
            ">= 3x",
            lambda v: v >= 3,
        )
    r = _num(taubin, "meshlab_filter", "new_layer", "ratio")
    row("pymeshlab filter (new layer) vs copy layer + Taubin", r, ">= 4x", lambda v: v >= 4)
    for label, goal in (
        ("estimate_kmax(L)", 30),
        ("spectrum(L, V) (defaults)", 60),
        ("denoise(L, V + noise)", 300),
        ("denoise(L, V + noise, split=False)", 300),
    ):
        v = _num(an, label + " passes")
        row(f"{label}, lambda|mu passes", v, f"<= {goal}", lambda v, g=goal: v <= g, unit="")
    b = _num(an, "Laplacian.from_mesh (uniform, graph)")
    row(
        "operator build (uniform), ms", None if b is None else 1e3 * b, "<= 60", lambda v: v <= 60, unit=" ms"
    )
    rows_sc = _get(sc, "rows")
    pv = [
        x
        for x in (_num(r, "per_vertex_pass_ns") for r in (rows_sc if isinstance(rows_sc, list) else []))
        if x
    ]
    row(
        "filter time per vertex and pass, max / min over sizes",
        max(pv) / min(pv) if pv else None,
        "<= 1.3x",
        lambda v: v <= 1.3,
    )
    row(
        "peak memory of smoothing, x the mesh arrays (uniform)",
        _num(sc, "memory", "multiple"),
        "<= 3x",
        lambda v: v <= 3,
    )
    fft = _get(sections.get("fft"), "fft")
    ratios = [_ratio(_num(r, "pysmooth"), _num(r, "pyfftw")) for r in (fft if isinstance(fft, list) else [])]
    ratios = [x for x in ratios if x is not None]
    row(
        "FFT, pysmooth / pyfftw (1 thread, plan reused), worst size",
        max(ratios) if ratios else None,
        "~1x",
        lambda v: v <= 1.2,
    )
    width = max(len(r[0]) for r in rows)
    on = ", ".join(sorted(meshes)) or "-"
    print(f'\nthe performance goals (benchmarks/README.md, "goals"), from this run on {on}')
    if not judged:
        print(f"  (the goals are stated for {GOAL_MESH}: not judged here)")
    print(f"  {'figure':{width}s} {'measured':>10s} {'goal':>8s} {'met':>4s}")
    print("  " + "-" * (width + 25))
    for label, value, goal, met in rows:
        print(f"  {label:{width}s} {value:>10s} {goal:>8s} {met:>4s}")
    print("  cotangent weights' peak memory: python benchmarks/bench_memory.py")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="bunny only, tiny FFTs, 2 repeats (CI smoke test)")
    ap.add_argument("--repeats", type=int, default=None, help="timed repeats per case (default 5, quick 2)")
    ap.add_argument("--json", default=os.path.join(HERE, "results.json"), help="where to write the results")
    ap.add_argument("--only", default=None, help=f"comma-separated sections of {','.join(SECTIONS)}")
    ap.add_argument(
        "--same-process",
        action="store_true",
        help="run every section in this process (default: each section in a fresh "
        "child process, so that no peer's thread pool or allocator state from "
        "one section affects the next)",
    )
    ap.add_argument(
        "--best",
        action="store_true",
        help="report the best (minimum) of the repeats instead of the median: "
        "steadier on a machine loaded by other work",
    )
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.best:
        STAT.update(name="best", fn=min)
    only = SECTIONS if not args.only else tuple(s.strip() for s in args.only.split(","))
    bad = [s for s in only if s not in SECTIONS]
    if bad:
        ap.error(f"unknown section(s) {bad}; choose from {SECTIONS}")

    ctx = Context()
    ctx.quick = args.quick
    ctx.repeats = args.repeats or (2 if args.quick else 5)
    ctx.meshes = Meshes()
    ctx.main_mesh = "bunny" if args.quick else "bunny1M"
    log("copy bandwidth")
    ctx.bandwidth = copy_bandwidth(1 << 26 if args.quick else 1 << 30, 3 if args.quick else 5)
    ctx.first_touch = first_touch_rate(1 << 26 if args.quick else 1 << 28, 4)

    peers = {}
    for name in ("pymeshlab", "trimesh", "open3d", "vtk", "pygsp", "pyfftw", "scipy"):
        mod = optional(name)
        peers[name] = NOT_INSTALLED if mod is None else str(version(mod))
    results = dict(
        machine=dict(
            platform=platform.platform(),
            python=platform.python_version(),
            cpus=os.cpu_count(),
            numpy=np.__version__,
            pysmooth=pysmooth.__version__,
            threads=pysmooth.get_num_threads(),
            copy_bandwidth=ctx.bandwidth,
            first_touch=ctx.first_touch,
        ),
        quick=args.quick,
        repeats=ctx.repeats,
        statistic=STAT["name"],
        peers=peers,
        sections={},
    )
    if not args.child:
        print(
            f"pysmooth {pysmooth.__version__} benchmark{' (--quick)' if args.quick else ''}: "
            f"{os.cpu_count()} cpus, {pysmooth.get_num_threads()} kernel threads, {STAT['name']} of "
            f"{ctx.repeats} repeats after a warm-up"
            f"{'' if args.same_process or len(only) == 1 else ', each section in its own process'}"
        )
        print(f"copy bandwidth (numpy copy, read + write counted): {ctx.bandwidth / 1e9:.2f} GB/s")
        print(
            f"writing fresh memory (page faults): {ctx.first_touch[0] / 1e9:.2f} GB/s the first time, "
            f"{ctx.first_touch[1] / 1e9:.2f} GB/s later; every call that allocates pays it, "
            "pysmooth's and the peers'"
        )
        print("peers: " + ", ".join(f"{k} {v}" for k, v in peers.items()))
    elif only[0] in ("bound", "scaling"):  # they divide by the bandwidth this process measured
        print(f"\n[{only[0]}: copy bandwidth measured in this process {ctx.bandwidth / 1e9:.2f} GB/s]")

    def save():
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=1, default=float)

    funcs = dict(
        taubin=section_taubin,
        vtk=section_vtk,
        analysis=section_analysis,
        fft=section_fft,
        bound=section_bound,
        scaling=section_scaling,
    )
    if not args.same_process and not args.child and len(only) > 1:
        for name in only:
            log(f"section {name} (child process)")
            results["sections"][name] = run_section_child(name, args)
            save()
        print_goals(results["sections"])
        print(f"\nresults written to {args.json}")
        return 0
    for name in only:
        if name in ("taubin", "vtk", "scaling") and optional("pymeshlab") is None and name != "fft":
            results["sections"][name] = "pymeshlab not installed: no meshes"
            print(f"\n{name}: skipped, pymeshlab (which builds the meshes) is not installed")
            continue
        log(f"section {name}")
        t0 = time.perf_counter()
        try:
            results["sections"][name] = funcs[name](ctx)
        except Exception as exc:
            traceback.print_exc(file=sys.stderr)
            results["sections"][name] = f"failed: {exc!r}"
            print(f"\n{name}: failed ({exc!r}); see stderr")
        log(f"section {name} done in {time.perf_counter() - t0:.1f} s")
        save()
    save()
    if not args.child:
        print_goals(results["sections"])
        print(f"\nresults written to {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
