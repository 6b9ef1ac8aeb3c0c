"""Statistics across study cases: extreme values over seeds and the allowable sea state.

Most probable maximum (MPM) over seeds: each seed's maximum of a run of the same duration is
a sample of the distribution of the maximum, taken as Gumbel, F(x) = exp(-exp(-(x - mu) /
beta)), fitted by moments (beta = s sqrt(6) / pi, mu = mean - 0.5772 beta, s the sample
standard deviation); its mode mu is the most probable largest value of one such run. Minima
(the least sling tension) by the same fit on the negated values. One seed: its own value.
"""

from __future__ import annotations

import math

import numpy as np

EULER_GAMMA = 0.5772156649015329


def gumbel_fit(samples) -> tuple[float, float]:
    """(mu, beta) of the Gumbel distribution of maxima with the samples' mean and variance."""
    x = np.asarray(samples, float)
    if x.size < 2:
        return float(x[0]), 0.0
    beta = float(np.std(x, ddof=1)) * math.sqrt(6.0) / math.pi
    return float(np.mean(x)) - EULER_GAMMA * beta, beta


def most_probable_maximum(samples) -> float:
    return gumbel_fit(samples)[0]


def most_probable_minimum(samples) -> float:
    return -gumbel_fit(-np.asarray(samples, float))[0]


def allowable_hs(hs_values, passes) -> float:
    """The largest Hs (or any swept severity: a current speed for the DP's capability) such
    that it and every smaller value of the sweep pass (0 if the smallest fails): operability
    is not claimed above a failing sea state even if a higher one passes."""
    order = np.argsort(hs_values)
    allowed = 0.0
    for i in order:
        if not passes[i]:
            break
        allowed = float(hs_values[i])
    return allowed
