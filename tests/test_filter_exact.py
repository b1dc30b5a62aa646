"""pysmooth.filter against a dense eigendecomposition of L.to_scipy():
f(K) x = sum_i f(k_i) xhat_i e_i to 1e-10 relative, for every design kind,
weights uniform and cotangent, boundary "graph" and "fixed"."""

import functools

import numpy as np
import pytest
from _oracle import DenseSpectrum
from conftest import created, load_sample

import pysmooth
from pysmooth import design as D


@functools.cache
def mesh(name):
    if name == "sphere":
        return created("create_sphere", subdiv=3)[1:]
    if name == "cap":
        return created("create_sphere_cap", subdiv=3)[1:]
    if name == "cow":
        return load_sample("cow.obj")[1:]
    raise KeyError(name)


@functools.cache
def operator(name, weights, boundary):
    V, F = mesh(name)
    fixed = None
    if boundary == "fixed" and name != "cap":
        # a closed mesh has no boundary: fix a few scattered vertices instead
        fixed = np.arange(0, len(V), 37)
    L = pysmooth.Laplacian.from_mesh(V, F, weights=weights, boundary=boundary, fixed=fixed)
    if L.mass is not None:
        spec = DenseSpectrum(L.to_scipy(), L.mass)
    else:
        # the free block is self-adjoint in the mass of the unconstrained operator
        L0 = pysmooth.Laplacian.from_mesh(V, F, weights=weights)
        spec = DenseSpectrum(L.to_scipy(), L0.mass, free=~L.fixed_vertices)
    return L, spec


CASES = [
    ("sphere", "uniform", "graph"),
    ("sphere", "cotangent", "graph"),
    ("sphere", "uniform", "fixed"),
    ("cap", "uniform", "graph"),
    ("cap", "cotangent", "graph"),
    ("cap", "uniform", "fixed"),
    ("cap", "cotangent", "fixed"),
    ("cow", "uniform", "graph"),
    ("cow", "cotangent", "graph"),
]


def designs(kmax):
    out = [
        D.taubin(lam=0.5, mu=-0.53, steps=10, kmax=kmax),
        D.taubin(k_pb=0.1, lam=0.6307, steps=5, kmax=kmax),
        D.bandpass(k_low=0.2, k_high=0.6, degree=30, kmax=kmax),
        D.highpass(k_pb=0.5, degree=12, kmax=kmax),
    ]
    for window in D.WINDOWS:
        for sigma in (0.0, "auto"):
            for interval in ("spectrum", "paper"):
                for power in (1, 3):
                    out.append(
                        D.window(
                            k_pb=0.1,
                            degree=10,
                            window=window,
                            sigma=sigma,
                            interval=interval,
                            power=power,
                            kmax=kmax,
                        )
                    )
    out.append(out[0] * out[5])
    return out


def relative_error(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.filterwarnings("ignore::pysmooth.UnstableDesignWarning")  # cotangent kmax > 2
@pytest.mark.parametrize("name,weights,boundary", CASES)
def test_filter_matches_eigendecomposition(name, weights, boundary):
    L, spec = operator(name, weights, boundary)
    V = mesh(name)[0]
    assert spec.asymmetry < 1e-12  # mass really makes the free block self-adjoint
    kmax = max(2.0, L.kmax)
    # the Gershgorin bound really bounds the spectrum
    assert spec.k.min() > -1e-10 and spec.k.max() <= L.kmax + 1e-10
    signal = np.column_stack([V, np.sin(3 * V[:, 0]) * np.cos(2 * V[:, 1])])
    for d in designs(kmax):
        got = pysmooth.filter(L, signal, d)
        want = spec.apply(d.response, signal)
        assert relative_error(got, want) < 1e-10, d


@pytest.mark.parametrize("name,weights,boundary", CASES[:3])
def test_response_is_the_eigen_gain(name, weights, boundary):
    """Filtering one eigenvector scales it by response(k_i)."""
    L, spec = operator(name, weights, boundary)
    d = D.window(k_pb=0.3, degree=25, window="blackman", sigma="auto")
    for i in (0, 5, len(spec.k) // 2, len(spec.k) - 1):
        e = np.zeros(L.n)
        e[spec.F] = spec.Q[:, i] / spec.r
        if len(spec.B):
            continue  # with fixed rows e_i of the free block is not an eigenvector of K
        got = pysmooth.filter(L, e, d)
        gain = d.response(spec.k[i])
        assert np.abs(got - gain * e).max() < 1e-10 * np.abs(e).max()


def test_unit_dc_gain_keeps_the_centroid(sphere):
    V, F = sphere
    V = V + np.random.default_rng(1).normal(scale=0.02, size=V.shape)
    L = pysmooth.Laplacian.from_mesh(V, F)
    for d in (D.window(k_pb=0.1, degree=20, sigma="auto"), D.taubin(lam=0.5, mu=-0.53)):
        assert abs(d.response(0.0) - 1.0) < 1e-14
        Y = pysmooth.filter(L, V, d)
        # f(0) = 1 keeps the M-weighted mean: the constant eigenvector's share
        c0 = (L.mass @ V) / L.mass.sum()
        c1 = (L.mass @ Y) / L.mass.sum()
        assert np.abs(c1 - c0).max() < 1e-12
    unnormalised = D.window(k_pb=0.1, degree=20, normalize=False, sigma=0.0)
    assert abs(unnormalised.response(0.0) - 1.0) > 1e-4  # windowing alone moves f(0)


def test_filter_internal_is_filter_in_the_internal_order():
    """``filter_internal`` on the internal rows gives the bits of ``filter``
    in that order (a renumbered operator with fixed rows; both forms)."""
    from pysmooth.apply import filter_internal

    V, F = load_sample("cow.obj")[1:]
    L = pysmooth.Laplacian.from_mesh(V, F, fixed=np.arange(0, len(V), 29), reorder=True)
    k = L.kernel
    assert k.reordered
    X = V + np.random.default_rng(2).normal(scale=0.01, size=V.shape)
    for d in (D.window(k_pb=0.1, degree=20, sigma="auto"), D.taubin(lam=0.5, mu=-0.53, steps=4)):
        xi = k.to_internal(np.ascontiguousarray(X))
        got = filter_internal(L, xi, d)
        assert got is xi  # in place, on the caller's array
        assert np.array_equal(k.to_external(got), pysmooth.filter(L, X, d))


def test_float32_option(sphere):
    V, F = sphere
    L = pysmooth.Laplacian.from_mesh(V, F)
    d = D.window(k_pb=0.1, degree=20, sigma=0.0)
    y64 = pysmooth.filter(L, V, d)
    y32 = pysmooth.filter(L, V, d, dtype=np.float32)
    assert y32.dtype == np.float32
    assert relative_error(y32.astype(float), y64) < 1e-5
    assert relative_error(y32.astype(float), y64) > 0  # really computed in float


def test_any_signal_and_shapes(cap):
    V, F = cap
    L = pysmooth.Laplacian.from_mesh(V, F)
    d = D.taubin(lam=0.5, mu=-0.53, steps=3)
    scalar = V[:, 2].copy()
    colours = np.random.default_rng(0).random((len(V), 4))
    y1 = pysmooth.filter(L, scalar, d)
    assert y1.shape == scalar.shape
    y4 = pysmooth.filter(L, colours, d)
    wide = np.random.default_rng(0).random((len(V), 11))  # wider than one kernel block
    y11 = pysmooth.filter(L, wide, d)
    for j in range(11):
        assert np.allclose(pysmooth.filter(L, wide[:, j], d), y11[:, j], rtol=0, atol=1e-14)
    assert np.allclose(pysmooth.filter(L, colours[:, 2], d), y4[:, 2], rtol=0, atol=1e-14)
    out = np.empty_like(colours)
    assert pysmooth.filter(L, colours, d, out=out) is out
    assert np.array_equal(out, y4)


def test_progress_and_cancel(sphere):
    V, F = sphere
    L = pysmooth.Laplacian.from_mesh(V, F)
    d = D.window(k_pb=0.1, degree=40, power=2, sigma=0.0) * D.taubin(lam=0.5, mu=-0.53, steps=10)
    seen = []
    pysmooth.filter(L, V, d, progress=lambda done, total: seen.append((done, total)), chunk=5)
    assert seen[-1] == (d.degree, d.degree)
    assert all(a[0] < b[0] for a, b in zip(seen, seen[1:]))
    with pytest.raises(pysmooth.CancelledError):
        pysmooth.filter(L, V, d, progress=lambda done, total: done < 10, chunk=5)

    def boom(done, total):
        raise KeyError("from the callback")

    with pytest.raises(KeyError):
        pysmooth.filter(L, V, d, progress=boom)


@pytest.mark.filterwarnings("ignore::pysmooth.UnstableDesignWarning")
@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
def test_every_signal_width(weights):
    """Signals of 1 to 40 columns (the kernels special-case 1, 2, 3 and 4
    columns and gather wider ones 32 at a time) filter exactly, and
    matvec is K X, with and without per-entry weights."""
    L, spec = operator("sphere", weights, "graph")
    K = L.to_scipy()
    rng = np.random.default_rng(5)
    kmax = max(2.0, L.kmax)
    des = (
        D.taubin(lam=0.5, mu=-0.53, steps=3, kmax=kmax),
        D.window(k_pb=0.2, degree=8, kmax=kmax, sigma=0.0),
    )
    for d in (1, 2, 3, 4, 5, 16, 40):
        X = rng.standard_normal((L.n, d))
        np.testing.assert_allclose(L.matvec(X), K @ X, rtol=0, atol=1e-12 * np.abs(X).max())
        for design in des:
            got = pysmooth.filter(L, X, design)
            assert relative_error(got, spec.apply(design.response, X)) < 1e-10, (d, design)
