"""The bytes of a mesh file under check, and the tools the format checks
share: the file memory-mapped once as a numpy ``uint8`` array, its lines,
batches of lines, the tokens of a batch and their integer values, and the
one-line error a check raises.  Everything works on whole arrays (numpy),
never byte by byte in Python, so that checking a file costs a fraction of
reading it (docs/files.md, "untrusted files")."""

import mmap
import os

import numpy as np

# a batch of lines is cut at about this many bytes, to keep temporaries small
BATCH_BYTES = 1 << 22


class MeshFileError(ValueError):
    """A mesh file that pymeshlab must not be given.  ``detail`` says where
    (line, element, byte) and what is wrong, on one line; ``str`` adds the
    file name once the check knows it."""

    def __init__(self, detail, path=None):
        self.detail = detail
        self.path = path
        super().__init__(detail if path is None else f"{path}: {detail}")


def shown(text, limit=40):
    """Bytes of a file as a short printable string for a message."""
    if isinstance(text, np.ndarray):
        text = text.tobytes()
    s = text[:limit].decode("utf-8", "backslashreplace")
    s = "".join(c if c.isprintable() else repr(c)[1:-1] for c in s)
    return s + ("..." if len(text) > limit else "")


class Source:
    """A file memory-mapped read-only: ``a`` is its bytes as a numpy array
    (a view, nothing is copied), ``size`` their number."""

    def __init__(self, path):
        self.path = path
        with open(path, "rb") as fh:
            self.size = os.fstat(fh.fileno()).st_size
            if self.size:
                self.data = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)
            else:
                self.data = b""
        self.a = np.frombuffer(self.data, np.uint8)

    def lines(self, lo=0, hi=None):
        """(starts, ends, raw_ends) of the lines of bytes [lo, hi): split at
        b'\\n'; ``ends`` leave out the newline and one carriage return
        before it, ``raw_ends`` only the newline.  A last line without a
        newline counts; an empty tail after a final newline does not."""
        a = self.a
        hi = self.size if hi is None else hi
        parts = []
        for s in range(lo, hi, BATCH_BYTES * 4):
            e = min(hi, s + BATCH_BYTES * 4)
            parts.append(np.flatnonzero(a[s:e] == 10) + s)
        nl = np.concatenate(parts) if parts else np.zeros(0, np.int64)
        starts = np.empty(len(nl) + 1, np.int64)
        starts[0] = lo
        starts[1:] = nl + 1
        raw_ends = np.empty(len(nl) + 1, np.int64)
        raw_ends[:-1] = nl
        raw_ends[-1] = hi
        if starts[-1] >= hi:
            starts, raw_ends = starts[:-1], raw_ends[:-1]
        ends = raw_ends.copy()
        if len(ends):
            last = np.maximum(raw_ends - 1, 0)
            ends -= (raw_ends > starts) & (a[last] == 13)
        return starts, ends, raw_ends


def batches(starts, ends, limit=BATCH_BYTES):
    """Index ranges [lo, hi) of consecutive selected lines spanning about
    ``limit`` bytes each (at least one line per range)."""
    n = len(starts)
    if n == 0:
        return
    cum = np.cumsum(ends - starts + 1)
    lo = 0
    while lo < n:
        base = int(cum[lo - 1]) if lo else 0
        hi = max(int(np.searchsorted(cum, base + limit, "right")), lo + 1)
        yield lo, hi
        lo = hi


class Batch:
    """Lines [starts, ends) of a file (the ones a check selected, in order)
    as one buffer ``b`` in which line i is b[ls[i]:le[i]], lines separated
    by at least one b'\\n'.  ``b`` is a view of the file when the lines are
    adjacent in it, else a copy of just those lines.  Each start is a line's
    start or follows only blanks, each end excludes the newline."""

    def __init__(self, a, starts, ends):
        self.starts = starts
        n = len(starts)
        s0, e1 = int(starts[0]), int(ends[-1])
        gaps = starts[1:] - ends[:-1]
        # a gap of one or two bytes between lines is b'\n', b'\r\n' or
        # b'\n\n' (an empty line): whitespace, so the file itself serves
        if n == 1 or gaps.max() <= 2:
            self.b = a[s0:e1]
            self.ls = starts - s0
            self.le = ends - s0
            return
        lens = ends - starts
        step = lens + 1
        ls = np.zeros(n, np.int64)
        np.cumsum(step[:-1], out=ls[1:])
        total = int(step.sum())
        src = np.repeat(starts - ls, step)
        src += np.arange(total, dtype=np.int64)
        np.minimum(src, len(a) - 1, out=src)
        b = a[src]
        b[ls + lens] = 10
        self.b, self.ls, self.le = b, ls, ls + lens

    def line_of(self, pos):
        """Index (into this batch) of the line holding buffer position(s) ``pos``."""
        return np.searchsorted(self.ls, pos, "right") - 1


def whitespace(b, table):
    """Boolean mask of the bytes of ``b`` that ``table`` (bytes) lists."""
    rest = set(table)
    ws = None
    if {9, 10, 11, 12, 13} <= rest:  # a range: two comparisons
        ws = (b >= 9) & (b <= 13)
        rest -= {9, 10, 11, 12, 13}
    for c in sorted(rest):
        ws = b == c if ws is None else ws | (b == c)
    return ws


def token_bounds(b, ws):
    """Starts and ends (exclusive) of the runs of non-whitespace in ``b``."""
    if len(b) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    nonws = ~ws
    start = nonws.copy()
    start[1:] &= ws[:-1]
    end = nonws
    end[:-1] &= ws[1:]
    return np.flatnonzero(start), np.flatnonzero(end) + 1


class Tokens:
    """The blank-separated tokens of a ``Batch`` (``blanks``: the bytes that
    separate them within a line; newlines always do): bounds ``ts``/``te``,
    and per line the index of its first token and the number of them."""

    def __init__(self, batch, blanks):
        b = self.b = batch.b
        self.ws = whitespace(b, blanks + b"\n")
        self.ts, self.te = token_bounds(b, self.ws)
        self.first = np.searchsorted(self.ts, batch.ls)
        self.count = np.searchsorted(self.ts, batch.le) - self.first
        self._odd = self._grammar = self._all = None

    def odd(self):
        """Per token: whether it holds a byte that is not a decimal digit
        (found from those bytes alone, which are few in integer data)."""
        if self._odd is None:
            b = self.b
            dig = (b >= 48) & (b <= 57)
            self._odd_pos = pos = np.flatnonzero(~(dig | self.ws))
            self._odd_tok = np.searchsorted(self.ts, pos, "right") - 1
            self._odd = np.zeros(len(self.ts), bool)
            self._odd[self._odd_tok] = True
        return self._odd

    def grammar(self):
        """Per token, whether C's scanf reads it whole: (as a number with
        "%f", as an integer with "%d").  A token it reads in part, like
        '1-2' or '1.5.3', is read as two values and shifts all later ones."""
        if self._grammar is None:
            odd = self.odd()
            number, integer = ~odd, ~odd
            if odd.any():
                number, integer = number.copy(), integer.copy()
                self._odd_tokens(number, integer)
            self._grammar = number, integer
        return self._grammar

    def _odd_tokens(self, number, integer):
        b, ts, te = self.b, self.ts, self.te
        pos, tok = self._odd_pos, self._odd_tok
        c = b[pos]
        at_start = pos == ts[tok]
        prev = np.where(at_start, 32, b[np.maximum(pos - 1, 0)])
        nxt = np.where(pos + 1 < te[tok], b[np.minimum(pos + 1, len(b) - 1)], 32)
        pdig = (prev >= 48) & (prev <= 57)
        ndig = (nxt >= 48) & (nxt <= 57)
        e_prev = (prev == 101) | (prev == 69)
        exp = (c == 101) | (c == 69)
        sign = (c == 43) | (c == 45)
        dot = c == 46
        good = sign & at_start & (ndig | (nxt == 46))
        good |= sign & e_prev & ndig
        good |= dot & (pdig | ndig)
        good |= exp & (pdig | (prev == 46)) & (ndig | (nxt == 43) | (nxt == 45))
        bad = np.zeros(len(ts), bool)
        bad[tok[~good]] = True
        for mark in (dot, exp):  # one of each at most
            t = tok[mark]
            bad[t[1:][t[1:] == t[:-1]]] = True
        if dot.any() and exp.any():  # the point before the exponent
            e_pos, e_tok = pos[exp], tok[exp]
            j = np.searchsorted(e_pos, pos[dot]) - 1
            after = (j >= 0) & (e_tok[np.maximum(j, 0)] == tok[dot])
            bad[tok[dot][after]] = True
        # words scanf and numpy both read whole
        for t in np.flatnonzero(bad)[:10000]:
            word = bytes(b[ts[t] : te[t]]).lower().lstrip(b"+-")
            if word in (b"nan", b"inf", b"infinity"):
                bad[t] = False
        number[:] = ~bad  # a token without odd bytes is not bad
        # integers: a sign, first, is the only byte that is not a digit
        nodd = np.bincount(tok, minlength=len(ts))
        signed = np.zeros(len(ts), bool)
        signed[tok[sign & at_start & ndig]] = True
        integer |= signed & (nodd == 1)

    def unsigned(self, idx):
        """Values of tokens ``idx`` as decimal integers; -1 where a token is
        not one (a sign, a point, a letter) or has more than 18 digits."""
        odd = self.odd()
        ts, te = self.ts[idx], self.te[idx]
        if not odd.any():  # integers only: numpy parses them all at once
            if self._all is None:
                self._all = np.fromstring(self.b.tobytes(), dtype=np.int64, sep=" ")
            if len(self._all) == len(self.ts):
                return np.where(te - ts <= 18, self._all[idx], -1)
        ok = ~odd[idx] & (te - ts <= 18)
        val = np.full(len(idx), -1, np.int64)
        if ok.any():
            val[ok] = int_values(self.b, ts[ok], te[ok])
        return val


def int_values(b, ts, te):
    """Values of tokens already known to be (signed) decimal integers."""
    if len(ts) == 0:
        return np.zeros(0, np.int64)
    neg = b[ts] == 45
    start = ts + (neg | (b[ts] == 43))
    val = np.zeros(len(ts), np.int64)
    length = te - start
    scale = np.ones(len(ts), np.int64)
    for k in range(int(length.max())):
        live = length > k
        pos = te[live] - 1 - k
        val[live] += (b[pos].astype(np.int64) - 48) * scale[live]
        scale[live] *= 10
    return np.where(neg, -val, val)
