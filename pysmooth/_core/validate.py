"""Argument checks at the Python boundary: numpy arrays in, clear
ValueError / TypeError messages out, caller's arrays never modified."""

import numbers

import numpy as np

INT32_MAX = np.iinfo(np.int32).max
INT64_MAX = np.iinfo(np.int64).max


def _as_real_array(x, name):
    if isinstance(x, np.ndarray):
        arr = x
    else:
        try:
            arr = np.asarray(x)
        except Exception as exc:  # ragged lists and the like
            raise TypeError(f"{name} must be a numeric array, got {type(x).__name__}") from exc
    if arr.dtype == object or not (
        np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)
    ):
        raise TypeError(f"{name} must be a real numeric array, got dtype {arr.dtype}")
    return arr


def vertices(v, name="vertices", convert=True):
    """(n, 3) float64, finite, n >= 1, C-contiguous: the caller's array
    itself when it already is one (it is only read), else a converted copy.
    With convert=False the checks are the same but the caller's array comes
    back as it is (for callers that need only its size)."""
    arr = _as_real_array(v, name)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ValueError(f"{name} must have shape (n, 3), got {arr.shape}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name} is empty: the mesh has no vertices")
    if arr.shape[0] > INT32_MAX:
        raise ValueError(f"{name}: at most {INT32_MAX} vertices are supported")
    out = np.ascontiguousarray(arr, dtype=np.float64) if convert else arr
    if not np.isfinite(out).all():
        row = int(np.argwhere(~np.isfinite(out))[0][0])
        raise ValueError(f"{name} holds NaN or infinite values (first at vertex {row})")
    return out


def _index_array(idx, name, n):
    arr = np.asarray(idx)
    if arr.size and not np.issubdtype(arr.dtype, np.integer):
        if (
            np.issubdtype(arr.dtype, np.floating)
            and np.all(np.isfinite(arr))
            and np.all(arr == np.round(arr))
        ):
            pass  # whole numbers stored as floats (as some loaders give) are fine
        else:
            raise TypeError(f"{name} must hold integer vertex indices, got dtype {arr.dtype}")
    if arr.size:
        lo, hi = arr.min(), arr.max()  # on the caller's dtype: no conversion yet
        if lo < 0:
            raise ValueError(f"{name} holds a negative vertex index ({int(lo)})")
        if hi >= n:
            raise ValueError(f"{name} holds vertex index {int(hi)}, but there are only {n} vertices")
    return np.ascontiguousarray(arr, dtype=np.int32)  # safe: 0 <= index < n <= INT32_MAX


def faces(f, n):
    """Faces as (fstart, fvert int32, arity): from an (m, k) integer array
    (k >= 3) fstart is None and every face has arity k vertices; from a
    sequence of index sequences (polygons, two-vertex faces allowed: an
    edge) fstart is the int64 (m+1,) CSR offsets and arity 0."""
    if isinstance(f, np.ndarray) and f.dtype != object:
        arr = f
        if arr.ndim != 2 or (arr.shape[0] and arr.shape[1] < 3):
            raise ValueError(
                f"faces must have shape (m, k) with k >= 3 (triangles: (m, 3)), got "
                f"{arr.shape}; for edges use Laplacian.from_edges"
            )
        return None, _index_array(arr.reshape(-1), "faces", n), arr.shape[1]
    try:
        polys = [np.asarray(p).reshape(-1) for p in f]
    except TypeError as exc:
        raise TypeError("faces must be an (m, k) integer array or a list of index lists") from exc
    sizes = np.array([len(p) for p in polys], dtype=np.int64)
    if sizes.size and sizes.min() < 2:
        raise ValueError(f"face {int(np.argmin(sizes))} has fewer than 2 vertices")
    fstart = np.zeros(len(polys) + 1, dtype=np.int64)
    np.cumsum(sizes, out=fstart[1:])
    flat = np.concatenate(polys) if polys else np.zeros(0, dtype=np.int64)
    return fstart, _index_array(flat, "faces", n), 0


def edges(e, n):
    arr = np.asarray(e)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise ValueError(f"edges must have shape (m, 2), got {arr.shape}")
    return np.ascontiguousarray(_index_array(arr.reshape(-1), "edges", n))


def mask(fixed, n, name="fixed"):
    """A boolean mask or an index array of vertices -> uint8 flags (n,).

    Only a bool array is read as a mask.  An integer array of n zeros and
    ones could mean either (a 0/1 mask, or indices 0 and 1 repeated) and is
    refused: pass ``mask.astype(bool)`` or ``np.flatnonzero(mask)``."""
    if fixed is None:
        return None
    arr = np.asarray(fixed)
    if arr.dtype == bool:
        if arr.shape != (n,):
            raise ValueError(f"{name} as a boolean mask must have shape ({n},), got {arr.shape}")
        return arr.astype(np.uint8)
    if arr.size and not np.issubdtype(arr.dtype, np.integer):
        raise TypeError(f"{name} must be a boolean mask or an array of vertex indices, got dtype {arr.dtype}")
    if n >= 2 and arr.shape == (n,) and np.all((arr == 0) | (arr == 1)):
        raise TypeError(
            f"{name} is an integer array of {n} zeros and ones: a 0/1 mask or vertex "
            f"indices? Pass a boolean mask ({name}.astype(bool)) or indices "
            f"(np.flatnonzero({name}))"
        )
    idx = _index_array(arr.reshape(-1), name, n)
    flags = np.zeros(n, dtype=np.uint8)
    flags[idx] = 1
    return flags


def signal(x, n, dtype=np.float64, name="signal", reorder=None):
    """A per-vertex signal: (n,) or (n, d) -> (C-contiguous (n, d) array of
    dtype, was_1d).  Always a copy, so the caller's array is never changed;
    ``reorder(a)``, if given, makes that copy in another row order from the
    C-contiguous (n, d) array a."""
    arr = _as_real_array(x, name)
    if arr.ndim not in (1, 2):
        raise ValueError(f"{name} must have shape (n,) or (n, d), got {arr.shape}")
    if arr.shape[0] != n:
        raise ValueError(f"{name} has {arr.shape[0]} rows but the operator has {n} vertices")
    if arr.ndim == 2 and arr.shape[1] == 0:
        raise ValueError(f"{name} has no columns")
    with np.errstate(over="ignore"):  # a value beyond float32: reported below
        if reorder is None:
            out = np.array(arr.reshape(n, -1), dtype=dtype, order="C", copy=True)
        else:
            out = reorder(np.ascontiguousarray(arr.reshape(n, -1), dtype=dtype))
    if not np.all(np.isfinite(out)):
        if np.all(np.isfinite(arr)):
            raise ValueError(
                f"{name} holds values beyond the range of {np.dtype(dtype).name} "
                f"(largest magnitude {float(np.max(np.abs(arr))):.4g})"
            )
        raise ValueError(f"{name} holds NaN or infinite values")
    return out, arr.ndim == 1


def positive_number(x, name, *, allow_zero=False):
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(x).__name__}")
    x = float(x)
    if not np.isfinite(x) or x < 0 or (x == 0 and not allow_zero):
        raise ValueError(f"{name} must be {'>= 0' if allow_zero else '> 0'} and finite, got {x}")
    return x


def count(x, name, *, minimum=0, maximum=None):
    """An integer in ``[minimum, maximum]`` (default maximum: what a C
    int64_t holds)."""
    if isinstance(x, bool) or not isinstance(x, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {type(x).__name__}")
    x = int(x)
    if x < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {x}")
    top = INT64_MAX if maximum is None else maximum
    if x > top:
        raise ValueError(f"{name} must be <= {top}, got {x}")
    return x


def choice(x, name, options):
    if x not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {x!r}")
    return x
