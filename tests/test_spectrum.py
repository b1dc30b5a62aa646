"""Power spectrum estimates against a dense eigendecomposition: band
energies (moments and filter bank), Parseval, the Lanczos bound and the
pass-band choice (paper sections 7-8)."""

import functools

import numpy as np
import pytest
from _oracle import DenseSpectrum
from conftest import created, load_sample

import pysmooth
import pysmooth.analysis as S
from pysmooth.report import plot_spectrum

_trapz = getattr(np, "trapezoid", None) or np.trapz


@functools.cache
def mesh(name):
    if name == "sphere":
        return created("create_sphere", subdiv=3)[1:]
    if name == "bone":
        return load_sample("bone.ply")[1:]
    if name == "cap":
        return created("create_sphere_cap", subdiv=4)[1:]
    raise KeyError(name)


@functools.cache
def operator(name, weights):
    V, F = mesh(name)
    L = pysmooth.Laplacian.from_mesh(V, F, weights=weights)
    return L, DenseSpectrum(L.to_scipy(), L.mass)


@functools.cache
def signals(name):
    V = mesh(name)[0]
    rng = np.random.default_rng(7)
    diag = np.linalg.norm(V.max(0) - V.min(0))
    noisy = V + 0.003 * diag * rng.standard_normal(V.shape)
    white = rng.standard_normal((len(V), 1))
    return {"noisy": noisy, "white": white, "both": np.column_stack([noisy, white])}


def exact_bands(spec, X, edges):
    """sum of xhat_i^2 per band [e_j, e_j+1) (last band closed), per column."""
    xh = spec.coefficients(X.reshape(len(X), -1))
    nb = len(edges) - 1
    idx = np.clip(np.searchsorted(edges, spec.k, side="right") - 1, 0, nb - 1)
    out = np.zeros((nb, xh.shape[1]))
    np.add.at(out, idx, xh**2)
    return out


CASES = [("bone", "uniform"), ("bone", "cotangent")]


@pytest.mark.parametrize("name,weights", CASES)
@pytest.mark.parametrize("nb", [8, 16])
@pytest.mark.parametrize("kind", ["noisy", "white", "both"])
def test_band_energies_match_eigendecomposition(name, weights, nb, kind):
    L, spec = operator(name, weights)
    X = signals(name)[kind]
    kmax = L.kmax
    edges = np.linspace(0.0, kmax, nb + 1)
    want = exact_bands(spec, X, edges).sum(axis=1)
    total = want.sum()
    N = 10 * nb
    e_m, got_m = S.spectrum(L, X, bands=nb, degree=N, method="moments")
    e_b, got_b = S.spectrum(L, X, bands=nb, degree=N, method="bank")
    assert np.array_equal(e_m, edges) and np.array_equal(e_b, edges)
    err_m = np.abs(got_m - want).max() / total
    err_b = np.abs(got_b - want).max() / total
    assert err_b < 0.01, err_b  # the tolerance for the bank
    assert err_m < 0.008, err_m  # moments, same cost (usually tighter)
    # a wrong inner product (Euclidean instead of M) is visibly off
    _, euclid = S.spectrum(L, X, bands=nb, degree=N, mass=np.ones(L.n))
    assert np.abs(euclid.sum() - total) / total > 0.05


@pytest.mark.parametrize("name,weights", CASES)
def test_parseval_and_per_column(name, weights):
    L, spec = operator(name, weights)
    X = signals(name)["both"]
    energy_M = np.einsum("ij,i,ij->j", X, L.mass, X)
    edges, per = S.spectrum(L, X, bands=12, per_column=True)
    assert per.shape == (12, 4)
    # moment energies of a partition add up to ||x||_M^2 exactly, per column
    assert np.allclose(per.sum(axis=0), energy_M, rtol=1e-12)
    # and they match the oracle column by column
    want = exact_bands(spec, X, edges)
    assert np.abs(per - want).max() < 0.01 * energy_M.max()
    # summed = sum of the columns; a 1-d signal gives the same as its column
    _, summed = S.spectrum(L, X, bands=12)
    assert np.allclose(summed, per.sum(axis=1))
    _, one = S.spectrum(L, X[:, 3], bands=12)
    assert np.allclose(one, per[:, 3])
    # bank: the filters sum to one, so the energies nearly do (section 8)
    # bank: power-complementary filters, their squares sum to one
    _, bank = S.spectrum(L, X, bands=12, method="bank")
    assert abs(bank.sum() - energy_M.sum()) / energy_M.sum() < 2e-3
    # the paper's Hanning bank: filters sum to one, squares do not (section 8)
    _, hann = S.spectrum(L, X, bands=12, method="bank", window="hanning")
    assert 0.01 < (energy_M.sum() - hann.sum()) / energy_M.sum() < 0.2


def test_custom_edges_and_density():
    L, spec = operator("bone", "uniform")
    X = signals("bone")["noisy"]
    edges = np.array([0.0, 0.01, 0.05, 0.2, 0.7, 1.2, L.kmax])
    _, got = S.spectrum(L, X, bands=edges, degree=300)
    want = exact_bands(spec, X, edges).sum(axis=1)
    assert np.abs(got - want).max() < 0.003 * want.sum()
    # edges not covering [0, kmax]: only the bands asked for
    _, part = S.spectrum(L, X, bands=[0.2, 0.7, 1.2], degree=300)
    assert np.allclose(part, got[3:5], rtol=0, atol=1e-9 * want.sum())
    k, rho = S.spectral_density(L, X, degree=150)
    assert rho.min() > -1e-9 * rho.max()  # Jackson damping: no negative lobes
    # the density integrates to the energy (it is smooth, trapezoid is enough)
    assert abs(_trapz(rho, k) - want.sum()) / want.sum() < 0.02
    # and its mass below 0.2 is the energy below 0.2
    below = k < 0.2
    assert abs(_trapz(rho[below], k[below]) - want[:3].sum()) / want.sum() < 0.02


def test_theta_edges():
    e = S.theta_edges(32, 2.0)
    assert e.size == 33 and e[0] == 0 and e[-1] == 2.0
    w = np.diff(e)
    assert w[0] < w[8] < w[16]  # finer at low frequency


def test_not_self_adjoint_uses_euclidean_or_given_mass(cap):
    V, F = mesh("cap")
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="meshlab")
    assert L.mass is None
    X = V + 0.01 * np.random.default_rng(0).standard_normal(V.shape)
    _, e = S.spectrum(L, X, bands=8)
    assert np.isclose(e.sum(), (X * X).sum(), rtol=1e-12)  # Euclidean Parseval
    m = pysmooth.Laplacian.from_mesh(V, F).mass
    _, em = S.spectrum(L, X, bands=8, mass=m)
    assert np.isclose(em.sum(), np.einsum("ij,i,ij->", X, m, X), rtol=1e-12)
    assert S.estimate_kmax(L) == L.kmax  # no mass: Gershgorin, unchanged


@pytest.mark.parametrize("name,weights", CASES + [("sphere", "uniform")])
def test_lanczos_bound(name, weights):
    L, spec = operator(name, weights)
    top = spec.k.max()
    b = S.estimate_kmax(L, steps=40)
    assert top <= b <= L.kmax
    assert b < top * 1.05  # much tighter than Gershgorin
    assert L.kmax > top * 1.2 or weights == "cotangent"
    # spectrum on the Lanczos interval still matches the oracle's Parseval
    X = mesh(name)[0]
    _, e = S.spectrum(L, X, bands=8, kmax="lanczos")
    assert np.isclose(e.sum(), np.einsum("ij,i,ij->", X, L.mass, X), rtol=1e-12)


@pytest.mark.parametrize("eps", [1e-2, 1e-3])
@pytest.mark.parametrize("name,weights", CASES)
def test_choose_passband_band(name, weights, eps):
    L, spec = operator(name, weights)
    X = signals(name)["noisy"]
    xh2 = (spec.coefficients(X) ** 2).sum(axis=1)
    order = np.argsort(spec.k)
    cum = np.cumsum(xh2[order])
    exact = spec.k[order][np.argmax(cum >= (1 - eps) * cum[-1])]
    got = S.choose_passband(L, X, eps=eps)
    assert 0.97 * exact <= got <= 1.15 * exact, (got, exact)
    kept = xh2[spec.k <= got].sum() / xh2.sum()
    assert kept >= 1 - 1.5 * eps
    # the paper's band estimate: the upper edge of the exact answer's band
    for edges in (S.theta_edges(16, L.kmax), np.linspace(0, L.kmax, 64 + 1)):
        j = int(np.searchsorted(edges, exact, side="right")) - 1
        assert S.choose_passband(L, X, eps=eps, bands=edges) == edges[j + 1]


def test_arguments():
    L, _ = operator("sphere", "cotangent")
    X = mesh("sphere")[0]
    with pytest.raises(ValueError):
        S.spectrum(L, X, method="fft")
    with pytest.raises(ValueError):
        S.spectrum(L, X, bands=[0.5, 0.2])
    with pytest.raises(ValueError):
        S.spectrum(L, X[:10])
    with pytest.raises(TypeError):
        S.spectrum("L", X)
    with pytest.raises(ValueError):
        S.choose_passband(L, X, eps=2)


def test_plot(tmp_path):
    L, _ = operator("sphere", "cotangent")
    edges, e = S.spectrum(L, mesh("sphere")[0], bands=16)
    path = tmp_path / "spec.png"
    plot_spectrum(edges, e, path=str(path), title="sphere")
    assert path.stat().st_size > 1000
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _moments_reference(K, m, x, a, N):
    """The moments of chebyshev_moments by the plain recurrence in numpy
    on the scipy operator in vertex order (the oracle of the C kernel)."""
    mu = np.empty((2 * N + 1, x.shape[1]))

    def dot(u, v):
        return np.einsum("ij,ij->j", m[:, None] * u, v)

    v0, v1 = x, x - a * (K @ x)
    mu[0], mu[1] = dot(v0, v0), dot(v1, v0)
    mu[2] = 2.0 * dot(v1, v1) - mu[0]
    for j in range(1, N):
        v2 = 2.0 * (v1 - a * (K @ v1)) - v0
        mu[2 * j + 1] = 2.0 * dot(v2, v1) - mu[1]
        mu[2 * j + 2] = 2.0 * dot(v2, v2) - mu[0]
        v0, v1 = v1, v2
    return mu


def test_moment_kernel_matches_numpy_recurrence_and_threads():
    """The fused C moment step on a renumbered operator of 40962 vertices
    (20 blocks of PS_MOMENT_BLOCK rows, threaded): the same moments as the
    numpy recurrence in vertex order, and bitwise the same for 1 and 2
    threads."""
    _, V, F = created("create_sphere", subdiv=6)
    V = V * (1 + 0.05 * np.sin(7 * V[:, :1]))
    L = pysmooth.Laplacian.from_mesh(V, F, weights="cotangent", reorder=True)
    assert L.reordered and L.n > 16384
    X = np.column_stack([V, np.random.default_rng(3).standard_normal((L.n, 2))])
    N = 40
    with pysmooth.num_threads(1):
        one, kint = S.chebyshev_moments(L, X, N, per_column=True)
    with pysmooth.num_threads(2):
        two, _ = S.chebyshev_moments(L, X, N, per_column=True)
    assert np.array_equal(one, two)
    ref = _moments_reference(L.to_scipy(), L.mass, X, 2.0 / kint, N)
    assert np.all(np.abs(one - ref) <= 1e-11 * ref[0])
    # the moments are bounded by mu_0 (|T_j| <= 1 on the spectrum)
    assert np.all(np.abs(one) <= ref[0] * (1 + 1e-9))
