"""Wave spectra: one-sided S(omega) in m^2 s/rad, omega in rad/s.

Conversions: S(f) [m^2/Hz] = 2 pi S(omega); Hm0 = 4 sqrt(m0), m_n = int omega^n S d omega.

Every parametric spectrum here carries exactly the energy its Hs asks for,
int S d omega = Hs^2 / 16: the published closed-form normalising factors are
approximations (DNV's A_gamma = 1 - 0.287 ln(gamma) is 1.8 % low in m0 at gamma = 7),
so the factor is computed by quadrature of the dimensionless shape, once per gamma.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy import integrate

G_STANDARD = 9.80665  # m/s^2, used by the Torsethaugen parameters (Torsethaugen & Haver 2004)


def default_gamma(hs: float, tp: float) -> float:
    """JONSWAP peak enhancement factor from DNV-RP-C205 (2010) §3.5.5.5.

    gamma = 5                              for Tp / sqrt(Hs) <= 3.6
    gamma = exp(5.75 - 1.15 Tp / sqrt(Hs))  for 3.6 < Tp / sqrt(Hs) < 5
    gamma = 1                              for Tp / sqrt(Hs) >= 5
    (Tp in s, Hs in m.)
    """
    r = tp / math.sqrt(hs)
    if r <= 3.6:
        return 5.0
    if r >= 5.0:
        return 1.0
    return math.exp(5.75 - 1.15 * r)


def _peak_shape(x: np.ndarray, gamma: float) -> np.ndarray:
    """gamma ** exp(-(x - 1)^2 / (2 sigma^2)), sigma = 0.07 (x <= 1) or 0.09 (x > 1)."""
    sigma = np.where(x <= 1.0, 0.07, 0.09)
    return gamma ** np.exp(-((x - 1.0) ** 2) / (2.0 * sigma**2))


@lru_cache(maxsize=256)
def _jonswap_normalisation(gamma: float) -> float:
    """A_gamma such that the JONSWAP spectrum integrates to Hs^2/16 exactly.

    With x = omega/omega_p the PM part integrates to (1/16) Hs^2 int 5 x^-5 e^{-5/4 x^-4} dx
    = Hs^2/16, so A_gamma = 1 / int 5 x^-5 exp(-5/4 x^-4) peak(x) dx.
    """
    if gamma == 1.0:
        return 1.0

    def f(x: float) -> float:
        return 5.0 * x**-5 * math.exp(-1.25 * x**-4) * float(_peak_shape(np.array(x), gamma))

    lo = integrate.quad(f, 0.05, 1.0, limit=200, epsabs=0.0, epsrel=1e-11)[0]
    hi = integrate.quad(f, 1.0, np.inf, limit=200, epsabs=0.0, epsrel=1e-11)[0]
    return 1.0 / (lo + hi)


def dnv_gamma_normalisation(gamma: float) -> float:
    """DNV-RP-C205 §3.5.5.2 closed form A_gamma = 1 - 0.287 ln(gamma) (for comparison)."""
    return 1.0 - 0.287 * math.log(gamma)


def pierson_moskowitz(omega: np.ndarray, hs: float, tp: float) -> np.ndarray:
    """Pierson-Moskowitz spectrum (DNV-RP-C205 §3.5.5.1).

    S_PM(omega) = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega/omega_p)^-4), omega_p = 2 pi/Tp.

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape; omega <= 0 gives 0.
    hs : float
        Significant wave height Hs in m.
    tp : float
        Peak period Tp in s.

    Returns
    -------
    ndarray, same shape as omega, in m^2 s/rad.
    """
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    out = np.zeros_like(w)
    pos = w > 0.0
    x = w[pos] / wp
    out[pos] = 5.0 / 16.0 * hs**2 / wp * x**-5 * np.exp(-1.25 * x**-4)
    return out


def jonswap(omega: np.ndarray, hs: float, tp: float, gamma: float | None = None) -> np.ndarray:
    """JONSWAP spectrum in the form of DNV-RP-C205 §3.5.5.2.

    S_J(omega) = A_gamma S_PM(omega) gamma^exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2))
    with sigma = 0.07 for omega <= omega_p and 0.09 above. A_gamma normalises the spectrum
    so that int S d omega = Hs^2/16 exactly (see the module notes); gamma defaults to the
    DNV rule :func:`default_gamma`.

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s, any shape.
    hs : float
        Significant wave height Hs in m.
    tp : float
        Peak period Tp in s.
    gamma : float, optional
        Peak enhancement factor (>= 1).

    Returns
    -------
    ndarray, same shape as omega, one-sided S(omega) in m^2 s/rad.
    """
    g = default_gamma(hs, tp) if gamma is None else float(gamma)
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    return _jonswap_normalisation(g) * pierson_moskowitz(w, hs, tp) * _peak_shape(w / wp, g)


# Torsethaugen & Haver (2004), "Simplified double peak spectral model for ocean waves",
# ISOPE 2004-JSC-193, Table 1; also DNV-RP-C205 (2010) §3.5.7.
_AF, _AE, _AU = 6.6, 2.0, 25.0  # s m^-1/3, s m^-1/2, s
_A10, _A1, _A20, _A2, _A3 = 0.7, 0.5, 0.6, 0.3, 6.0
_KG, _B1 = 35.0, 2.0  # -, s


@lru_cache(maxsize=256)
def _torsethaugen_normalisation(gamma: float) -> float:
    """Factor making G(x) = x^-4 exp(-x^-4) peak(x) integrate to 1 over x = omega/omega_p."""

    def f(x: float) -> float:
        return x**-4 * math.exp(-(x**-4)) * float(_peak_shape(np.array(x), gamma))

    lo = integrate.quad(f, 0.05, 1.0, limit=200, epsabs=0.0, epsrel=1e-11)[0]
    hi = integrate.quad(f, 1.0, np.inf, limit=200, epsabs=0.0, epsrel=1e-11)[0]
    return 1.0 / (lo + hi)


def torsethaugen_parameters(hs: float, tp: float) -> dict[str, float]:
    """The two sea systems of the simplified Torsethaugen spectrum.

    Tpf = 6.6 Hs^(1/3) is the peak period of a fully developed wind sea. For Tp <= Tpf the
    sea is wind dominated (primary = wind sea), otherwise swell dominated (primary = swell).

    Returns a dict with hs1, tp1, gamma1 (primary) and hs2, tp2 (secondary, gamma = 1).
    """
    tpf = _AF * hs ** (1.0 / 3.0)
    if tp <= tpf:
        tl = _AE * math.sqrt(hs)
        eps_l = min(max((tpf - tp) / (tpf - tl), 0.0), 1.0)
        rw = (1.0 - _A10) * math.exp(-((eps_l / _A1) ** 2)) + _A10
        hs1, tp1 = rw * hs, tp
        hs2, tp2 = math.sqrt(1.0 - rw**2) * hs, tpf + _B1
        gamma1 = _KG * (2.0 * math.pi * hs1 / (G_STANDARD * tp**2)) ** (6.0 / 7.0)
    else:
        eps_u = min((tp - tpf) / (_AU - tpf), 1.0)
        rs = (1.0 - _A20) * math.exp(-((eps_u / _A2) ** 2)) + _A20
        hs1, tp1 = rs * hs, tp
        hs2 = math.sqrt(1.0 - rs**2) * hs
        tp2 = _AF * hs2 ** (1.0 / 3.0)
        gamma_f = _KG * (2.0 * math.pi * hs / (G_STANDARD * tpf**2)) ** (6.0 / 7.0)
        gamma1 = gamma_f * (1.0 + _A3 * eps_u)
    return {"hs1": hs1, "tp1": tp1, "gamma1": max(gamma1, 1.0), "hs2": hs2, "tp2": tp2}


def torsethaugen(omega: np.ndarray, hs: float, tp: float) -> np.ndarray:
    """Simplified Torsethaugen double-peak spectrum (Torsethaugen & Haver 2004).

    S(omega) = sum_j (Hj^2 / 16) / omega_pj * G(omega / omega_pj; gamma_j),
    G(x) = A_gamma x^-4 exp(-x^-4) gamma^exp(-(x - 1)^2 / (2 sigma^2)),
    for the primary system j = 1 (peak Tp, gamma_1) and the secondary j = 2 (gamma = 1);
    see :func:`torsethaugen_parameters`. Each system is normalised to carry Hj^2/16
    exactly, so that int S = Hs^2/16 (H1^2 + H2^2 = Hs^2).

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s.
    hs, tp : float
        Significant wave height (m) and the primary peak period (s).

    Returns
    -------
    ndarray, same shape as omega, in m^2 s/rad.
    """
    p = torsethaugen_parameters(hs, tp)
    w = np.asarray(omega, dtype=float)
    out = np.zeros_like(w)
    pos = w > 0.0
    for h, t, g in ((p["hs1"], p["tp1"], p["gamma1"]), (p["hs2"], p["tp2"], 1.0)):
        if h <= 0.0:
            continue
        wp = 2.0 * math.pi / t
        x = w[pos] / wp
        shape = x**-4 * np.exp(-(x**-4)) * _peak_shape(x, g)
        out[pos] += h**2 / 16.0 / wp * _torsethaugen_normalisation(g) * shape
    return out


def tabulated(omega: np.ndarray, omega_table: np.ndarray, density_table: np.ndarray) -> np.ndarray:
    """A user spectrum: linear interpolation of (omega, S) pairs, zero outside the table.

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s.
    omega_table : array_like, shape (M,)
        Strictly increasing frequencies in rad/s.
    density_table : array_like, shape (M,)
        S(omega) in m^2 s/rad, >= 0.
    """
    return np.interp(np.asarray(omega, dtype=float), omega_table, density_table, left=0.0, right=0.0)
