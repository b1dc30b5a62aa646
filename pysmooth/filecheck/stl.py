"""STL files against what pymeshlab's STL importer does with them.

The importer takes a file for binary when its size is exactly that of a
binary STL of the triangle count at byte 80, or when a byte above 127
follows that count; it then allocates that many triangles.  So a file it
would read as binary passes only if its size matches the count (a few
bytes of padding, less than one triangle, are let through).  A file it
would read as text must hold a line break: the importer first skips to
the end of the first line, and without one it loops forever.
"""

import numpy as np

from .source import MeshFileError

_HEADER = 84  # 80-byte label, uint32 triangle count
_FACET = 50  # normal, 3 vertices (float32), uint16 attribute


def check(src):
    """Raise ``MeshFileError`` unless the STL file in ``src`` is safe."""
    a, size = src.a, src.size
    if size < _HEADER:
        if bytes(a[:5]).lower() == b"solid":
            return _text(a)
        raise MeshFileError(f"only {size} bytes: too short for a binary STL and not a text one ('solid')")
    count = int(np.frombuffer(a[80:84].tobytes(), "<u4")[0])
    expected = _HEADER + _FACET * count
    binary = size == expected or bool((a[_HEADER : _HEADER + 1000] > 127).any())
    if binary and not 0 <= size - expected < _FACET:
        raise MeshFileError(
            f"byte 80: the binary STL declares {count} triangles ({expected} bytes), "
            f"but the file has {size} bytes"
        )
    if not binary:
        _text(a)


def _text(a):
    if not (a == 10).any():
        raise MeshFileError(
            "a text STL without a line break (pymeshlab's importer would look for the end "
            "of its first line forever)"
        )
