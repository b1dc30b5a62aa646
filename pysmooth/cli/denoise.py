"""``pysmooth denoise``: parameter-free spectral Wiener denoising of a mesh
file's coordinates."""

import os

from .options import FEATURES_HELP, Stages, feature_angle


def run(args):
    """``pysmooth denoise``."""
    from ..analysis import bbox_diagonal, denoise
    from ..files import check_output_path, load_mesh, save_mesh_like
    from ..operator import Laplacian

    if args.noise is not None and args.noise < 0:
        raise ValueError("--noise must be >= 0")
    if args.features is not None and args.weights != "uniform":
        raise ValueError(f"--features is the uniform crease rule: use --weights uniform, not {args.weights}")
    if os.path.exists(args.output) and os.path.samefile(args.output, args.mesh) and not args.force:
        raise ValueError(f"refusing to overwrite the input {args.mesh} (use --force)")
    check_output_path(args.output, inputs=[args.mesh], force=args.force)  # before any work
    with Stages(args, "denoise", ("load", "build", "denoise", "save")) as stages:
        with stages.stage("load"):
            ms, V, F = load_mesh(args.mesh)
        with stages.stage("build"):
            L = Laplacian.from_mesh(V, F, weights=args.weights, features=args.features)
        noise = None
        if args.noise is not None:
            noise = args.noise * bbox_diagonal(V) if args.relative else args.noise
        with stages.stage("denoise"):
            Y, sigma = denoise(L, V, noise=noise)
        with stages.stage("save"):
            save_mesh_like(ms, Y, args.output, force=args.force, source=args.mesh)
    diag = bbox_diagonal(V)
    print(
        f"noise level {'estimated' if noise is None else 'given'}: {sigma:.6g} "
        f"({100 * sigma / diag:.4g} % of the bounding-box diagonal); wrote {args.output}"
    )
    return 0


def register(subparsers):
    """Add ``pysmooth denoise``."""
    dn = subparsers.add_parser("denoise", help="parameter-free spectral Wiener denoising")
    dn.add_argument("mesh", help="input mesh file")
    dn.add_argument("output", help="output mesh file (written atomically)")
    dn.add_argument(
        "--noise", type=float, default=None, help="known noise standard deviation (default: estimated)"
    )
    dn.add_argument(
        "--relative", action="store_true", help="--noise is a fraction of the bounding-box diagonal"
    )
    dn.add_argument("--weights", choices=("uniform", "cotangent"), default="uniform")
    dn.add_argument("--features", type=feature_angle, default=None, metavar="ANGLE", help=FEATURES_HELP)
    dn.add_argument("--force", action="store_true", help="allow overwriting the input")
    dn.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    dn.set_defaults(func=run)
