"""Realisation of spectra into components: statistics against the target spectrum and the
spreading function."""

import math

import numpy as np
import pytest
from scipy import signal, stats

from seamujoco import Environment
from seamujoco.environment import spreading
from seamujoco.environment.realisation import BAND_TAIL_FRACTION, default_band


def realise(seed=1, **sea):
    base = {"spectrum": "jonswap", "hs_m": 2.5, "tp_s": 10.0}
    return Environment.realise({"sea": {**base, **sea}, "seed": seed})


def elevation_record(env, duration, dt):
    t = np.arange(0.0, duration, dt)
    # zeta(0, 0, t) for all t at once from eq. 2 (the kernel's own evaluation is tested
    # against this formula in test_kinematics)
    w = env.waves
    return t, (w.amplitude * np.sin(np.outer(t, w.omega) - w.phase)).sum(axis=1)


@pytest.mark.parametrize("method", ["random", "random_in_bin", "equal_energy"])
def test_long_record_has_the_target_significant_wave_height(method):
    env = realise(components=400, discretisation=method, spreading="none")
    _, zeta = elevation_record(env, 3 * 3600.0, 0.5)
    assert 4 * zeta.std() == pytest.approx(2.5, rel=0.03)


@pytest.mark.parametrize("method", ["random_in_bin", "equal_energy"])
def test_welch_psd_follows_the_target_spectrum(method):
    env = realise(seed=4, components=600, discretisation=method, spreading="none")
    fs = 2.0
    _, zeta = elevation_record(env, 3 * 3600.0, 1 / fs)
    nperseg = 1024
    f, psd_hz = signal.welch(zeta, fs=fs, nperseg=nperseg)
    omega = 2 * math.pi * f
    psd = psd_hz / (2 * math.pi)  # S(omega) = S(f) / 2 pi
    target = env.target_spectrum().density(omega)
    energetic = target > 0.1 * target.max()
    ratio = psd[energetic] / target[energetic]
    # Welch with 50 % overlap (Hann): about 1.8 x 2 degrees of freedom per segment
    segments = 2 * len(zeta) // nperseg - 1
    dof = 2 * 1.8 * segments / 2
    lo, hi = stats.chi2.ppf([0.0005, 0.9995], dof) / dof
    assert np.mean((ratio > lo) & (ratio < hi)) >= 0.95
    assert np.mean(ratio) == pytest.approx(1.0, abs=0.05)


def test_realised_energy_matches_the_band():
    env = realise(components=200, discretisation="equal_energy")
    band_fraction = 1 - 2 * BAND_TAIL_FRACTION
    assert env.waves.m0 == pytest.approx(2.5**2 / 16 * band_fraction, rel=1e-3)
    assert np.allclose(env.waves.amplitude, env.waves.amplitude[0])


def test_random_in_bin_puts_one_frequency_in_each_bin():
    env = realise(components=50, discretisation="random_in_bin")
    lo, hi = default_band(env.target_spectrum())
    dw = (hi - lo) / 50
    np.testing.assert_allclose(env.waves.bandwidth, dw, rtol=1e-12)
    bins = np.floor((env.waves.omega - lo) / dw)
    np.testing.assert_array_equal(np.sort(bins), np.arange(50))


def test_components_sorted_by_amplitude_and_truncation_keeps_the_largest():
    env = realise(components=60)
    a = env.waves.amplitude
    assert np.all(np.diff(a) <= 0)
    short = env.truncate(10)
    assert len(short.waves) == 10
    np.testing.assert_array_equal(short.waves.amplitude, a[:10])
    assert short.waves.m0 < env.waves.m0
    assert short.fingerprint() != env.fingerprint()


def test_same_seed_same_components_other_seed_different():
    a, b, c = realise(seed=11), realise(seed=11), realise(seed=12)
    for name in ("amplitude", "omega", "direction", "phase"):
        np.testing.assert_array_equal(getattr(a.waves, name), getattr(b.waves, name))
        assert not np.array_equal(getattr(a.waves, name), getattr(c.waves, name))


@pytest.mark.parametrize("kind,exponent", [("cos2", None), ("cosn", 6.0), ("cos2s", 10.0)])
def test_paper_directions_are_a_stratified_sample_of_the_spreading(kind, exponent):
    n = 48
    mean = math.radians(30.0)
    env = realise(components=n, spreading=kind, spreading_exponent=exponent,
                  direction_deg=30.0)
    rel = np.sort(env.waves.direction - mean)
    grid = np.linspace(-spreading.half_width(kind), spreading.half_width(kind), 20001)
    pdf = spreading.density(grid, kind, exponent)
    cdf = np.concatenate([[0], np.cumsum(0.5 * (pdf[1:] + pdf[:-1]) * np.diff(grid))])
    cdf /= cdf[-1]
    f = np.interp(rel, grid, cdf)
    i = np.arange(n)
    # one sample in each stratum [i/n, (i+1)/n)
    assert np.all(f >= i / n - 1e-4) and np.all(f <= (i + 1) / n + 1e-4)
    # circular mean direction at the mean, spread that of D
    assert math.atan2(np.sin(rel).mean(), np.cos(rel).mean()) == pytest.approx(0.0, abs=0.03)
    r1, _ = spreading.circular_spread(kind, exponent)
    assert np.cos(rel).mean() == pytest.approx(r1, rel=0.02)


def test_paper_assignment_gives_the_largest_waves_the_directions_nearest_the_mean():
    env = realise(components=40, spreading="cos2", direction_deg=-60.0)
    deviation = np.abs(env.waves.direction - math.radians(-60.0))
    assert np.all(np.diff(deviation) >= 0)


def test_random_assignment_energy_weighted_spread_matches_spreading():
    env = realise(seed=5, components=2000, spreading="cos2", direction_assignment="random",
                  discretisation="equal_energy", direction_deg=90.0)
    rel = env.waves.direction - math.pi / 2
    energy = env.waves.amplitude**2
    r1_energy = np.sum(energy * np.cos(rel)) / energy.sum()
    mean = math.atan2(np.sum(energy * np.sin(rel)), np.sum(energy * np.cos(rel)))
    r1, _ = spreading.circular_spread("cos2")
    assert r1_energy == pytest.approx(r1, rel=0.01)
    assert mean == pytest.approx(0.0, abs=0.02)


@pytest.mark.parametrize("kind,exponent", [("cos2", None), ("cosn", 4.0), ("cosn", 7.5),
                                           ("cos2s", 1.0), ("cos2s", 15.0)])
def test_spreading_functions_are_normalised(kind, exponent):
    w = spreading.half_width(kind)
    grid = np.linspace(-w, w, 200001)
    assert np.trapezoid(spreading.density(grid, kind, exponent), grid) == pytest.approx(1, rel=1e-6)


def test_cos2_constant_is_two_over_pi():
    assert spreading.density(0.0, "cos2") == pytest.approx(2 / math.pi)
    assert spreading.density(math.pi / 2 + 0.1, "cos2") == 0.0


def test_cos2_circular_spread_is_analytic():
    # E[cos t] under (2/pi) cos^2 t on [-pi/2, pi/2] = (2/pi) * 4/3
    r1, _ = spreading.circular_spread("cos2")
    assert r1 == pytest.approx(8 / (3 * math.pi), rel=1e-6)


def test_long_crested_sea_has_one_direction():
    env = realise(spreading="none", direction_deg=135.0)
    assert np.allclose(env.waves.direction, math.radians(135.0))


def test_frequencies_lie_in_the_band_and_the_peak_period_is_near_tp():
    env = realise(components=300, discretisation="equal_energy")
    target = env.target_spectrum()
    w = np.linspace(*target.support(), 20001)
    assert env.waves.omega.min() > 0.5 * 2 * math.pi / 10
    # equal-energy bins are narrowest at the peak
    narrowest = env.waves.omega[np.argmin(env.waves.bandwidth)]
    assert 2 * math.pi / narrowest == pytest.approx(10.0, rel=0.05)
    assert target.density(w).max() > 0
