"""PLY files against what pymeshlab's PLY importer (VCG's plylib) does with
them.

The importer allocates each element's count from the header before
reading (a lying count: ``vector::_M_default_append`` or
``std::bad_alloc``), copies list properties into fixed buffers (512 face
vertex indices, 32 texture coordinates or colours, 5 range-grid points;
in ASCII files any count fits the copy), skips the lists it does not want
with a one-byte count into a 512-byte buffer, reads a one-byte count
whatever the header declares except for lists of ``int``, checks only some
face indices (never the last corner of a polygon, never an edge or a
triangle strip), and reads a face, edge, strip or range-grid element it
could not map onto its own fields as uninitialised memory.

So a file passes only if its header is well formed (as plylib reads it:
lines of at most 500 bytes, integer element counts, known types) and
describes data pymeshlab reads as the PLY format means it, the data have
exactly the size (binary) or the numbers a line (ASCII, one element a
line) the header gives, and every list count and index is within what
the importer can hold and names an existing vertex.
"""

import os
import struct

import numpy as np

from .source import Batch, MeshFileError, Tokens, batches, shown, whitespace

# plylib's type names, the numpy type of each, and its size
TYPES = {
    "char": "i1",
    "int8": "i1",
    "uchar": "u1",
    "uint8": "u1",
    "short": "i2",
    "int16": "i2",
    "ushort": "u2",
    "uint16": "u2",
    "int": "i4",
    "int32": "i4",
    "uint": "u4",
    "uint32": "u4",
    "float": "f4",
    "float32": "f4",
    "double": "f8",
    "float64": "f8",
}
_CANON = {
    "i1": "char",
    "u1": "uchar",
    "i2": "short",
    "u2": "ushort",
    "i4": "int",
    "u4": "uint",
    "f4": "float",
    "f8": "double",
}
_LINE_MAX = 500  # plylib reads header lines of up to 510 bytes
_SKIP_BUFFER = 512  # bytes of a list the importer skips
_NAMED = ("vertex", "face", "edge", "tristrips", "range_grid", "camera")

# lists the importer copies: (element, property, item type, count type)
# in the order it tries them, with the most entries it holds
_FACE_LISTS = [("vertex_indices", "int", "uchar")] + [
    ("vertex_index", "int", "uchar"),
    ("vertex_index", "int", "char"),
    ("vertex_index", "int", "int"),
    ("vertex_indices", "int", "char"),
    ("vertex_indices", "int", "int"),
    ("vertex_indices", "uint", "uchar"),
    ("vertex_indices", "uint", "char"),
    ("vertex_indices", "uint", "int"),
    ("vertex_indices", "short", "char"),
    ("vertex_indices", "short", "uchar"),
    ("vertex_indices", "short", "int"),
    ("vertex_indices", "char", "uchar"),
]


class Prop:
    """A property: ``kind`` (canonical type), for a list ``count_kind``;
    what the importer does with it: ``stored`` (copied, else skipped),
    ``cap`` (most list entries it holds), ``least`` (fewest), ``index``
    (values must name a vertex)."""

    def __init__(self, name, kind, count_kind=None):
        self.name, self.kind, self.count_kind = name, kind, count_kind
        self.stored, self.cap, self.least, self.index = False, None, 0, False

    @property
    def is_list(self):
        return self.count_kind is not None

    def size(self):
        return np.dtype(TYPES[self.kind]).itemsize


class Element:
    def __init__(self, name, count, line):
        self.name, self.count, self.line, self.props = name, count, line, []

    def prop(self, name):
        return next((p for p in self.props if p.name == name), None)

    def label(self, i=None):
        return f"element {self.name}" + ("" if i is None else f" {i}")


def check(src):
    """Raise ``MeshFileError`` unless the PLY file in ``src`` is safe."""
    fmt, elements, comments, data_start = _header(src)
    nv = _importer_model(src, elements, comments)
    if fmt == "ascii":
        _check_ascii(src, elements, data_start, nv)
    else:
        _check_binary(src, elements, data_start, nv, "<" if fmt == "binary_little_endian" else ">")


# ------------------------------------------------------------------ header
def _header(src):
    a = src.a
    head = bytes(a[: min(src.size, 1 << 20)])
    if not head.startswith(b"ply"):
        raise MeshFileError("not a PLY file: it does not start with 'ply'")
    lines, pos = [], 0
    while True:
        nl = head.find(b"\n", pos)
        if nl < 0:
            raise MeshFileError("the header has no 'end_header' line")
        line = head[pos:nl]
        lines.append(line)
        pos = nl + 1
        if len(line) > _LINE_MAX:
            raise MeshFileError(f"header line {len(lines)} is longer than {_LINE_MAX} bytes")
        if _words(line)[:1] == [b"end_header"]:
            break
    fmt = _words(lines[1]) if len(lines) > 1 else []
    if (
        len(fmt) < 3
        or fmt[0] != b"format"
        or fmt[1] not in (b"ascii", b"binary_little_endian", b"binary_big_endian")
    ):
        raise MeshFileError(
            "header line 2: expected 'format ascii|binary_little_endian|binary_big_endian 1.0'"
        )
    elements, comments = [], []
    for n, line in enumerate(lines[2:-1], 3):
        w = _words(line)
        where = f"header line {n}"
        if not w:
            raise MeshFileError(f"{where}: an empty line")
        if w[0] in (b"comment", b"obj_info"):
            comments.append(line[len(w[0]) + 1 :] if line.startswith(w[0]) else b"")
        elif w[0] == b"element":
            if len(w) < 3 or not w[2].isdigit() or len(w[2]) > 10 or int(w[2]) >= 2**31:
                raise MeshFileError(f"{where}: expected 'element NAME COUNT' with a count below 2^31")
            elements.append(Element(w[1].decode("ascii", "replace"), int(w[2]), n))
        elif w[0] == b"property":
            if not elements:
                raise MeshFileError(f"{where}: a property before any element")
            kinds = [x.decode("ascii", "replace") for x in w[1:]]
            if kinds[:1] == ["list"]:
                if len(kinds) < 4 or kinds[1] not in TYPES or kinds[2] not in TYPES:
                    raise MeshFileError(f"{where}: expected 'property list COUNT_TYPE TYPE NAME'")
                prop = Prop(kinds[3], _CANON[TYPES[kinds[2]]], _CANON[TYPES[kinds[1]]])
                if prop.count_kind in ("float", "double"):
                    raise MeshFileError(f"{where}: a list count of type {kinds[1]}")
            else:
                if len(kinds) < 2 or kinds[0] not in TYPES:
                    raise MeshFileError(f"{where}: expected 'property TYPE NAME' with a PLY type")
                prop = Prop(kinds[1], _CANON[TYPES[kinds[0]]])
            elements[-1].props.append(prop)
        else:
            raise MeshFileError(f"{where}: unknown header keyword '{shown(w[0])}'")
    return fmt[1].decode(), elements, comments, pos


def _words(line):
    """plylib's header tokens: split at blanks, tabs and carriage returns."""
    return [w for w in line.replace(b"\t", b" ").replace(b"\r", b" ").split(b" ") if w]


# --------------------------------------------------- what the importer does
def _importer_model(src, elements, comments):
    """Mark the lists the importer copies and their limits; refuse the
    layouts it misreads.  Returns the vertex count."""
    seen = set()
    for e in elements:
        if e.name in _NAMED:
            if e.name in seen:
                raise MeshFileError(f"header line {e.line}: a second '{e.name}' element")
            seen.add(e.name)
    by_name = {e.name: e for e in elements}
    vertex = by_name.get("vertex")
    nv = vertex.count if vertex else 0

    def stored(element, name, kind, count_kind):
        prop = element.prop(name) if element else None
        if prop and prop.kind == kind and prop.count_kind == count_kind:
            prop.stored = True
            return prop
        return None

    face = by_name.get("face")
    faces = None
    for name, kind, count_kind in _FACE_LISTS:
        faces = stored(face, name, kind, count_kind)
        if faces:
            faces.cap, faces.least, faces.index = 255, 3, True
            break
    strips = grid = None
    if faces is None:
        strips = stored(by_name.get("tristrips"), "vertex_indices", "int", "int")
        if strips is None:
            grid = stored(by_name.get("range_grid"), "vertex_indices", "int", "uchar")
    for name in ("texcoord", "color"):
        extra = stored(face, name, "float", "uchar")
        if extra:
            extra.cap = 32
    edge = by_name.get("edge")
    if edge:
        ends = [edge.prop(n) for n in ("vertex1", "vertex2")]
        if edge.count and not all(p is not None and not p.is_list and p.kind == "int" for p in ends):
            raise MeshFileError(f"header line {edge.line}: an edge element without int vertex1 and vertex2")
        for p in ends:
            p.stored = p.index = True
    if face and face.count and faces is None:
        raise MeshFileError(
            f"header line {face.line}: no face list pymeshlab reads (e.g. 'property list uchar int "
            "vertex_indices'); it would read the faces from uninitialised memory"
        )
    for e, ok in (("tristrips", strips), ("range_grid", grid)):
        element = by_name.get(e)
        if element and element.count and ok is None:
            raise MeshFileError(
                f"header line {element.line}: a '{e}' element pymeshlab does not read (it needs "
                f"'property list {'int int' if e == 'tristrips' else 'uchar int'} vertex_indices' "
                "and no face list); it would read it from uninitialised memory"
            )
    if strips:
        strips.index = "strip"
    if grid:
        grid.cap, grid.index = 5, "grid"
        element = by_name["range_grid"]
        cols = rows = 0
        for c in comments:
            text = c.decode("ascii", "replace")
            if text.startswith("num_cols"):
                cols = _atoi(text[9:])
            if text.startswith("num_rows"):
                rows = _atoi(text[9:])
        if cols * rows != element.count:
            raise MeshFileError(
                f"header line {element.line}: the range grid has {element.count} points, but its "
                f"num_cols and num_rows comments give {cols} x {rows}"
            )
    for c in comments:
        if c.startswith(b"TextureFile"):
            name = bytes(x for x in c[12:] if 32 < x < 125)
            length = len(name)
            if b"<this>" in name:
                length += name.count(b"<this>") * (len(os.fsencode(os.path.basename(src.path))) - 6)
            if length > 200:
                raise MeshFileError("a TextureFile comment longer than pymeshlab's 255-byte buffer")
    return nv


def _atoi(text):
    text = text.strip()
    j = 1 if text[:1] in ("+", "-") else 0
    k = j
    while k < len(text) and text[k].isdigit():
        k += 1
    return int(text[:k]) if k > j else 0


def _list_rules(element, prop, i, counts, *, binary):
    """Raise unless list counts ``counts`` (records from ``i``) fit."""
    if not len(counts):
        return
    low = prop.least
    high = prop.cap
    if binary and not prop.stored:
        high = _SKIP_BUFFER // prop.size()
    bad = counts < low
    if high is not None:
        bad |= counts > high
    if bad.any():
        k = int(np.argmax(bad))
        what = "a list pymeshlab skips" if binary and not prop.stored else "a list"
        limit = f"{low} to {high}" if high is not None else f"at least {low}"
        raise MeshFileError(
            f"{element.label(i + k)}: {what} '{prop.name}' with {counts[k]} entries; pymeshlab's "
            f"importer takes {limit}"
        )


def _index_rules(element, prop, first_record, values, nv, records=None, per=1):
    """Raise unless every value names one of the ``nv`` vertices (-1 too
    in a range grid); value k is of record ``records[k]``, else ``k // per``."""
    if not len(values):
        return
    low = -1 if prop.index == "grid" else 0
    if values.min() >= low and values.max() < nv:
        return
    bad = (values < low) | (values >= nv)
    if bad.any():
        k = int(np.argmax(bad))
        rec = first_record + (int(records[k]) if records is not None else k // per)
        raise MeshFileError(
            f"{element.label(rec)}: '{prop.name}' names vertex {values[k]}, but the file has {nv}"
        )


def _strip_rules(element, counts, items, nv):
    """The importer's walk along triangle strips (-1 restarts one), which
    checks only the first index of each triangle."""
    if items.min(initial=0) < -1 or items.max(initial=-1) >= nv:
        bad = (items < -1) | (items >= nv)
        raise MeshFileError(
            f"{element.label()}: a strip names vertex {items[np.argmax(bad)]}, but the file has {nv}"
        )
    ends = np.cumsum(counts)
    for s, (start, n) in enumerate(zip(ends - counts, counts)):
        v = items[start : start + n]
        k = 0
        while k < n - 2:
            if v[k] < 0:
                raise MeshFileError(f"{element.label(s)}: a strip uses the restart -1 where a vertex is due")
            if v[k + 2] == -1:
                k += 3
                continue
            if v[k + 1] < 0:
                raise MeshFileError(f"{element.label(s)}: a strip uses the restart -1 where a vertex is due")
            k += 1


# ------------------------------------------------------------------ binary
def _check_binary(src, elements, pos, nv, order):
    a, size = src.a, src.size
    for e in elements:
        for p in e.props:
            if p.is_list and np.dtype(TYPES[p.count_kind]).itemsize != 1:
                if not p.stored or p.kind != "int":
                    what = "copies" if p.stored else "skips"
                    raise MeshFileError(
                        f"header line {e.line}: pymeshlab {what} list '{p.name}' reading a one-byte "
                        f"count, but its count is a {p.count_kind}; save it with 'list uchar'"
                    )
        pos = _binary_element(a, size, e, pos, nv, order)
    tail = a[pos:]
    if len(tail) and not np.isin(tail, (0, 9, 10, 13, 32)).all():
        raise MeshFileError(
            f"{len(tail)} bytes after the last element (byte {pos} on): does a count in the header lie?"
        )


def _binary_element(a, size, e, pos, nv, order):
    """Check element ``e`` starting at byte ``pos``; return where it ends."""
    if not e.count:
        return pos
    if not e.props:
        return pos
    fixed = sum(p.size() for p in e.props if not p.is_list)
    least = fixed + sum(np.dtype(TYPES[p.count_kind]).itemsize for p in e.props if p.is_list)
    if e.count * least > size - pos:
        raise MeshFileError(
            f"{e.label()}: the header declares {e.count} of them, at least {e.count * least} bytes, "
            f"but only {size - pos} bytes remain"
        )
    # assume every record has the first record's list counts: one stride
    layout, stride = _record_layout(a, size, e, pos, order)
    if layout is not None and pos + e.count * stride <= size:
        rec = a[pos : pos + e.count * stride].reshape(e.count, stride)
        uniform = True
        for p, off, n in layout:
            if p.is_list and n is not None:
                col = _column(rec, off, p.count_kind, order)
                if not (col == n).all():
                    uniform = False
                    break
        if uniform:
            for p, off, n in layout:
                if p.is_list:
                    counts = np.full(1, n)
                    _list_rules(e, p, 0, counts, binary=True)
                    csize = np.dtype(TYPES[p.count_kind]).itemsize
                    if p.index and n:
                        values = _column(rec, off + csize, p.kind, order, n).ravel()
                        if p.index == "strip":
                            _strip_rules(e, np.full(e.count, n), values, nv)
                        else:
                            first = (
                                _column(rec, off + csize, p.kind, order, 1).ravel()
                                if p.index == "grid"
                                else None
                            )
                            _index_rules(
                                e,
                                p,
                                0,
                                values if first is None else first,
                                nv,
                                per=1 if first is not None else n,
                            )
                elif p.index:
                    _index_rules(e, p, 0, _column(rec, off, p.kind, order).ravel(), nv)
            return pos + e.count * stride
    return _walk_records(a, size, e, pos, nv, order)


def _record_layout(a, size, e, pos, order):
    """[(prop, offset, list count)] of the record at ``pos``, and its size."""
    layout, off = [], 0
    for p in e.props:
        if p.is_list:
            csize = np.dtype(TYPES[p.count_kind]).itemsize
            if pos + off + csize > size:
                return None, 0
            n = int(np.frombuffer(a[pos + off : pos + off + csize].tobytes(), order + TYPES[p.count_kind])[0])
            if n < 0:
                return None, 0
            layout.append((p, off, n))
            off += csize + n * p.size()
        else:
            layout.append((p, off, None))
            off += p.size()
    return layout, off


def _column(rec, off, kind, order, n=1):
    """Values of a field of ``n`` entries at byte ``off`` of each record."""
    dt = np.dtype(order + TYPES[kind])
    block = np.ascontiguousarray(rec[:, off : off + n * dt.itemsize])
    return block.view(dt).reshape(len(rec), n).astype(np.int64 if dt.kind in "iu" else np.float64)


def _walk_records(a, size, e, pos, nv, order):
    """Records of varying list counts, one by one."""
    buf = memoryview(a)
    steps = []
    for p in e.props:
        if p.is_list:
            code = (
                order
                + {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I"}[TYPES[p.count_kind]]
            )
            steps.append((p, struct.Struct(code), p.size()))
        else:
            steps.append((p, None, p.size()))
    lists = {id(p): ([], []) for p, s, _ in steps if s is not None or p.index}
    for i in range(e.count):
        for p, fmt, isize in steps:
            if fmt is None:
                if p.index:
                    lists[id(p)][0].append(1)
                    lists[id(p)][1].append(pos)
                pos += isize
                continue
            if pos + fmt.size > size:
                raise MeshFileError(f"{e.label(i)}: the file ends inside it (the header declares {e.count})")
            n = fmt.unpack_from(buf, pos)[0]
            pos += fmt.size
            counts, offsets = lists[id(p)]
            counts.append(n)
            offsets.append(pos)
            if n < 0:
                raise MeshFileError(f"{e.label(i)}: list '{p.name}' with a negative count {n}")
            pos += n * isize
        if pos > size:
            raise MeshFileError(f"{e.label(i)}: the file ends inside it (the header declares {e.count})")
    for p, fmt, _ in steps:
        if fmt is None and not p.index:
            continue
        counts, offsets = (np.array(x, np.int64) for x in lists[id(p)])
        if fmt is not None:
            _list_rules(e, p, 0, counts, binary=True)
        if p.index:
            values, owner = _gather(a, offsets, counts, p.kind, order)
            if p.index == "strip":
                _strip_rules(e, counts, values, nv)
            elif p.index == "grid":
                firsts = counts > 0
                values, owner = _gather(
                    a, offsets[firsts], np.ones(int(firsts.sum()), np.int64), p.kind, order
                )
                _index_rules(e, p, 0, values, nv, np.flatnonzero(firsts)[owner])
            else:
                _index_rules(e, p, 0, values, nv, owner)
    return pos


def _gather(a, offsets, counts, kind, order):
    """Values of list entries (``counts`` of them at byte ``offsets``) and
    the record each comes from, read with views aligned to each offset's
    remainder (no Python loop, no per-byte index)."""
    dt = np.dtype(order + TYPES[kind])
    total = int(counts.sum())
    owner = np.repeat(np.arange(len(counts)), counts)
    start = np.repeat(offsets - (np.cumsum(counts) - counts) * dt.itemsize, counts)
    byte = start + np.arange(total) * dt.itemsize
    values = np.empty(total, np.int64)
    for r in range(dt.itemsize):
        pick = byte % dt.itemsize == r
        if pick.any():
            view = np.frombuffer(a, dt, offset=r, count=(len(a) - r) // dt.itemsize)
            values[pick] = view[(byte[pick] - r) // dt.itemsize]
    return values, owner


# ------------------------------------------------------------------- ascii
_ASCII_BLANKS = b" \t\r\v\f"


def _check_ascii(src, elements, pos, nv):
    a = src.a
    starts, ends, _ = src.lines(pos)
    # records are the lines that hold a number (the importer's fscanf skips
    # the others); a line starting with a blank is looked at closer
    lens = ends - starts
    first = a[np.minimum(starts, src.size - 1)]
    blank_start = (lens == 0) | whitespace(first, _ASCII_BLANKS)
    keep = ~blank_start
    for i in np.flatnonzero(blank_start & (lens > 0)):
        keep[i] = bool(bytes(a[starts[i] : ends[i]]).strip(_ASCII_BLANKS))
    rows = np.flatnonzero(keep)
    skip = bytes(a[:pos]).count(b"\n")  # header lines before the first data line
    at = 0
    for e in elements:
        if e.count > len(rows) - at:
            raise MeshFileError(
                f"{e.label()}: the header declares {e.count} of them, but only {len(rows) - at} "
                "data lines remain (one element a line)"
            )
        _ascii_element(a, starts, ends, rows[at : at + e.count], e, nv, skip)
        at += e.count
    if at < len(rows):
        i = rows[at]
        raise MeshFileError(
            f"line {skip + i + 1}: data after the last element ('{shown(a[starts[i] : ends[i]])}'): "
            "does a count in the header lie?"
        )


def _ascii_element(a, starts, ends, rows, e, nv, skip):
    done = 0
    for lo, hi in batches(starts[rows], ends[rows]):
        lines = rows[lo:hi]
        toks = Tokens(Batch(a, starts[lines], ends[lines]), _ASCII_BLANKS)
        _ascii_batch(toks, e, lines + skip, done, nv)
        done += hi - lo


def _ascii_batch(toks, e, lines, done, nv):
    """One batch of lines of element ``e`` (records ``done`` on)."""

    def where(i):
        return f"line {lines[i] + 1} ({e.label(done + i)})"

    at = toks.first.copy()  # the next token of each line
    ints, floats = [], []  # token indices that must be integers / numbers
    for p in e.props:
        if not p.is_list:
            (floats if p.kind in ("float", "double") else ints).append(at.copy())
            if p.index:  # an edge's end
                have = toks.count > at - toks.first
                values = np.where(have, toks.unsigned(np.minimum(at, len(toks.ts) - 1)), 0)
                _index_rules(e, p, done, values, nv)
            at += 1
            continue
        have = toks.count - (at - toks.first)
        if (have < 1).any():
            i = int(np.argmax(have < 1))
            raise MeshFileError(f"{where(i)}: has {toks.count[i]} numbers, too few for the header")
        counts = toks.unsigned(at)
        if (counts < 0).any():
            i = int(np.argmax(counts < 0))
            s, t = toks.ts[at[i]], toks.te[at[i]]
            raise MeshFileError(f"{where(i)}: list '{p.name}' has count '{shown(toks.b[s:t])}'")
        _list_rules(e, p, done, counts, binary=False)
        if ((at + 1 + counts) > toks.first + toks.count).any():
            i = int(np.argmax((at + 1 + counts) > toks.first + toks.count))
            raise MeshFileError(
                f"{where(i)}: list '{p.name}' of {counts[i]} entries does not fit on the line"
            )
        idx = np.repeat(at + 1 - (np.cumsum(counts) - counts), counts) + np.arange(int(counts.sum()))
        if p.kind in ("float", "double") or not p.stored:
            floats.append(idx)
        else:
            ints.append(idx)
        if p.index:
            values = toks.unsigned(idx) if p.index != "strip" else _signed(toks, idx)
            owner = np.repeat(np.arange(len(counts)), counts)
            if p.index == "strip":
                _strip_rules(e, counts, values, nv)
            elif p.index == "grid":
                has = counts > 0
                firsts = (at + 1)[has]
                _index_rules(e, p, done, _signed(toks, firsts), nv, np.flatnonzero(has))
            else:
                bad = values < 0
                if bad.any():
                    k = int(np.argmax(bad))
                    s, t = toks.ts[idx[k]], toks.te[idx[k]]
                    raise MeshFileError(
                        f"{where(int(owner[k]))}: '{p.name}' entry '{shown(toks.b[s:t])}' is not a vertex index"
                    )
                _index_rules(e, p, done, values, nv, owner)
        ints.append(at.copy())
        at += 1 + counts
    extra = toks.first + toks.count - at
    if (extra != 0).any():
        i = int(np.argmax(extra != 0))
        raise MeshFileError(
            f"{where(i)}: has {toks.count[i]} numbers, the header gives {toks.count[i] - extra[i]} (one element a line)"
        )
    for idx in ints:
        bad = ~_integer_tokens(toks, idx)
        if bad.any():
            k = int(np.argmax(bad))
            i = int(np.searchsorted(toks.first, idx[k], "right") - 1)
            s, t = toks.ts[idx[k]], toks.te[idx[k]]
            raise MeshFileError(f"{where(i)}: '{shown(toks.b[s:t])}' where an integer is due")
    for idx in floats:
        bad = ~_number_tokens(toks, idx)
        if bad.any():
            k = int(np.argmax(bad))
            i = int(np.searchsorted(toks.first, idx[k], "right") - 1)
            s, t = toks.ts[idx[k]], toks.te[idx[k]]
            raise MeshFileError(f"{where(i)}: '{shown(toks.b[s:t])}' is not a number")


def _signed(toks, idx):
    """Values of integer tokens that may carry a sign (-1 in strips)."""
    b = toks.b
    ts, te = toks.ts[idx], toks.te[idx]
    neg = b[ts] == 45
    plain = toks.unsigned(idx)
    if not neg.any():
        return plain
    out = plain.copy()
    body = np.array(
        [int(bytes(b[s:t])) if bytes(b[s + 1 : t]).isdigit() else -(2**40) for s, t in zip(ts[neg], te[neg])]
    )
    out[neg] = body
    return out


def _integer_tokens(toks, idx):
    """Whether tokens ``idx`` are integers C's scanf("%d") reads whole."""
    return toks.grammar()[1][idx]


def _number_tokens(toks, idx):
    """Whether tokens ``idx`` are numbers C's scanf("%f") reads whole."""
    return toks.grammar()[0][idx]
