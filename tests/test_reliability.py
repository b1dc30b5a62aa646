"""Defects found by an adversarial pass over the Python API, one test each:
interrupts stop the work, ambiguous or wrong-shaped arguments are refused,
unbounded work is refused early, operators pickle and copy."""

import copy
import os
import pickle
import signal
import threading
import time

import numpy as np
import pytest

import pysmooth
from pysmooth.grids.gridmesh import grid_faces


@pytest.fixture(scope="module")
def grid():
    F = grid_faces(300, 300, wrap_u=True, wrap_v=True)
    V = np.random.default_rng(0).random((300 * 300, 3))
    return V, F


def test_ctrl_c_stops_a_long_filter_without_a_callback(grid):
    V, F = grid
    L = pysmooth.Laplacian.from_mesh(V, F)
    long = pysmooth.taubin(lam=0.5, mu=-0.53, steps=20000)  # minutes if not stopped
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    t = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        pysmooth.filter(L, V, long)
    timer.cancel()
    assert time.monotonic() - t < 30


@pytest.mark.parametrize("exc", [KeyboardInterrupt, SystemExit, RuntimeError])
def test_any_exception_from_the_callback_stops_and_propagates(grid, exc):
    V, F = grid
    L = pysmooth.Laplacian.from_mesh(V, F)
    calls = []

    def progress(done, total):
        calls.append(done)
        raise exc("stop")

    with pytest.raises(exc):
        pysmooth.filter(L, V, pysmooth.taubin(lam=0.5, mu=-0.53, steps=100), progress=progress)
    assert len(calls) == 1  # the kernel stopped at the first call


def test_out_of_the_wrong_shape_is_refused(grid):
    V, F = grid
    L = pysmooth.Laplacian.from_mesh(V, F)
    with pytest.raises(ValueError, match="shape"):
        pysmooth.filter(L, V, pysmooth.taubin(steps=1, lam=0.5, mu=-0.53), out=np.empty((3, V.shape[0])))
    out = np.empty_like(V)
    got = pysmooth.filter(L, V, pysmooth.taubin(steps=1, lam=0.5, mu=-0.53), out=out)
    assert got is out


def test_a_0_1_integer_array_as_fixed_is_refused():
    V = np.random.default_rng(1).random((4, 3))
    F = [[0, 1, 2], [0, 2, 3]]
    flags = np.array([1, 0, 0, 1], dtype=np.uint8)
    with pytest.raises(TypeError, match="boolean mask"):
        pysmooth.Laplacian.from_mesh(V, F, fixed=flags)
    L = pysmooth.Laplacian.from_mesh(V, F, fixed=flags.astype(bool))
    assert L.fixed_vertices.tolist() == [True, False, False, True]
    L = pysmooth.Laplacian.from_mesh(V, F, fixed=[0, 3])  # indices stay indices
    assert L.fixed_vertices.tolist() == [True, False, False, True]


def test_face_arrays_need_three_columns():
    V = np.random.default_rng(1).random((4, 3))
    with pytest.raises(ValueError, match="k >= 3.*from_edges"):
        pysmooth.Laplacian.from_mesh(V, np.array([[0, 1], [1, 2]]))


def test_unbounded_designs_and_spectra_are_refused_at_once(grid):
    V, F = grid
    t = time.monotonic()
    with pytest.raises(ValueError, match="degree must be <= 65536"):
        pysmooth.window(k_pb=0.1, degree=10**6, sigma="auto")
    L = pysmooth.Laplacian.from_mesh(V, F)
    with pytest.raises(ValueError, match="bands"):
        pysmooth.spectrum(L, V, bands=10**6)
    assert time.monotonic() - t < 5
    # the largest window degree still solves sigma="auto" exactly
    d = pysmooth.window(k_pb=0.1, degree=4096, sigma="auto")
    assert abs(float(d.response(0.1)) - 1.0) < 1e-9


def test_huge_chunk_is_a_clear_error(grid):
    V, F = grid
    L = pysmooth.Laplacian.from_mesh(V, F)
    with pytest.raises(ValueError, match="chunk must be <="):
        pysmooth.filter(L, V, pysmooth.taubin(steps=1, lam=0.5, mu=-0.53), chunk=2**70)


def test_float32_overflow_is_named_as_such():
    V = np.random.default_rng(1).random((4, 3))
    L = pysmooth.Laplacian.from_mesh(V, [[0, 1, 2], [0, 2, 3]])
    X = V.copy()
    X[0, 0] = 1e300
    with pytest.raises(ValueError, match="beyond the range of float32"):
        pysmooth.filter(L, X, pysmooth.taubin(steps=1, lam=0.5, mu=-0.53), dtype=np.float32)


@pytest.mark.parametrize("clone", [copy.deepcopy, copy.copy, lambda L: pickle.loads(pickle.dumps(L))])
def test_operators_pickle_and_copy(grid, clone):
    V, F = grid
    L = pysmooth.Laplacian.from_mesh(V, F, weights="cotangent", reorder=True)
    M = clone(L)
    d = pysmooth.window(k_pb=0.2, degree=12, kmax=L.kmax, sigma=0.0)
    assert np.array_equal(pysmooth.filter(M, V, d), pysmooth.filter(L, V, d))
    assert M.reordered and np.array_equal(M.mass, L.mass)
