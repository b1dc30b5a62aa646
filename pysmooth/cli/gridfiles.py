"""Grid files for the grid sub-commands: ``.npy`` arrays and ``.png``
images in and out (range-map meshes are read by
``pysmooth.grids.gridmesh.load_rangemap``).  Outputs are checked before
the work (``check_grid_output``) and written atomically (``save_grid``,
through ``pysmooth.files.write_atomic``: a target is complete or
untouched, docs/files.md)."""

import io
import os
import pathlib

import numpy as np

from .._core.optional import require
from ..filecheck import printable_name
from ..files import check_output_path, write_atomic

MESH_SUFFIXES = (".ply", ".obj", ".off", ".stl")
# what save_grid writes
GRID_FORMATS = ("npy", "png")


def is_mesh(path):
    return pathlib.Path(path).suffix.lower() in MESH_SUFFIXES


def check_input(path, what="file"):
    """A one-line FileNotFoundError / ValueError unless ``path`` is an
    existing file (checked before the work, so a typo fails at once)."""
    if not os.path.exists(path):
        raise FileNotFoundError(f"no such {what}: {printable_name(str(path))}")
    if not os.path.isfile(path):
        raise ValueError(f"not a {what}: {printable_name(str(path))}")


def check_grid_output(path, *, inputs=(), force=False, meshes=False):
    """``pysmooth.files.check_output_path`` for a grid command's output: a
    ``.npy`` or ``.png`` (or, with ``meshes``, one of ``MESH_SUFFIXES``)
    in an existing folder this process can write, not one of ``inputs``
    unless ``force``.  Returns the absolute path; one-line errors."""
    formats = GRID_FORMATS + (tuple(s.lstrip(".") for s in MESH_SUFFIXES) if meshes else ())
    return check_output_path(path, inputs=[str(p) for p in inputs if p], force=force, formats=formats)


def load_grid(path):
    path = pathlib.Path(path)
    if is_mesh(path):
        raise ValueError(f"{path}: internal error, meshes are read by load_rangemap")
    suffix = path.suffix.lower()
    if suffix not in (".npy", ".png"):
        raise ValueError(
            f"{path}: unsupported input type (accepted: .npy grids, .png images, "
            f"range-map meshes {', '.join(MESH_SUFFIXES)})"
        )
    check_input(path)
    name = printable_name(str(path))
    try:
        if suffix == ".npy":
            return np.load(path), False
        mpimg = require("matplotlib.image", "plot")

        return np.asarray(mpimg.imread(path), dtype=np.float64), True
    except OSError as exc:
        raise OSError(f"cannot read {name}: {exc.strerror or exc}") from None
    except (ValueError, SyntaxError) as exc:  # a damaged .npy header or .png
        raise ValueError(f"cannot read {name}: {' '.join(str(exc).split())}") from None


def save_grid(path, arr):
    """Write ``arr`` to ``path`` (``.npy``, or ``.png`` clipped to [0, 1],
    grey for a 2-D array) atomically: the file is built in memory and
    renamed into place, so an error or an interrupt leaves no partial file
    at ``path`` and an existing one untouched."""
    suffix = pathlib.Path(path).suffix.lower()
    buf = io.BytesIO()
    if suffix == ".npy":
        np.save(buf, arr)
    elif suffix == ".png":
        mpimg = require("matplotlib.image", "plot")

        a = np.clip(arr, 0.0, 1.0)
        mpimg.imsave(buf, a, format="png", cmap=None if a.ndim == 3 else "gray", vmin=0.0, vmax=1.0)
    else:
        raise ValueError(
            f"{path}: unsupported output type (accepted: .npy, .png, and "
            f"{', '.join(MESH_SUFFIXES)} for range-map input)"
        )
    return write_atomic(path, buf.getvalue())
