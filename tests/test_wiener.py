"""Wiener splines and metrics on seeded synthetic data (the Table 3 setting)."""

import numpy as np
import pytest

from pysmooth.grids import metrics, spline
from pysmooth.grids import wiener as W

LEVELS = [0.11, 0.25, 0.5, 1.0]


def terrain(n=100, seed=1, fc=0.06):
    """A smooth, non-periodic 100 x 100 terrain: a corner of a larger
    random field with a power-law spectrum and a Gaussian roll-off."""
    rng = np.random.default_rng(seed)
    m = 2 * n
    f = np.fft.fftfreq(m)
    rho = np.hypot(f[:, None], f[None, :])
    amp = (rho**2 + (2 / m) ** 2) ** -0.75 * np.exp(-0.5 * (rho / fc) ** 2)
    z = np.fft.ifft2(amp * (rng.standard_normal((m, m)) + 1j * rng.standard_normal((m, m))))
    z = z.real[:n, :n]
    return 10 * z / z.std()


@pytest.fixture(scope="module")
def clean():
    return terrain()


def best_lowpass_db(noisy, clean):
    return max(
        metrics.snr_db(W.ideal_lowpass(noisy, cutoff=c, fitted=True)[1], clean)
        for c in np.linspace(0.05, 0.6, 23)
    )


@pytest.mark.parametrize("level", LEVELS)
def test_wiener_beats_noise_and_matches_best_lowpass(clean, level):
    rng = np.random.default_rng(int(level * 1000))
    noisy = clean + level * rng.standard_normal(clean.shape)
    fit = W.fit(noisy, degree=3)
    assert metrics.l2_error(fit.fitted, clean) < metrics.l2_error(noisy, clean)
    assert metrics.snr_db(fit.fitted, clean) > metrics.snr_db(noisy, clean)
    assert metrics.snr_db(fit.fitted, clean) >= best_lowpass_db(noisy, clean) - 1.0
    # the noise level is found from the data alone
    assert fit.noise == pytest.approx(level, rel=0.3)
    # the coefficients are the spline through the fitted values
    back = spline.knot_values(fit.coeffs, degree=3, boundary="mirror")
    np.testing.assert_allclose(back, fit.fitted, atol=1e-9 * np.abs(clean).max())


def test_raw_bin_gain_falls_short(clean):
    rng = np.random.default_rng(99)
    noisy = clean + 1.0 * rng.standard_normal(clean.shape)
    smooth = metrics.snr_db(W.fit(noisy).fitted, clean)
    raw = metrics.snr_db(W.fit(noisy, smoothing="none").fitted, clean)
    assert raw < smooth - 3.0


def test_mirror_extension_beats_periodic_on_open_data(clean):
    rng = np.random.default_rng(5)
    ramp = clean + np.linspace(0, 30, 100)[:, None]  # strongly non-periodic
    noisy = ramp + 0.5 * rng.standard_normal(ramp.shape)
    m = W.fit(noisy, boundary="mirror")
    p = W.fit(noisy, boundary="periodic")
    assert metrics.snr_db(m.fitted, ramp) > metrics.snr_db(p.fitted, ramp) + 1.0
    assert abs(m.noise - 0.5) < abs(p.noise - 0.5)


def test_zero_crossing_noise_estimate_for_oversampled_periodic_splines():
    rng = np.random.default_rng(11)
    knots, r = 25, 4
    c = rng.standard_normal((knots, knots))
    clean = spline.resample(c, (knots * r, knots * r), degree=3)  # 4 samples per knot
    sigma = 0.05
    noisy = clean + sigma * rng.standard_normal(clean.shape)
    fit = W.fit(noisy, noise="zeros", knot_spacing=r, boundary="periodic")
    assert fit.noise == pytest.approx(sigma, rel=0.1)
    assert metrics.l2_error(fit.fitted, clean) < 0.7 * sigma
    # exactly zero spectrum there without noise
    F = np.fft.fft2(clean)
    assert np.abs(F[knots, :]).max() < 1e-9 * np.abs(F).max()


def test_curve_channels_and_known_noise():
    rng = np.random.default_rng(2)
    t = np.arange(400) / 400
    curve = np.column_stack([np.cos(2 * np.pi * t), np.sin(4 * np.pi * t)])
    noisy = curve + 0.05 * rng.standard_normal(curve.shape)
    fit = W.fit(noisy, axes=0, boundary="periodic")
    assert fit.noise.shape == (2,)
    np.testing.assert_allclose(fit.noise, 0.05, rtol=0.25)
    assert metrics.l2_error(fit.fitted, curve) < 0.4 * metrics.l2_error(noisy, curve)
    known = W.fit(noisy, axes=0, boundary="periodic", noise=0.05)
    assert metrics.l2_error(known.fitted, curve) < 0.4 * metrics.l2_error(noisy, curve)


def test_lowpass_limits():
    rng = np.random.default_rng(3)
    x = rng.standard_normal((20, 30))
    c = W.ideal_lowpass(x, cutoff=1.0)  # keeps every frequency: interpolation
    np.testing.assert_allclose(c, spline.interpolate(x, boundary="mirror"), atol=1e-10)
    c, v = W.ideal_lowpass(x, cutoff=1e-6, fitted=True)  # only the mean survives,
    w0 = np.r_[0.5, np.ones(18), 0.5]  # of the mirrored data
    w1 = np.r_[0.5, np.ones(28), 0.5]
    np.testing.assert_allclose(v, w0 @ x @ w1 / (w0.sum() * w1.sum()), atol=1e-12)


def test_metrics():
    a = np.array([1.0, 2.0, 3.0])
    b = np.array([1.0, 2.0, 5.0])
    assert metrics.l2_error(b, a) == pytest.approx(np.sqrt(4 / 3))
    assert metrics.linf_error(b, a) == 2.0
    assert metrics.snr_db(b, a) == pytest.approx(20 * np.log10(np.sqrt(14) / 2))
    assert metrics.snr_db(a, a) == np.inf
    with pytest.raises(ValueError, match="shape"):
        metrics.l2_error(a, a[:2])


def test_bad_input():
    x = np.zeros((10, 10))
    with pytest.raises(ValueError, match="noise"):
        W.fit(x, noise="magic")
    with pytest.raises(ValueError, match="knot_spacing"):
        W.fit(x, noise="zeros", boundary="periodic")
    with pytest.raises(ValueError, match="periodic"):
        W.fit(x, noise="zeros", knot_spacing=2)
    with pytest.raises(ValueError, match="NaN"):
        W.fit(np.full((5, 5), np.nan))
    with pytest.raises(ValueError, match="smoothing"):
        W.fit(x, smoothing="gaussian")
    with pytest.raises(ValueError, match="cutoff"):
        W.ideal_lowpass(x, cutoff=0)
    with pytest.raises(ValueError, match="boundary"):
        W.ideal_lowpass(x, cutoff=0.2, boundary="wrap")
