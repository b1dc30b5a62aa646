"""``pysmooth compare``: run MeshLab's smoothing filters and pysmooth's
designs on the same meshes and write the HTML report."""

import os
import sys


def run(args):
    """``pysmooth compare``: the report against MeshLab's smoothing filters."""
    from ..files import check_output_dir
    from ..report import compare, text_table

    check_output_dir(args.out, create=False)  # before the work; the report makes it
    quiet = getattr(args, "quiet", False)

    def log(s):
        if not quiet:
            print(s, file=sys.stderr, flush=True)

    rows = compare(
        list(args.meshes),
        args.out,
        noise=args.noise,
        seed=args.seed,
        lam=args.lam,
        mu=args.mu,
        steps=args.steps,
        render=not args.no_render,
        render_faces=args.render_faces,
        log=log,
    )
    if not quiet:
        print(text_table(rows))
        print(f"report: {os.path.join(args.out, 'report.html')}")
    return 0


def register(subparsers):
    """Add ``pysmooth compare``."""
    sub = subparsers
    co = sub.add_parser(
        "compare",
        help="compare pysmooth with MeshLab's smoothing filters and write an HTML report",
        description="Run MeshLab's Taubin, Laplacian, HC Laplacian and two-step "
        "smoothing and pysmooth's designs on each mesh and write "
        "DIR/report.html, PNG plots, results.csv and results.json.",
    )
    co.add_argument("meshes", nargs="*", metavar="IN", help="mesh files (default: pymeshlab's bunny)")
    co.add_argument("--out", required=True, metavar="DIR", help="output directory (created if missing)")
    co.add_argument(
        "--noise",
        type=float,
        default=0.0,
        help="add Gaussian noise of this std. dev. (fraction of the bounding-box diagonal) "
        "first, and measure errors against the clean mesh (e.g. 0.002)",
    )
    co.add_argument("--seed", type=int, default=0, help="noise seed (default 0)")
    co.add_argument("--lam", type=float, default=0.5, help="Taubin lambda (default 0.5)")
    co.add_argument("--mu", type=float, default=-0.53, help="Taubin mu (default -0.53)")
    co.add_argument(
        "--steps", type=int, default=10, help="Taubin steps; the mat-vec budget is 2 x steps (default 10)"
    )
    co.add_argument(
        "--render-faces",
        type=int,
        default=6000,
        help="decimate to about this many faces for the displacement pictures and the 3D view "
        "(shaded pictures use the full mesh; default 6000)",
    )
    co.add_argument("--no-render", action="store_true", help="skip the rendered pictures")
    co.add_argument("-q", "--quiet", action="store_true", help="no progress output")
    co.set_defaults(func=run)
