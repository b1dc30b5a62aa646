"""``pysmooth warp``: warp an image with a spline-interpolated grid of
source positions (*Wiener Splines* section 5.4, Fig. 11)."""

import numpy as np

from ..grids import spline
from .gridfiles import check_grid_output, load_grid, save_grid

PRESETS = ("identity", "wave", "twist")


def preset_grid(name, rows, cols, height, width, strength=0.08):
    """Control grid (rows, cols, 2) of source positions (row, col) in pixels:
    "identity", "wave" (sinusoidal shear) or "twist" (swirl about the centre)."""
    _check_preset(name)
    gy, gx = np.meshgrid(np.linspace(0, height - 1, rows), np.linspace(0, width - 1, cols), indexing="ij")
    if name == "identity":
        return np.stack([gy, gx], axis=-1)
    if name == "wave":
        dy = strength * height * np.sin(2 * np.pi * gx / (width - 1))
        dx = strength * width * np.sin(2 * np.pi * gy / (height - 1))
        return np.stack([gy + dy, gx + dx], axis=-1)
    # "twist"
    cy, cx = (height - 1) / 2, (width - 1) / 2
    ry, rx = gy - cy, gx - cx
    r = np.hypot(ry / height, rx / width)
    ang = 8 * strength * np.pi * np.exp(-((r / 0.3) ** 2))
    c, s = np.cos(ang), np.sin(ang)
    return np.stack([cy + c * ry - s * rx, cx + s * ry + c * rx], axis=-1)


def _check_preset(name):
    if name not in PRESETS:
        raise ValueError(
            f"unknown warp grid {name!r}; accepted: identity, wave, twist, or a .npy "
            "file of shape (rows, cols, 2)"
        )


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
    base = np.stack(
        np.meshgrid(np.linspace(0, h - 1, rows), np.linspace(0, w - 1, cols), indexing="ij"), axis=-1
    )
    cg = spline.interpolate(grid - base, degree=gdeg, boundary="open", end_multiplicity=3, axes=(0, 1))
    pos = spline.resample(cg, out_shape, degree=gdeg, boundary="open", end_multiplicity=3)
    pos = pos + np.stack(
        np.meshgrid(np.linspace(0, h - 1, out_shape[0]), np.linspace(0, w - 1, out_shape[1]), indexing="ij"),
        axis=-1,
    )
    ci = spline.interpolate(image, degree=degree, boundary="mirror", axes=(0, 1))
    pts = pos.reshape(-1, 2)
    inside = (pts[:, 0] >= 0) & (pts[:, 0] <= h - 1) & (pts[:, 1] >= 0) & (pts[:, 1] <= w - 1)
    vals = spline.evaluate(ci, pts, degree=degree, boundary="mirror")
    vals[~inside] = 0.0
    return vals.reshape(out_shape + image.shape[2:])


def _warp(args):
    grid_file = args.grid if args.grid.lower().endswith(".npy") else None
    if grid_file is None:
        _check_preset(args.grid)
    # the output before any work: a .npy or .png, not one of the inputs
    check_grid_output(args.output, inputs=[args.image, grid_file], force=args.force)
    grid = None if grid_file is None else load_grid(grid_file)[0]
    image, _ = load_grid(args.image)
    h, w = image.shape[:2]
    if grid is None:
        grid = preset_grid(args.grid, args.rows, args.cols, h, w, args.strength)
    out = warp_image(image, grid, degree=args.degree)
    if image.ndim == 3 and image.shape[2] == 4:
        out[..., 3] = np.clip(out[..., 3], 0, 1)
    save_grid(args.output, out)
    return 0


def register(subparsers):
    """Add ``pysmooth warp``."""
    q = subparsers.add_parser(
        "warp",
        help="warp an image with a spline-interpolated grid",
        description="Section 5.4 of Wiener Splines (Fig. 11).  OUTPUT (.png or .npy) is "
        "written atomically; an input is never overwritten without --force.",
    )
    q.add_argument("image")
    q.add_argument("output")
    q.add_argument(
        "--grid", default="wave", help="identity, wave, twist or a .npy (rows, cols, 2) of source positions"
    )
    q.add_argument("--rows", type=int, default=6)
    q.add_argument("--cols", type=int, default=6)
    q.add_argument("--strength", type=float, default=0.06)
    q.add_argument("--degree", type=int, default=3)
    q.add_argument("--force", action="store_true", help="allow overwriting an input file")
    q.set_defaults(func=_warp)
