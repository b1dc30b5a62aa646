"""What an input file holds that the loaded mesh does not say: its
encoding (text or binary) and whether it stores vertex normals.

pymeshlab computes normals for every mesh it loads and forgets whether a
PLY was text or binary, so the command line asks the file itself, reading
its header (PLY, STL, OFF, legacy VTK, Gmsh) or searching it for a
keyword through a memory map (OBJ's ``vn`` lines, VTU's ``format=``), at
a cost far below that of the load (docs/files.md, "What an output keeps").
"""

import mmap
import os
import re

# output formats that can be written as text or binary, and what each
# writer calls the choice
ENCODED_FORMATS = ("ply", "stl", "vtk", "vtu", "msh")
ENCODINGS = ("ascii", "binary")

_HEADER_MAX = 1 << 16  # a PLY header longer than this is not looked at
_STL_HEADER, _STL_FACET = 84, 50


def extension(path):
    """The lower-case extension of ``path`` without its dot ("" if none)."""
    return os.path.splitext(os.fspath(path))[1].lower().lstrip(".")


def _head(path, size=_HEADER_MAX):
    with open(path, "rb") as fh:
        return fh.read(size)


def _mapped(path):
    """A read-only memory map of ``path`` (None for an empty file)."""
    with open(path, "rb") as fh:
        if os.fstat(fh.fileno()).st_size == 0:
            return None
        return mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)


def ply_header(path):
    """``(format, {element: [property names]})`` of a PLY file's header."""
    head = _head(path)
    end = head.find(b"end_header")
    lines = (head if end < 0 else head[:end]).decode("latin-1").splitlines()
    fmt, elements, current = None, {}, None
    for line in lines:
        words = line.split()
        if not words:
            continue
        if words[0] == "format" and len(words) > 1:
            fmt = words[1]
        elif words[0] == "element" and len(words) > 1:
            current = elements.setdefault(words[1], [])
        elif words[0] == "property" and current is not None and len(words) > 2:
            current.append(words[-1])
    return fmt, elements


def encoding(path):
    """ "ascii" or "binary" for a PLY, STL, legacy VTK, VTU or Gmsh MSH file;
    None for a format without the choice (or one not recognised)."""
    ext = extension(path)
    try:
        if ext == "ply":
            fmt = ply_header(path)[0]
            return None if fmt is None else ("ascii" if fmt == "ascii" else "binary")
        if ext == "stl":
            return _stl_encoding(path)
        if ext == "vtk":
            lines = _head(path, 1024).splitlines()
            word = lines[2].strip().upper() if len(lines) > 2 else b""
            return {b"ASCII": "ascii", b"BINARY": "binary"}.get(word)
        if ext == "vtu":
            return _search(path, rb"<DataArray[^>]*?format=\"(\w+)\"", {b"ascii": "ascii"}, "binary")
        if ext == "msh":
            m = re.search(rb"\$MeshFormat\s+\S+\s+(\d)", _head(path, 1024))
            return None if m is None else ("binary" if m.group(1) == b"1" else "ascii")
    except OSError:
        return None
    return None


def _stl_encoding(path):
    """As pymeshlab's importer decides (pysmooth/filecheck/stl.py): binary
    when the size is that of the triangle count at byte 80, or a byte above
    127 follows it."""
    size = os.path.getsize(path)
    head = _head(path, _STL_HEADER + 1000)
    if size >= _STL_HEADER:
        count = int.from_bytes(head[80:84], "little")
        if size == _STL_HEADER + _STL_FACET * count or any(b > 127 for b in head[_STL_HEADER:]):
            return "binary"
    return "ascii" if head[:5].lower() == b"solid" else "binary"


def _search(path, pattern, values, default):
    mm = _mapped(path)
    if mm is None:
        return None
    with mm:
        m = re.search(pattern, mm)
        return None if m is None else values.get(m.group(1).lower(), default)


def has_vertex_normals(path):
    """Whether the file stores vertex normals: PLY (``nx`` of the vertex
    element), OBJ (``vn`` lines), OFF (``NOFF`` and its variants), XYZ (six
    numbers a line), X3D (a ``Normal`` node), COLLADA (a ``NORMAL`` input).
    None for other formats (not known)."""
    ext = extension(path)
    try:
        if ext == "ply":
            return "nx" in ply_header(path)[1].get("vertex", [])
        if ext == "obj":
            return _search(path, rb"(?m)^(vn)[ \t]", {}, True) is not None
        if ext == "off":
            for line in _head(path, 4096).splitlines():
                word = line.split(b"#")[0].strip().split(b" ")[0]
                if word:
                    return word.upper().endswith(b"OFF") and b"N" in word.upper()[:-3]
            return False
        if ext == "xyz":
            for line in _head(path, 4096).splitlines():
                if line.strip() and not line.lstrip().startswith(b"#"):
                    return len(line.replace(b",", b" ").split()) >= 6
            return False
        if ext == "x3d":
            return _search(path, rb"<(Normal)[\s/>]", {}, True) is not None
        if ext == "dae":
            return _search(path, rb"semantic=\"(NORMAL)\"", {}, True) is not None
    except OSError:
        return None
    return None


def output_encoding(out, source=None, override=None):
    """The encoding to write ``out`` in: ``override`` ("ascii", "binary",
    from --ascii / --binary), else the encoding of ``source``, else binary;
    None for an output format without the choice (where an override is a
    one-line ValueError)."""
    ext = extension(out)
    if override is not None and override not in ENCODINGS:
        raise ValueError(f"encoding must be one of {', '.join(ENCODINGS)}, got {override!r}")
    if ext not in ENCODED_FORMATS:
        if override is not None:
            raise ValueError(
                f"--{override} applies to .{', .'.join(ENCODED_FORMATS)} outputs, not "
                f"{('.' + ext) if ext else 'a name without extension'}"
            )
        return None
    if override is not None:
        return override
    return (encoding(source) if source is not None else None) or "binary"
