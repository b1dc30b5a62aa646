"""Laplacian.from_points: the symmetric kNN / radius graph against brute
force, self-adjointness in mass, filtering against a dense
eigendecomposition (tests/_oracle.py), isolated and fixed points bit for
bit, the k-spectrum relation of the docs, bad input."""

import numpy as np
import pytest
from _oracle import DenseSpectrum

import pysmooth
from pysmooth import design as D


def sphere_points(n=400, seed=3, noise=0.0):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, 3))
    X /= np.linalg.norm(X, axis=1)[:, None]
    return X + noise * rng.normal(size=X.shape)


def brute_pairs(X, k=None, radius=None):
    """Adjacency (n, n) bool from all pairwise distances."""
    d = np.linalg.norm(X[:, None, :] - X[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    if radius is not None:
        A = d <= radius
    else:
        nearest = np.argsort(d, axis=1)[:, :k]
        A = np.zeros(d.shape, dtype=bool)
        A[np.repeat(np.arange(len(X)), k), nearest.ravel()] = True
    return A | A.T, d


def designs():
    return [
        D.taubin(lam=0.5, mu=-0.53, steps=8),
        D.taubin(k_pb=0.1, lam=0.6307, steps=4),
        D.window(k_pb=0.1, degree=12, window="hamming", sigma="auto"),
        D.window(k_pb=0.2, degree=10, window="blackman", sigma=0.0, power=2),
        D.lowpass(k_pb=0.1, k_stop=0.3),
        D.bandpass(k_low=0.2, k_high=0.6, degree=20),
        D.highpass(k_pb=0.5, degree=12),
    ]


def relative_error(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("mode", [{"k": 7}, {"radius": 0.25}])
def test_graph_is_the_symmetric_neighbour_graph(mode):
    X = sphere_points(300)
    A, _ = brute_pairs(X, **mode)
    L = pysmooth.Laplacian.from_points(X, **mode)
    W = -L.to_scipy().toarray()
    np.fill_diagonal(W, 0)
    assert np.array_equal(W != 0, A)
    deg = A.sum(axis=1)
    has = deg > 0
    assert np.allclose(W[has], A[has] / deg[has, None], rtol=0, atol=1e-15)
    assert np.array_equal(L.mass, np.where(has, deg, 1.0))
    if "k" in mode:
        assert deg.min() >= mode["k"]


def test_gaussian_weights_and_default_sigma():
    X = sphere_points(250)
    k = 6
    A, d = brute_pairs(X, k=k)
    sigma = np.mean(np.sort(d, axis=1)[:, :k])  # mean kNN distance
    for s, want_sigma in ((None, sigma), (0.3, 0.3)):
        L = pysmooth.Laplacian.from_points(X, k=k, weights="gaussian", sigma=s)
        raw = np.where(A, np.exp(-(np.where(A, d, 0) ** 2) / (2 * want_sigma**2)), 0.0)
        W = -L.to_scipy().toarray()
        np.fill_diagonal(W, 0)
        assert np.allclose(W, raw / raw.sum(axis=1)[:, None], rtol=1e-13, atol=0)
        assert np.allclose(L.mass, raw.sum(axis=1), rtol=1e-13)
        assert L.weights == "gaussian" and L.kmax == pytest.approx(2.0)


@pytest.mark.parametrize("weights", ["uniform", "gaussian"])
@pytest.mark.parametrize("mode", [{"k": 8}, {"radius": 0.2}])
def test_self_adjoint_in_mass(weights, mode):
    X = sphere_points(500, noise=0.02)
    L = pysmooth.Laplacian.from_points(X, weights=weights, **mode)
    MK = L.mass[:, None] * L.to_scipy().toarray()
    assert np.abs(MK - MK.T).max() <= 1e-15 * np.abs(MK).max()


@pytest.mark.parametrize("weights", ["uniform", "gaussian"])
def test_filter_matches_eigendecomposition(weights):
    X = sphere_points(400, noise=0.03)
    L = pysmooth.Laplacian.from_points(X, k=10, weights=weights)
    spec = DenseSpectrum(L.to_scipy(), L.mass)
    assert spec.asymmetry < 1e-12
    # the spectrum lies in [0, 2] = [0, kmax]
    assert spec.k.min() > -1e-12 and spec.k.max() <= 2.0 + 1e-12
    assert L.kmax == pytest.approx(2.0, abs=1e-12)
    signal = np.column_stack([X, np.sin(3 * X[:, 0]) * X[:, 1]])
    for d in designs():
        got = pysmooth.filter(L, signal, d)
        assert relative_error(got, spec.apply(d.response, signal)) < 1e-10, d


def test_fixed_points_match_the_oracle_and_stay_put():
    X = sphere_points(300, noise=0.03)
    fixed = np.arange(0, 300, 17)
    L = pysmooth.Laplacian.from_points(X, k=8, weights="gaussian", fixed=fixed)
    assert L.mass is None
    L0 = pysmooth.Laplacian.from_points(X, k=8, weights="gaussian")
    spec = DenseSpectrum(L.to_scipy(), L0.mass, free=~L.fixed_vertices)
    assert spec.asymmetry < 1e-12
    d = D.window(k_pb=0.1, degree=15)
    got = pysmooth.filter(L, X, d)
    assert relative_error(got, spec.apply(d.response, X)) < 1e-10
    assert np.array_equal(got[fixed], X[fixed])


@pytest.mark.parametrize("weights", ["uniform", "gaussian"])
def test_isolated_points_stay_bit_exact(weights):
    X = sphere_points(200, noise=0.05)
    far = np.array([[5.0, 5, 5], [-7, 3, 1.0 / 3.0], [np.pi, -9, 2]])
    X = np.vstack([X[:100], far, X[100:]])
    L = pysmooth.Laplacian.from_points(X, radius=0.35, weights=weights)
    iso = np.arange(100, 103)
    assert L.fixed_vertices[iso].all() and np.array_equal(L.mass[iso], np.ones(3))
    spec = DenseSpectrum(L.to_scipy(), L.mass)
    for d in (
        D.taubin(lam=0.5, mu=-0.53, steps=5),
        D.window(k_pb=0.1, degree=20),
        D.lowpass(k_pb=0.1, k_stop=0.3),
    ):
        Y = pysmooth.filter(L, X, d)
        assert np.array_equal(Y[iso], X[iso]), d
        assert relative_error(Y, spec.apply(d.response, X)) < 1e-10
    # Gaussian weights that underflow leave a point isolated too
    if weights == "gaussian":
        L = pysmooth.Laplacian.from_points(X, k=3, weights="gaussian", sigma=0.01)
        assert L.fixed_vertices[iso].all()
        Y = pysmooth.filter(L, X, D.window(k_pb=0.1, degree=10))
        assert np.array_equal(Y[L.fixed_vertices], X[L.fixed_vertices])


def test_duplicates_low_dimensions_and_reorder():
    X = sphere_points(120)
    X = np.vstack([X, np.repeat(X[:1], 6, axis=0)])  # 7 copies of point 0, k = 4
    L = pysmooth.Laplacian.from_points(X, k=4)
    K = L.to_scipy()
    assert np.all(K.diagonal() == 1.0)  # no point is its own neighbour
    for d in (1, 2, 5):
        Xd = np.random.default_rng(d).uniform(size=(150, d))
        Ld = pysmooth.Laplacian.from_points(Xd, k=5)
        MK = Ld.mass[:, None] * Ld.to_scipy().toarray()
        assert np.allclose(MK, MK.T, rtol=0, atol=1e-15)
    Y = sphere_points(300, noise=0.05)[np.random.default_rng(0).permutation(300)]
    a = pysmooth.Laplacian.from_points(Y, k=6, weights="gaussian", reorder=True)
    b = pysmooth.Laplacian.from_points(Y, k=6, weights="gaussian", reorder=False)
    assert a.reordered and not b.reordered
    d = D.window(k_pb=0.1, degree=12)
    assert np.array_equal(pysmooth.filter(a, Y, d), pysmooth.filter(b, Y, d))


def test_passband_scales_with_k_over_density():
    """docs/domains.md: a detail of wavelength l sits at k ~ pi k_nn / (2 rho l^2)."""
    rng = np.random.default_rng(1)
    n, l = 3000, 0.25
    X = np.column_stack([rng.uniform(size=n), rng.uniform(size=n), np.zeros(n)])
    f = np.cos(2 * np.pi * X[:, 0] / l)
    inner = np.all((X[:, :2] > 0.15) & (X[:, :2] < 0.85), axis=1)
    rq = {}
    for k in (6, 24):
        L = pysmooth.Laplacian.from_points(X, k=k)
        rq[k] = np.sum((L.mass * f * L.matvec(f))[inner]) / np.sum((L.mass * f * f)[inner])
        assert 0.7 < rq[k] / (np.pi * k / (2 * n * l**2)) < 1.5
    assert 2.5 < rq[24] / rq[6] < 4.5


def test_spectrum_and_denoise_on_a_cloud():
    """The analysis layer works on point-cloud operators: band energies add
    up to ||X||_M^2 (Parseval in the mass norm) and denoise brings the
    points of a noisy sphere closer to the sphere."""
    clean = sphere_points(600)
    noisy = clean + 0.03 * np.random.default_rng(7).normal(size=clean.shape)
    L = pysmooth.Laplacian.from_points(noisy, k=10)
    _, energy = pysmooth.spectrum(L, noisy, bands=8)
    total = np.sum(L.mass[:, None] * noisy**2)
    assert energy.sum() == pytest.approx(total, rel=1e-10)
    Y, _ = pysmooth.denoise(L, noisy, degree=64, probes=4)

    def distance(P):  # mean distance to the unit sphere
        return np.mean(np.abs(np.linalg.norm(P, axis=1) - 1.0))

    assert distance(Y) < 0.6 * distance(noisy)


BAD = [
    (dict(X=np.zeros(5), k=2), ValueError, r"shape \(n, d\)"),
    (dict(X=np.zeros((5, 0)), k=2), ValueError, r"shape \(n, d\)"),
    (dict(X=np.zeros((0, 3)), k=2), ValueError, "no points"),
    (dict(X=[[0, 0], [1]], k=1), TypeError, "numeric array"),
    (dict(X=np.array([["a", "b"]]), k=1), TypeError, "real numeric"),
    (dict(X=np.array([[0.0, np.nan], [1, 1]]), k=1), ValueError, "NaN"),
    (dict(k=0), ValueError, "k must be >= 1"),
    (dict(k=2.5), TypeError, "k must be an integer"),
    (dict(k=True), TypeError, "k must be an integer"),
    (dict(k=10), ValueError, "at most n - 1 = 9"),
    (dict(radius=0.0), ValueError, "radius must be > 0"),
    (dict(radius=-1.0), ValueError, "radius must be > 0"),
    (dict(radius=float("nan")), ValueError, "radius must be > 0"),
    (dict(radius="1"), TypeError, "radius must be a real number"),
    (dict(), ValueError, "exactly one of k"),
    (dict(k=3, radius=0.5), ValueError, "exactly one of k"),
    (dict(k=3, weights="cotangent"), ValueError, "weights must be one of 'uniform', 'gaussian'"),
    (dict(k=3, sigma=0.1), ValueError, 'weights="gaussian"'),
    (dict(k=3, weights="gaussian", sigma=0.0), ValueError, "sigma must be > 0"),
    (dict(k=3, weights="gaussian", sigma="wide"), TypeError, "sigma must be a positive number"),
    (dict(k=3, fixed=[20]), ValueError, "only 10 vertices"),
    (dict(k=3, reorder="sometimes"), ValueError, "reorder must be"),
]


@pytest.mark.parametrize("kwargs,exc,message", BAD)
def test_bad_input(kwargs, exc, message):
    kwargs = dict(kwargs)
    X = kwargs.pop("X", np.random.default_rng(0).uniform(size=(10, 3)))
    with pytest.raises(exc, match=message):
        pysmooth.Laplacian.from_points(X, **kwargs)


def test_caller_array_unchanged():
    X = sphere_points(100)
    keep = X.copy()
    pysmooth.Laplacian.from_points(X, k=5, weights="gaussian")
    assert np.array_equal(X, keep)
