"""Wave spectra against their definitions and DNV-RP-C205's published relations."""

import itertools
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import integrate

from seamujoco.environment import spectra


def m_n(density, n, wp, lo=0.02, hi=200.0):
    """int omega^n S d omega by adaptive quadrature, split at the peak and on a geometric
    grid (a second peak, wherever it lies, falls within one short interval); m0 to infinity
    (the omega^-4 tail of a Torsethaugen system holds 1e-6 of it beyond 60 peak frequencies)."""
    f = lambda w: w**n * float(density(np.array([w]))[0])  # noqa: E731
    edges = np.unique(np.concatenate([np.geomspace(lo * wp, hi * wp, 61), [wp, 3 * wp],
                                      [np.inf] if n == 0 else []]))
    return sum(integrate.quad(f, a, b, limit=400, epsrel=1e-11)[0]
               for a, b in itertools.pairwise(edges))


@pytest.mark.parametrize("gamma", [1.0, 1.5, 2.0, 3.3, 5.0, 6.0, 7.0])
@pytest.mark.parametrize("hs,tp", [(1.0, 7.0), (2.5, 10.0), (6.0, 13.0)])
def test_jonswap_integrates_to_hs_squared_over_16(hs, tp, gamma):
    wp = 2 * math.pi / tp
    m0 = m_n(lambda w: spectra.jonswap(w, hs, tp, gamma), 0, wp)
    assert m0 == pytest.approx(hs**2 / 16, rel=1e-6)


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
    assert m_n(dens, 0, wp, lo=0.02, hi=200.0) == pytest.approx(hs**2 / 16, rel=1e-6)
    p = spectra.torsethaugen_parameters(hs, tp)
    assert p["hs1"] ** 2 + p["hs2"] ** 2 == pytest.approx(hs**2, rel=1e-12)
    # the primary system peaks at Tp: the largest local maximum near omega_p
    w = np.linspace(0.7 * wp, 1.3 * wp, 60001)
    s = dens(w)
    assert w[np.argmax(s)] == pytest.approx(wp, rel=0.02)


# The sea systems by hand from the simplified Torsethaugen model (Torsethaugen & Haver 2004,
# as DNV-RP-C205 (2010) §3.5.6 gives it; the Hs partition and the wind-dominated Tp2 are
# also those of Norsk Hydro's 1996 code, MSS torsetSpectrum.m), g = 9.80665:
# A, wind dominated, Hs 4 m, Tp 8 s: Tpf = 6.6 Hs^(1/3) = 10.4768, Tl = 2 sqrt(Hs) = 4,
#   eps = (Tpf - Tp) / (Tpf - Tl) = 0.38245, Rw = 0.3 exp(-(eps / 0.5)^2) + 0.7 = 0.86714:
#   Hs1 = 3.46855, Hs2 = sqrt(1 - Rw^2) Hs = 1.99228, Tp2 = Tpf + 2 = 12.4768,
#   gamma = 35 (2 pi Hs1 / (g Tp^2))^(6/7) = 1.96416
# B, swell dominated, Hs 2 m, Tp 16 s: Tpf = 8.31552, eps = (Tp - Tpf) / (25 - Tpf) = 0.46058,
#   Rs = 0.4 exp(-(eps / 0.3)^2) + 0.6 = 0.63788: Hs1 = 1.27576, Hs2 = 1.54027,
#   Tp2 = 6.6 Hs2^(1/3) = 7.62213, gamma = 35 (2 pi Hs / (g Tpf^2))^(6/7) (1 + 6 eps) = 4.31531
TORSETHAUGEN_BY_HAND = [
    (4.0, 8.0, {"hs1": 3.468549, "hs2": 1.992276, "tp2": 12.476847, "gamma1": 1.964161}),
    (2.0, 16.0, {"hs1": 1.275761, "hs2": 1.540270, "tp2": 7.622128, "gamma1": 4.315306}),
]


@pytest.mark.parametrize("hs,tp,expected", TORSETHAUGEN_BY_HAND)
def test_torsethaugen_sea_systems_by_hand(hs, tp, expected):
    p = spectra.torsethaugen_parameters(hs, tp)
    for key, value in expected.items():
        assert p[key] == pytest.approx(value, rel=1e-6), key
    assert p["tp1"] == tp


def test_torsethaugen_swell_dominated_sea_has_two_peaks():
    """Hs 2 m, Tp 16 s (case B above): peaks at the swell's Tp and near the wind sea's
    7.622 s by hand."""
    hs, tp = 2.0, 16.0
    assert tp > 6.6 * hs ** (1 / 3)  # swell dominated
    w = np.linspace(0.2, 2.5, 200001)
    s = spectra.torsethaugen(w, hs, tp)
    interior = (s[1:-1] > s[:-2]) & (s[1:-1] > s[2:])
    peaks = w[1:-1][interior]
    assert len(peaks) == 2
    assert peaks[0] == pytest.approx(2 * math.pi / tp, rel=0.02)
    # the swell's falling tail moves the sum's second maximum below the wind sea's own
    # 2 pi / Tp2 (where S_wind' = -S_swell' > 0): 3 % here
    assert 0.95 * 2 * math.pi / 7.622128 < peaks[1] < 2 * math.pi / 7.622128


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
