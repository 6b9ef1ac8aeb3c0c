"""Current profiles and wind: profiles against their formulas, gust variance against the
spectrum's integral."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import integrate, special

from seamujoco import Environment
from seamujoco.environment import wind as wind_mod
from seamujoco.errors import InputError
from seamujoco.scenario import scenario_from_dict


def env_with(current=None, wind=None, sea=None, seed=0):
    return Environment.realise({"current": current or {}, "wind": wind or {},
                                "sea": sea or {"spectrum": "none"}, "seed": seed})


def column(depths):
    return np.column_stack([np.zeros(len(depths)), np.zeros(len(depths)), -np.asarray(depths)])


# ---- current ------------------------------------------------------------------------------
def test_exponential_current_is_paper_equation_4():
    env = env_with({"profile": "exponential", "speed_m_s": 0.5, "decay_per_m": 0.05,
                    "direction_deg": 90.0})
    d = np.array([0.0, 5.0, 20.0, 60.0])
    v = env.current_velocity(column(d))
    assert_allclose(v[:, 1], 0.5 * np.exp(-0.05 * d), rtol=1e-14)
    assert_allclose(v[:, [0, 2]], 0.0, atol=1e-15)


def test_uniform_current_direction_is_where_it_flows_to():
    env = env_with({"speed_m_s": 1.0, "direction_deg": 210.0})
    v = env.current_velocity(column([3.0]))[0]
    assert_allclose(v, [math.cos(math.radians(210)), math.sin(math.radians(210)), 0.0],
                    atol=1e-15)


def test_power_law_current():
    h = 80.0
    env = env_with({"profile": "power", "speed_m_s": 1.2}, sea={"spectrum": "none",
                                                                   "water_depth_m": h})
    d = np.array([0.0, 40.0, 79.0, 80.0])
    v = env.current_velocity(column(d))[:, 0]
    assert_allclose(v, 1.2 * ((h - d) / h) ** (1 / 7), rtol=1e-14)


def test_tabulated_current_interpolates_speed_and_direction_on_the_short_arc():
    rows = [{"depth_m": 0, "speed_m_s": 1.0, "direction_deg": 350.0},
            {"depth_m": 10, "speed_m_s": 0.6, "direction_deg": 10.0},
            {"depth_m": 50, "speed_m_s": 0.2, "direction_deg": 10.0}]
    env = env_with({"profile": "table", "table": rows}, sea={"spectrum": "none",
                                                              "water_depth_m": 100.0})
    speed, direction = env.current.speed_and_direction(np.array([-5.0, -30.0, -80.0, 1.0]))
    assert_allclose(speed, [0.8, 0.4, 0.2, 1.0], rtol=1e-14)
    assert_allclose(direction[0] % (2 * math.pi), 0.0, atol=1e-12)
    assert_allclose(np.degrees(direction[1:3]) % 360, [10.0, 10.0], atol=1e-9)


def test_current_above_the_surface_takes_the_surface_value():
    env = env_with({"profile": "exponential", "speed_m_s": 0.5, "decay_per_m": 0.1})
    v = env.current_velocity(np.array([[0.0, 0.0, 1.5], [0.0, 0.0, 0.0]]))
    assert_allclose(v[0], v[1])


# ---- wind profiles --------------------------------------------------------------------------
def test_npd_profile():
    u0 = 10.0
    env = env_with(wind={"speed_m_s": u0, "profile": "npd"})
    z = np.array([10.0, 50.0, 3.0])
    c = 0.0573 * math.sqrt(1 + 0.148 * u0)
    u = env.wind_velocity(np.column_stack([np.zeros(3), np.zeros(3), z]), 0.0)[:, 0]
    assert_allclose(u, u0 * (1 + c * np.log(z / 10)), rtol=1e-12)
    assert u[1] == pytest.approx(11.452, abs=2e-3)  # 10 (1 + 0.0902 ln 5)


def test_power_profile_and_no_wind_in_the_water():
    env = env_with(wind={"speed_m_s": 8.0, "profile": "power", "power_exponent": 0.12,
                         "reference_height_m": 10.0, "direction_deg": 90.0})
    pts = np.array([[0, 0, 40.0], [0, 0, 10.0], [0, 0, -1.0], [0, 0, 0.0]])
    v = env.wind_velocity(pts, 0.0)
    assert_allclose(v[:, 1], [8.0 * 4**0.12, 8.0, 0.0, 0.0], rtol=1e-12)
    assert_allclose(v[:, 0], 0.0, atol=1e-12)


# ---- gust spectra -----------------------------------------------------------------------------
@pytest.mark.parametrize("u0,z", [(5.0, 10.0), (15.0, 30.0)])
def test_npd_spectrum_integral_is_analytic(u0, z):
    """int_0^inf (1 + x^n)^(-p) dx = Gamma(1 + 1/n) Gamma(p - 1/n) / Gamma(p), p = 5/(3n)."""
    n = 0.468
    p = 5 / (3 * n)
    a = 172.0 * (z / 10) ** (2 / 3) * (u0 / 10) ** -0.75
    analytic = (320.0 * (u0 / 10) ** 2 * (z / 10) ** 0.45 / a
                * special.gamma(1 + 1 / n) * special.gamma(p - 1 / n) / special.gamma(p))
    numeric = integrate.quad(lambda f: float(wind_mod.npd_gust_spectrum(f, u0, z)), 0, np.inf,
                             limit=400)[0]
    assert numeric == pytest.approx(analytic, rel=1e-6)


def test_kaimal_spectrum_integrates_to_sigma_squared():
    sigma, length, u = 1.3, 150.0, 12.0
    iec = integrate.quad(lambda f: wind_mod.kaimal_gust_spectrum(f, sigma, length, u), 0,
                         np.inf, limit=400)[0]
    assert iec == pytest.approx(sigma**2, rel=1e-8)          # 4 / 6 * 3/2 = 1 exactly
    dnv = integrate.quad(lambda f: wind_mod.kaimal_dnv_gust_spectrum(f, sigma, length, u), 0,
                         np.inf, limit=400)[0]
    # 6.868 / 10.32 * 3/2 = 0.99826: DNV's rounded constants give sigma^2 to 0.2 %
    assert dnv == pytest.approx(sigma**2 * 6.868 / 10.32 * 1.5, rel=1e-8)


# By hand from the standards' formulas, U(z) = 12 m/s, sigma = 0.1 U = 1.2 m/s at z = 20 m:
# IEC 61400-1 ed. 3: L = 8.1 * 0.7 * 20 = 113.4 m, L/U = 9.45 s,
#   S = 4 * 1.44 * 9.45 / (1 + 6 f 9.45)^(5/3);  f = 0.05: 54.432 / 3.835^(5/3) = 5.79311
# DNV-RP-C205: L_u = 200 m given, L_u/U = 16.667 s,
#   S = 1.44 * 6.868 * 16.667 / (1 + 10.32 f 16.667)^(5/3)
@pytest.mark.parametrize("spectrum, length, expected", [
    ("kaimal", None, {0.005: 35.90827, 0.05: 5.793113, 0.5: 0.1949130}),
    ("kaimal_dnv", 200.0, {0.005: 58.59402, 0.05: 3.801218, 0.5: 0.09649603}),
])
def test_kaimal_each_standard_in_its_own_form_and_length_scale(spectrum, length, expected):
    env = env_with(wind={"speed_m_s": 12.0, "profile": "uniform", "gust_spectrum": spectrum,
                         "turbulence_intensity": 0.1, "length_scale_m": length})
    for f, s in expected.items():
        assert float(env.wind.gust_spectral_density(f, 20.0)) == pytest.approx(s, rel=1e-6)


def test_kaimal_dnv_without_its_length_scale_is_refused():
    with pytest.raises(InputError, match=r"wind\.length_scale_m"):
        scenario_from_dict({"duration_s": 1.0, "sea": {"hs_m": 1.0, "tp_s": 8.0},
                            "wind": {"speed_m_s": 10.0, "gust_spectrum": "kaimal_dnv"}})


@pytest.mark.parametrize("spectrum", [pytest.param("npd", marks=pytest.mark.slow), "kaimal"])
def test_realised_gust_variance_equals_the_spectrum_integral(spectrum):
    f_min, f_max = 1.0 / 600.0, 0.5
    env = env_with(wind={"speed_m_s": 12.0, "gust_spectrum": spectrum, "gust_components": 400,
                         "gust_frequency_min_hz": f_min, "gust_frequency_max_hz": f_max}, seed=3)
    z = 10.0
    band = integrate.quad(lambda f: float(env.wind.gust_spectral_density(f, z)), f_min, f_max,
                          limit=400, points=[0.01, 0.1])[0]
    t = np.arange(0.0, 40 * 3600.0, 0.5)
    freq, phase = env.wind.gust_frequency, env.wind.gust_phase
    amp = np.sqrt(2 * env.wind.gust_spectral_density(freq, z) * env.wind.gust_bandwidth)
    # the record, evaluated through the public API at a few times and in bulk by the sum
    record = np.cos(2 * math.pi * np.outer(t, freq) + phase) @ amp
    sample = env.wind_velocity(np.array([[0, 0, z]]), t[123])[0, 0] - env.wind.mean_speed(z)
    assert sample == pytest.approx(record[123], rel=1e-12)
    assert np.sum(amp**2) / 2 == pytest.approx(band, rel=0.02)
    assert record.var() == pytest.approx(band, rel=0.05)


def test_gusts_are_deterministic_and_do_not_disturb_the_waves():
    sea = {"hs_m": 2.0, "tp_s": 8.0}
    calm = env_with(sea=sea, seed=9)
    gusty = env_with(wind={"speed_m_s": 10.0, "gust_spectrum": "npd"}, sea=sea, seed=9)
    again = env_with(wind={"speed_m_s": 10.0, "gust_spectrum": "npd"}, sea=sea, seed=9)
    np.testing.assert_array_equal(calm.waves.phase, gusty.waves.phase)
    np.testing.assert_array_equal(gusty.wind.gust_phase, again.wind.gust_phase)
    pts = np.array([[0, 0, 20.0]])
    assert gusty.wind_velocity(pts, 100.0)[0, 0] != gusty.wind_velocity(pts, 130.0)[0, 0]
