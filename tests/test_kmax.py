"""estimate_kmax's default path (the fused C step ps_lanczos_step) against a
plain numpy Lanczos on scipy's matrix, across thread counts, and on
operators small enough for the Krylov space to run out."""

import functools

import numpy as np
import pytest
import scipy.sparse as sp
from conftest import created

import pysmooth


def numpy_lanczos(L, steps, seed=0):
    """The textbook three-term recurrence on S = R K R^-1 (R = sqrt(mass)),
    in the caller's vertex numbering, from estimate_kmax's start vector:
    the Ritz values, and beta of the last step."""
    r = np.sqrt(L.mass)
    S = sp.diags(r) @ L.to_scipy() @ sp.diags(1.0 / r)
    v = np.random.default_rng(seed).random(L.n) - 0.5  # on the internal rows
    order = L.kernel.order if L.reordered else np.arange(L.n)
    q = np.empty(L.n)
    q[order] = r[order] * v
    q /= np.linalg.norm(q)
    q_prev = np.zeros(L.n)
    alpha, beta, b = [], [], 0.0
    for _ in range(steps):
        w = S @ q
        a = q @ w
        w = w - a * q - b * q_prev
        b = np.linalg.norm(w)
        alpha.append(a)
        beta.append(b)
        q_prev, q = q, w / b
    T = np.diag(alpha) + np.diag(beta[:-1], 1) + np.diag(beta[:-1], -1)
    return np.linalg.eigvalsh(T), beta[-1]


@functools.cache
def big_sphere():
    """A bumpy sphere of 163842 vertices, renumbered: past PS_PARALLEL_ROWS,
    so the C step runs on two threads when asked to."""
    _, V, F = created("create_sphere", subdiv=7)
    V = V * (1 + 0.05 * np.sin(7 * V[:, :1]))
    L = pysmooth.Laplacian.from_mesh(V, F, weights="cotangent", reorder=True)
    assert L.reordered and L.n > 65536
    return L


@pytest.mark.parametrize("steps", [1, 2, 30])
def test_c_lanczos_matches_numpy_and_is_the_same_for_any_thread_count(steps):
    L = big_sphere()
    with pysmooth.num_threads(1):
        b1, ritz1 = pysmooth.estimate_kmax(L, steps=steps, return_ritz=True)
    with pysmooth.num_threads(2):
        b2, ritz2 = pysmooth.estimate_kmax(L, steps=steps, return_ritz=True)
    assert b1 == b2 and np.array_equal(ritz1, ritz2)
    ref, _ = numpy_lanczos(L, steps)
    assert ritz1.shape == (steps,)
    # other summation orders, the same Ritz values (ghosts included)
    assert np.abs(ritz1 - ref).max() <= 1e-12 * ref[-1]
    assert ritz1[-1] < b1 <= L.kmax


@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
def test_exhausted_krylov_space_gives_the_exact_top(weights):
    """A tetrahedron (4 vertices) and an octahedron (6): steps are cut to
    n, beta vanishes once the Krylov space is the whole space, and the top
    Ritz value is the top eigenvalue; the bound is it plus the margin."""
    for name in ("create_tetrahedron", "create_octahedron"):
        _, V, F = created(name)
        L = pysmooth.Laplacian.from_mesh(V, F, weights=weights)
        K = L.to_scipy().toarray()
        r = np.sqrt(L.mass)
        top = np.linalg.eigvalsh(r[:, None] * K / r[None, :]).max()
        b, ritz = pysmooth.estimate_kmax(L, steps=30, return_ritz=True)
        assert len(ritz) <= L.n
        assert np.isclose(ritz[-1], top, rtol=1e-12)
        assert top <= b <= top * (1.01 + 1e-9)


def test_reorthogonalized_path_finds_the_same_top():
    """reorthogonalize=True (numpy) and the default C path: both bounds hold
    against the dense top eigenvalue and their top Ritz values agree (the
    top converges first, ghosts or not)."""
    _, V, F = created("create_sphere", subdiv=3)
    V = V * (1 + 0.1 * np.sin(5 * V[:, :1]))
    L = pysmooth.Laplacian.from_mesh(V, F, weights="cotangent")
    r = np.sqrt(L.mass)
    top = np.linalg.eigvalsh(r[:, None] * L.to_scipy().toarray() / r[None, :]).max()
    b0, ritz0 = pysmooth.estimate_kmax(L, steps=40, return_ritz=True)
    b1, ritz1 = pysmooth.estimate_kmax(L, steps=40, return_ritz=True, reorthogonalize=True)
    assert top <= b0 < top * 1.05 and top <= b1 < top * 1.05
    assert np.isclose(ritz0[-1], ritz1[-1], rtol=1e-8)
    assert np.all(np.diff(ritz1) > 1e-9)  # no repeated (ghost) values with reorthogonalisation
