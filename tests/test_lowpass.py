"""lowpass(k_pb, k_stop, ripple, attenuation, method): the designs meet their
spec on a dense grid and on the exact eigenvalues of a mesh operator, have
f(0) = 1 exactly, and minimax is minimal (checked against an independent
linear-programming minimax on a grid)."""

import numpy as np
import pytest
from scipy.optimize import linprog
from test_spectrum import mesh, operator

import pysmooth
from pysmooth.design import ChebyshevDesign
from pysmooth.design import minimax as LPM
from pysmooth.design.minimax import SpecificationError, lowpass, meets

SPECS = [
    dict(k_pb=0.1, k_stop=0.3, ripple=0.01, attenuation=0.01),
    dict(k_pb=0.05, k_stop=0.2, ripple=0.02, attenuation=0.05),
    dict(k_pb=0.3, k_stop=0.5, ripple=0.001, attenuation=0.001),
]


def lp_minimax_error(N, k_pb, k_stop, ripple, attenuation, kmax=2.0):
    """Best weighted error of any degree-N polynomial with f(0) = 1 on a grid
    (an LP: minimise delta subject to |W (f - D)| <= delta)."""
    k = 0.5 * kmax * (1 - np.cos(np.linspace(0, np.pi, 3001)))
    k = k[(k <= k_pb) | (k >= k_stop)]
    B = np.polynomial.chebyshev.chebvander(1 - 2 * k / kmax, N)
    D = (k <= k_pb).astype(float)
    W = np.where(k <= k_pb, 1 / ripple, 1 / attenuation)
    one = np.ones((len(k), 1))
    A = np.vstack([np.hstack([W[:, None] * B, -one]), np.hstack([-W[:, None] * B, -one])])
    res = linprog(
        np.r_[np.zeros(N + 1), 1.0],
        A_ub=A,
        b_ub=np.r_[W * D, -W * D],
        A_eq=np.r_[np.ones(N + 1), 0.0][None],
        b_eq=[1.0],
        bounds=[(None, None)] * (N + 2),
        method="highs",
    )
    assert res.success
    return res.x[-1]


@pytest.mark.parametrize("spec", SPECS)
@pytest.mark.parametrize("method", ["minimax", "lsq", "window"])
def test_meets_spec_on_grid_and_dc(spec, method):
    d = lowpass(method=method, **spec)
    assert isinstance(d, ChebyshevDesign) and d.kmax == 2.0
    assert d.response(0.0) == pytest.approx(1.0, abs=2e-15)
    assert d.coeffs.sum() == pytest.approx(1.0, abs=2e-15)
    # a grid denser than the one meets() uses by default, independent of it
    k = np.linspace(0, 2, 200001)
    f = d.response(k)
    assert np.abs(f[k <= spec["k_pb"]] - 1).max() <= spec["ripple"] * (1 + 1e-9)
    assert np.abs(f[k >= spec["k_stop"]]).max() <= spec["attenuation"] * (1 + 1e-9)
    # and the degree is the lowest for this method: one less fails
    if d.degree > 1:
        assert d.weighted_error <= 1
        fewer = {
            "minimax": lambda N: LPM._remez(
                N, *LPM._grid(spec["k_pb"], spec["k_stop"], 2.0, 40 * N), spec["ripple"], spec["attenuation"]
            )[0],
            "lsq": lambda N: LPM._lsq(
                N, *LPM._grid(spec["k_pb"], spec["k_stop"], 2.0, 40 * N), spec["ripple"], spec["attenuation"]
            ),
            "window": lambda N: LPM._window(N, spec["k_pb"], spec["k_stop"], 2.0, "hamming"),
        }
        assert meets(fewer[method](d.degree - 1), **spec) > 1


@pytest.mark.parametrize("spec", SPECS[:2])
def test_minimax_is_minimal_and_equiripple(spec):
    d = lowpass(**spec)
    N = d.degree
    # no polynomial of degree N-1 with f(0) = 1 meets the spec (LP oracle)
    assert lp_minimax_error(N - 1, **spec) > 1.0
    assert lp_minimax_error(N, **spec) <= 1.0
    # the Remez result is (close to) the true minimax error at its degree
    assert d.weighted_error <= 1.03 * lp_minimax_error(N, **spec)
    # and minimax needs no more mat-vecs than least squares or a window
    assert N <= lowpass(method="lsq", **spec).degree <= lowpass(method="window", **spec).degree
    # equiripple: the weighted error alternates in sign at >= N + 1 near-peaks
    tp, ts = LPM._grid(spec["k_pb"], spec["k_stop"], 2.0, 200 * N)
    ep, es = LPM._weighted_error(d.coeffs, tp[1:], ts, spec["ripple"], spec["attenuation"])
    e = np.concatenate([ep, es])
    peaks = np.flatnonzero(np.abs(e) > 0.9 * d.weighted_error)
    signs = np.sign(e[peaks])
    assert 1 + np.count_nonzero(np.diff(signs)) >= N + 1


def test_meets_spec_on_exact_eigenvalues():
    L, spec_ = operator("bone", "uniform")
    k = spec_.k
    kmax = float(L.kmax)
    for spec in SPECS:
        d = lowpass(kmax=kmax, **spec)
        f = d.response(k)
        assert np.abs(f[k <= spec["k_pb"]] - 1).max() <= spec["ripple"]
        assert np.abs(f[k >= spec["k_stop"]]).max() <= spec["attenuation"]
        # and the filter really applies it: stop-band energy shrinks by att^2
        X = mesh("bone")[0] + 0.01 * np.random.default_rng(3).standard_normal((L.n, 3))
        Y = pysmooth.filter(L, X, d)
        xh, yh = spec_.coefficients(X), spec_.coefficients(Y)
        stop = k >= spec["k_stop"]
        assert (yh[stop] ** 2).sum() <= spec["attenuation"] ** 2 * (xh[stop] ** 2).sum()
        assert np.allclose(yh, d.response(k)[:, None] * xh, atol=1e-9 * np.abs(xh).max())


def test_lanczos_interval_needs_lower_degree():
    L, spec_ = operator("bone", "uniform")
    kl = pysmooth.estimate_kmax(L)
    from pysmooth import estimate_kmax

    kl = estimate_kmax(L)
    spec = SPECS[0]
    d2 = lowpass(kmax=2.0, **spec)
    dl = lowpass(kmax=kl, **spec)
    assert dl.kmax == kl and dl.degree < d2.degree
    f = dl.response(spec_.k)
    assert np.abs(f[spec_.k >= spec["k_stop"]]).max() <= spec["attenuation"]


def test_arguments():
    with pytest.raises(ValueError):
        lowpass(k_pb=0.3, k_stop=0.2)
    with pytest.raises(ValueError):
        lowpass(k_pb=0.1, k_stop=3.0)
    with pytest.raises(ValueError):
        lowpass(k_pb=0.1, k_stop=0.3, method="remez")
    with pytest.raises(ValueError):
        lowpass(k_pb=0.1, k_stop=0.3, ripple=0)
    with pytest.raises(SpecificationError):
        lowpass(k_pb=0.1, k_stop=0.101, ripple=1e-6, attenuation=1e-6, max_degree=64)
