"""``pysmooth spline-fit``: interpolate or Wiener-fit a cardinal B-spline to
a grid (``.npy``), an image (``.png``) or a range-map mesh."""

import pathlib

import numpy as np

from .._core.optional import require
from ..filecheck import printable_name
from ..files import save_mesh_atomic
from ..grids import gridmesh, spline, wiener
from .gridfiles import MESH_SUFFIXES, check_grid_output, check_input, is_mesh, load_grid, save_grid


def run(args):
    """``pysmooth spline-fit``."""
    mesh_in = is_mesh(args.input)
    if is_mesh(args.output) and not mesh_in:
        raise ValueError(
            f"cannot write {printable_name(args.output)}: a mesh output needs a range-map mesh "
            f"input ({', '.join(MESH_SUFFIXES)})"
        )
    # the output and the options before any work (the input is not read yet)
    check_grid_output(args.output, inputs=[args.input], force=args.force, meshes=mesh_in)
    if args.mode == "lowpass" and args.cutoff is None:
        raise ValueError("--mode lowpass needs --cutoff")
    grid = None
    if mesh_in:
        # a range map: its grid of (rows, cols, 3) positions, holes filled
        check_input(args.input, "mesh file")
        grid = gridmesh.load_rangemap(args.input)
        data, is_image = grid.xyz, False
    else:
        data, is_image = load_grid(args.input)
    if grid is not None:
        axes = (0, 1)
    else:
        axes = (0, 1) if is_image or data.ndim == 3 and args.channels_last else None
    if axes is None and args.axes:
        axes = tuple(int(a) for a in args.axes.split(","))
    if args.mode == "interpolate":
        out = spline.interpolate(
            data, degree=args.degree, boundary=args.boundary, axes=axes, method=args.method
        )
        values = None
    elif args.mode == "lowpass":
        boundary = "mirror" if args.boundary == "open" else args.boundary
        out, values = wiener.ideal_lowpass(
            data, cutoff=args.cutoff, degree=args.degree, boundary=boundary, axes=axes, fitted=True
        )
    else:
        noise = args.noise
        try:
            noise = float(noise)
        except ValueError:
            pass
        boundary = "mirror" if args.boundary == "open" else args.boundary
        fit = wiener.fit(
            data,
            degree=args.degree,
            noise=noise,
            boundary=boundary,
            axes=axes,
            knot_spacing=args.knot_spacing,
        )
        out, values = fit.coeffs, fit.fitted
        print(f"estimated noise level: {np.round(fit.noise, 6)}")
    if grid is not None:
        print(
            f"range map: {grid.shape[0]} x {grid.shape[1]} grid, {int(grid.mask.sum())} "
            f"samples, {int((~grid.mask).sum())} filled"
        )
        if is_mesh(args.output):
            pymeshlab = require("pymeshlab", "meshlab")

            if values is None:  # interpolation: the spline passes through the data
                values = data
            ms = pymeshlab.MeshSet()
            ms.add_mesh(grid.to_mesh(values))
            save_mesh_atomic(ms, args.output)
            return 0
    if pathlib.Path(args.output).suffix.lower() == ".png":
        save_grid(args.output, values if values is not None else data)
    else:
        save_grid(args.output, out if not args.values or values is None else values)
    return 0


def register(subparsers):
    """Add ``pysmooth spline-fit``."""
    p = subparsers.add_parser(
        "spline-fit",
        help="interpolate or Wiener-fit a B-spline to a grid (.npy), image (.png) "
        "or range-map mesh (.ply, ...)",
        description="Writes the control points (.npy) or the fitted values (.png, or a mesh "
        "file for a range-map input: the fitted surface at the scan's samples, "
        "with the scan's triangles).  A mesh input must be a range map (vertices "
        "on a scanner grid, e.g. pymeshlab's rangemaps/face000.ply); its grid is "
        "recovered by pysmooth.grids.gridmesh.load_rangemap and missing samples are "
        "filled harmonically before the fit.  The output is written atomically and the "
        "input is never overwritten without --force.",
    )
    p.add_argument("input")
    p.add_argument("output")
    p.add_argument("--mode", choices=["interpolate", "wiener", "lowpass"], default="wiener")
    p.add_argument("--degree", type=int, default=3)
    p.add_argument("--boundary", choices=list(spline.BOUNDARIES), default="mirror")
    p.add_argument("--method", choices=list(spline.METHODS), default="fft")
    p.add_argument("--noise", default="regression", help="regression, zeros or a known standard deviation")
    p.add_argument("--knot-spacing", type=int, default=None)
    p.add_argument("--cutoff", type=float, default=None, help="low-pass cutoff, cycles/sample")
    p.add_argument("--axes", default=None, help="comma-separated spline axes (default all)")
    p.add_argument("--channels-last", action="store_true", help="a 3-D .npy is (rows, cols, channels)")
    p.add_argument(
        "--values", action="store_true", help="write the fitted values instead of the control points (.npy)"
    )
    p.add_argument("--force", action="store_true", help="allow overwriting the input file")
    p.set_defaults(func=run)
