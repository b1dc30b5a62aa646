"""Threads: the C kernels keep no global state and run without the GIL, so
the same filters from 8 Python threads at once give results bitwise equal
to a serial run, and results are bitwise reproducible across runs.

GIL release is a property of cffi's out-of-line API mode (the mode
pysmooth/_build.py uses): every wrapper of a C function it generates is
    Py_BEGIN_ALLOW_THREADS  <call>  Py_END_ALLOW_THREADS
(cffi documentation, "Out-of-line, API mode": the GIL is released around
every call).  A timing test of that would be flaky on a shared machine, so
test_kernels_release_the_gil checks the generated wrapper code instead.
"""

import hashlib
import os
import re
import subprocess
import sys
import threading

import numpy as np
import pytest

import pysmooth
from pysmooth import design as D
from pysmooth.grids.gridmesh import grid_faces

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NTHREADS = 8


def torus(n=40, m=30):
    """A closed torus of n * m vertices (no pymeshlab: the child process of
    the determinism test rebuilds it quickly)."""
    u, v = np.meshgrid(2 * np.pi * np.arange(n) / n, 2 * np.pi * np.arange(m) / m, indexing="ij")
    r = 1 + 0.02 * np.sin(7 * u) * np.cos(5 * v)  # a little high-frequency noise
    V = np.column_stack(
        [
            ((2 + r * np.cos(v)) * np.cos(u)).ravel(),
            ((2 + r * np.cos(v)) * np.sin(u)).ravel(),
            (r * np.sin(v)).ravel(),
        ]
    )
    return V, grid_faces(n, m, wrap_u=True, wrap_v=True)


def jobs():
    """(name, function) pairs; each function returns one result array."""
    V, F = torus()
    Lu = pysmooth.Laplacian.from_mesh(V, F)
    Lc = pysmooth.Laplacian.from_mesh(V, F, weights="cotangent")
    Lm = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    X5 = np.column_stack([V, V[:, :2] ** 2])  # a wider signal (d = 5)
    taubin = D.taubin(lam=0.6307, mu=-0.6732, steps=15)
    win = D.window(k_pb=0.1, degree=25, window="hamming", sigma=0.0)
    cot = D.window(k_pb=0.1, degree=20, kmax=Lc.kmax, sigma=0.0)
    combo = win * D.taubin(lam=0.5, mu=-0.53, steps=3)
    return [
        ("taubin", lambda: pysmooth.filter(Lu, V, taubin)),
        ("window", lambda: pysmooth.filter(Lu, V, win)),
        ("cotangent", lambda: pysmooth.filter(Lc, V, cot)),
        ("meshlab", lambda: pysmooth.filter(Lm, V, taubin)),
        ("combo_d5", lambda: pysmooth.filter(Lu, X5, combo)),
        ("scalar", lambda: pysmooth.filter(Lu, V[:, 2], win)),
        ("float32", lambda: pysmooth.filter(Lu, V, win, dtype=np.float32)),
        ("matvec", lambda: Lc.matvec(X5)),
    ]


def digest(results):
    h = hashlib.sha256()
    for name in sorted(results):
        h.update(name.encode())
        h.update(np.ascontiguousarray(results[name]).tobytes())
    return h.hexdigest()


@pytest.fixture(scope="module")
def serial():
    js = jobs()
    return js, {name: fn() for name, fn in js}


def test_serial_runs_are_bitwise_equal(serial):
    js, first = serial
    again = {name: fn() for name, fn in js}
    assert digest(again) == digest(first)


def test_eight_threads_match_the_serial_run(serial):
    js, expected = serial
    barrier = threading.Barrier(NTHREADS)
    results = [None] * NTHREADS
    errors = []

    def worker(t):
        try:
            barrier.wait()
            # each thread runs every job, in its own rotated order, so that
            # different kernels overlap
            order = js[t % len(js) :] + js[: t % len(js)]
            out = {}
            for _ in range(2):
                for name, fn in order:
                    y = fn()
                    if name in out:
                        assert np.array_equal(out[name], y)
                    out[name] = y
            results[t] = out
        except BaseException as exc:  # reported by the main thread
            errors.append(exc)

    threads = [threading.Thread(target=worker, args=(t,)) for t in range(NTHREADS)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors, errors
    for out in results:
        assert out.keys() == expected.keys()
        for name in expected:
            assert out[name].dtype == expected[name].dtype
            assert np.array_equal(out[name], expected[name]), name


def test_progress_callbacks_of_concurrent_calls_do_not_mix():
    V, F = torus()
    L = pysmooth.Laplacian.from_mesh(V, F)
    designs = [D.window(k_pb=0.1, degree=10 + 7 * t, sigma=0.0) for t in range(NTHREADS)]
    logs = [[] for _ in range(NTHREADS)]
    outs = [None] * NTHREADS
    barrier = threading.Barrier(NTHREADS)

    def worker(t):
        barrier.wait()
        outs[t] = pysmooth.filter(
            L, V, designs[t], chunk=1, progress=lambda done, total: logs[t].append((done, total))
        )

    threads = [threading.Thread(target=worker, args=(t,)) for t in range(NTHREADS)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for t in range(NTHREADS):
        deg = designs[t].degree
        assert logs[t] and all(total == deg for _, total in logs[t])
        done = [d for d, _ in logs[t]]
        assert done == sorted(done) and done[-1] == deg
        assert np.array_equal(outs[t], pysmooth.filter(L, V, designs[t]))


def test_bitwise_equal_across_processes(serial):
    """A fresh interpreter computes the same bits."""
    _, expected = serial
    code = (
        "import sys; sys.path.insert(0, %r); import test_threads as t; "
        "print(t.digest({n: f() for n, f in t.jobs()}))" % os.path.dirname(__file__)
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == digest(expected)


KERNELS = [
    "ps_filter_product",
    "ps_filter_chebyshev",
    "ps_filter_product_f32",
    "ps_filter_chebyshev_f32",
    "ps_matvec",
    "ps_laplacian_from_faces",
    "ps_laplacian_from_edges",
    "ps_operator_check",
]


def test_kernels_release_the_gil(tmp_path):
    """The wrappers cffi generates for pysmooth._kernels release the GIL
    around each kernel call (out-of-line API mode)."""
    from pysmooth import _build

    source = tmp_path / "_kernels.c"
    _build.ffibuilder.emit_c_code(str(source))
    text = source.read_text()
    for name in KERNELS:
        m = re.search(r"\n_cffi_f_%s\(PyObject \*self, PyObject \*\w+\)\n\{(.*?)\n\}\n" % name, text, re.S)
        assert m, f"no cffi wrapper for {name}"
        body = m.group(1)
        begin = body.find("Py_BEGIN_ALLOW_THREADS")
        call = body.find(f"{name}(", begin)
        end = body.find("Py_END_ALLOW_THREADS", call)
        assert 0 <= begin < call < end, f"{name} is called with the GIL held"
    # and the module in use is that compiled API-mode extension, not ABI mode
    from pysmooth import _kernels

    assert _kernels.__file__.endswith((".so", ".pyd"))
    assert type(_kernels.lib).__name__ == "Lib"
