"""The pieces of ``pysmooth.denoise`` against the truth, on small meshes:
the noise level estimators (``pysmooth.analysis.noise``) on the shapes of
``benchmarks/denoise_benchmark.py``, Stein's unbiased risk estimate
(``pysmooth.analysis.risk``) against the true risk by Monte Carlo, SURE's
choice against the oracle's, the split mode, the cut-down work of large
meshes against the dense answer, and what happens when the noise is not
white (docs/spectrum.md, "Wiener denoising")."""

import functools

import numpy as np
import pytest
from _oracle import DenseSpectrum
from conftest import created, load_sample

import pysmooth
from pysmooth.analysis import noise, risk
from pysmooth.analysis.denoising import (
    _monotone_qp,
    _nodes,
    denoise,
    gain_design,
    isotonic_decreasing,
    monotone_gain,
    wiener_gain,
)
from pysmooth.analysis.moments import band_energies, chebyshev_moments, chebyshev_terms, theta_edges


@functools.cache
def shape(name):
    """A benchmark shape without the vertices no face uses."""
    if name == "sphere":
        V, F = created("create_sphere", subdiv=4)[1:]
    else:
        V, F = load_sample(name)[1:]
    used = np.zeros(len(V), bool)
    used[F.ravel()] = True
    remap = np.cumsum(used) - 1
    return np.ascontiguousarray(V[used]), np.ascontiguousarray(remap[F], dtype=np.int32)


def noisy(V, level, seed):
    sigma = level * float(np.linalg.norm(V.max(0) - V.min(0)))
    return V + sigma * np.random.default_rng(seed).standard_normal(V.shape), sigma


def rms(a, b):
    return float(np.sqrt(((a - b) ** 2).sum(axis=1).mean()))


# ------------------------------------------------------------ noise level
# Where the estimate is within 10 % of the truth (two seeds each).
WITHIN_10 = [
    ("bone.ply", 0.001),
    ("bone.ply", 0.003),
    ("bone.ply", 0.01),
    ("airplane.obj", 0.001),
    ("airplane.obj", 0.003),
    ("airplane.obj", 0.01),
    ("cow.obj", 0.01),
    ("bunny10k_textured.obj", 0.003),
    ("bunny10k_textured.obj", 0.01),
    ("sphere", 0.001),
    ("sphere", 0.01),
]


@pytest.mark.parametrize("name,level", WITHIN_10)
@pytest.mark.parametrize("seed", [1, 2])
def test_sigma_within_10_percent(name, level, seed):
    V, F = shape(name)
    X, sigma = noisy(V, level, seed)
    _, s, info = denoise(pysmooth.Laplacian.from_mesh(X, F), X, return_info=True)
    assert abs(s / sigma - 1) < 0.1, (s / sigma, info["sigma_spectral"] / sigma)


# Where it cannot be.  The clean cow (2904 vertices) and bunny10k (5051) are
# decimated meshes, rough at the vertex scale: a cubic fitted to a vertex's
# two-ring misses the vertex itself by 0.12 % (cow) and 0.07 % (bunny10k) of
# the diagonal at the median vertex (the MAD of the clean mesh's residuals:
# the "geometric floor" of docs/spectrum.md), and the spectrum's top bands
# hold clean geometry worth 3.5x (cow) and 2.3x (bunny10k) a 0.1 % noise.
# The data cannot tell that roughness from noise: both estimators read it
# as noise, so the estimate is too high (about sqrt(sigma^2 + floor^2)) and
# never too low.  Asserted: the bounds the floor implies, with room for the
# scatter of the median.
FLOOR_BOUND = [
    ("cow.obj", 0.001, 1.0, 1.8),
    ("cow.obj", 0.003, 1.0, 1.3),
    ("bunny10k_textured.obj", 0.001, 1.0, 1.5),
]


@pytest.mark.parametrize("name,level,low,high", FLOOR_BOUND)
def test_sigma_upper_bound_where_geometry_looks_like_noise(name, level, low, high):
    V, F = shape(name)
    X, sigma = noisy(V, level, 1)
    _, s, info = denoise(pysmooth.Laplacian.from_mesh(X, F), X, return_info=True)
    assert low <= s / sigma <= high, s / sigma
    # the local estimate is what brings it down: the spectrum alone is far worse
    assert info["sigma_spectral"] > 1.25 * s
    # the floor is the clean mesh's own: measured there, it explains the excess
    L0 = pysmooth.Laplacian.from_mesh(V, F)
    floor = noise.local_noise(L0, V, pilot=V)
    assert 0.9 < s / np.hypot(sigma, floor) < 1.35, (s, sigma, floor)


def test_spectral_estimate_unbiased_on_white_noise():
    """With no signal the median over the top quarter of the bands is not
    biased low (``estimate_noise``'s low quantile is, by the scatter of
    the band energies: about 0.9 on this mesh)."""
    V, F = shape("bone.ply")
    L = pysmooth.Laplacian.from_mesh(V, F)
    Z = 0.01 * np.random.default_rng(3).standard_normal((L.n, 3))
    _, s, info = denoise(L, Z, return_info=True, geometry=False)
    assert abs(s / 0.01 - 1) < 0.05, s / 0.01


def test_local_estimate_ignores_creases_and_is_none_for_too_few_vertices():
    V, F = shape("sphere")
    X, sigma = noisy(V, 0.002, 4)
    L = pysmooth.Laplacian.from_mesh(X, F)
    s, info = noise.local_noise(L, X, return_info=True)
    assert abs(s / sigma - 1) < 0.08 and info["fraction"] > 0.95 and info["count"] > 2000
    # a sampled subset gives the same answer to its scatter
    s2 = noise.local_noise(L, X, sample=800, seed=1)
    assert abs(s2 / s - 1) < 0.1
    L3 = pysmooth.Laplacian.from_mesh(X[:3], np.array([[0, 1, 2]]))
    assert noise.local_noise(L3, X[:3]) is None
    with pytest.raises(ValueError):
        noise.local_noise(L, X[:, :2])


# ------------------------------------------------------------ SURE
@functools.cache
def sphere_case():
    V, F = created("create_sphere", subdiv=3)[1:]
    L = pysmooth.Laplacian.from_mesh(V, F)
    D = DenseSpectrum(L.to_scipy(), L.mass)
    return V, F, L, D


def dense_traces(D, L, c, kint):
    """Exact tr(M f), tr(M f^2) and the Hutchinson variance of tr(M f) for the
    Chebyshev series c (in S = 1 - 2K/kmax)."""
    f = np.polynomial.chebyshev.chebval(1 - 2 * D.k / kint, c)
    qm = (L.mass[:, None] * D.Q**2).sum(axis=0)  # q_i^T M q_i
    r = np.sqrt(L.mass)
    A = (r[:, None] * D.Q) @ (f[:, None] * (D.Q.T * r[None, :]))  # M f(K), symmetric
    off = (A**2).sum() - (np.diag(A) ** 2).sum()
    return f, float(f @ qm), float((f * f) @ qm), 2.0 * off


def test_sure_is_unbiased_for_the_true_risk():
    """Monte Carlo over 24 noise draws: the mean of SURE (exact traces)
    equals the true risk ``||(f-1)x||_M^2 + sigma^2 d tr(M f^2)`` within 3
    standard errors, and so does the mean true loss; the Hutchinson trace
    of 16 probes is within 4 of its standard deviations of the exact one."""
    V, F, L, D = sphere_case()
    sigma, d, N = 0.01, 3, 64
    kint = float(L.kmax)
    edges = theta_edges(32, kint)
    X0 = V + sigma * np.random.default_rng(0).standard_normal(V.shape)
    mu0, _ = chebyshev_moments(L, X0, N, kmax=kint, per_column=True)
    tau = risk.probe_moments(L, N, kmax=kint, probes=16)
    w = band_energies(tau[:, None], edges, kint)[:, 0]
    design = gain_design(edges, wiener_gain(band_energies(mu0, edges, kint).sum(1), w, sigma, d), kint, N)
    c = design.coeffs
    f, trMf, trMf2, hvar = dense_traces(D, L, c, kint)
    xh = D.coefficients(V)
    true_risk = float((((f - 1.0) ** 2)[:, None] * xh**2).sum() + sigma**2 * d * trMf2)
    exact_tau = np.array(
        [
            float(
                np.polynomial.chebyshev.chebval(1 - 2 * D.k / kint, np.eye(2 * N + 1)[m])
                @ (L.mass[:, None] * D.Q**2).sum(0)
            )
            for m in range(2 * N + 1)
        ]
    )
    sures, sures_h, losses = [], [], []
    rng = np.random.default_rng(11)
    for _ in range(24):
        Y = V + sigma * rng.standard_normal(V.shape)
        mu, _ = chebyshev_moments(L, Y, N, kmax=kint)
        sures.append(risk.sure(mu, exact_tau, c, sigma, d))
        sures_h.append(risk.sure(mu, tau, c, sigma, d))
        Z = pysmooth.filter(L, Y, design)
        losses.append(float((L.mass[:, None] * (Z - V) ** 2).sum()))
    for vals in (sures, losses):
        se = np.std(vals, ddof=1) / np.sqrt(len(vals))
        assert abs(np.mean(vals) - true_risk) < 3 * se, (np.mean(vals), true_risk, se)
    assert abs(risk.trace(exact_tau, c) - trMf) < 1e-8 * trMf
    assert abs(risk.trace(tau, c) - trMf) < 4 * np.sqrt(hvar / 16)
    # with the probe traces SURE is off by 2 sigma^2 d (trace error) exactly
    bias = 2 * sigma**2 * d * (risk.trace(tau, c) - trMf)
    assert np.allclose(np.array(sures_h) - np.array(sures), bias, rtol=1e-6, atol=1e-12 * true_risk)
    # the pieces: residual energy from moments equals the direct one
    Z0 = pysmooth.filter(L, X0, design)
    direct = float((L.mass[:, None] * (Z0 - X0) ** 2).sum())
    assert abs(risk.residual_energy(mu0.sum(1), c) - direct) < 1e-9 * direct


def test_sure_choice_matches_the_oracle():
    """Among Wiener gains for sigma x s (s from 0.5 to 2), SURE with the
    known sigma picks a scale whose true error is within 1 % of the best
    one's (the clean mesh's choice)."""
    V, F = shape("bone.ply")
    X, sigma = noisy(V, 0.003, 5)
    L = pysmooth.Laplacian.from_mesh(X, F)
    _, _, info = denoise(L, X, noise=sigma, return_info=True)
    kint = float(L.kmax)
    mu, _ = chebyshev_moments(L, X, 256, kmax=kint)
    tau = risk.probe_moments(L, 256, kmax=kint, probes=16)
    E, w, edges = info["energy"].sum(1), info["noise_shape"], info["edges"]
    scores, errors = [], []
    for s in np.geomspace(0.5, 2.0, 9):
        dsg = gain_design(edges, monotone_gain(E, w, s * sigma, 3), kint, 256)
        scores.append(risk.sure(mu, tau, dsg.coeffs, sigma, 3))
        errors.append(rms(pysmooth.filter(L, X, dsg), V))
    assert errors[int(np.argmin(scores))] < 1.01 * min(errors)
    assert abs(np.log2(np.geomspace(0.5, 2.0, 9)[int(np.argmin(scores))])) <= 0.25


def test_monotone_gain():
    E = np.array([100.0, 20.0, 1.0, 1.3, 0.9, 1.1])
    w = np.ones(6)
    G = monotone_gain(E, w, 1.0, 1)
    W = wiener_gain(E, w, 1.0, 1)
    assert np.all(np.diff(G) <= 1e-15) and G.min() >= 0 and G.max() <= 1
    assert np.allclose(G[:2], W[:2])  # already decreasing: unchanged
    assert G[3] < W[3]  # a noise band that came out above the noise is pooled down
    y = np.array([3.0, 1.0, 2.0, 0.0])
    assert np.allclose(isotonic_decreasing(y, [1, 1, 1, 1]), [3.0, 1.5, 1.5, 0.0])


# ------------------------------------------------------------ split, cut work
def test_split_lowers_the_vertex_error_on_a_decimated_mesh():
    V, F = shape("cow.obj")
    X, sigma = noisy(V, 0.003, 6)
    L = pysmooth.Laplacian.from_mesh(X, F)
    Y, _ = denoise(L, X, noise=sigma, split=False)
    Ys, _, info = denoise(L, X, noise=sigma, split=True, return_info=True)
    assert rms(Ys, V) < 0.98 * rms(Y, V)
    gn, gt = info["gain_normal"], info["gain_tangential"]
    assert np.all(np.diff(gn) <= 1e-12) and np.all(np.diff(gt) <= 1e-12)
    # the shape keeps less high frequency than the sampling does
    assert gn.sum() < gt.sum()
    # SURE of the result (mass norm) is of the size of its true loss
    loss = float((L.mass[:, None] * (Ys - V) ** 2).sum())
    assert 0.8 < info["sure"] / loss < 1.25
    with pytest.raises(ValueError):
        denoise(L, X[:, :2], split=True)


def test_chebyshev_terms_are_the_recurrence_on_the_matrix():
    """The split gains' terms T_j(I - 2K/kmax) X, against the recurrence on
    scipy's matrix of K (vertex order), and their moments against
    chebyshev_moments'."""
    V, F = shape("bone.ply")
    X, _ = noisy(V, 0.003, 9)
    L = pysmooth.Laplacian.from_mesh(X, F)
    K = L.to_scipy()
    kint = float(L.kmax)
    want = [X, X - (2 / kint) * (K @ X)]
    for _ in range(2, 13):
        want.append(2 * (want[-1] - (2 / kint) * (K @ want[-1])) - want[-2])
    seen = []
    for j, t in chebyshev_terms(L, X, 12, kmax=kint):
        got = L.kernel.to_external(np.ascontiguousarray(t))
        assert np.abs(got - want[j]).max() < 1e-12 * np.abs(want[j]).max() + 1e-15, j
        seen.append(j)
    assert seen == list(range(13))
    mu, _ = chebyshev_moments(L, X, 6, kmax=kint, per_column=True)
    dots = [float((L.mass[:, None] * want[0] * w).sum()) for w in want]
    assert np.allclose(mu.sum(axis=1), dots, rtol=1e-10, atol=1e-12 * abs(dots[0]))


@functools.lru_cache(maxsize=1)
def _big_sphere():
    return created("create_sphere", subdiv=7)[1:]  # 163842 vertices


@pytest.mark.parametrize(
    "weights, degree", [("uniform", 12), ("cotangent", 5), ("uniform", 1), ("uniform", 0)]
)
def test_normal_terms_are_the_terms_normal_components(weights, degree):
    """The split's normal components of every term, by the C kernel
    ps_chebyshev_normal_step from the third term on: bit for bit those of
    chebyshev_terms' terms, summed by _normal_components; on an operator
    past PS_PARALLEL_ROWS (threaded rows)."""
    from pysmooth.analysis.denoising import _normal_components, _normal_terms

    V, F = _big_sphere()
    X, _ = noisy(V, 0.01, 4)
    L = pysmooth.Laplacian.from_mesh(X, F, weights=weights)
    x = L.kernel.to_internal(X)
    nrm = noise.internal_vertex_normals(L, x, internal=True)
    kint = float(L.kmax)
    want = np.array(
        [_normal_components(t, nrm) for _, t in chebyshev_terms(L, x, degree, kmax=kint, internal=True)]
    )
    got = _normal_terms(L, x, nrm, degree, kint)
    assert got.shape == (degree + 1, L.n)
    assert np.array_equal(got, want)
    assert np.array_equal(x, L.kernel.to_internal(X))  # its input kept


def _qp_oracle(C, q):
    """The same QP by SLSQP over the increments, G = 1 - cumsum(eps),
    eps >= 0, sum(eps) <= 1: an independent solver."""
    from scipy.optimize import minimize

    m = len(q)

    def f(e):
        G = 1.0 - np.cumsum(e)
        return (G - 1) @ C @ (G - 1) + 2 * q @ G

    cons = [{"type": "ineq", "fun": lambda e: 1.0 - e.sum()}]
    e = minimize(
        f,
        np.full(m, 0.5 / m),
        bounds=[(0, 1)] * m,
        constraints=cons,
        method="SLSQP",
        options=dict(maxiter=1000, ftol=1e-15),
    ).x
    # SLSQP may end a little outside the set: its point made feasible
    G = np.minimum.accumulate(np.clip(1.0 - np.cumsum(e), 0.0, 1.0))
    return G, (G - 1) @ C @ (G - 1) + 2 * q @ G


@pytest.mark.parametrize("seed", range(4))
def test_monotone_qp_is_the_constrained_optimum(seed):
    """Gains whose unconstrained optimum lies above 1 in the first band (a
    strong signal there, as a sphere's shape in the normal part): the QP
    must return the constrained optimum, not a clipped relaxation."""
    rng = np.random.default_rng(seed)
    m = 12
    A = rng.standard_normal((m, 3 * m)) * np.geomspace(30.0, 0.1, m)[:, None]
    C = A @ A.T
    q = np.abs(rng.standard_normal(m)) * np.geomspace(0.1, 5.0, m) * np.trace(C) / m / 50
    q[0] = -0.3 * C[0, 0]  # pulls G_1 above 1 without the bound
    G = _monotone_qp(C, q, np.ones(m))
    assert np.all(np.diff(G) <= 1e-12) and G.min() >= 0 and G.max() <= 1
    _, fmin = _qp_oracle(C, q)
    got = (G - 1) @ C @ (G - 1) + 2 * q @ G
    # the objective is flat along some directions: compare its values, not G
    assert got <= fmin + 1e-9 * abs(fmin)


def test_split_beats_one_gain_on_a_smooth_sphere():
    """A sphere's shape lies in the lowest band of its normal part; the
    split gains must keep it (a clipped QP shrank the sphere: up to 4x the error
    of one shared gain)."""
    V, F = created("create_sphere", subdiv=4)[1:]
    for level in (0.001, 0.01):
        X, sigma = noisy(V, level, 3)
        L = pysmooth.Laplacian.from_mesh(X, F)
        Yp, _ = denoise(L, X, noise=sigma, split=False)
        Ys, _ = denoise(L, X, noise=sigma, split=True)
        assert rms(Ys, V) < 0.97 * rms(Yp, V)  # 0.92 and 0.88 here


def test_split_on_a_flat_patch_with_normal_noise():
    """An open plane with noise along its normal only: the split cuts the
    normal noise to well below one shared gain's."""
    from pysmooth.grids.gridmesh import grid_faces

    k = 40
    u, v = np.meshgrid(np.arange(k, dtype=float), np.arange(k, dtype=float), indexing="ij")
    V = np.column_stack([u.ravel(), v.ravel(), np.zeros(k * k)])
    X = V.copy()
    X[:, 2] += 0.05 * np.random.default_rng(4).standard_normal(k * k)
    L = pysmooth.Laplacian.from_mesh(X, grid_faces(k, k))
    Yp, _ = denoise(L, X, noise=0.05, split=False)
    Ys, _ = denoise(L, X, noise=0.05, split=True)
    z = lambda Y: float(np.sqrt((Y[:, 2] ** 2).mean()))  # noqa: E731
    assert z(Ys) < 0.5 * z(Yp)  # 0.012 against 0.030 (input 0.05)
    assert rms(Ys, V) < 0.85 * rms(Yp, V)


def test_split_auto_resolves_like_its_documentation():
    V, F = shape("bone.ply")
    X, sigma = noisy(V, 0.003, 8)
    L = pysmooth.Laplacian.from_mesh(X, F)
    Ys, _ = denoise(L, X, noise=sigma, split=True)
    assert np.array_equal(denoise(L, X, noise=sigma)[0], Ys)  # 3 columns, small mesh
    Yp, _ = denoise(L, X, noise=sigma, split=False)
    assert np.array_equal(denoise(L, X, noise=sigma, geometry=False)[0], Yp)
    assert not np.array_equal(Ys, Yp)
    # one column, and one gain per column: never split
    assert np.array_equal(
        denoise(L, X[:, 0], noise=sigma)[0], denoise(L, X[:, 0], noise=sigma, split=False)[0]
    )
    Yc, _ = denoise(L, X, noise=sigma, per_column=True)
    assert np.array_equal(Yc, denoise(L, X, noise=sigma, per_column=True, split=False)[0])
    with pytest.raises(ValueError, match="split"):
        denoise(L, X, split="yes")
    # a volume's operator: its inner vertices have no tangent plane, never split
    from test_cli_files import cube_tetrahedra

    P, T = cube_tetrahedra()
    Lv = pysmooth.Laplacian.from_cells(P, T)
    assert Lv.volume and not L.volume
    Pn = P + 0.01 * np.random.default_rng(8).standard_normal(P.shape)
    assert np.array_equal(denoise(Lv, Pn, noise=0.01)[0], denoise(Lv, Pn, noise=0.01, split=False)[0])


def test_cut_work_against_the_dense_answer():
    """4 probes and 128 mat-vecs (the defaults above 250,000 vertices) on
    the bone: the spectral sigma within 10 % of the dense one (exact band
    energies and white-noise shape from an eigendecomposition) and the
    result within 0.1 sigma RMS of the dense Wiener filter's."""
    V, F = shape("bone.ply")
    X, sigma = noisy(V, 0.003, 7)
    L = pysmooth.Laplacian.from_mesh(X, F)
    D = DenseSpectrum(L.to_scipy(), L.mass)
    kint = float(L.kmax)
    edges = theta_edges(32, kint)
    idx = np.clip(np.searchsorted(edges, D.k, side="right") - 1, 0, 31)
    E = np.zeros(32)
    np.add.at(E, idx, (D.coefficients(X) ** 2).sum(1))
    w = np.zeros(32)
    np.add.at(w, idx, (L.mass[:, None] * D.Q**2).sum(0))
    s_dense = noise.spectral_noise(E, w, 3)
    G = monotone_gain(E, w, sigma, 3)
    th = np.arccos(np.clip(1 - 2 * D.k / kint, -1, 1))
    xs = _nodes(edges, kint)
    g = np.interp(th, np.concatenate([xs, [np.pi]]), np.concatenate([[1.0], G, [G[-1]]]))
    Y_dense = D.apply(lambda k: np.interp(np.arccos(np.clip(1 - 2 * k / kint, -1, 1)), th, g), X)
    Y, _, info = denoise(L, X, noise=sigma, degree=128, probes=4, split=False, return_info=True)
    assert abs(info["sigma_spectral"] / s_dense - 1) < 0.1
    assert rms(Y, Y_dense) < 0.1 * sigma
    assert rms(Y, V) < 1.02 * rms(Y_dense, V)


# ------------------------------------------------------------ not white
@pytest.mark.parametrize("direction", [(0.0, 0.0, 1.0), (1.0, 1.0, 1.0)])
def test_noise_along_one_direction(direction):
    """The denoiser assumes white noise: independent, of one level on every
    vertex and coordinate.  Scanner noise along a view direction v (sigma_v
    = sqrt(3) times an isotropic level of the same total) breaks it: the
    local estimator measures the noise along each vertex's normal,
    ``sigma_v |n . v|``, whose median is well below the RMS over the columns,
    so the shared gain under-smooths.  ``per_column=True`` (one level per
    column) repairs it when v is a coordinate axis, ``per_column="axes"``
    (the principal axes of the pilot's residual) for any v."""
    V, F = shape("sphere")
    v = np.array(direction) / np.linalg.norm(direction)
    diag = float(np.linalg.norm(V.max(0) - V.min(0)))
    sv = np.sqrt(3) * 0.003 * diag
    X = V + np.outer(sv * np.random.default_rng(8).standard_normal(len(V)), v)
    L = pysmooth.Laplacian.from_mesh(X, F)
    Y, s = denoise(L, X)
    assert s < 0.8 * sv / np.sqrt(3)  # the assumption fails: sigma read too low
    Ya, sa, info = denoise(L, X, per_column="axes", return_info=True)
    assert abs(abs(info["axes"][:, 0] @ v) - 1) < 1e-3  # the view direction found
    assert abs(sa[0] / sv - 1) < 0.1 and sa[1:].max() < 0.1 * sv
    assert rms(Ya, V) < 0.6 * rms(Y, V)
    Yc, sc = denoise(L, X, per_column=True)
    if direction == (0.0, 0.0, 1.0):
        assert rms(Yc, V) < 1.05 * rms(Ya, V)
    else:
        assert rms(Yc, V) > 1.1 * rms(Ya, V)


def test_noise_proportional_to_edge_length():
    """Noise whose level follows the local mean edge length h_i (RMS level
    0.3 % of the diagonal) on bunny10k, where h varies with a coefficient of
    variation of 0.37: the Wiener gain assumes one level; the spectral
    estimate reads the RMS level (energy adds), the local one a median
    vertex's.  Here that costs little: the estimate is within 10 % of the RMS
    level and the result within 2 % of the one with the RMS level given.
    (On the benchmark's irregular bunny, edge lengths varying fourfold, the
    estimate at 0.1 % is 0.78 of the RMS level; docs/spectrum.md.)"""
    V, F = shape("bunny10k_textured.obj")
    n = len(V)
    i = np.concatenate([F[:, 0], F[:, 1], F[:, 2]])
    j = np.concatenate([F[:, 1], F[:, 2], F[:, 0]])
    h = np.bincount(i, np.linalg.norm(V[i] - V[j], axis=1), n) / np.bincount(i, None, n)
    level = 0.003 * float(np.linalg.norm(V.max(0) - V.min(0)))
    si = level * h / np.sqrt((h**2).mean())
    X = V + si[:, None] * np.random.default_rng(9).standard_normal(V.shape)
    L = pysmooth.Laplacian.from_mesh(X, F)
    Y, s = denoise(L, X)
    Yk, _ = denoise(L, X, noise=level)
    assert abs(s / level - 1) < 0.1
    assert rms(Y, V) < 1.02 * rms(Yk, V) and rms(Y, V) < 0.75 * rms(X, V)


@pytest.mark.parametrize("reorder", [True, False])
def test_internal_pattern_is_the_operators_graph(reorder):
    """The graph the local estimators read (internal order, no renumbering
    into vertex order) is the off-diagonal pattern of ``to_scipy`` in the
    kernel's order; the median edge agrees with the edges of the faces."""
    V, F = shape("bunny10k_textured.obj")
    rng = np.random.default_rng(3)
    perm = rng.permutation(len(V))
    inv = np.argsort(perm)
    Vp, Fp = V[perm], inv[F].astype(np.int32)
    L = pysmooth.Laplacian.from_mesh(Vp, Fp, boundary="fixed", reorder=reorder)
    K = L.to_scipy()
    order = L.kernel.order if L.kernel.reordered else np.arange(L.n)
    Kp = K[order][:, order].tocoo()
    off = (Kp.row != Kp.col) & (Kp.data != 0)
    A = L.kernel.pattern().tocoo()
    assert set(zip(A.row.tolist(), A.col.tolist())) == set(zip(Kp.row[off].tolist(), Kp.col[off].tolist()))
    assert np.all(A.data == 1.0)
    assert reorder == L.kernel.reordered
    e = np.linalg.norm(Vp[Fp] - Vp[np.roll(Fp, 1, axis=1)], axis=2).ravel()
    rms_faces = np.sqrt(np.mean(e**2))
    assert abs(noise.edge_rms(L, Vp, sample=10**9) / rms_faces - 1) < 0.05
    # white noise adds 6 sigma^2 to the mean square
    X, sigma = noisy(Vp, 0.003, 5)
    assert abs((noise.edge_rms(L, X, sample=10**9) ** 2 - 6 * sigma**2) / rms_faces**2 - 1) < 0.05


@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
@pytest.mark.parametrize("boundary", ["graph", "fixed"])
def test_degrees_and_rings_without_the_pattern(weights, boundary):
    """``kernel.degrees()`` and the local fit's neighbourhoods, made from
    the sampled rows' entries only, are the full pattern's: its row lengths
    (fixed rows empty, the zero cotangent weights of a grid's right angles
    left out) and its rows and their 2- and 3-rings, entry for entry."""
    import scipy.sparse as sp

    from pysmooth.analysis.noise import _pattern_rows, _rings

    sphere = created("create_sphere", subdiv=3)[1:]
    grid_points = np.column_stack(
        [np.repeat(np.arange(20.0), 20), np.tile(np.arange(20.0), 20), np.zeros(400)]
    )
    grid = grid_points, pysmooth.grids.gridmesh.grid_faces(20, 20)
    for V, F in (sphere, grid):
        L = pysmooth.Laplacian.from_mesh(V, F, weights=weights, boundary=boundary)
        kernel = L.kernel
        A = kernel.pattern()
        assert np.array_equal(kernel.degrees(), np.diff(A.indptr))
        if weights == "cotangent" and V is grid_points:
            assert (L.weight_values() == 0).any()  # the right angles' zero weights
        rows = np.sort(np.random.default_rng(3).choice(L.n, 50, replace=False))
        R = _pattern_rows(kernel, rows)
        assert np.array_equal(R.indptr, A[rows].indptr) and np.array_equal(R.indices, A[rows].indices)
        for rings in (2, 3):
            want = A[rows]
            P = want
            for _ in range(rings - 1):
                P = P @ A
                want = want + P
            c = want.tocoo()
            other = c.col != rows[c.row]  # the vertex itself left out
            want = sp.csr_matrix((c.data[other], (c.row[other], c.col[other])), shape=want.shape)
            want.sort_indices()
            got = _rings(kernel, R, rows, rings)
            assert np.array_equal(got.indptr, want.indptr) and np.array_equal(got.indices, want.indices)
            assert got.nnz > R.nnz  # the rings reach further


@pytest.mark.parametrize("weights", ["uniform", "cotangent"])
@pytest.mark.parametrize("reorder", [True, False])
def test_neighbours_are_the_patterns_rows(reorder, weights):
    """``kernel.neighbours(rows)`` gives the entries of ``pattern()[rows]``
    in their order (fixed rows empty, zero weights left out), and the
    sampled edge RMS is the one computed from the pattern, bit for bit."""
    V, F = shape("bunny10k_textured.obj")
    L = pysmooth.Laplacian.from_mesh(V, F, boundary="fixed", weights=weights, reorder=reorder)
    kernel = L.kernel
    A = kernel.pattern()
    empty = np.flatnonzero(np.diff(A.indptr) == 0)
    assert empty.size > 0  # the boundary's fixed vertices
    rows = np.sort(np.random.default_rng(4).choice(L.n, 500, replace=False))
    rows = np.union1d(rows, empty[:5])  # fixed rows among them
    # every CSR entry in order, less the diagonal and the zero weights
    csr = L.to_scipy()  # vertex order: back to the internal one
    order = kernel.order if kernel.reordered else np.arange(L.n)
    Kc = csr[order][:, order].tocsr()
    Kc.sort_indices()
    entry_row = np.repeat(np.arange(L.n), np.diff(L._rowptr))
    keep = (L.weight_values() != 0) & (L._col != entry_row)
    want_i, want_j = entry_row[keep], L._col[keep]
    assert set(zip(want_i.tolist(), want_j.tolist())) == set(zip(*[a.tolist() for a in Kc.nonzero()])) - {
        (r, r) for r in range(L.n)
    }
    i, j = kernel.neighbours(np.arange(L.n))
    assert np.array_equal(i, want_i) and np.array_equal(j, want_j)
    R = A[rows].tocoo()
    i, j = kernel.neighbours(rows)
    assert np.array_equal(i, rows[R.row]) and np.array_equal(j, R.col)
    pick = np.isin(want_i, rows)
    assert np.array_equal(i, want_i[pick]) and np.array_equal(j, want_j[pick])
    assert kernel.neighbours(np.zeros(0, dtype=np.int64))[0].size == 0
    X, _ = noisy(V, 0.003, 6)
    xi = kernel.to_internal(np.ascontiguousarray(X))
    sampled = np.sort(np.random.default_rng(0).choice(L.n, 2000, replace=False))
    R = A[sampled].tocoo()
    want = np.sqrt(np.mean(((xi[sampled[R.row]] - xi[R.col]) ** 2).sum(axis=1)))
    assert noise.edge_rms(L, X, sample=2000, seed=0) == want
    with pytest.raises(ValueError, match="shape"):
        noise.edge_rms(L, X[:, :2])


def test_normal_components_in_their_fixed_order():
    """The split's per-vertex dot products are summed as (0 + 2) + 1 on any
    machine (np.einsum's order with AVX-512, so those results kept their
    bits), over magnitudes 1e-5..1e5."""
    from pysmooth.analysis.denoising import _normal_components

    rng = np.random.default_rng(5)
    for n in (1, 7, 1000, 100003):
        t = rng.standard_normal((n, 3)) * 10.0 ** rng.uniform(-5, 5, (n, 3))
        u = rng.standard_normal((n, 3))
        want = (t[:, 0] * u[:, 0] + t[:, 2] * u[:, 2]) + t[:, 1] * u[:, 1]
        assert np.array_equal(_normal_components(t, u), want)
        out = np.empty(n)
        assert _normal_components(t, u, out=out) is out and np.array_equal(out, want)
        work = np.full((n, 3), np.nan)
        assert _normal_components(t, u, work=work) is not work and np.array_equal(work, t * u)
        other = (t[:, 0] * u[:, 0] + t[:, 1] * u[:, 1]) + t[:, 2] * u[:, 2]
        assert n < 1000 or not np.array_equal(other, want)  # the order is seen
        assert np.allclose(want, np.einsum("ni,ni->n", t, u), rtol=1e-12, atol=1e-12 * np.abs(t).max())
