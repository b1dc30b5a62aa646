"""``pysmooth denoise``: parameter-free spectral Wiener denoising of a mesh
file's coordinates."""

import argparse
import os

from .options import FEATURES_HELP, Stages, add_encoding_options, feature_angle


def run(args):
    """``pysmooth denoise``."""
    from .. import files
    from ..analysis import bbox_diagonal, denoise
    from ..operator import Laplacian

    if args.noise is not None and args.noise < 0:
        raise ValueError("--noise must be >= 0")
    if args.features is not None and args.weights != "uniform":
        raise ValueError(f"--features is the uniform crease rule: use --weights uniform, not {args.weights}")
    if os.path.exists(args.output) and os.path.samefile(args.output, args.mesh) and not args.force:
        raise ValueError(f"refusing to overwrite the input {args.mesh} (use --force)")
    out = files.check_output_path(args.output, inputs=[args.mesh], force=args.force)  # before any work
    encoding = files.output_encoding(out, args.mesh, args.encoding)
    with Stages(args, "denoise", ("load", "build", "denoise", "save")) as stages:
        with stages.stage("load"):
            source = files.read_meshio(args.mesh) if files.reads_with_meshio(args.mesh) else None
            volume = source is not None and files.mesh_kind(source, args.mesh) == "volume"
            if volume:
                _check_volume(args, out)
                V = files.coordinates(source)
            elif source is not None:
                V, F = files.surface_arrays(source)
                ms = files.meshset_from_arrays(V, F)
            else:
                ms, V, F = files.load_mesh(args.mesh)
        with stages.stage("build"):
            if volume:
                L = Laplacian.from_cells(V, files.volume_cells(source), weights=args.weights)
            else:
                L = Laplacian.from_mesh(V, F, weights=args.weights, features=args.features)
        noise = None
        if args.noise is not None:
            noise = args.noise * bbox_diagonal(V) if args.relative else args.noise
        with stages.stage("denoise"):
            # "auto" never splits a volume's operator: its inner vertices have no tangent plane
            Y, sigma = denoise(L, V, noise=noise, split="auto" if args.split is None else args.split)
        with stages.stage("save"):
            if volume:
                files.write_meshio(files.replace_points(source, Y), out, encoding=encoding)
            else:
                files.save_mesh_like(
                    ms,
                    Y,
                    out,
                    force=args.force,
                    source=args.mesh,
                    encoding=args.encoding,
                    meshio_source=source,
                )
    diag = bbox_diagonal(V)
    print(
        f"noise level {'estimated' if noise is None else 'given'}: {sigma:.6g} "
        f"({100 * sigma / diag:.4g} % of the bounding-box diagonal); wrote {args.output}"
    )
    return 0


def _check_volume(args, out):
    """A volume mesh (tetrahedra, hexahedra) is denoised with the Laplacian
    of its cells and written through meshio."""
    from .. import files

    name = os.path.basename(args.mesh)
    if args.weights != "uniform" or args.features is not None or args.split is True:
        raise ValueError(
            f"{name} is a volume mesh: uniform weights only (no --weights cotangent, --features, --split)"
        )
    files.check_volume_output(out, name)


def register(subparsers):
    """Add ``pysmooth denoise``."""
    dn = subparsers.add_parser("denoise", help="parameter-free spectral Wiener denoising")
    dn.add_argument("mesh", help="input mesh file")
    dn.add_argument(
        "output",
        help="output mesh file, written atomically with the input's attributes, encoding and "
        "normals (recomputed); docs/files.md",
    )
    dn.add_argument(
        "--noise", type=float, default=None, help="known noise standard deviation (default: estimated)"
    )
    dn.add_argument(
        "--relative", action="store_true", help="--noise is a fraction of the bounding-box diagonal"
    )
    dn.add_argument("--weights", choices=("uniform", "cotangent"), default="uniform")
    dn.add_argument("--features", type=feature_angle, default=None, metavar="ANGLE", help=FEATURES_HELP)
    dn.add_argument(
        "--split",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="filter the motion along and across the normals with their own risk-optimal gains "
        "(lower vertex error on every row of benchmarks/denoise_benchmark.py, for 1.5-4x the time); "
        "default: split on surfaces of at most 4,000,000 vertices",
    )
    add_encoding_options(dn)
    dn.add_argument("--force", action="store_true", help="allow overwriting the input")
    dn.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    dn.set_defaults(func=run)
