"""The README's recipes do what they say: the pass band chosen from the
spectrum smooths a noisy mesh closer to the clean one."""

import numpy as np
import pymeshlab
import pytest

import pysmooth


@pytest.fixture(scope="module")
def noisy_torus():
    ms = pymeshlab.MeshSet()
    ms.create_torus(hradius=1, vradius=0.3, hsubdiv=96, vsubdiv=48)
    V = ms.current_mesh().vertex_matrix()
    F = ms.current_mesh().face_matrix()
    diag = np.linalg.norm(V.max(0) - V.min(0))
    noisy = V + 0.002 * diag * np.random.default_rng(1).standard_normal(V.shape)
    return V, F, noisy, diag


def rms(A, V, diag):
    return np.sqrt(((A - V) ** 2).sum(axis=1).mean()) / diag


def test_choose_passband_then_window_improves_a_noisy_mesh(noisy_torus):
    V, F, noisy, diag = noisy_torus
    L = pysmooth.Laplacian.from_mesh(noisy, F)
    k_pb = pysmooth.choose_passband(L, noisy)
    smoothed = pysmooth.filter(L, noisy, pysmooth.window(k_pb=k_pb, degree=40))
    before, after = rms(noisy, V, diag), rms(smoothed, V, diag)
    assert after < 0.3 * before
    # close to the best pass band of a grid chosen with the clean mesh in hand
    best = min(
        rms(pysmooth.filter(L, noisy, pysmooth.window(k_pb=k, degree=40)), V, diag)
        for k in np.geomspace(0.005, 0.5, 13)
    )
    assert after < 1.5 * best


def test_known_noise_and_the_energy_rule(noisy_torus):
    V, F, noisy, diag = noisy_torus
    L = pysmooth.Laplacian.from_mesh(noisy, F)
    known = pysmooth.choose_passband(L, noisy, noise=0.002 * diag)
    estimated = pysmooth.choose_passband(L, noisy)
    assert 0.5 < known / estimated < 2
    # no noise at all: nothing sinks into it, the whole interval passes
    assert pysmooth.choose_passband(L, noisy, noise=0.0) == pytest.approx(L.kmax)
    # the paper's energy rule answers another question: a much smaller k_pb
    assert pysmooth.choose_passband(L, noisy, eps=1e-3) < estimated
