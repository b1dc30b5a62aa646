"""OFF files against what pymeshlab's OFF importer does with them.

The importer allocates the vertex count of the header before reading (a
negative or inflated count: ``std::bad_alloc``), skips lines that are
empty or start with '#' or a carriage return, and splits the others at
blanks and tabs only.  It reads each face from one line, ``tokens[0]``
even when the file ended early; it checks the indices of triangles only
(a polygon or an edge reads any address), and a face followed by a single
colour-map index makes it write the colour into a face two places back
(before the first face, heap corruption).

So a file passes only if: its header line holds OFF with the flags it
supports (C, N, ST) and is followed by integer vertex and face counts; the
next data lines are exactly one vertex each (3 coordinates, 3 more for N,
2 texture coordinates for ST, 0 to 4 colour components for C, a single one
a colour-map index in 0..147), then exactly one face each (a count n of 2
or more, n vertex indices of existing vertices, then nothing or a 3 or 4
component colour); and nothing but blank lines and comments follows.
"""

import numpy as np

from .source import Batch, MeshFileError, Tokens, batches, shown

_BLANKS = b" \t\r"  # a carriage return only ends a line (checked first)
_COLOURMAP = 148  # entries of the importer's colour map


def check(src):
    """Raise ``MeshFileError`` unless the OFF file in ``src`` is safe."""
    a = src.a
    starts, ends, raw_ends = src.lines()
    lens = ends - starts
    first = a[np.minimum(starts, src.size - 1)]
    data = np.flatnonzero((lens > 0) & (first != ord("#")) & (first != 13))
    _no_inner_returns(a, starts, raw_ends, data)
    if not len(data):
        raise MeshFileError("no OFF header")

    def words(i):
        return a[starts[i] : ends[i]].tobytes().replace(b"\t", b" ").split(b" ")

    head = [w for w in words(data[0]) if w]
    where = f"line {data[0] + 1}"
    if not head or b"OFF" not in head[0]:
        raise MeshFileError(
            f"{where}: the first line is not an OFF header ('{shown(head[0] if head else b'')}')"
        )
    flags = head[0][: head[0].rfind(b"OFF")]
    if b"n" in flags or b"4" in flags:
        raise MeshFileError(
            f"{where}: {head[0].decode('ascii', 'replace')} files (4D or n-D) are not supported"
        )
    colour, normal, tex = b"C" in flags, b"N" in flags, b"ST" in flags
    body = 1
    counts = head[1:]
    if not counts:
        if len(data) < 2:
            raise MeshFileError(f"{where}: the header has no vertex and face counts")
        counts = [w for w in words(data[1]) if w]
        where = f"line {data[1] + 1}"
        body = 2
    if len(counts) < 3 or not all(c.isdigit() and len(c) < 10 for c in counts[:2]):
        raise MeshFileError(
            f"{where}: expected the vertex, face and edge counts, got '{shown(b' '.join(counts))}'"
        )
    nv, nf = int(counts[0]), int(counts[1])
    rows = data[body:]
    if len(rows) < nv + nf:
        raise MeshFileError(
            f"{where}: the header declares {nv} vertices and {nf} faces, but only "
            f"{len(rows)} data lines follow"
        )
    _check_vertices(a, starts, ends, rows[:nv], 3 + 3 * normal, 2 * tex, colour)
    _check_faces(a, starts, ends, rows[nv : nv + nf], nv)
    rest = rows[nv + nf :]
    if len(rest):
        nonblank = [i for i in rest[:1000] if a[starts[i] : ends[i]].tobytes().strip(b" \t")]
        if nonblank or len(rest) > 1000:
            i = nonblank[0] if nonblank else rest[1000]
            raise MeshFileError(
                f"line {i + 1}: data after the {nv} vertices and {nf} faces the header declares "
                f"('{shown(a[starts[i] : ends[i]])}'): does the header lie?"
            )


def _no_inner_returns(a, starts, raw_ends, data):
    """The importer keeps a carriage return inside a token: only one right
    before the newline (or the end of the file) is harmless."""
    is_data = np.zeros(len(starts), bool)
    is_data[data] = True
    for lo in range(0, len(a), 1 << 24):
        cr = np.flatnonzero(a[lo : lo + (1 << 24)] == 13) + lo
        if not len(cr):
            continue
        line = np.searchsorted(starts, cr, "right") - 1
        inner = (cr != raw_ends[line] - 1) & is_data[line]
        if inner.any():
            i = int(line[np.argmax(inner)])
            raise MeshFileError(f"line {i + 1}: a carriage return inside the line")


def _check_vertices(a, starts, ends, rows, base, tex, colour):
    """One vertex a line: ``base`` numbers (coordinates, normals), colour
    components (0 to 4 with C), ``tex`` texture coordinates."""
    for lo, hi in batches(starts[rows], ends[rows]):
        lines = rows[lo:hi]
        batch = Batch(a, starts[lines], ends[lines])
        toks = Tokens(batch, _BLANKS)
        extra = toks.count - base - tex
        bad = (extra < 0) | (extra > 4) if colour else extra != 0
        if bad.any():
            i = int(np.argmax(bad))
            want = f"{base + tex} to {base + tex + 4}" if colour else f"{base + tex}"
            raise MeshFileError(
                f"line {lines[i] + 1}: vertex {lo + i} has {toks.count[i]} numbers, expected {want} "
                "(one vertex a line)"
            )
        if colour and (extra == 1).any():
            one = np.flatnonzero(extra == 1)
            idx = toks.first[one] + base
            val = np.array([_atoi(toks.b[s:e].tobytes()) for s, e in zip(toks.ts[idx], toks.te[idx])])
            bad = (val < 0) | (val >= _COLOURMAP)
            if bad.any():
                i = int(one[np.argmax(bad)])
                raise MeshFileError(
                    f"line {lines[i] + 1}: vertex {lo + i} has colour-map index {val[np.argmax(bad)]}, "
                    f"the map has {_COLOURMAP} entries"
                )


def _atoi(text):
    """C's atoi: an optional sign and the digits that follow, else 0."""
    j = 1 if text[:1] in (b"+", b"-") else 0
    k = j
    while k < len(text) and 48 <= text[k] <= 57:
        k += 1
    return int(text[:k]) if k > j else 0


def _check_faces(a, starts, ends, rows, nv):
    """One face a line: a vertex count n >= 2, n indices below ``nv``, then
    nothing or a 3 or 4 component colour (a single colour-map index makes
    the importer write before its faces)."""
    for lo, hi in batches(starts[rows], ends[rows]):
        lines = rows[lo:hi]
        batch = Batch(a, starts[lines], ends[lines])
        toks = Tokens(batch, _BLANKS)

        def fail(i, what, lines=lines, lo=lo):
            raise MeshFileError(f"line {lines[i] + 1}: face {lo + i} {what}")

        n = toks.unsigned(toks.first)
        bad = n < 2
        if bad.any():
            i = int(np.argmax(bad))
            s, e = toks.ts[toks.first[i]], toks.te[toks.first[i]]
            fail(i, f"starts with '{shown(toks.b[s:e])}', not a vertex count of 2 or more")
        if (toks.count == 1).any():
            fail(
                int(np.argmax(toks.count == 1)),
                "has its vertex count alone on the line (write a face on one line)",
            )
        extra = toks.count - 1 - n
        bad = (extra < 0) | (extra == 1) | (extra > 4)
        if bad.any():
            i = int(np.argmax(bad))
            what = (
                f"has {toks.count[i] - 1} numbers after its vertex count {n[i]}"
                if extra[i] < 0 or extra[i] > 4
                else "has a single colour-map index after its vertices, which pymeshlab's "
                "importer writes into another face"
            )
            fail(i, what)
        total = int(n.sum())
        idx = np.repeat(toks.first + 1 - np.cumsum(n) + n, n) + np.arange(total)
        val = toks.unsigned(idx)
        bad = (val < 0) | (val >= nv)
        if bad.any():
            k = int(np.argmax(bad))
            i = int(np.searchsorted(np.cumsum(n), k, "right"))
            s, e = toks.ts[idx[k]], toks.te[idx[k]]
            fail(i, f"names vertex '{shown(toks.b[s:e])}', but the file has {nv} (0 to {nv - 1})")
