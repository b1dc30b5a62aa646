"""Spectral Wiener denoising: the applied filter is the designed gain (dense
oracle), the gains follow the exact band energies, the noise level is
recovered on smooth meshes, and the error really drops."""

import functools

import numpy as np
import pytest
from conftest import created
from test_spectrum import exact_bands, mesh, operator

import pysmooth
from pysmooth.analysis.denoising import denoise, wiener_gain


@functools.cache
def smooth_sphere():
    return created("create_sphere", subdiv=4)[1:]


def noisy(V, level, seed=0):
    diag = np.linalg.norm(V.max(0) - V.min(0))
    sigma = level * diag
    return V + sigma * np.random.default_rng(seed).standard_normal(V.shape), sigma


def rms(a, b):
    return float(np.sqrt(((a - b) ** 2).sum(axis=1).mean()))


@pytest.mark.parametrize("level", [0.003, 0.01])
def test_sphere_noise_estimate_and_error(level):
    V, F = smooth_sphere()
    X, sigma = noisy(V, level)
    L = pysmooth.Laplacian.from_mesh(X, F)
    Y, s = denoise(L, X)
    assert abs(s / sigma - 1) < 0.1, s / sigma  # noise level recovered
    assert rms(Y, V) < 0.45 * rms(X, V)  # much better than the input
    Yk, s2 = denoise(L, X, noise=sigma)
    assert s2 == sigma
    assert rms(Yk, V) < 0.45 * rms(X, V)
    # a lambda-mu filter with a reasonable choice does worse on this smooth shape
    T = pysmooth.filter(L, X, pysmooth.taubin(lam=0.5, mu=-0.53, steps=10))
    assert rms(Y, V) < rms(T, V)


def test_applied_filter_is_the_gain_design():
    L, spec = operator("bone", "uniform")
    V = mesh("bone")[0]
    X, sigma = noisy(V, 0.003, seed=2)
    # one shared gain: the result is one polynomial filter of X
    Y, s, info = denoise(L, X, split=False, return_info=True)
    d = info["design"]
    assert abs(d.response(0.0) - 1) < 1e-14
    want = spec.apply(d.response, X)
    assert np.abs(Y - want).max() < 1e-9 * np.abs(X).max()
    # the M-weighted centroid is kept (f(0) = 1)
    assert np.allclose(L.mass @ Y, L.mass @ X, rtol=1e-12, atol=1e-9 * np.abs(L.mass @ X).max())
    # the band energies it used match the exact ones of the noisy signal
    E = info["energy"].sum(axis=1)
    exact = exact_bands(spec, X, info["edges"]).sum(axis=1)
    assert np.abs(E - exact).max() < 0.01 * exact.sum()
    # the white-noise shape matches the exact expectation tr(P_j) in the M basis:
    # E||P_j z||_M^2 = sum_{k_i in band j} e_i^T M^2 e_i / ... estimated, so compare to a
    # brute-force average over many white signals
    Z = np.random.default_rng(9).standard_normal((L.n, 64))
    zb = exact_bands(spec, Z, info["edges"]).mean(axis=1)
    w = info["noise_shape"]
    big = zb > 0.02 * zb.max()
    assert np.abs(w[big] / zb[big] - 1).max() < 0.3
    # gains lie in [0, 1], low bands pass, the top bands are cut
    G = info["gain"]
    assert G.min() >= 0 and G.max() <= 1 and G[0] > 0.99 and G[-8:].max() < 0.5


def test_zero_noise_is_identity_and_signals():
    V, F = smooth_sphere()
    L = pysmooth.Laplacian.from_mesh(V, F)
    Y, s = denoise(L, V, noise=0.0)
    assert s == 0.0
    assert np.abs(Y - V).max() < 1e-5 * np.abs(V).max()  # gain 1 on the spectrum
    # a scalar field (1-d) and a colour-like signal (4 columns)
    f = np.sin(3 * V[:, 0]) * np.cos(2 * V[:, 1])
    fn = f + 0.2 * np.random.default_rng(1).standard_normal(L.n)
    g, sg = denoise(L, fn)
    assert g.shape == f.shape
    assert abs(sg / 0.2 - 1) < 0.15
    assert np.sqrt(((g - f) ** 2).mean()) < 0.3 * 0.2
    C = np.column_stack([f, f**2, V[:, 2], np.ones(L.n)])
    Cn = C + 0.05 * np.random.default_rng(2).standard_normal(C.shape)
    Cd, _ = denoise(L, Cn, per_column=True)
    assert Cd.shape == C.shape
    assert np.sqrt(((Cd - C) ** 2).mean()) < 0.5 * np.sqrt(((Cn - C) ** 2).mean())


def test_wiener_gain_formula():
    E = np.array([10.0, 2.0, 1.0, 0.5])
    w = np.array([1.0, 1.0, 1.0, 1.0])
    G = wiener_gain(E, w, 1.0, 1)
    assert np.allclose(G, [0.9, 0.5, 0.0, 0.0])


def test_arguments():
    V, F = smooth_sphere()
    L = pysmooth.Laplacian.from_mesh(V, F)
    with pytest.raises(TypeError):
        denoise(V, V)
    with pytest.raises(ValueError):
        denoise(L, V[:5])
    with pytest.raises(ValueError):
        denoise(L, V, noise=-1.0)


def test_pymeshlab_filter_adds_a_layer():
    import pymeshlab

    from pysmooth.meshlab import apply_coord_spectral_denoising

    V, F = smooth_sphere()
    X, sigma = noisy(V, 0.01, seed=4)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=X, face_matrix=F), mesh_name="noisy")
    out = apply_coord_spectral_denoising(ms)
    assert ms.mesh_number() == 2 and ms.current_mesh_id() == 1
    Y = ms.current_mesh().vertex_matrix()
    assert np.array_equal(ms.current_mesh().face_matrix(), F)
    assert np.array_equal(ms.mesh(0).vertex_matrix(), X)  # source layer untouched
    Yd, s = denoise(pysmooth.Laplacian.from_mesh(X, F), X)
    assert np.allclose(Y, Yd, atol=1e-12) and out["noise"] == s
    assert rms(Y, V) < 0.45 * rms(X, V)
    # split=False: one shared gain, as the Python call
    ms.set_current_mesh(0)
    out = apply_coord_spectral_denoising(ms, split=False)
    Yp, s = denoise(pysmooth.Laplacian.from_mesh(X, F), X, split=False)
    assert np.allclose(ms.current_mesh().vertex_matrix(), Yp, atol=1e-12) and out["noise"] == s
    assert np.abs(Yp - Yd).max() > 1e-3 * sigma
    with pytest.raises(TypeError, match="split"):
        apply_coord_spectral_denoising(ms, split="no")


def test_cli(tmp_path):
    import pymeshlab

    from pysmooth.cli import main

    V, F = smooth_sphere()
    X, sigma = noisy(V, 0.01, seed=5)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=X, face_matrix=F))
    src = str(tmp_path / "in.ply")
    ms.save_current_mesh(src)
    before = open(src, "rb").read()
    out = str(tmp_path / "out.ply")
    assert main(["denoise", src, out]) == 0
    ms2 = pymeshlab.MeshSet()
    ms2.load_new_mesh(out)
    Y = ms2.current_mesh().vertex_matrix()
    assert rms(Y, V) < 0.45 * rms(X, V)
    assert main(["denoise", src, src]) == 1  # never overwrites the input
    assert open(src, "rb").read() == before
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".pysmooth-")]
    png = str(tmp_path / "spec.png")
    assert main(["spectrum", src, "--plot", png, "--bands", "8"]) == 0
    assert open(png, "rb").read()[:4] == b"\x89PNG"


def test_split_gram_matches_one_product():
    """The split's normal Gram matrix (the C kernel ps_weighted_gram, over
    fixed blocks of vertices) is ``(T * m) @ T.T``, symmetric: sizes within
    one block, past one and past several."""
    from pysmooth.analysis.denoising import _weighted_gram

    rng = np.random.default_rng(3)
    for k, n in ((7, 1000), (5, 2048), (9, 5001), (1, 3)):
        T = rng.standard_normal((k, n))
        m = rng.uniform(0.5, 2.0, n)
        want = (T * m) @ T.T
        got = _weighted_gram(T, m)
        assert np.allclose(got, want, rtol=1e-13, atol=1e-12)
        assert np.array_equal(got, got.T)
