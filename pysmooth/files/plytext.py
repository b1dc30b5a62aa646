"""Text PLY files whose numbers read back bit for bit.

pymeshlab's text PLY writer prints doubles with 16 significant digits and
floats with 7, so a text PLY saved by it can differ from what it held by a
unit in the last place (coordinates, quality) or more (float texture
coordinates).  ``binary_to_text`` rewrites the binary PLY pymeshlab writes
exactly: doubles with 17 significant digits, floats with 9, integers as
they are -- the shortest widths that always read back the same value.
Vectorised with numpy when every list of an element has one length (as in
pymeshlab's output: triangles); otherwise plyfile does it record by record.
"""

import numpy as np

from ..filecheck.ply import TYPES as _TYPES  # plylib's type names -> numpy

_FORMAT = {"f8": "%.17g", "f4": "%.9g"}


def _header(buf):
    end = buf.find(b"end_header")
    if end < 0:
        raise ValueError("no end_header")
    stop = buf.index(b"\n", end) + 1
    lines = buf[:stop].decode("latin-1").splitlines()
    elements, order = [], "<"
    for line in lines:
        w = line.split()
        if not w:
            continue
        if w[0] == "format":
            if w[1] == "ascii":
                raise ValueError("already text")
            order = "<" if w[1] == "binary_little_endian" else ">"
        elif w[0] == "element":
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            if w[1] == "list":
                elements[-1][2].append((w[4], _TYPES[w[2]], _TYPES[w[3]]))
            else:
                elements[-1][2].append((w[2], None, _TYPES[w[1]]))
    return lines, elements, order, stop


def _records(buf, pos, count, props, order):
    """The element's records as a structured array (every list of one
    length, read from the first record), or None if they are not."""
    offset, fields = pos, []
    for name, count_type, item_type in props:
        if count_type is None:
            fields.append((name, order + item_type))
            offset += np.dtype(item_type).itemsize
        else:
            k = int(np.frombuffer(buf, order + count_type, 1, offset)[0]) if count else 0
            fields.append(("count of " + name, order + count_type))
            fields.append((name, order + item_type, (k,)))
            offset += np.dtype(count_type).itemsize + k * np.dtype(item_type).itemsize
    dtype = np.dtype(fields)
    if pos + dtype.itemsize * count > len(buf):
        return None
    a = np.frombuffer(buf, dtype, count, pos)
    for name, count_type, _ in props:
        if count_type is not None and not np.all(a["count of " + name] == dtype[name].shape[0]):
            return None
    return a


def binary_to_text(src, dst):
    """Write the binary PLY ``src`` as a text PLY ``dst`` with every number
    exact (the header as it was, with ``format ascii 1.0``)."""
    with open(src, "rb") as fh:
        buf = fh.read()
    lines, elements, order, pos = _header(buf)
    columns = []
    for _, count, props in elements:
        a = _records(buf, pos, count, props, order)
        if a is None:
            return _with_plyfile(src, dst)
        pos += a.dtype.itemsize * count
        cols, fmts = [], []
        for name in a.dtype.names:
            v = a[name].reshape(count, -1)
            cols.append(v.astype(np.float64))
            fmts += [_FORMAT.get(a.dtype[name].base.str[1:], "%d")] * v.shape[1]
        columns.append((np.hstack(cols) if cols else np.zeros((count, 0)), fmts))
    head = [("format ascii 1.0" if line.startswith("format ") else line) for line in lines]
    with open(dst, "w", encoding="latin-1", newline="\n") as fh:
        fh.write("\n".join(head) + "\n")
        for table, fmts in columns:
            if len(table):
                np.savetxt(fh, table, fmt=fmts, delimiter=" ")
    return dst


def _with_plyfile(src, dst):
    from .._core.optional import require

    plyfile = require("plyfile", "scale")
    data = plyfile.PlyData.read(src, mmap=False)
    data.text = True
    data.write(dst)
    return dst
