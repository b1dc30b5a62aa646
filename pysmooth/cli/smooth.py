"""``pysmooth smooth``: smooth the coordinates, colours or quality of a mesh
file with one of pysmooth's designs and write the result."""

import os

from .._core.optional import require
from .options import (
    FEATURES_HELP,
    Stages,
    UsageError,
    add_design_options,
    add_encoding_options,
    byte_size,
    feature_angle,
    lam_mu_args,
    make_design,
    say,
    window_options,
)

SIGNALS = {"coord": "coord", "color": "color", "quality": "scalar"}


def run(args):
    """``pysmooth smooth``: filter a mesh file with a pymeshlab filter of pysmooth."""
    from .. import files
    from .. import meshlab as psm

    if len(args.paths) > 2:
        raise UsageError("smooth takes IN OUT, or just OUT to smooth pymeshlab's bunny")
    if len(args.paths) == 2:
        src, dst = args.paths
    else:
        src, dst = None, args.paths[0]
        if os.path.exists(dst) and not args.force:
            raise ValueError(
                f"{dst} exists and only one path was given (it would be replaced by the "
                "smoothed bunny); give IN OUT, or --force"
            )
    src = src or files.sample_mesh_path("bunny.obj")
    out = files.check_output_path(dst, inputs=[src], force=args.force)
    encoding = getattr(args, "encoding", None)
    files.output_encoding(out, src, encoding)  # --ascii / --binary fit the output
    if args.selected and args.fixed_selected:
        raise ValueError(
            "--selected (smooth only the selection) and --fixed-selected (keep the "
            "selection fixed) exclude each other"
        )
    features = getattr(args, "features", None)
    if features is not None and args.weights != "uniform":
        raise ValueError(f"--features is the uniform crease rule: use --weights uniform, not {args.weights}")
    if features is not None and args.boundary == "fixed":
        raise ValueError("--features makes boundary edges creases: --boundary fixed cannot apply")
    if args.boundary is None:
        args.boundary = "meshlab" if args.filter == "taubin" and args.weights == "uniform" else "graph"
    if features is not None:
        args.boundary = "graph"  # boundary edges are creases (the rule replaces the boundary's)
    signal = SIGNALS[args.signal]
    if args.filter != "window":
        make_design(args)  # fail on bad parameters before reading the mesh
    if getattr(args, "max_memory", None) is not None:
        if features is not None:
            raise ValueError("--max-memory smooths without --features (the crease rule needs the whole mesh)")
        return _out_of_core(args, src, out, dst)

    with Stages(args, "smooth", ("load", "build and filter", "save")) as stages:
        with stages.stage("load"):
            source = files.read_meshio(src) if files.reads_with_meshio(src) else None
            volume = source is not None and files.mesh_kind(source, src) == "volume"
            if not volume:
                if args.boundary == "surface":
                    raise ValueError(
                        "--boundary surface is the rule of volume meshes; use graph, fixed or meshlab"
                    )
                ms = (
                    files.load_meshset(src)
                    if source is None
                    else files.meshset_from_arrays(*files.surface_arrays(source))
                )
        if volume:
            return _volume(args, stages, source, src, out, dst)
        mesh = ms.current_mesh()
        if args.select is not None:
            pymeshlab = require("pymeshlab", "meshlab")

            try:
                ms.compute_selection_by_condition_per_vertex(condselect=args.select)
            except pymeshlab.PyMeshLabException as exc:
                raise ValueError(f"--select {args.select!r}: {exc}") from exc
            mesh = ms.current_mesh()
        fixed = None
        if args.fixed_selected:
            fixed = mesh.vertex_selection_array().astype(bool)
        common = dict(
            weights=args.weights,
            boundary=args.boundary,
            selected=args.selected,
            fixed=fixed,
            inplace=True,
            progress=stages.matvecs,
        )
        if features is not None:
            common["features"] = features
        with stages.stage("build and filter"):
            info = _apply(args, psm, ms, signal, common)
        with stages.stage("save"):
            files.save_meshset(ms, out, source=src, encoding=encoding, meshio_source=source)
    d = info["design"]
    k_pb = "" if info["k_pb"] is None else f", k_pb={info['k_pb']:.4g}"
    say(
        args,
        f"{os.path.basename(src)} -> {dst}: {d.name} ({d.degree} mat-vecs{k_pb}), "
        f"{mesh.vertex_number()} vertices, "
        + (f"boundary={args.boundary}" if features is None else f"features={features:g}")
        + f", weights={args.weights}",
    )
    return 0


def _volume(args, stages, mesh, src, out, dst):
    """A tetrahedral or hexahedral mesh read through meshio: its coordinates
    smoothed with the Laplacian of its cells (``Laplacian.from_cells``),
    written through meshio with its cells and point data."""
    from .. import files
    from ..apply import filter
    from ..operator import Laplacian

    name = os.path.basename(src)
    if args.signal != "coord" or args.select or args.selected or args.fixed_selected:
        raise ValueError(
            f"{name} is a volume mesh: its coordinates are smoothed (no --signal, --select, "
            "--selected or --fixed-selected)"
        )
    if getattr(args, "features", None) is not None:
        raise ValueError(f"{name} is a volume mesh: --features is a rule of surfaces")
    if args.weights not in ("uniform", "inverse_length"):
        raise ValueError(
            f"{name} is a volume mesh: use --weights uniform or inverse_length, not {args.weights}"
        )
    files.check_volume_output(out, name)
    # MeshLab's rule one dimension up: boundary vertices move along the
    # boundary surface (pysmooth/operator/cells.py)
    boundary = {"meshlab": "surface"}.get(args.boundary, args.boundary)
    args.boundary = boundary
    design = make_design(args)
    with stages.stage("build and filter"):
        V = files.coordinates(mesh)
        L = Laplacian.from_cells(V, files.volume_cells(mesh), weights=args.weights, boundary=boundary)
        Y = filter(L, V, design, progress=stages.matvecs)
    with stages.stage("save"):
        files.write_meshio(
            files.replace_points(mesh, Y),
            out,
            encoding=files.output_encoding(out, src, getattr(args, "encoding", None)),
        )
    say(
        args,
        f"{name} -> {dst}: {design.name} ({design.degree} mat-vecs), volume mesh of {L.n} vertices, "
        f"boundary={boundary}, weights={args.weights}",
    )
    return 0


def _out_of_core(args, src, out, dst):
    """``--max-memory``: the binary PLY is smoothed part by part from the
    file (``pysmooth.scale.outofcore``), never held whole."""
    from ..scale.outofcore import smooth_ply

    if getattr(args, "encoding", None) == "ascii":
        raise ValueError("--max-memory writes binary PLY files: no --ascii")

    if args.signal != "coord" or args.select or args.selected or args.fixed_selected:
        raise ValueError(
            "--max-memory smooths coordinates of whole meshes: no --signal, --select, "
            "--selected or --fixed-selected"
        )
    if not src.lower().endswith(".ply"):
        raise ValueError(f"--max-memory reads binary PLY files; {src} is not one")
    design = make_design(args)
    with Stages(args, "smooth", ("parts",)) as stages:
        with stages.stage("parts"):
            info = smooth_ply(
                src,
                out,
                design,
                max_memory=args.max_memory,
                weights=args.weights,
                boundary=args.boundary,
                progress=stages.counter("parts"),
            )
    say(
        args,
        f"{os.path.basename(src)} -> {dst}: {design.name} ({design.degree} mat-vecs), "
        f"{info['vertices']} vertices in {info['parts']} parts (halo overhead "
        f"{info['halo_overhead']:.2f}), boundary={args.boundary}, weights={args.weights}",
    )
    return 0


def _apply(args, psm, ms, signal, common):
    """Run the pymeshlab filter of pysmooth that --filter and --signal name."""
    if args.filter == "taubin":
        lam, mu, _ = lam_mu_args(args)
        name = {
            "coord": "apply_coord_lambda_mu_smoothing",
            "color": "apply_color_lambda_mu_smoothing_per_vertex",
            "scalar": "apply_scalar_lambda_mu_smoothing_per_vertex",
        }[signal]
        return getattr(psm, name)(ms, lam=lam, mu=mu, stepsmoothnum=args.steps, **common)
    if args.filter == "window":
        name = {
            "coord": "apply_coord_chebyshev_smoothing",
            "color": "apply_color_chebyshev_smoothing_per_vertex",
            "scalar": "apply_scalar_chebyshev_smoothing_per_vertex",
        }[signal]
        return getattr(psm, name)(ms, **window_options(args), **common)
    return psm.apply_design(ms, make_design(args), signal, **common)


def register(subparsers):
    """Add ``pysmooth smooth``."""
    sub = subparsers
    sm = sub.add_parser(
        "smooth",
        help="smooth a mesh file and write the result",
        description="Smooth IN (default: pymeshlab's bunny) and write OUT. "
        "OUT keeps IN's attributes (colours, quality, texture coordinates, face colours) bit for "
        "bit, its encoding (text or binary; --ascii / --binary) and its vertex normals, recomputed "
        "from the smoothed surface. Formats pymeshlab does not read or write (.vtu, .vtk, .msh, "
        ".mesh, ...) go through meshio; tetrahedral and hexahedral meshes are smoothed with the "
        "Laplacian of their cells and keep their cells and point data (docs/files.md). "
        "The input is never overwritten without --force.",
    )
    sm.add_argument(
        "paths",
        nargs="+",
        metavar="IN OUT",
        help="input and output mesh files (with one path: the output; input is the bunny); "
        "output formats: .ply, .obj, .off, .stl, .vtu, .vtk, .msh, ... (an unknown one is refused "
        "with the full list)",
    )
    add_smooth_options(sm)
    sm.add_argument("--force", action="store_true", help="allow overwriting the input file")
    sm.add_argument(
        "--max-memory",
        type=byte_size,
        default=None,
        metavar="SIZE",
        help="smooth a binary PLY part by part from the file within about this much memory "
        "(e.g. 4GB): for meshes larger than memory",
    )
    sm.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")
    sm.set_defaults(func=run)


def add_smooth_options(sm):
    """The design, operator and signal options of ``smooth`` (``batch`` takes
    them too)."""
    add_design_options(sm)
    add_encoding_options(sm.add_argument_group("output"))
    g = sm.add_argument_group("operator and signal")
    g.add_argument(
        "--signal",
        choices=tuple(SIGNALS),
        default="coord",
        help="what to smooth: coordinates, per-vertex colour or quality (default coord)",
    )
    g.add_argument("--weights", choices=("uniform", "cotangent", "inverse_length"), default="uniform")
    g.add_argument(
        "--boundary",
        choices=("graph", "fixed", "meshlab", "surface"),
        default=None,
        help="boundary rule (default: meshlab for taubin with uniform weights, else graph); "
        "volume meshes: surface (boundary vertices move along the boundary surface, what meshlab "
        "means there), graph or fixed",
    )
    g.add_argument(
        "--select",
        metavar="EXPR",
        default=None,
        help="select vertices by a MeshLab condition first, e.g. 'y > 0'",
    )
    g.add_argument("--features", type=feature_angle, default=None, metavar="ANGLE", help=FEATURES_HELP)
    g.add_argument("--selected", action="store_true", help="smooth only the selected vertices")
    g.add_argument("--fixed-selected", action="store_true", help="keep the selected vertices fixed")
