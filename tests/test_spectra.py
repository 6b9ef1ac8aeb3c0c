"""Wave spectra against their definitions and DNV-RP-C205's published relations."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import integrate

from seamujoco.environment import spectra


def m_n(density, n, wp, lo=0.02, hi=200.0):
    """int omega^n S d omega by adaptive quadrature, split at the peak."""
    f = lambda w: w**n * float(density(np.array([w]))[0])  # noqa: E731
    return sum(integrate.quad(f, a, b, limit=400, epsrel=1e-10)[0]
               for a, b in ((lo * wp, wp), (wp, 3 * wp), (3 * wp, hi * wp)))


@pytest.mark.parametrize("gamma", [1.0, 1.5, 2.0, 3.3, 5.0, 6.0, 7.0])
@pytest.mark.parametrize("hs,tp", [(1.0, 7.0), (2.5, 10.0), (6.0, 13.0)])
def test_jonswap_integrates_to_hs_squared_over_16(hs, tp, gamma):
    wp = 2 * math.pi / tp
    m0 = m_n(lambda w: spectra.jonswap(w, hs, tp, gamma), 0, wp)
    assert m0 == pytest.approx(hs**2 / 16, rel=0.01)


@pytest.mark.parametrize("gamma", [1.0, 3.3, 7.0])
def test_jonswap_peaks_at_omega_p(gamma):
    tp = 9.0
    w = np.linspace(0.3, 1.5, 120001)
    s = spectra.jonswap(w, 2.0, tp, gamma)
    assert w[np.argmax(s)] == pytest.approx(2 * math.pi / tp, abs=2e-5)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 6.9])
def test_jonswap_zero_crossing_and_mean_period_follow_dnv(gamma):
    """DNV-RP-C205 §3.5.5.5: Tz/Tp = 0.6673 + 0.05037 g - 0.006230 g^2 + 0.0003341 g^3 and
    T1/Tp = 0.7303 + 0.04936 g - 0.006556 g^2 + 0.0003610 g^3, for 1 <= gamma < 7."""
    tp, hs = 10.0, 3.0
    wp = 2 * math.pi / tp
    dens = lambda w: spectra.jonswap(w, hs, tp, gamma)  # noqa: E731
    m0, m1, m2 = (m_n(dens, n, wp, hi=2000.0) for n in (0, 1, 2))
    tz = 2 * math.pi * math.sqrt(m0 / m2)
    t1 = 2 * math.pi * m0 / m1
    g = gamma
    assert tz / tp == pytest.approx(0.6673 + 0.05037 * g - 0.006230 * g**2 + 0.0003341 * g**3,
                                    rel=0.01)
    assert t1 / tp == pytest.approx(0.7303 + 0.04936 * g - 0.006556 * g**2 + 0.0003610 * g**3,
                                    rel=0.01)


def test_pierson_moskowitz_is_jonswap_with_gamma_one():
    w = np.linspace(0.1, 4.0, 500)
    assert_allclose(spectra.jonswap(w, 2.0, 8.0, 1.0), spectra.pierson_moskowitz(w, 2.0, 8.0),
                    rtol=1e-14)
    wp = 2 * math.pi / 8.0
    assert m_n(lambda x: spectra.pierson_moskowitz(x, 2.0, 8.0), 0, wp) == pytest.approx(
        0.25, rel=1e-6)


@pytest.mark.parametrize(
    "ratio,expected",
    [(2.0, 5.0), (3.6, 5.0), (4.0, math.exp(5.75 - 1.15 * 4.0)), (5.0, 1.0), (7.0, 1.0)],
)
def test_default_gamma_rule(ratio, expected):
    hs = 4.0
    assert spectra.default_gamma(hs, ratio * math.sqrt(hs)) == pytest.approx(expected, rel=1e-12)


def test_default_gamma_is_continuous_at_the_limits():
    hs = 1.0
    below, above = spectra.default_gamma(hs, 3.6 - 1e-9), spectra.default_gamma(hs, 3.6 + 1e-9)
    assert above == pytest.approx(below, rel=2e-3)  # exp(5.75 - 4.14) = 5.003
    assert spectra.default_gamma(hs, 5 - 1e-9) == pytest.approx(1.0, rel=1e-6)


def test_jonswap_uses_the_default_gamma_when_none():
    w = np.linspace(0.2, 3.0, 300)
    g = spectra.default_gamma(2.5, 7.0)
    assert_allclose(spectra.jonswap(w, 2.5, 7.0), spectra.jonswap(w, 2.5, 7.0, g))


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
def test_dnv_closed_form_normalisation_agrees_below_gamma_five(gamma):
    """DNV's A_gamma = 1 - 0.287 ln(gamma) is an approximation of the exact factor used here."""
    exact = spectra._jonswap_normalisation(gamma)
    assert spectra.dnv_gamma_normalisation(gamma) == pytest.approx(exact, rel=3e-3)


@pytest.mark.parametrize("hs,tp", [(1.0, 4.0), (2.0, 6.0), (4.0, 10.0), (2.0, 12.0),
                                   (1.5, 16.0), (3.0, 20.0)])
def test_torsethaugen_energy_and_primary_peak(hs, tp):
    wp = 2 * math.pi / tp
    dens = lambda w: spectra.torsethaugen(w, hs, tp)  # noqa: E731
    assert m_n(dens, 0, wp, lo=0.05, hi=60.0) == pytest.approx(hs**2 / 16, rel=0.01)
    p = spectra.torsethaugen_parameters(hs, tp)
    assert p["hs1"] ** 2 + p["hs2"] ** 2 == pytest.approx(hs**2, rel=1e-12)
    # the primary system peaks at Tp: the largest local maximum near omega_p
    w = np.linspace(0.7 * wp, 1.3 * wp, 60001)
    s = dens(w)
    assert w[np.argmax(s)] == pytest.approx(wp, rel=0.02)


def test_torsethaugen_swell_dominated_sea_has_two_peaks():
    hs, tp = 2.0, 16.0
    p = spectra.torsethaugen_parameters(hs, tp)
    assert tp > 6.6 * hs ** (1 / 3)  # swell dominated
    w = np.linspace(0.2, 2.5, 200001)
    s = spectra.torsethaugen(w, hs, tp)
    interior = (s[1:-1] > s[:-2]) & (s[1:-1] > s[2:])
    peaks = w[1:-1][interior]
    assert len(peaks) == 2
    assert peaks[0] == pytest.approx(2 * math.pi / tp, rel=0.02)
    assert peaks[1] == pytest.approx(2 * math.pi / p["tp2"], rel=0.05)


def test_torsethaugen_fully_developed_sea_is_single_peaked():
    hs = 4.0
    tpf = 6.6 * hs ** (1 / 3)
    p = spectra.torsethaugen_parameters(hs, tpf)
    assert p["hs2"] == pytest.approx(0.0, abs=1e-12)
    assert p["gamma1"] == pytest.approx(35 * (2 * math.pi * hs / (9.80665 * tpf**2)) ** (6 / 7))


def test_tabulated_spectrum_interpolates_and_is_zero_outside():
    wt = np.array([0.5, 1.0, 1.5])
    st = np.array([0.0, 2.0, 0.0])
    assert_allclose(spectra.tabulated([0.4, 0.75, 1.0, 1.25, 1.6], wt, st),
                    [0.0, 1.0, 2.0, 1.0, 0.0])


def test_spectra_are_zero_at_non_positive_frequency():
    for s in (spectra.jonswap([0.0, -1.0], 2, 8), spectra.pierson_moskowitz([0.0], 2, 8),
              spectra.torsethaugen([0.0], 2, 8)):
        assert np.all(s == 0.0)
