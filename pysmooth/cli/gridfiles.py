"""Grid files for the grid sub-commands: ``.npy`` arrays and ``.png``
images in and out (range-map meshes are read by
``pysmooth.grids.gridmesh.load_rangemap``)."""

import pathlib

import numpy as np

from .._core.optional import require

MESH_SUFFIXES = (".ply", ".obj", ".off", ".stl")


def is_mesh(path):
    return pathlib.Path(path).suffix.lower() in MESH_SUFFIXES


def load_grid(path):
    path = pathlib.Path(path)
    if is_mesh(path):
        raise ValueError(f"{path}: internal error, meshes are read by load_rangemap")
    if path.suffix.lower() == ".npy":
        return np.load(path), False
    if path.suffix.lower() == ".png":
        mpimg = require("matplotlib.image", "plot")

        return np.asarray(mpimg.imread(path), dtype=np.float64), True
    raise ValueError(
        f"{path}: unsupported input type (accepted: .npy grids, .png images, "
        f"range-map meshes {', '.join(MESH_SUFFIXES)})"
    )


def save_grid(path, arr):
    path = pathlib.Path(path)
    if path.suffix.lower() == ".npy":
        np.save(path, arr)
    elif path.suffix.lower() == ".png":
        mpimg = require("matplotlib.image", "plot")

        a = np.clip(arr, 0.0, 1.0)
        mpimg.imsave(path, a if a.ndim == 3 else a, cmap=None if a.ndim == 3 else "gray", vmin=0.0, vmax=1.0)
    else:
        raise ValueError(
            f"{path}: unsupported output type (accepted: .npy, .png, and "
            f"{', '.join(MESH_SUFFIXES)} for range-map input)"
        )
