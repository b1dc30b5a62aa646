"""Untrusted mesh files: every file that made pymeshlab's importers crash
the process (SIGSEGV, heap corruption, std::bad_alloc, a pybind error
dump) is refused with one line naming the file, the place and the fault;
valid files of every checked format still load (pysmooth.filecheck,
docs/files.md)."""

import os
import random
import struct
import subprocess
import sys

import numpy as np
import pymeshlab
import pytest
from conftest import sample_path

from pysmooth.filecheck import MeshFileError, check_mesh_file
from pysmooth.files import load_meshset, sample_mesh_path

V4 = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
OFF4 = "OFF\n4 {nf} 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"


def cli(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "pysmooth", *map(os.fsdecode, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        errors="replace",
        timeout=300,
    )


def one_error_line(r):
    assert r.returncode == 1, (r.returncode, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("pysmooth: error: cannot "), r.stderr
    return lines[0]


def write(path, data):
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    return path


def ply(header, body, fmt="binary_little_endian", vertices=True):
    lines = ["ply", f"format {fmt} 1.0"]
    if vertices:
        lines += ["element vertex 4", "property float x", "property float y", "property float z"]
    head = ("\n".join(lines + header + ["end_header"]) + "\n").encode()
    if vertices:
        v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], "<f4").tobytes()
        if fmt == "ascii":
            v = b"0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
        head += v
    return head + body


def faces_u8(*faces):
    return b"".join(struct.pack(f"<B{len(f)}i", len(f), *f) for f in faces)


FACE = ["element face 1", "property list uchar int vertex_indices"]

# (file name, content, words the one-line message must hold): each of these
# crashed pymeshlab's importer (or read or wrote out of its arrays)
CRASHERS = [
    ("face999.obj", V4 + "f 2 4 999\n", ["line 5", "'999'", "4 before it"]),
    ("polygon.obj", V4 + "f 1 2 3 9999999\n", ["line 5", "'9999999'"]),
    ("one_past.obj", V4 + "f 1 2 3\nf 1 2 5\n", ["line 6", "'5'"]),
    ("zero.obj", V4 + "f 0 1 2\n", ["line 5", "'0'"]),
    ("negative.obj", V4 + "f -1 -2 -5\n", ["line 5", "'-5'"]),
    ("slashes.obj", V4 + "vt 0 0\nf 1/1 2/1 3/7\n", ["line 6", "'3/7'", "texture"]),
    ("normals.obj", V4 + "vn 0 0 1\nf 1//1 2//1 3//2\n", ["'3//2'", "normal"]),
    ("implicit_normal.obj", V4 + "vn 0 0 1\nf 1 2 3\n", ["'2'", "no normal index"]),
    ("edge.obj", V4 + "f 1 2 3\nl 1 999\n", ["line 6", "'l'", "999"]),
    ("leading_blank.obj", " v 0 0 0\n v 1 0 0\n" + V4 + "f 1 2 3\n", ["line 1", "leading blanks"]),
    ("vtx.obj", V4 + "vtx 0 0\nvt 0 0\nf 1/1 2/1 3/1\n", ["line 5", "vtx"]),
    ("continued.obj", "v 0 0 \\\n0\n" + V4 + "f 1 2 3\n", ["line 1", "backslash"]),
    ("garbage.obj", V4 + "f 1 2 x\n", ["line 5", "'x'"]),
    ("mrgb.obj", "#MRGB ffffffff\n" + V4 + "f 1 2 3\n", ["#MRGB", "1 vertices"]),
    ("mtl.obj", "mtllib /dev/zero\n" + V4 + "f 1 2 3\n", ["line 1", "/dev/zero", "regular file"]),
    ("face999.off", OFF4.format(nf=1) + "3 1 2 999\n", ["line 7", "'999'"]),
    ("polygon.off", OFF4.format(nf=1) + "4 0 1 2 99999\n", ["line 7", "'99999'"]),
    ("index4.off", OFF4.format(nf=1) + "3 1 2 4\n", ["line 7", "'4'"]),
    ("edge.off", OFF4.format(nf=1) + "2 0 99999\n", ["line 7", "'99999'"]),
    ("colourmap.off", OFF4.format(nf=2) + "3 0 1 2 5\n3 0 2 3 7\n", ["line 7", "colour-map index"]),
    ("short.off", OFF4.format(nf=3) + "3 0 1 2\n", ["line 2", "3 faces", "5 data lines"]),
    ("negative_count.off", "OFF\n-1 1 0\n0 0 0\n", ["line 2", "'-1 1 0'"]),
    (
        "trailing.off",
        OFF4.format(nf=1) + "3 0 1 2\n3 0 1 3\n",
        ["line 8", "after the 4 vertices and 1 faces"],
    ),
    (
        "shifted.off",
        OFF4.format(nf=1).replace("0 0 1\n", "0 0 1 0.5\n") + "3 0 1 2\n",
        ["line 6", "4 numbers"],
    ),
    (
        "lie.ply",
        ply(["element face 1000000000"] + FACE[1:], faces_u8([0, 1, 2])),
        ["element face", "1000000000"],
    ),
    (
        "lie_vertices.ply",
        b"ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\n"
        b"property float y\nproperty float z\nend_header\n0 0 0\n",
        ["element vertex", "1000000000"],
    ),
    (
        "negative_count.ply",
        b"ply\nformat binary_little_endian 1.0\nelement vertex -5\nproperty float x\n"
        b"property float y\nproperty float z\nend_header\n" + bytes(48),
        ["header line 3"],
    ),
    (
        "no_count.ply",
        b"ply\nformat binary_little_endian 1.0\nelement vertex\nproperty float x\nend_header\n" + bytes(48),
        ["header line 3", "COUNT"],
    ),
    ("quad.ply", ply(FACE, faces_u8([0, 1, 2, 99999999])), ["element face 0", "99999999"]),
    ("index.ply", ply(FACE, faces_u8([0, 1, 4])), ["element face 0", "vertex 4"]),
    (
        "int_count.ply",
        ply(
            ["element face 1", "property list int int vertex_indices"],
            struct.pack("<i", 600) + struct.pack("<600i", *([0, 1, 2] * 200)),
        ),
        ["element face 0", "600 entries", "3 to 255"],
    ),
    (
        "texcoord.ply",
        ply(
            FACE + ["property list uchar float texcoord"],
            faces_u8([0, 1, 2]) + struct.pack("<B200f", 200, *([0.5] * 200)),
        ),
        ["texcoord", "200 entries", "0 to 32"],
    ),
    (
        "skipped.ply",
        ply(
            FACE + ["property list uchar double junk"],
            faces_u8([0, 1, 2]) + struct.pack("<B255d", 255, *([0.5] * 255)),
        ),
        ["junk", "255 entries", "0 to 64"],
    ),
    (
        "ascii_list.ply",
        ply(FACE, b"1000 " + b" ".join([b"0 1 2"] * 334) + b"\n", "ascii"),
        ["element face 0", "1000 entries"],
    ),
    (
        "ascii_shift.ply",
        ply(FACE, b"3 0 1 2\n", "ascii").replace(b"0 0 1\n", b"0 0 1-2\n"),
        ["line 13", "'1-2'"],
    ),
    (
        "count_type.ply",
        ply(["element face 1", "property list int uint vertex_indices"], struct.pack("<i3I", 3, 0, 1, 2)),
        ["one-byte count", "list uchar"],
    ),
    (
        "no_faces_read.ply",
        ply(["element face 1", "property list ushort int vertex_indices"], struct.pack("<H3i", 3, 0, 1, 2)),
        ["no face list pymeshlab reads"],
    ),
    (
        "edge.ply",
        ply(
            ["element edge 1", "property int vertex1", "property int vertex2"],
            struct.pack("<ii", 0, 99999999),
        ),
        ["element edge 0", "99999999"],
    ),
    (
        "strip.ply",
        ply(
            ["element tristrips 1", "property list int int vertex_indices"],
            struct.pack("<i5i", 5, 0, -1, 2, 3, 1),
        ),
        ["element tristrips 0", "restart"],
    ),
    ("tail.ply", ply(FACE, faces_u8([0, 1, 2]) + b"junk"), ["4 bytes after the last element"]),
    (
        "long_line.ply",
        ply(["comment " + "x" * 600] + FACE, faces_u8([0, 1, 2])),
        ["header line 7", "500 bytes"],
    ),
    (
        "texture_name.ply",
        ply(["comment TextureFile " + "a" * 300] + FACE, faces_u8([0, 1, 2])),
        ["TextureFile"],
    ),
    (
        "twice.ply",
        ply(["element vertex 1", "property float x"] + FACE, bytes(4) + faces_u8([0, 1, 2])),
        ["a second 'vertex' element"],
    ),
    ("hang.stl", b"solid " + b"x" * 100, ["line break", "forever"]),
    (
        "lie.stl",
        b"binary stl".ljust(80, b"\xff") + struct.pack("<I", 100000000) + bytes(150) + b"\xff" * 4,
        ["byte 80", "100000000 triangles"],
    ),
]


@pytest.mark.parametrize("name, content, words", CRASHERS, ids=[c[0] for c in CRASHERS])
def test_check_refuses_each_crasher_in_one_line(tmp_path, name, content, words):
    path = write(tmp_path / name, content)
    with pytest.raises(MeshFileError) as err:
        check_mesh_file(path)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and "\n" not in message
    for w in words:
        assert w in message, message
    with pytest.raises(ValueError, match=f"^cannot read mesh {path}: "):
        load_meshset(path)


# the ones that killed `pysmooth smooth` outright before the check
KILLERS = [
    "face999.off",
    "polygon.obj",
    "polygon.off",
    "colourmap.off",
    "leading_blank.obj",
    "quad.ply",
    "ascii_list.ply",
    "skipped.ply",
    "no_count.ply",
    "lie.ply",
    "negative_count.ply",
]


@pytest.mark.parametrize("name", KILLERS)
def test_cli_survives_files_that_crashed_it(tmp_path, name):
    content = dict((c[0], c[1]) for c in CRASHERS)[name]
    write(tmp_path / name, content)
    r = cli("smooth", name, "out.ply", "-q", cwd=tmp_path)
    line = one_error_line(r)
    assert f"cannot read mesh {name}: " in line
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]  # nothing written


def test_file_names_that_are_not_utf8(tmp_path):
    if sys.platform == "darwin":
        pytest.skip("macOS file names are always UTF-8")
    src = tmp_path / "bunny.obj"
    src.write_bytes(open(sample_path("cube.obj"), "rb").read())
    bad_in = os.fsencode(tmp_path) + b"/cube\xff.obj"
    try:
        os.link(src, bad_in)
    except OSError:
        pytest.skip("the file system refuses non-UTF-8 names")
    r = cli("smooth", os.fsdecode(bad_in), "out.ply", "-q", cwd=tmp_path)
    line = one_error_line(r)
    assert "cube\\xff.obj" in line and "not valid UTF-8" in line
    assert "incompatible function arguments" not in r.stderr
    r = cli("smooth", "bunny.obj", os.fsdecode(b"out\xfe.ply"), "-q", cwd=tmp_path)
    line = one_error_line(r)
    assert "cannot write out\\xfe.ply" in line and "not valid UTF-8" in line
    assert sorted(os.listdir(tmp_path)) == sorted(["bunny.obj", os.fsdecode(b"cube\xff.obj")])


SAMPLES = [
    "bunny.obj",
    "cow.obj",
    "airplane.obj",
    "cube.obj",
    "bunny10k_textured.obj",
    "bone.ply",
    "colored_airplane.ply",
    "rangemaps/face000.ply",
]


@pytest.mark.parametrize("name", SAMPLES)
def test_pymeshlab_samples_pass(name):
    check_mesh_file(sample_mesh_path(name))


def _saved_forms(tmp_path):
    """A textured, coloured mesh saved by pymeshlab in every checked form."""
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(sample_path("bunny10k_textured.obj"))
    ms.compute_color_by_function_per_vertex()
    out = []
    for name, kw in [
        ("a.ply", {}),
        ("b.ply", {"binary": False}),
        ("c.obj", {}),
        ("d.off", {}),
        ("e.stl", {}),
        ("f.stl", {"binary": False}),
    ]:
        ms.save_current_mesh(str(tmp_path / name), **kw)
        out.append(tmp_path / name)
    return out


def test_files_pymeshlab_writes_pass_and_load(tmp_path):
    for path in _saved_forms(tmp_path):
        check_mesh_file(path)
        assert load_meshset(path).current_mesh().vertex_number() > 0


VALID_EDGE_CASES = [
    (
        "mixed.obj",
        V4 + "vt 0 0\nvn 0 0 1\nvn 0 1 0\nvn 1 0 0\nvn 1 1 1\nf 1/1/1 2//2 3/1/3\nf -1 -2 -3 -4\n"
        "usemtl x\ns 1\nf 1 2 3\nq 0//1 1//2 2//3 3//4\nl 1 2\n",
    ),
    ("crlf.obj", (V4 + "f 1 2 3\n").replace("\n", "\r\n")),
    ("interleaved.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 0 0 1\nf 1 -1 3\n"),
    (
        "comments.off",
        "# c\nOFF\n# c\n4 2 0\n\n0 0 0\n1 0 0\n# c\n0 1 0\n0 0 1\n3 0 1 2 255 0 0\n4 0 1 2 3\n# end\n",
    ),
    ("inline_counts.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
    ("colours.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0.5 0.5 0.5\n0 1 0 7\n3 0 1 2\n"),
]


@pytest.mark.parametrize("name, content", VALID_EDGE_CASES, ids=[c[0] for c in VALID_EDGE_CASES])
def test_valid_edge_cases_pass(tmp_path, name, content):
    check_mesh_file(write(tmp_path / name, content))


def test_binary_ply_of_mixed_polygons(tmp_path):
    """Faces of varying sizes take the record-by-record walk; a bad last
    corner of a quad (which the importer never checks) is found there."""
    faces = [[0, 1, 2], [0, 1, 2, 3], [1, 2, 3], [0, 2, 3, 1, 0]]
    good = write(
        tmp_path / "good.ply",
        ply(
            ["element face 4", FACE[1], "property uchar red"], b"".join(faces_u8(f) + b"\x07" for f in faces)
        ),
    )
    check_mesh_file(good)
    assert load_meshset(good).current_mesh().face_number() > 0
    faces[1][3] = 4
    bad = write(
        tmp_path / "bad.ply",
        ply(
            ["element face 4", FACE[1], "property uchar red"], b"".join(faces_u8(f) + b"\x07" for f in faces)
        ),
    )
    with pytest.raises(MeshFileError, match="element face 1: 'vertex_indices' names vertex 4"):
        check_mesh_file(bad)


def test_big_binary_ply_is_checked_in_bulk(tmp_path):
    """10^6 faces: checked with a handful of numpy passes (the record
    walk would visit each face in Python)."""
    n = 1000
    x, y = np.meshgrid(np.arange(n, dtype="<f4"), np.arange(n, dtype="<f4"))
    verts = np.c_[x.ravel(), y.ravel(), np.zeros(n * n, "<f4")]
    i = np.arange(n * n).reshape(n, n)
    a, b, c = i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, :-1].ravel()
    tri = np.zeros(len(a), [("n", "u1"), ("v", "<i4", 3)])
    tri["n"], tri["v"] = 3, np.c_[a, b, c]
    head = (
        f"ply\nformat binary_little_endian 1.0\nelement vertex {n * n}\nproperty float x\nproperty float y\n"
        f"property float z\nelement face {len(tri)}\nproperty list uchar int vertex_indices\nend_header\n"
    )
    path = write(tmp_path / "grid.ply", head.encode() + verts.tobytes() + tri.tobytes())
    import pysmooth.filecheck.ply as plycheck

    walked = []
    original = plycheck._walk_records
    plycheck._walk_records = lambda *a: walked.append(1) or original(*a)
    try:
        check_mesh_file(path)
        tri["v"][-1, 2] = n * n
        with open(path, "r+b") as fh:
            fh.seek(-4, 2)
            fh.write(struct.pack("<i", n * n))
        with pytest.raises(MeshFileError, match=f"element face {len(tri) - 1}: .* names vertex {n * n}"):
            check_mesh_file(path)
    finally:
        plycheck._walk_records = original
    assert not walked


# ------------------------------------------------------------------ fuzzing
def _mutants(seed, base, count):
    """``count`` random corruptions of ``base``: bytes replaced, digits
    changed, numbers inflated, lines dropped or duplicated, cuts."""
    rnd = random.Random(seed)
    out = []
    for _ in range(count):
        data = bytearray(base)
        for _ in range(rnd.randint(1, 3)):
            op = rnd.randrange(6)
            pos = rnd.randrange(len(data))
            if op == 0:
                data[pos] = rnd.randrange(256)
            elif op == 1:
                data[pos : pos + 1] = str(rnd.choice([0, 9, 99, 999999, -1, -7])).encode()
            elif op == 2:
                data[pos] = rnd.choice(b"0123456789 -/\n\t\r.e")
            elif op == 3:
                data = data[: rnd.randrange(len(data))]
            elif op == 4:
                nl = data.find(b"\n", pos)
                if nl > 0:
                    data[pos:pos] = data[pos : nl + 1]
            else:
                nl = data.find(b"\n", pos)
                if nl > 0:
                    del data[pos : nl + 1]
            if not data:
                data = bytearray(b"x")
        out.append(bytes(data))
    return out


def test_fuzzed_files_never_crash_the_importer(tmp_path):
    """Whatever the check lets through, pymeshlab reads without crashing
    or hanging (in one subprocess: a crash there would kill it and fail
    the test)."""
    bases = {
        "obj": (
            V4 + "vt 0 0\nvt 1 0\nvn 0 0 1\nf 1/1/1 2/2/1 3/1/1\nf 1 2 4\nf 2//1 3//1 4//1 1//1\nl 1 2\n"
        ).encode(),
        "off": (OFF4.format(nf=3) + "3 0 1 2\n4 0 1 2 3 255 0 0\n3 1 2 3\n").encode(),
        "ply": ply(
            ["element face 3", FACE[1], "property list uchar float texcoord"],
            faces_u8([0, 1, 2]) + b"\x00" + faces_u8([0, 1, 2, 3]) + b"\x00" + faces_u8([1, 2, 3]) + b"\x00",
        ),
        "ascii.ply": ply(
            ["element face 2", FACE[1], "property float q"], b"3 0 1 2 0.5\n4 0 1 2 3 -1e-3\n", "ascii"
        ),
        "stl": b"\xff" * 80 + struct.pack("<I", 2) + struct.pack("<12fH", *([0.5] * 12), 0) * 2,
    }
    passed = []
    for seed, (ext, base) in enumerate(bases.items()):
        for k, data in enumerate(_mutants(seed, base, 150)):
            path = tmp_path / f"m{k}.{ext}"
            path.write_bytes(data)
            try:
                check_mesh_file(path)
            except MeshFileError:
                path.unlink()
            else:
                passed.append(str(path))
    assert len(passed) > 50  # the fuzzing lets enough through to mean something
    # a hang (SIGALRM after 60 s) counts as a crash
    loader = (
        "import sys, signal, pymeshlab\nfor p in sys.argv[1:]:\n    print(p, flush=True)\n"
        "    signal.alarm(60)\n    ms = pymeshlab.MeshSet()\n    try:\n        ms.load_new_mesh(p)\n"
        "    except Exception:\n        pass\n    signal.alarm(0)\nprint('done')\n"
    )
    r = subprocess.run([sys.executable, "-c", loader, *passed], capture_output=True, text=True, timeout=900)
    last = r.stdout.strip().splitlines()[-1:] or ["(nothing)"]
    assert r.returncode == 0 and last == ["done"], (r.returncode, "crashed on", last, r.stderr[-2000:])
