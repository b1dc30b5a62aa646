"""Smoothing a binary PLY file larger than memory, file to file.

The mesh is never loaded whole.  Its arrays are read from the file in
chunks or through short-lived memory maps; an index from each vertex to its
faces is written beside the output as a temporary file; the vertices are cut
into parts along a space-filling (Morton) curve sized to the memory budget;
each part is filtered with its N-ring halo (``pysmooth.scale.partition``
says why that is exact) and its rows are written into the output file.
The result equals ``pysmooth.filter`` of the whole mesh, bit for bit, then
rounded to the file's coordinate type as any writer does.

Peak memory: about ``8 n + m`` bytes for the order of the vertices and the
markers (n vertices, m faces), plus the largest part's local mesh (about
900 bytes per vertex); the budget sets the part size.
"""

import os
import shutil
import tempfile

import numpy as np

from .._core import validate as valid
from .._core.optional import require
from ..apply import filter as apply_filter
from ..design import Design
from ..operator import Laplacian

# bytes one local vertex costs while its part is filtered, measured (VmHWM of
# a 10^8-vertex run): coordinates, signal, result and work in float64, the
# operator and its build scratch, local faces, index and marker arrays
BYTES_PER_LOCAL_VERTEX = 900
# local vertices per own vertex the part size allows for (a part of a few
# million vertices has a 20-ring halo of a few per cent; docs/scale.md)
HALO_ALLOWANCE = 1.2
CHUNK = 1 << 22  # elements per chunk of a streaming pass


def _read_layout(path):
    """(PlyData with memory-mapped vertex and face records, the number of
    vertices per face) of a binary PLY whose faces all have one size
    (checked)."""
    plyfile = require("plyfile", "scale")

    def read(arity):
        try:
            return plyfile.PlyData.read(path, mmap="r", known_list_len={"face": {"vertex_indices": arity}})
        except plyfile.PlyParseError as exc:
            raise ValueError(f"{path}: {exc}") from None

    data = None
    for arity in range(3, 9):  # plyfile checks the first face against the length given
        try:
            data = read(arity)
            break
        except ValueError as exc:
            if "unexpected list length" not in str(exc):
                raise
    if data is None:
        raise ValueError(f"{path}: faces of 3 to 8 vertices are read out of core")
    if data.text:
        raise ValueError(f"{path}: the out-of-core path reads binary PLY; this file is ASCII")
    names = [e.name for e in data.elements]
    if names[:2] != ["vertex", "face"]:
        raise ValueError(f"{path}: a PLY mesh with 'vertex' then 'face' elements is needed, found {names}")
    props = [p.name for p in data["face"].properties]
    if props != ["vertex_indices"]:
        raise ValueError(f"{path}: faces must hold one list 'vertex_indices', found {props}")
    counts = _face_counts(data["face"])
    for s in range(0, counts.size, CHUNK):
        block = counts[s : s + CHUNK]
        bad = np.flatnonzero(block != arity)
        if bad.size:
            raise ValueError(
                f"{path}: face {s + int(bad[0])} has {int(block[bad[0]])} vertices where the first has "
                f"{arity}; the out-of-core path needs faces of one size"
            )
    if arity < 3:
        raise ValueError(f"{path}: faces need at least 3 vertices")
    return data, arity


def _face_counts(face_el):
    """The list lengths of the face records: a strided view of the map."""
    mm = face_el.data
    dt = np.dtype(face_el.properties[0].len_dtype).newbyteorder(mm.dtype["vertex_indices"].base.byteorder)
    return np.ndarray((len(mm),), dtype=dt, buffer=mm, offset=0, strides=(mm.dtype.itemsize,))


def _morton_order(xyz_chunks, n):
    """Vertices sorted along a Morton curve of 21 bits per axis: compact runs
    of it are compact parts."""
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for c in xyz_chunks():
        lo = np.minimum(lo, c.min(axis=0))
        hi = np.maximum(hi, c.max(axis=0))
    scale = (2**21 - 1) / np.maximum(hi - lo, 1e-300)
    codes = np.empty(n, dtype=np.uint64)
    start = 0
    for c in xyz_chunks():
        q = ((c - lo) * scale).astype(np.uint64)
        code = np.zeros(len(c), dtype=np.uint64)
        for bit in range(21):
            for axis in range(3):
                code |= ((q[:, axis] >> np.uint64(bit)) & np.uint64(1)) << np.uint64(3 * bit + axis)
        codes[start : start + len(c)] = code
        start += len(c)
    order = np.argsort(codes, kind="stable").astype(np.int64)
    del codes
    return order


class _Records:
    """Fixed-size records of one element of a binary file: streamed in
    chunks with plain reads, gathered by index through a memory map that is
    dropped right after (so mapped pages do not pile up in the process)."""

    def __init__(self, path, offset, dtype, count, field=None):
        self.path, self.offset, self.dtype, self.count, self.field = path, offset, dtype, count, field

    def __len__(self):
        return self.count

    def chunk(self, start, stop):
        with open(self.path, "rb") as f:
            f.seek(self.offset + start * self.dtype.itemsize)
            block = np.fromfile(f, dtype=self.dtype, count=stop - start)
        return block if self.field is None else block[self.field]

    def take(self, index):
        mm = np.memmap(self.path, dtype=self.dtype, mode="r", offset=self.offset, shape=(self.count,))
        block = mm[index]
        del mm
        return block if self.field is None else block[self.field]


class _FaceIndex:
    """Faces of each vertex, as CSR in two temporary files."""

    def __init__(self, faces, n, folder, arity):
        # One array of n int64 is held (the counts, then the write cursors);
        # the two files are written through maps opened per chunk, so their
        # pages do not pile up in the process.
        m = len(faces)
        counts = np.zeros(n, dtype=np.int64)
        for s in range(0, m, CHUNK):
            block = np.asarray(faces.chunk(s, min(s + CHUNK, m))).reshape(-1)
            if block.size == 0:
                continue
            lo, hi = int(block.min()), int(block.max())
            if lo < 0 or hi >= n:
                bad = s + int(np.flatnonzero((block < 0) | (block >= n))[0]) // arity
                raise ValueError(f"face {bad} names a vertex outside 0 .. {n - 1}")
            counts[lo : hi + 1] += np.bincount(block - lo, minlength=hi - lo + 1)
        self.offsets_path = os.path.join(folder, "vertex_faces.offsets")
        self.faces_path = os.path.join(folder, "vertex_faces.ids")
        np.cumsum(counts, out=counts)  # inclusive ends, in place
        np.lib.format.open_memmap(self.offsets_path, mode="w+", dtype=np.int64, shape=(n + 1,)).flush()
        for s in range(0, n, CHUNK):
            offsets = np.load(self.offsets_path, mmap_mode="r+")
            offsets[0] = 0
            offsets[s + 1 : min(s + CHUNK, n) + 1] = counts[s : min(s + CHUNK, n)]
            offsets.flush()
            del offsets
        for e in range(n, 0, -CHUNK):  # inclusive ends -> starts (the cursors), in place
            s = max(e - CHUNK, 0)
            counts[s + 1 : e] = counts[s : e - 1].copy()
            counts[s] = counts[s - 1] if s > 0 else 0
        cursor = counts
        np.lib.format.open_memmap(self.faces_path, mode="w+", dtype=np.int32, shape=(m * arity,)).flush()
        for s in range(0, m, CHUNK):
            block = np.asarray(faces.chunk(s, min(s + CHUNK, m))).reshape(-1)
            fid = np.repeat(np.arange(s, s + len(block) // arity, dtype=np.int32), arity)
            order = np.argsort(block, kind="stable")
            v = block[order]
            first = np.r_[True, v[1:] != v[:-1]]
            group_start = np.flatnonzero(first)
            rank = np.arange(v.size) - np.repeat(group_start, np.diff(np.r_[group_start, v.size]))
            ids = np.load(self.faces_path, mmap_mode="r+")
            ids[cursor[v] + rank] = fid[order]
            ids.flush()
            del ids
            uniq = v[group_start]
            cursor[uniq] += np.diff(np.r_[group_start, v.size])
        del cursor, counts

    def faces_of(self, vertices):
        """Ids of the faces around the given vertices (a face once per
        corner among them: not unique, not sorted)."""
        offsets = np.load(self.offsets_path, mmap_mode="r")
        ids = np.load(self.faces_path, mmap_mode="r")
        a, b = offsets[vertices], offsets[vertices + 1]
        total = int((b - a).sum())
        if total == 0:
            return np.zeros(0, dtype=np.int64)
        starts = np.repeat(a - np.cumsum(b - a) + (b - a), b - a) + np.arange(total)
        out = np.asarray(ids[starts], dtype=np.int64)
        del offsets, ids
        return out


def smooth_ply(
    source,
    target,
    design,
    *,
    max_memory=4 << 30,
    weights="uniform",
    boundary="graph",
    progress=None,
    temp_dir=None,
    part_size=None,
):
    """Smooth the coordinates of the binary PLY ``source`` with ``design``
    and write ``target`` (same header, properties and encoding; vertex
    normals, if the file has them, recomputed from the smoothed surface),
    holding at most about ``max_memory`` bytes.  ``progress(done, total)``
    is called per part.  ``part_size`` (vertices per part) overrides the one
    the budget gives.  Returns a dict of what was done (parts, halo
    overhead, ...)."""
    if not isinstance(design, Design):
        raise TypeError(f"design must be a pysmooth design, got {type(design).__name__}")
    max_memory = valid.count(max_memory, "max_memory", minimum=1 << 20)
    data, arity = _read_layout(source)
    vmap, fmap = data["vertex"].data, data["face"].data
    vert = _Records(os.fspath(source), vmap.offset, vmap.dtype, len(vmap))
    faces = _Records(os.fspath(source), fmap.offset, fmap.dtype, len(fmap), field="vertex_indices")
    header_bytes = vmap.offset
    del vmap, fmap, data  # no map of the whole file stays open
    n, m = len(vert), len(faces)
    names = vert.dtype.names or ()
    for axis in "xyz":
        if axis not in names:
            raise ValueError(f"{source}: vertices have no {axis!r} property")

    def xyz(s, e):
        block = vert.chunk(s, e)
        return np.stack([block["x"], block["y"], block["z"]], axis=1).astype(np.float64)

    def chunks():
        for s in range(0, n, CHUNK):
            yield xyz(s, min(s + CHUNK, n))

    folder = tempfile.mkdtemp(
        prefix=f".pysmooth-{os.getpid()}-", dir=temp_dir or os.path.dirname(os.path.abspath(target))
    )
    try:
        index = _FaceIndex(faces, n, folder, arity)
        order = _morton_order(chunks, n)
        # held through the part loop: the order, the vertex and face markers
        fixed_cost = order.nbytes + n + m
        budget = max(max_memory - fixed_cost, 64 << 20)
        rings = design.degree
        if part_size is None:
            part_size = max(1024, int(budget / (BYTES_PER_LOCAL_VERTEX * HALO_ALLOWANCE)))
        part_size = valid.count(part_size, "part_size", minimum=1)
        parts = max(1, -(-n // part_size))
        out_path = os.path.join(folder, "result.npy")
        np.lib.format.open_memmap(out_path, mode="w+", dtype=np.float64, shape=(n, 3)).flush()
        local_total = 0
        # markers of the vertices and faces a part has reached (n + m bytes,
        # cleared after each part): ring growth without sorting whole sets
        vmark = np.zeros(n, dtype=bool)
        fmark = np.zeros(m, dtype=bool)
        for p in range(parts):
            own = np.sort(order[p * part_size : (p + 1) * part_size])
            vmark[own] = True
            reached = [own]
            frontier = own
            for ring in range(rings):
                fids = index.faces_of(frontier)
                fids = fids[~fmark[fids]]
                fmark[fids] = True  # faces touching rings 0 .. N - 1
                if ring == rings - 1:
                    break
                # a face may come up to three times here: cheaper than sorting it out
                vs = np.asarray(faces.take(fids), dtype=np.int64).reshape(-1)
                frontier = _distinct(vs[~vmark[vs]])
                if frontier.size == 0:
                    break
                vmark[frontier] = True
                reached.append(frontier)
            keep = np.flatnonzero(fmark)  # in the file's order
            fmark[keep] = False
            local_faces = np.asarray(faces.take(keep), dtype=np.int64)
            vs = local_faces.reshape(-1)
            outer = _distinct(vs[~vmark[vs]])  # ring N: on kept faces, not reached
            for r in reached:
                vmark[r] = False
            local = np.sort(np.concatenate(reached + [outer]))
            del reached, vs
            local_total += local.size
            F = np.searchsorted(local, local_faces)
            V = _gather_xyz(vert, local)
            L = Laplacian.from_mesh(V, F, weights=weights, boundary=boundary)
            Y = apply_filter(L, V, design)
            result = np.load(out_path, mmap_mode="r+")
            result[own] = Y[np.searchsorted(local, own)]
            result.flush()
            del result, L, Y, V, F, local_faces
            if progress is not None:
                progress(p + 1, parts)
        _write_like(source, target, header_bytes, vert, faces, out_path, arity)
        return {
            "vertices": n,
            "faces": m,
            "parts": parts,
            "part_size": part_size,
            "halo_overhead": local_total / n,
            "degree": rings,
        }
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _distinct(a):
    """The distinct values of an integer array, sorted (a sort, which beats
    hashing for these sizes)."""
    if a.size == 0:
        return a
    a = np.sort(a)
    return a[np.r_[True, a[1:] != a[:-1]]]


def _gather_xyz(vert, idx):
    block = vert.take(idx)
    return np.stack([block["x"], block["y"], block["z"]], axis=1).astype(np.float64)


def _write_like(source, target, header_bytes, vert, faces, result_path, arity):
    """``source`` with the vertex coordinates replaced by the result (and
    normals recomputed when it has them), written atomically to ``target``,
    streaming: the header and the faces are copied byte for byte."""
    n = len(vert)
    names = vert.dtype.names
    normals_path = None
    if all(k in names for k in ("nx", "ny", "nz")):
        normals_path = result_path + ".normals.npy"
        acc = np.lib.format.open_memmap(normals_path, mode="w+", dtype=np.float64, shape=(n, 3))
        del acc
        for s in range(0, len(faces), CHUNK):
            f = np.asarray(faces.chunk(s, min(s + CHUNK, len(faces))), dtype=np.int64)
            result = np.load(result_path, mmap_mode="r")
            a, b, c = result[f[:, 0]], result[f[:, 1]], result[f[:, 2]]
            del result
            fn = np.cross(b - a, c - a)  # area-weighted face normals
            acc = np.load(normals_path, mmap_mode="r+")
            for j in range(arity):
                np.add.at(acc, f[:, j], fn)
            acc.flush()
            del acc
    tmp = os.path.join(
        os.path.dirname(os.path.abspath(target)), f".pysmooth-{os.getpid()}-{os.path.basename(target)}.tmp"
    )
    try:
        with open(source, "rb") as src, open(tmp, "wb") as dst:
            dst.write(src.read(header_bytes))  # the header, unchanged
            for s in range(0, n, CHUNK):
                e = min(s + CHUNK, n)
                block = vert.chunk(s, e)
                result = np.load(result_path, mmap_mode="r")
                for j, k in enumerate("xyz"):
                    block[k] = result[s:e, j]
                del result
                if normals_path is not None:
                    acc = np.load(normals_path, mmap_mode="r")
                    nrm = acc[s:e] / np.maximum(np.linalg.norm(acc[s:e], axis=1, keepdims=True), 1e-300)
                    del acc
                    for j, k in enumerate(("nx", "ny", "nz")):
                        block[k] = nrm[:, j]
                dst.write(block.tobytes())
            src.seek(faces.offset)
            shutil.copyfileobj(src, dst, 1 << 24)  # faces and anything after them, unchanged
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
