"""The pysmooth command line (``pysmooth ...`` or ``python -m pysmooth ...``).

Commands: ``demo`` (the main job), ``smooth`` (filter a mesh file),
``design`` (print and plot a transfer function), ``compare`` (the report
against MeshLab's own smoothing filters), plus the commands that
``pysmooth.cli_spline`` and ``pysmooth.cli_spectrum`` register when they are
installed.  Errors print one line ``pysmooth: error: ...`` on stderr and exit
with status 1 (2 for a bad command line); output files are written
atomically and an input file is never overwritten without ``--force``.
"""
import argparse
import importlib
import os
import sys
import warnings

# modules that add sub-commands through register(subparsers), when present
PLUGINS = ("pysmooth.cli_spline", "pysmooth.cli_spectrum")

FILTERS = ("taubin", "schedule", "window")
SIGNALS = {"coord": "coord", "color": "color", "quality": "scalar"}


class UsageError(Exception):
    """A bad command line (exit status 2)."""


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage dump), exit status 2."""

    def error(self, message):
        raise UsageError(f"{message} (see {self.prog} --help)")


# ------------------------------------------------------------------ helpers
def _number_list(text):
    try:
        return [float(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}")


def _sigma(text):
    if text == "auto":
        return "auto"
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number or 'auto', got {text!r}")


def _progress_bar(args, desc):
    """A progress(done, total) callable drawing a tqdm bar on stderr, or None
    (with --quiet, or when stderr is not a terminal)."""
    if getattr(args, "quiet", False) or not sys.stderr.isatty():
        return None, lambda: None
    from tqdm import tqdm

    bar = tqdm(total=None, desc=desc, unit="matvec", leave=False, file=sys.stderr)

    def progress(done, total):
        if bar.total != total:
            bar.total = total
        bar.n = done
        bar.refresh()
        return True

    return progress, bar.close


def _info(args, text):
    if not getattr(args, "quiet", False):
        print(text, file=sys.stderr)


def _add_design_options(p, *, default_filter="taubin"):
    g = p.add_argument_group("filter design")
    g.add_argument("--filter", choices=FILTERS, default=default_filter,
                   help="taubin: lambda|mu pairs; schedule: staged lambda|mu at one k_pb "
                        "(--lams); window: windowed Chebyshev design (default: %(default)s)")
    g.add_argument("--lam", type=float, default=None, help="lambda > 0 (taubin; default 0.5)")
    g.add_argument("--mu", type=float, default=None, help="mu < 0 (taubin; default -0.53 unless --k-pb)")
    g.add_argument("--k-pb", type=float, default=None,
                   help="pass-band frequency (window: default 0.1; taubin: with --lam sets mu)")
    g.add_argument("--steps", type=int, default=10, help="lambda|mu pairs per stage (default 10)")
    g.add_argument("--lams", type=_number_list, default=None,
                   help="schedule: comma-separated increasing lambdas, e.g. 0.5,0.6,0.66")
    g.add_argument("--degree", type=int, default=20, help="window: Chebyshev order N (default 20)")
    g.add_argument("--window", default="hamming",
                   choices=("rectangular", "hanning", "hamming", "blackman"),
                   help="window: taper (default hamming)")
    g.add_argument("--sigma", type=_sigma, default="auto",
                   help="window: cut-off shift in radians or 'auto' (f(k_pb) = 1; default)")
    g.add_argument("--power", type=int, default=1, help="window: apply the design M times")
    g.add_argument("--interval", choices=("spectrum", "paper"), default="spectrum",
                   help="window: [0, kmax] (default) or the paper's T_n(1 - k/2)")


def _lam_mu(args):
    """Resolve --lam / --mu / --k-pb for the taubin filter."""
    lam, mu, k_pb = args.lam, args.mu, args.k_pb
    if k_pb is None:
        lam = 0.5 if lam is None else lam
        mu = -0.53 if mu is None else mu
    elif lam is None and mu is None:
        lam = 0.5
    from .design import lam_mu as resolve

    return resolve(lam=lam, mu=mu, k_pb=k_pb)


def _make_design(args, kmax=2.0):
    from . import design

    if args.filter == "taubin":
        lam, mu, _ = _lam_mu(args)
        return design.taubin(lam=lam, mu=mu, steps=args.steps, kmax=kmax)
    if args.filter == "schedule":
        if not args.lams:
            raise ValueError("--filter schedule needs --lams, e.g. --lams 0.5,0.6,0.66")
        return design.taubin_schedule(k_pb=0.1 if args.k_pb is None else args.k_pb, lams=args.lams,
                                      steps=args.steps, kmax=kmax)
    return design.window(k_pb=0.1 if args.k_pb is None else args.k_pb, degree=args.degree,
                         window=args.window, sigma=args.sigma, power=args.power,
                         interval=args.interval, kmax=kmax)


# ------------------------------------------------------------------ demo
def _demo(args):
    from .demo import run

    return run(args.mesh, lam=args.lam, mu=args.mu, steps=args.steps)


# ------------------------------------------------------------------ smooth
def _smooth(args):
    from . import meshlab as psm
    from .meshes import check_output_path, load_meshset, sample_mesh_path, save_mesh_atomic

    if len(args.paths) > 2:
        raise UsageError("smooth takes IN OUT, or just OUT to smooth pymeshlab's bunny")
    if len(args.paths) == 2:
        src, dst = args.paths
    else:
        src, dst = None, args.paths[0]
        if os.path.exists(dst) and not args.force:
            raise ValueError(f"{dst} exists and only one path was given (it would be replaced by the "
                             "smoothed bunny); give IN OUT, or --force")
    src = src or sample_mesh_path("bunny.obj")
    out = check_output_path(dst, inputs=[src], force=args.force)
    if args.selected and args.fixed_selected:
        raise ValueError("--selected (smooth only the selection) and --fixed-selected (keep the "
                         "selection fixed) exclude each other")
    if args.boundary is None:
        args.boundary = "meshlab" if args.filter == "taubin" and args.weights == "uniform" else "graph"
    signal = SIGNALS[args.signal]
    if args.filter != "window":
        _make_design(args)  # fail on bad parameters before reading the mesh

    ms = load_meshset(src)
    mesh = ms.current_mesh()
    if args.select is not None:
        import pymeshlab

        try:
            ms.compute_selection_by_condition_per_vertex(condselect=args.select)
        except pymeshlab.PyMeshLabException as exc:
            raise ValueError(f"--select {args.select!r}: {exc}") from exc
        mesh = ms.current_mesh()
    fixed = None
    if args.fixed_selected:
        fixed = mesh.vertex_selection_array().astype(bool)
    progress, close = _progress_bar(args, "smoothing")
    common = dict(weights=args.weights, boundary=args.boundary, selected=args.selected,
                  fixed=fixed, inplace=True, progress=progress)
    try:
        if args.filter == "taubin":
            lam, mu, _ = _lam_mu(args)
            info = getattr(psm, {"coord": "apply_coord_lambda_mu_smoothing",
                                 "color": "apply_color_lambda_mu_smoothing_per_vertex",
                                 "scalar": "apply_scalar_lambda_mu_smoothing_per_vertex"}[signal])(
                ms, lam=lam, mu=mu, stepsmoothnum=args.steps, **common)
        elif args.filter == "window":
            info = getattr(psm, {"coord": "apply_coord_chebyshev_smoothing",
                                 "color": "apply_color_chebyshev_smoothing_per_vertex",
                                 "scalar": "apply_scalar_chebyshev_smoothing_per_vertex"}[signal])(
                ms, k_pb=0.1 if args.k_pb is None else args.k_pb, degree=args.degree,
                window=args.window, sigma=args.sigma, power=args.power, interval=args.interval,
                **common)
        else:
            info = psm.apply_design(ms, _make_design(args), signal, **common)
    finally:
        close()
    save_mesh_atomic(ms, out)
    d = info["design"]
    k_pb = "" if info["k_pb"] is None else f", k_pb={info['k_pb']:.4g}"
    _info(args, f"{os.path.basename(src)} -> {dst}: {d.name} ({d.degree} mat-vecs{k_pb}), "
                f"{mesh.vertex_number()} vertices, boundary={args.boundary}, weights={args.weights}")
    return 0


# ------------------------------------------------------------------ design
def design_summary(d, k_sb=None):
    """Key numbers of a design: degree, k_pb, f at a few frequencies, the
    worst pass-band deviation and the stop-band attenuation on
    [k_sb, kmax] (k_sb defaults to 2 k_pb)."""
    import numpy as np

    kmax = float(getattr(d, "kmax", 2.0))
    k_pb = getattr(d, "k_pb", None)
    out = {"name": getattr(d, "name", repr(d)), "degree": int(d.degree), "kmax": kmax,
           "k_pb": None if k_pb is None else float(k_pb)}
    grid = [0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 1.5, 2.0]
    if k_pb is not None:
        grid = sorted(set(grid + [float(k_pb), min(2 * float(k_pb), kmax)]))
    out["response"] = {f"{k:g}": float(d.response(k)) for k in grid}
    if k_pb is not None:
        k_sb = min(2 * k_pb, kmax) if k_sb is None else k_sb
        kp = np.linspace(0, k_pb, 501)
        ks = np.linspace(k_sb, kmax, 2001)
        out["k_sb"] = float(k_sb)
        out["passband_max_deviation"] = float(np.max(np.abs(d.response(kp) - 1.0)))
        att = float(np.max(np.abs(d.response(ks))))
        out["stopband_max_abs"] = att
        out["stopband_attenuation_db"] = float(-20 * np.log10(att)) if att > 0 else float("inf")
    return out


def plot_designs(designs, path, *, kmax=2.0, db=False, title=None, marks=()):
    """Plot transfer functions over [0, kmax] to a PNG (atomically)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from .meshes import savefig_atomic

    k = np.linspace(0, kmax, 1001)
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    for label, d, style in designs:
        f = d.response(k)
        ax.plot(k, 20 * np.log10(np.maximum(np.abs(f), 1e-12)) if db else f, label=label, **style)
    for x, text in marks:
        ax.axvline(x, color="0.5", lw=0.8, ls=":")
        ax.annotate(text, (x, ax.get_ylim()[1]), xytext=(3, -12), textcoords="offset points",
                    fontsize=8, color="0.35")
    ax.set_xlim(0, kmax)
    if not db:
        ax.axhline(0, color="0.7", lw=0.6)
        ax.set_ylim(-0.3, 1.15)
    ax.set_xlabel("k (eigenvalue of the Laplacian K)")
    ax.set_ylabel("|f(k)| [dB]" if db else "f(k)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    savefig_atomic(fig, path)
    plt.close(fig)
    return path


def _design(args):
    import json
    import math

    d = _make_design(args)
    s = design_summary(d, k_sb=args.k_sb)
    if args.plot:
        from .meshes import check_output_path

        check_output_path(args.plot, formats=("png", "svg", "pdf"), force=True)
    if args.json:
        print(json.dumps(s, indent=2))
    else:
        print(f"design   {s['name']}")
        print(f"degree   {s['degree']} mat-vecs")
        print(f"interval [0, {s['kmax']:g}]")
        if s["k_pb"] is not None:
            print(f"k_pb     {s['k_pb']:.6g}")
            print(f"pass band [0, k_pb]: max |f - 1| = {s['passband_max_deviation']:.3e}")
            att = s["stopband_attenuation_db"]
            print(f"stop band [{s['k_sb']:.4g}, {s['kmax']:g}]: max |f| = {s['stopband_max_abs']:.3e}"
                  f" ({att:.1f} dB)" if math.isfinite(att) else " (exact zero)")
        print("   k       f(k)")
        for k, v in s["response"].items():
            print(f"{float(k):6.4g}  {v:+.6e}")
    if args.plot:
        marks = [] if s["k_pb"] is None else [(s["k_pb"], "k_pb")]
        plot_designs([(s["name"], d, {"lw": 1.6})], args.plot, kmax=max(2.0, min(s["kmax"], 4.0)),
                     db=args.db, title="transfer function", marks=marks)
        if not args.json:
            print(f"plot     {args.plot}")
    return 0


# ------------------------------------------------------------------ compare
def _compare(args):
    from .report import run_compare

    return run_compare(args)


# ------------------------------------------------------------------ parser
def build_parser():
    parser = _Parser(prog="pysmooth", description=__doc__.split("\n\n")[0],
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    demo = sub.add_parser("demo", help="smooth a mesh (default: pymeshlab's bunny) with pysmooth "
                                       "and MeshLab's Taubin filter and compare")
    demo.add_argument("mesh", nargs="?", help="mesh file (default: the bunny shipped with pymeshlab)")
    demo.add_argument("--lam", type=float, default=0.5)
    demo.add_argument("--mu", type=float, default=-0.53)
    demo.add_argument("--steps", type=int, default=10)
    demo.set_defaults(func=_demo)

    sm = sub.add_parser("smooth", help="smooth a mesh file and write the result",
                        description="Smooth IN (default: pymeshlab's bunny) and write OUT. "
                                    "The input is never overwritten without --force.")
    sm.add_argument("paths", nargs="+", metavar="IN OUT",
                    help="input and output mesh files (with one path: the output; input is the bunny)")
    _add_design_options(sm)
    g = sm.add_argument_group("operator and signal")
    g.add_argument("--signal", choices=tuple(SIGNALS), default="coord",
                   help="what to smooth: coordinates, per-vertex colour or quality (default coord)")
    g.add_argument("--weights", choices=("uniform", "cotangent", "inverse_length"), default="uniform")
    g.add_argument("--boundary", choices=("graph", "fixed", "meshlab"), default=None,
                   help="boundary rule (default: meshlab for taubin with uniform weights, else graph)")
    g.add_argument("--select", metavar="EXPR", default=None,
                   help="select vertices by a MeshLab condition first, e.g. 'y > 0'")
    g.add_argument("--selected", action="store_true", help="smooth only the selected vertices")
    g.add_argument("--fixed-selected", action="store_true", help="keep the selected vertices fixed")
    sm.add_argument("--force", action="store_true", help="allow overwriting the input file")
    sm.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")
    sm.set_defaults(func=_smooth)

    de = sub.add_parser("design", help="print a filter design's key numbers and plot its transfer function")
    _add_design_options(de)
    de.add_argument("--k-sb", type=float, default=None, help="start of the stop band (default 2 k_pb)")
    de.add_argument("--plot", metavar="PNG", default=None, help="write the transfer function plot here")
    de.add_argument("--db", action="store_true", help="plot |f| in dB")
    de.add_argument("--json", action="store_true", help="print the numbers as JSON")
    de.set_defaults(func=_design)

    co = sub.add_parser("compare", help="compare pysmooth with MeshLab's smoothing filters and write "
                                        "an HTML report",
                        description="Run MeshLab's Taubin, Laplacian, HC Laplacian and two-step "
                                    "smoothing and pysmooth's designs on each mesh and write "
                                    "DIR/report.html, PNG plots, results.csv and results.json.")
    co.add_argument("meshes", nargs="*", metavar="IN", help="mesh files (default: pymeshlab's bunny)")
    co.add_argument("--out", required=True, metavar="DIR", help="output directory (created if missing)")
    co.add_argument("--noise", type=float, default=0.0,
                    help="add Gaussian noise of this std. dev. (fraction of the bounding-box diagonal) "
                         "first, and measure errors against the clean mesh (e.g. 0.002)")
    co.add_argument("--seed", type=int, default=0, help="noise seed (default 0)")
    co.add_argument("--lam", type=float, default=0.5, help="Taubin lambda (default 0.5)")
    co.add_argument("--mu", type=float, default=-0.53, help="Taubin mu (default -0.53)")
    co.add_argument("--steps", type=int, default=10,
                    help="Taubin steps; the mat-vec budget is 2 x steps (default 10)")
    co.add_argument("--render-faces", type=int, default=6000,
                    help="decimate to about this many faces for the pictures only (default 6000)")
    co.add_argument("--no-render", action="store_true", help="skip the rendered pictures")
    co.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    co.set_defaults(func=_compare)

    for name in PLUGINS:
        try:
            module = importlib.import_module(name)
        except ImportError as exc:
            if getattr(exc, "name", None) == name:
                continue  # not installed yet
            raise
        module.register(sub)
    return parser


def _warning_line(message, category, filename, lineno, file=None, line=None):
    print(f"pysmooth: warning: {' '.join(str(message).split())}", file=sys.stderr)


def main(argv=None):
    from .meshes import one_line

    warnings.showwarning = _warning_line
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if not getattr(args, "func", None):
            parser.print_help()
            return 2
        return args.func(args) or 0
    except UsageError as exc:
        print(f"pysmooth: error: {one_line(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pysmooth: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # every failure is one line and a non-zero exit
        if os.environ.get("PYSMOOTH_TRACEBACK"):
            raise
        print(f"pysmooth: error: {one_line(exc)}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
