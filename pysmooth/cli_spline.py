"""Command-line tools for splines on grids: ``spline-fit`` and ``warp``.

The main CLI calls :func:`register` with its argparse subparsers object.
"""
import argparse
import pathlib
import sys

import numpy as np

from . import gridmesh, spline, wiener as _wiener

__all__ = ["register", "warp_image", "preset_grid"]


MESH_SUFFIXES = (".ply", ".obj", ".off", ".stl")


def _is_mesh(path):
    return pathlib.Path(path).suffix.lower() in MESH_SUFFIXES


def _load(path):
    path = pathlib.Path(path)
    if _is_mesh(path):
        raise ValueError(f"{path}: internal error, meshes are read by _load_rangemap")
    if path.suffix.lower() == ".npy":
        return np.load(path), False
    if path.suffix.lower() == ".png":
        import matplotlib.image as mpimg
        return np.asarray(mpimg.imread(path), dtype=np.float64), True
    raise ValueError(f"{path}: unsupported input type (accepted: .npy grids, .png images, "
                     f"range-map meshes {', '.join(MESH_SUFFIXES)})")


def _save(path, arr):
    path = pathlib.Path(path)
    if path.suffix.lower() == ".npy":
        np.save(path, arr)
    elif path.suffix.lower() == ".png":
        import matplotlib.image as mpimg
        a = np.clip(arr, 0.0, 1.0)
        mpimg.imsave(path, a if a.ndim == 3 else a, cmap=None if a.ndim == 3 else "gray",
                     vmin=0.0, vmax=1.0)
    else:
        raise ValueError(f"{path}: unsupported output type (accepted: .npy, .png, and "
                         f"{', '.join(MESH_SUFFIXES)} for range-map input)")


def _spline_fit(args):
    grid = None
    if _is_mesh(args.input):
        # a range map: its grid of (rows, cols, 3) positions, holes filled
        grid = gridmesh.load_rangemap(args.input)
        data, is_image = grid.xyz, False
    else:
        data, is_image = _load(args.input)
    if _is_mesh(args.output) and grid is None:
        raise ValueError(f"{args.output}: a mesh output needs a range-map mesh input")
    if grid is not None:
        axes = (0, 1)
    else:
        axes = (0, 1) if is_image or data.ndim == 3 and args.channels_last else None
    if axes is None and args.axes:
        axes = tuple(int(a) for a in args.axes.split(","))
    if args.mode == "interpolate":
        out = spline.interpolate(data, degree=args.degree, boundary=args.boundary, axes=axes,
                                 method=args.method)
        values = None
    elif args.mode == "lowpass":
        if args.cutoff is None:
            raise ValueError("--mode lowpass needs --cutoff")
        boundary = "mirror" if args.boundary == "open" else args.boundary
        out, values = _wiener.lowpass(data, cutoff=args.cutoff, degree=args.degree,
                                      boundary=boundary, axes=axes, fitted=True)
    else:
        noise = args.noise
        try:
            noise = float(noise)
        except ValueError:
            pass
        boundary = "mirror" if args.boundary == "open" else args.boundary
        fit = _wiener.wiener(data, degree=args.degree, noise=noise, boundary=boundary,
                             axes=axes, knot_spacing=args.knot_spacing)
        out, values = fit.coeffs, fit.fitted
        print(f"estimated noise level: {np.round(fit.noise, 6)}")
    if grid is not None:
        print(f"range map: {grid.shape[0]} x {grid.shape[1]} grid, {int(grid.mask.sum())} "
              f"samples, {int((~grid.mask).sum())} filled")
        if _is_mesh(args.output):
            import pymeshlab
            if values is None:   # interpolation: the spline passes through the data
                values = data
            ms = pymeshlab.MeshSet()
            ms.add_mesh(grid.to_mesh(values))
            ms.save_current_mesh(str(args.output))
            return 0
    if pathlib.Path(args.output).suffix.lower() == ".png":
        _save(args.output, values if values is not None else data)
    else:
        _save(args.output, out if not args.values or values is None else values)
    return 0


def preset_grid(name, rows, cols, height, width, strength=0.08):
    """Control grid (rows, cols, 2) of source positions (row, col) in pixels:
    "identity", "wave" (sinusoidal shear) or "twist" (swirl about the centre)."""
    gy, gx = np.meshgrid(np.linspace(0, height - 1, rows), np.linspace(0, width - 1, cols),
                         indexing="ij")
    if name == "identity":
        return np.stack([gy, gx], axis=-1)
    if name == "wave":
        dy = strength * height * np.sin(2 * np.pi * gx / (width - 1))
        dx = strength * width * np.sin(2 * np.pi * gy / (height - 1))
        return np.stack([gy + dy, gx + dx], axis=-1)
    if name == "twist":
        cy, cx = (height - 1) / 2, (width - 1) / 2
        ry, rx = gy - cy, gx - cx
        r = np.hypot(ry / height, rx / width)
        ang = 8 * strength * np.pi * np.exp(-(r / 0.3) ** 2)
        c, s = np.cos(ang), np.sin(ang)
        return np.stack([cy + c * ry - s * rx, cx + s * ry + c * rx], axis=-1)
    raise ValueError(f"unknown warp grid {name!r}; accepted: identity, wave, twist, or a .npy "
                     "file of shape (rows, cols, 2)")


def warp_image(image, grid, out_shape=None, *, degree=3):
    """Image warp of section 5.4: the control ``grid`` (rows, cols, 2) of
    source positions (row, col in pixels; node (i, j) sits at the regular
    position of an evenly spaced rows x cols grid of the output) is
    interpolated by a cubic spline s(u, v) (open boundary, triple end points,
    on the displacement from the regular grid), sampled densely at
    ``out_shape``, and the
    image (prefiltered with mirror boundary, one channel at a time) is
    evaluated at those positions."""
    image = np.asarray(image, dtype=np.float64)
    grid = np.asarray(grid, dtype=np.float64)
    if grid.ndim != 3 or grid.shape[2] != 2:
        raise ValueError(f"a warp grid is (rows, cols, 2), got shape {grid.shape}")
    h, w = image.shape[:2]
    out_shape = (h, w) if out_shape is None else tuple(out_shape)
    gdeg = min(degree, min(grid.shape[:2]) - 1)
    # spline the displacement from the regular grid, so an identity grid is
    # reproduced exactly and the end conditions only act on the warp itself
    rows, cols = grid.shape[:2]
    base = np.stack(np.meshgrid(np.linspace(0, h - 1, rows), np.linspace(0, w - 1, cols),
                                indexing="ij"), axis=-1)
    cg = spline.interpolate(grid - base, degree=gdeg, boundary="open", end_multiplicity=3,
                            axes=(0, 1))
    pos = spline.resample(cg, out_shape, degree=gdeg, boundary="open", end_multiplicity=3)
    pos = pos + np.stack(np.meshgrid(np.linspace(0, h - 1, out_shape[0]),
                                     np.linspace(0, w - 1, out_shape[1]), indexing="ij"),
                         axis=-1)
    ci = spline.interpolate(image, degree=degree, boundary="mirror", axes=(0, 1))
    pts = pos.reshape(-1, 2)
    inside = (pts[:, 0] >= 0) & (pts[:, 0] <= h - 1) & (pts[:, 1] >= 0) & (pts[:, 1] <= w - 1)
    vals = spline.evaluate(ci, pts, degree=degree, boundary="mirror")
    vals[~inside] = 0.0
    return vals.reshape(out_shape + image.shape[2:])


def _warp(args):
    image, _ = _load(args.image)
    h, w = image.shape[:2]
    if args.grid.lower().endswith(".npy"):
        grid = np.load(args.grid)
    else:
        grid = preset_grid(args.grid, args.rows, args.cols, h, w, args.strength)
    out = warp_image(image, grid, degree=args.degree)
    if image.ndim == 3 and image.shape[2] == 4:
        out[..., 3] = np.clip(out[..., 3], 0, 1)
    _save(args.output, out)
    return 0


def _run(func):
    def wrapped(args):
        try:
            return func(args)
        except (ValueError, TypeError, OSError) as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    return wrapped


def register(subparsers):
    """Adds the ``spline-fit`` and ``warp`` sub-commands."""
    p = subparsers.add_parser(
        "spline-fit", help="interpolate or Wiener-fit a B-spline to a grid (.npy), image (.png) "
                           "or range-map mesh (.ply, ...)",
        description="Writes the control points (.npy) or the fitted values (.png, or a mesh "
                    "file for a range-map input: the fitted surface at the scan's samples, "
                    "with the scan's triangles).  A mesh input must be a range map (vertices "
                    "on a scanner grid, e.g. pymeshlab's rangemaps/face000.ply); its grid is "
                    "recovered by pysmooth.gridmesh.load_rangemap and missing samples are "
                    "filled harmonically before the fit.")
    p.add_argument("input")
    p.add_argument("output")
    p.add_argument("--mode", choices=["interpolate", "wiener", "lowpass"], default="wiener")
    p.add_argument("--degree", type=int, default=3)
    p.add_argument("--boundary", choices=list(spline.BOUNDARIES), default="mirror")
    p.add_argument("--method", choices=list(spline.METHODS), default="fft")
    p.add_argument("--noise", default="regression",
                   help="regression, zeros or a known standard deviation")
    p.add_argument("--knot-spacing", type=int, default=None)
    p.add_argument("--cutoff", type=float, default=None, help="low-pass cutoff, cycles/sample")
    p.add_argument("--axes", default=None, help="comma-separated spline axes (default all)")
    p.add_argument("--channels-last", action="store_true",
                   help="a 3-D .npy is (rows, cols, channels)")
    p.add_argument("--values", action="store_true",
                   help="write the fitted values instead of the control points (.npy)")
    p.set_defaults(func=_run(_spline_fit))

    q = subparsers.add_parser("warp", help="warp an image with a spline-interpolated grid",
                              description="Section 5.4 of Wiener Splines (Fig. 11).")
    q.add_argument("image")
    q.add_argument("output")
    q.add_argument("--grid", default="wave",
                   help="identity, wave, twist or a .npy (rows, cols, 2) of source positions")
    q.add_argument("--rows", type=int, default=6)
    q.add_argument("--cols", type=int, default=6)
    q.add_argument("--strength", type=float, default=0.06)
    q.add_argument("--degree", type=int, default=3)
    q.set_defaults(func=_run(_warp))
    return subparsers


def main(argv=None):
    """Stand-alone entry point (``python -m pysmooth.cli_spline``)."""
    parser = argparse.ArgumentParser(prog="pysmooth")
    register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
