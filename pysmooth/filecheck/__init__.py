"""Checks of untrusted mesh files before pymeshlab reads them.

pymeshlab's importers trust the files they read: a face naming a vertex
that does not exist, a header whose counts lie or a list longer than a
fixed buffer makes them read or write outside their arrays, and the
process dies (SIGSEGV, heap corruption, ``std::bad_alloc``).
``check_mesh_file`` reads the file once more, with numpy, and raises a
one-line ``MeshFileError`` (a ``ValueError``) naming the file, the line or
element and what is wrong, for OBJ, OFF, PLY and STL files; other formats
pass unchecked.  ``check_file_name`` refuses names pymeshlab cannot take.
What each format's check covers is in its module and in docs/files.md.
"""

import os

from . import obj, off, ply, stl
from .source import MeshFileError, Source

__all__ = ["CHECKED_FORMATS", "MeshFileError", "check_file_name", "check_mesh_file"]

_CHECKS = {".obj": obj.check, ".off": off.check, ".ply": ply.check, ".stl": stl.check}

# the formats whose files are checked before pymeshlab reads them
CHECKED_FORMATS = tuple(ext[1:] for ext in _CHECKS)


def printable_name(path):
    """``path`` as text that can be printed, whatever bytes it holds."""
    return os.fsencode(path).decode("utf-8", "backslashreplace")


def check_file_name(path):
    """Refuse a file name pymeshlab cannot be given: it takes only names
    that are valid UTF-8 (its functions take Python ``str`` converted to
    UTF-8) and contain no NUL."""
    raw = os.fsencode(path)
    if b"\0" in raw:
        raise MeshFileError("the file name contains a NUL byte", printable_name(path))
    try:
        raw.decode("utf-8")
    except UnicodeDecodeError:
        raise MeshFileError(
            "the file name is not valid UTF-8, which pymeshlab requires; rename the file",
            printable_name(path),
        ) from None


def check_mesh_file(path):
    """Raise ``MeshFileError`` if pymeshlab must not read the mesh file at
    ``path`` (by its extension: OBJ, OFF, PLY, STL; other files pass)."""
    check_file_name(path)
    check = _CHECKS.get(os.path.splitext(os.fspath(path))[1].lower())
    if check is None:
        return
    src = Source(path)
    try:
        if src.size == 0:
            raise MeshFileError("the file is empty")
        check(src)
    except MeshFileError as exc:
        raise MeshFileError(exc.detail, printable_name(path)) from None
