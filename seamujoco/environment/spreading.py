"""Directional spreading functions D(theta) about the mean direction, and sampling from them.

D is a probability density over the direction relative to the mean, theta - theta0, in rad:

* ``none``: long-crested, all energy at theta0.
* ``cosn`` (``cos2`` is n = 2, the paper's choice):
  D = Gamma(1 + n/2) / (sqrt(pi) Gamma(1/2 + n/2)) cos^n(theta - theta0), |theta - theta0| <= pi/2
  (DNV-RP-C205 §3.5.8.4); for n = 2 the constant is 2/pi.
* ``cos2s``: D = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)) cos^(2s)((theta - theta0)/2),
  |theta - theta0| <= pi (Longuet-Higgins et al. 1963; Goda, Random Seas, §2.3).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import gammaln

KINDS = ("none", "cos2", "cosn", "cos2s")
_GRID = 4001  # points of the tabulated CDF used for inverse sampling


def _exponent(kind: str, exponent: float | None) -> float:
    if kind == "cos2":
        return 2.0
    if exponent is None or not exponent > 0:
        raise ValueError(f"spreading {kind!r} needs a positive exponent")
    return float(exponent)


def half_width(kind: str) -> float:
    """Largest |theta - theta0| with energy, rad."""
    return {"none": 0.0, "cos2": math.pi / 2, "cosn": math.pi / 2, "cos2s": math.pi}[kind]


def density(theta_rel: np.ndarray, kind: str, exponent: float | None = None) -> np.ndarray:
    """D(theta - theta0) in 1/rad for the relative directions ``theta_rel`` (rad, any shape).

    ``none`` has no density (a Dirac at 0) and raises ValueError.
    """
    th = np.asarray(theta_rel, dtype=float)
    if kind == "none":
        raise ValueError("long-crested seas have no spreading density")
    n = _exponent(kind, exponent)
    if kind in ("cos2", "cosn"):
        c = math.exp(gammaln(1.0 + n / 2.0) - gammaln(0.5 + n / 2.0)) / math.sqrt(math.pi)
        inside = np.abs(th) <= math.pi / 2
        return np.where(inside, c * np.abs(np.cos(th)) ** n, 0.0)
    if kind == "cos2s":
        c = math.exp(gammaln(n + 1.0) - gammaln(n + 0.5)) / (2.0 * math.sqrt(math.pi))
        inside = np.abs(th) <= math.pi
        return np.where(inside, c * np.abs(np.cos(th / 2.0)) ** (2.0 * n), 0.0)
    raise ValueError(f"unknown spreading {kind!r}; expected one of {KINDS}")


def inverse_cdf(u: np.ndarray, kind: str, exponent: float | None = None) -> np.ndarray:
    """Relative directions (rad) at the cumulative probabilities u in [0, 1]."""
    uu = np.asarray(u, dtype=float)
    if kind == "none":
        return np.zeros_like(uu)
    w = half_width(kind)
    grid = np.linspace(-w, w, _GRID)
    pdf = density(grid, kind, exponent)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (pdf[1:] + pdf[:-1]) * np.diff(grid))])
    cdf /= cdf[-1]
    return np.interp(uu, cdf, grid)


def circular_spread(kind: str, exponent: float | None = None) -> tuple[float, float]:
    """(r1, sigma) of D: mean resultant length r1 = E[cos(theta - theta0)] and the circular
    standard deviation sigma = sqrt(2 (1 - r1)) in rad (Kuik et al. 1988)."""
    if kind == "none":
        return 1.0, 0.0
    w = half_width(kind)
    grid = np.linspace(-w, w, _GRID)
    pdf = density(grid, kind, exponent)
    r1 = float(np.trapezoid(pdf * np.cos(grid), grid) / np.trapezoid(pdf, grid))
    return r1, math.sqrt(max(2.0 * (1.0 - r1), 0.0))
