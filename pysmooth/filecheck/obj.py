"""Wavefront OBJ files against what pymeshlab's OBJ importer does with them.

The importer counts ``v``, ``vt`` and ``vn`` lines in a first pass over raw
lines and allocates that many vertices, then parses in a second pass that
skips leading blanks and joins lines ending in a backslash; a line the two
passes count differently writes past the vertex array.  It reads a face
corner's vertex before checking its index (a polygon with a bad index
reads any address), accepts index 0 and the index one past the end, never
checks an ``l`` (edge) line, and takes a corner without a normal index to
name the normal of its vertex index whenever the file has normals.

So a file passes only if: every line is counted alike by both passes (no
leading blanks before ``v``/``vt``/``vn``, no ``vtx``-like keywords, no
continuation lines); every face corner is ``v``, ``v/t``, ``v//n`` or
``v/t/n`` with integers naming an existing element (a negative index
counts back from the elements read so far); ``f`` faces have three corners
or more, ``q`` quads four (0-based); ``l`` lines name two vertices that
exist; ZBrush ``#MRGB`` colours, if any, cover every vertex; material
files named by ``mtllib`` are regular files.
"""

import os

import numpy as np

from .source import Batch, MeshFileError, batches, shown, whitespace

_NUMBERS = bytes.maketrans(b"/fql", b"    ")  # corners to numbers
_V, _T, _N = 0, 1, 2  # fields of a corner


def check(src):
    """Raise ``MeshFileError`` unless the OBJ file in ``src`` is safe."""
    a = src.a
    last = src.size - 1
    starts, ends, raw_ends = src.lines()
    lens = ends - starts
    first = a[np.minimum(starts, last)]

    # a line's first three bytes (past its end: the newline, a blank)
    pos = starts + 1
    np.minimum(pos, last, out=pos)
    k1 = a[pos]
    pos += 1
    np.minimum(pos, last, out=pos)
    k2 = a[pos]
    del pos
    k0 = first
    kw = starts
    lead = np.flatnonzero((lens > 0) & _blank(first))
    if len(lead):  # blanks before the keyword: rare, so one by one
        kw = starts.copy()
        k0, k1, k2 = k0.copy(), k1.copy(), k2.copy()
        for i in lead:
            line = a[starts[i] : ends[i]]
            rest = np.flatnonzero(~_blank(line))
            kw[i] = starts[i] + (rest[0] if len(rest) else lens[i])
            nxt = a[kw[i] : min(kw[i] + 3, ends[i])].tolist() + [32, 32, 32]
            k0[i], k1[i], k2[i] = nxt[:3]
    end1, end2 = _blank(k1), _blank(k2)
    v0 = k0 == ord("v")
    is_v = v0 & end1
    is_vt = v0 & (k1 == ord("t")) & end2
    is_vn = v0 & (k1 == ord("n")) & end2
    kind = np.zeros(len(starts), np.int8)  # 1 f, 2 q, 3 l
    kind[(k0 == ord("f")) & end1] = 1
    kind[(k0 == ord("q")) & end1] = 2
    kind[(k0 == ord("l")) & end1] = 3

    # the first pass counts raw lines (a carriage return counts) longer
    # than 2 bytes by their first two bytes, whatever follows
    long = (raw_ends - starts > 2) & (first == ord("v"))
    if len(lead):
        r1 = a[np.minimum(starts + 1, last)]
    else:
        r1 = k1
    pre_v = long & ((r1 == 32) | (r1 == 9))
    pre_vt = long & (r1 == ord("t"))
    pre_vn = long & (r1 == ord("n"))

    problems = []
    odd = np.flatnonzero((pre_v != is_v) | (pre_vt != is_vt) | (pre_vn != is_vn))
    if len(odd):
        i = odd[0]
        text = shown(a[starts[i] : ends[i]])
        if kw[i] > starts[i]:
            why = "a 'v', 'vt' or 'vn' statement after leading blanks"
        elif is_v[i] or is_vt[i] or is_vn[i]:
            why = f"a truncated '{text}' statement"
        else:
            why = f"'{text}' starts like 'v', 'vt' or 'vn' but is none of them"
        problems.append(
            (
                i,
                f"{why}: pymeshlab's importer would count it apart from "
                "the vertices it reads and write past them",
            )
        )
    cont = np.flatnonzero((lens > 0) & (a[np.maximum(ends - 1, 0)] == ord("\\")))
    if len(cont):
        problems.append(
            (
                cont[0],
                "a line continued with a backslash: pymeshlab's importer "
                "counts vertices before joining lines (join it)",
            )
        )
    first_problem = min(problems)[0] if problems else len(starts)

    nv_total, nvt_total = int(is_v.sum()), int(is_vt.sum())
    sel = np.flatnonzero(kind)
    sel = sel[sel < first_problem]
    # how many of each precede each face line
    nv_before, nvt_before, nvn_before = (
        np.searchsorted(np.flatnonzero(x), sel).astype(np.int64) for x in (is_v, is_vt, is_vn)
    )
    counts = dict(nv=nv_total, nvt=nvt_total, has_vn=bool(pre_vn.any()))

    for lo, hi in batches(kw[sel], ends[sel]):
        lines = sel[lo:hi]
        found = _check_corners(
            a,
            lines,
            kw[lines],
            ends[lines],
            kind[lines],
            nv_before[lo:hi],
            nvt_before[lo:hi],
            nvn_before[lo:hi],
            counts,
        )
        if found is not None:
            problems.append(found)
            break
    if problems:
        line, what = min(problems)
        raise MeshFileError(f"line {line + 1}: {what}")

    _check_mrgb(a, starts, ends, first, nv_total)
    _check_materials(src, a, ends, kw, k0)


def _blank(x):
    """Blanks of the importer (and the newline, past a line's end)."""
    return (x == 32) | (x == 9) | (x == 13) | (x == 10)


def _check_corners(a, lines, starts, ends, kinds, nvb, nvtb, nvnb, counts):
    """(line, message) of the first bad corner of face lines (bytes
    [starts, ends) from their one-letter keyword on), or None."""
    batch = Batch(a, starts, ends)
    if _fast_corners_ok(batch, kinds, nvb, nvtb, nvnb, counts):
        return None
    b = batch.b
    size = len(b)
    ws = whitespace(b, b" \t\r\n")
    ws[batch.ls] = True  # the keyword
    dig = (b >= 48) & (b <= 57)
    minus = b == 45
    slash = b == 47

    def report(pos, what):
        i = int(batch.line_of(pos))
        s, e = pos, pos
        while s > batch.ls[i] and not ws[s - 1]:
            s -= 1
        while e < batch.le[i] and not ws[e]:
            e += 1
        return int(lines[i]), what.format(shown(b[s:e]))

    malformed = "malformed corner '{}' (corners are v, v/t, v//n or v/t/n)"
    # the masks are disjoint: they cover the buffer or a byte is foreign
    if sum(int(np.count_nonzero(m)) for m in (ws, dig, minus, slash)) != size:
        bad = ~(ws | dig | minus | slash)
        return report(int(np.argmax(bad)), "unexpected '{}' in a face (corners are v, v/t, v//n or v/t/n)")
    # '-' opens a number after a blank or '/'; '/' follows a digit (or the
    # '/' of '//') and precedes a number (or, once, a '/')
    mp = np.flatnonzero(minus)
    if len(mp):
        nxt, prv = b[np.minimum(mp + 1, size - 1)], b[mp - 1]
        bad = (mp + 1 >= size) | (nxt < 48) | (nxt > 57) | ~(ws[mp - 1] | (prv == 47))
        if bad.any():
            return report(int(mp[np.argmax(bad)]), malformed)
    sp = np.flatnonzero(slash)
    if len(sp):
        nxt, prv = b[np.minimum(sp + 1, size - 1)], b[sp - 1]
        nxt_num = ((nxt >= 48) & (nxt <= 57)) | (nxt == 45)
        prv_dig = (prv >= 48) & (prv <= 57)
        bad = (sp + 1 >= size) | ~(prv_dig | (prv == 47))
        bad |= ~(nxt_num | ((nxt == 47) & prv_dig))
        if bad.any():
            return report(int(sp[np.argmax(bad)]), malformed)

    # numbers: where a digit run starts, or its '-'
    ns = np.flatnonzero(dig[1:] & ~(dig[:-1] | minus[:-1])) + 1
    if len(mp):
        ns = np.union1d(ns[~minus[ns - 1]], mp)
    first = ws[ns - 1]  # the first number of its corner
    dd = (b[ns - 1] == 47) & (b[np.maximum(ns - 2, 0)] == 47)  # right after '//'
    try:
        vals = np.fromstring(b.tobytes().translate(_NUMBERS), dtype=np.int64, sep=" ")
    except ValueError:
        vals = np.zeros(0, np.int64)
    if len(vals) != len(ns):  # the grammar above makes this impossible
        return report(int(ns[0]) if len(ns) else 0, "cannot read the numbers of corner '{}'")

    order = np.arange(len(ns))
    rank = order - np.maximum.accumulate(np.where(first, order, 0))
    field = rank + dd
    prev_dd = np.zeros_like(dd)
    prev_dd[1:] = dd[:-1]
    bad = (rank > 2) | ((rank == 2) & (dd | prev_dd))
    if bad.any():
        return report(int(ns[np.argmax(bad)]), malformed)

    line = batch.line_of(ns)
    corner = np.cumsum(first) - 1  # each number's corner
    line_start = np.ones(len(ns), bool)
    line_start[1:] = line[1:] != line[:-1]
    corner_in_line = corner - np.maximum.accumulate(np.where(line_start, corner, 0))
    kind = kinds[line]
    nvb, nvtb, nvnb = nvb[line], nvtb[line], nvnb[line]
    is_v, is_t, is_n = field == _V, field == _T, field == _N
    problems = []

    ncorner = np.bincount(line[first], minlength=len(lines))
    need = np.array([0, 3, 4, 2])[kinds]
    bad_line = np.where(kinds == 2, ncorner != 4, ncorner < need)
    if bad_line.any():
        i = int(np.argmax(bad_line))
        what = {
            1: "a face needs 3 corners or more",
            2: "a 'q' quad needs 4 corners",
            3: "an 'l' line needs 2 vertices",
        }[int(kinds[i])]
        problems.append((int(batch.ls[i]), f"{what}, this one has {ncorner[i]}"))

    def outside(value, before, total=None):
        """Not an OBJ index of one of ``total`` elements, counting back
        from the ``before`` ones read so far when negative."""
        upper = before if total is None else total
        return ~(((value >= 1) & (value <= upper)) | ((value < 0) & (value >= -before)))

    v = vals
    fq = kind != 3
    checks = [
        (
            is_v & (kind == 1) & outside(v, nvb),
            lambda k: f"corner '{{}}' names a vertex that is not among the {nvb[k]} before it",
        ),
        (
            is_v & (kind == 2) & ~((v >= 0) & (v < nvb)),
            lambda k: f"'q' corner '{{}}' (0-based) names a vertex that is not among the {nvb[k]} before it",
        ),
        (
            (kind == 3) & is_v & (corner_in_line < 2) & ~((v >= 1) & (v <= counts["nv"])),
            lambda k: f"'l' names vertex '{{}}', but the file has {counts['nv']} vertices",
        ),
        (
            is_t & fq & outside(v, nvtb, counts["nvt"]),
            lambda k: f"corner '{{}}' names a texture coordinate that is not among the {counts['nvt']} vt",
        ),
        (
            is_n & fq & outside(v, nvnb),
            lambda k: f"corner '{{}}' names a normal that is not among the {nvnb[k]} vn before it",
        ),
    ]
    if counts["has_vn"]:
        has_n = np.zeros(int(corner[-1]) + 1 if len(corner) else 0, bool)
        has_n[corner[is_n]] = True
        checks.append(
            (
                is_v & fq & ~has_n[corner] & outside(v, nvnb),
                lambda k: (
                    f"corner '{{}}' has no normal index, so pymeshlab's importer takes its "
                    f"vertex index for one, but only {nvnb[k]} vn precede it"
                ),
            )
        )
    for mask, message in checks:
        if mask.any():
            k = int(np.argmax(mask))
            problems.append((int(ns[k]), message(k)))
    if not problems:
        return None
    pos, what = min(problems)
    return report(pos, what)


def _fast_corners_ok(batch, kinds, nvb, nvtb, nvnb, counts):
    """Whether a batch of ``f`` lines is surely good, proved cheaply (a
    few passes over its bytes, the extremes of each field): when all its
    corners have one form (v, v/t, v//n or v/t/n) without negative
    indices, and as many elements precede each of its lines (faces after
    vertices, the usual layout).  False sends the batch to the exact check,
    which finds the culprit."""
    if (kinds != 1).any():
        return False
    bounds = (nvb, nvtb, nvnb)
    if any(x[0] != x[-1] or x.min() != x.max() for x in bounds):
        return False
    b = batch.b
    raw = b.tobytes()
    if raw.translate(None, b"0123456789 \t\r\n/f") or raw.count(b"f") != len(batch.ls):
        return False  # another byte, a '-', or an 'f' off the keyword
    dig = b >= 48  # digits and the keyword
    ns = np.flatnonzero(dig[1:] & ~dig[:-1]) + 1
    del dig
    ns = ns[b[ns] <= 57]  # number starts (not the keyword)
    first = b[ns - 1] <= 32  # a corner's first number
    ntok = int(np.count_nonzero(first))
    if not ntok or len(ns) % ntok:
        return False
    k = len(ns) // ntok
    if k > 3 or not first[::k].all():
        return False
    nslash = raw.count(b"/")
    sp = np.flatnonzero(b == 47) if nslash else np.zeros(0, np.int64)
    if k == 1:
        form = "V" if nslash == 0 else None
    elif k == 3:
        ok = nslash == 2 * ntok and (sp[0::2] + 1 == ns[1::3]).all() and (sp[1::2] + 1 == ns[2::3]).all()
        form = "VTN" if ok and (b[sp - 1] >= 48).all() else None
    elif nslash == ntok:
        form = "VT" if (sp + 1 == ns[1::2]).all() and (b[sp - 1] >= 48).all() else None
    elif nslash == 2 * ntok:
        ok = (sp[0::2] + 1 == sp[1::2]).all() and (sp[1::2] + 1 == ns[1::2]).all()
        form = "VN" if ok and (b[sp[0::2] - 1] >= 48).all() else None
    else:
        form = None
    if form is None:
        return False
    try:
        vals = np.fromstring(raw.translate(_NUMBERS), dtype=np.int64, sep=" ")
    except ValueError:
        return False
    if len(vals) != len(ns):
        return False
    nv, nvt, nvn = (int(x[0]) for x in bounds)

    def within(x, upper):  # all in 1..upper (no negative index here)
        return bool(len(x) == 0 or (x.min() >= 1 and x.max() <= upper))

    limits = {"V": nv, "T": counts["nvt"], "N": nvn}
    if not all(within(vals[j::k], limits[f]) for j, f in enumerate(form)):
        return False
    if counts["has_vn"] and "N" not in form and not within(vals[0::k], nvn):
        return False
    corners = np.diff(np.searchsorted(ns[first], np.r_[batch.ls, len(b)]))
    return bool(corners.min() >= 3)


def _check_mrgb(a, starts, ends, first, nv):
    """ZBrush colours (``#MRGB`` comments, 8 hex digits a vertex) must
    cover every vertex: the importer copies one per vertex from them."""
    lens = ends - starts
    cand = np.flatnonzero((first == ord("#")) & (lens >= 5))
    if not len(cand):
        return
    s = starts[cand]
    mrgb = cand[
        (a[s + 1] == ord("M")) & (a[s + 2] == ord("R")) & (a[s + 3] == ord("G")) & (a[s + 4] == ord("B"))
    ]
    if not len(mrgb):
        return
    n = lens[mrgb]
    colours = int(np.where(n >= 14, (n - 14) // 8 + 1, 0).sum())
    if 0 < colours < nv:
        raise MeshFileError(
            f"line {mrgb[-1] + 1}: the #MRGB comments colour {colours} vertices, but the file "
            f"has {nv} (pymeshlab's importer would read colours past their end)"
        )


def _check_materials(src, a, ends, kw, k0):
    """Material files the importer opens (``mtllib`` names, and the OBJ's
    own name with .mtl when ``usemtl`` appears) must be regular files: it
    reads them to the end, so a device or a pipe never ends."""

    def keyword(word):
        cand = np.flatnonzero(k0 == word[0])
        cand = cand[ends[cand] - kw[cand] >= len(word)]
        for i, c in enumerate(word[1:] + b" ", 1):
            got = a[np.minimum(kw[cand] + i, len(a) - 1)]
            cand = cand[_blank(got) if c == 32 else got == c]
        return cand

    folder = os.path.dirname(os.path.abspath(src.path))
    names = []
    for i in keyword(b"mtllib"):
        line = a[kw[i] : ends[i]].tobytes()
        words = line.split()
        if len(words) < 2:
            continue
        name = words[1] if len(words) == 2 else line[7:]
        names.append((i, os.fsdecode(name)))
    if len(keyword(b"usemtl")):
        names.append((None, os.path.splitext(os.path.basename(src.path))[0] + ".mtl"))
    for i, name in names:
        path = os.path.join(folder, name)
        if os.path.exists(path) and not os.path.isfile(path):
            where = f"line {i + 1}: " if i is not None else ""
            raise MeshFileError(f"{where}material file {name} is not a regular file")
