"""Realisation of a wave spectrum into K components (paper §3.1.1; physics sheet).

Frequencies, over the band [omega_min, omega_max] (by default the band holding all but
0.5 % of the energy at each end):

* ``random`` (the paper's way): K frequencies drawn uniformly at random over the band; each
  represents the band between the midpoints to its neighbours, a_i = sqrt(2 S(omega_i) d omega_i).
* ``random_in_bin``: K equal bins, one frequency drawn uniformly inside each, d omega = bin width.
* ``equal_energy``: K bins of equal energy m0_band / K, each frequency drawn inside its bin with
  probability proportional to S (inverse CDF), a_i = sqrt(2 m0_band / K).

Random (not equally spaced) frequencies keep the record from repeating after 2 pi / d omega.

Directions: K directions drawn from the spreading function by stratified inverse-CDF
sampling (one in each of K equal-probability strata), then assigned either the paper's way,
by descending amplitude and distance from the mean direction (the largest component nearest
the mean), or at random. Phases uniform on [0, 2 pi). The list is sorted by descending
amplitude, so that truncation keeps the most energetic components.

Draw order from the generator: frequencies, directions, assignment (random only), phases.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from seamujoco.environment import spectra, spreading
from seamujoco.environment.waves import WaveComponents, wavenumber

BAND_TAIL_FRACTION = 0.005  # energy left out at each end of the default band
_GRID = 20001


@dataclass(frozen=True)
class TargetSpectrum:
    """The one-sided spectrum S(omega) a sea state is realised from."""

    kind: str
    hs: float | None = None
    tp: float | None = None
    gamma: float | None = None
    table_omega: tuple[float, ...] = ()
    table_density: tuple[float, ...] = ()

    def density(self, omega: np.ndarray) -> np.ndarray:
        """S(omega) in m^2 s/rad at omega in rad/s."""
        if self.kind == "jonswap":
            return spectra.jonswap(omega, self.hs, self.tp, self.gamma)
        if self.kind == "pierson_moskowitz":
            return spectra.pierson_moskowitz(omega, self.hs, self.tp)
        if self.kind == "torsethaugen":
            return spectra.torsethaugen(omega, self.hs, self.tp)
        if self.kind == "table":
            return spectra.tabulated(omega, np.array(self.table_omega),
                                     np.array(self.table_density))
        return np.zeros_like(np.asarray(omega, dtype=float))

    def support(self) -> tuple[float, float]:
        """A frequency range (rad/s) outside which S is negligible (< 1e-12 of m0)."""
        if self.kind == "table":
            return self.table_omega[0], self.table_omega[-1]
        wp = 2.0 * math.pi / self.tp
        # Torsethaugen's secondary peak can lie below omega_p, by up to a factor ~3
        return 0.1 * wp, 40.0 * wp

    @property
    def gamma_used(self) -> float | None:
        if self.kind != "jonswap":
            return None
        return spectra.default_gamma(self.hs, self.tp) if self.gamma is None else self.gamma

    def cumulative(self) -> tuple[np.ndarray, np.ndarray]:
        """(omega grid, cumulative energy) over :meth:`support`, for bands and moments."""
        lo, hi = self.support()
        w = np.linspace(lo, hi, _GRID)
        s = self.density(w)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(w))])
        return w, cum

    def moment(self, n: int) -> float:
        """Spectral moment m_n = int omega^n S d omega."""
        lo, hi = self.support()
        w = np.linspace(lo, hi, _GRID)
        return float(np.trapezoid(w**n * self.density(w), w))


def default_band(target: TargetSpectrum) -> tuple[float, float]:
    """The band (rad/s) leaving out BAND_TAIL_FRACTION of the energy at each end."""
    w, cum = target.cumulative()
    total = cum[-1]
    lo = np.interp(BAND_TAIL_FRACTION * total, cum, w)
    hi = np.interp((1.0 - BAND_TAIL_FRACTION) * total, cum, w)
    return float(lo), float(hi)


def _frequencies(target: TargetSpectrum, count: int, band: tuple[float, float], method: str,
                 rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(omega, bandwidth, amplitude), each (count,), ordered by frequency."""
    lo, hi = band
    if method == "random":
        omega = np.sort(rng.uniform(lo, hi, count))
        mid = np.concatenate([[lo], 0.5 * (omega[1:] + omega[:-1]), [hi]])
        dw = np.diff(mid)
        amp = np.sqrt(2.0 * target.density(omega) * dw)
    elif method == "random_in_bin":
        edges = np.linspace(lo, hi, count + 1)
        dw = np.diff(edges)
        omega = edges[:-1] + rng.random(count) * dw
        amp = np.sqrt(2.0 * target.density(omega) * dw)
    elif method == "equal_energy":
        w, cum = target.cumulative()
        c_lo, c_hi = np.interp([lo, hi], w, cum)
        edges_c = np.linspace(c_lo, c_hi, count + 1)
        edges = np.interp(edges_c, cum, w)
        u = edges_c[:-1] + rng.random(count) * np.diff(edges_c)
        omega = np.interp(u, cum, w)
        dw = np.diff(edges)
        amp = np.full(count, math.sqrt(2.0 * (c_hi - c_lo) / count))
    else:
        raise ValueError(f"unknown discretisation {method!r}")
    return omega, dw, amp


def realise_components(
    target: TargetSpectrum, *, count: int, mean_direction: float, spreading_kind: str,
    spreading_exponent: float | None, method: str, assignment: str,
    band: tuple[float, float] | None, depth: float, g: float, rng: np.random.Generator,
) -> WaveComponents:
    """Draw K wave components from the target spectrum and spreading (module notes)."""
    if target.kind == "none":
        empty = np.zeros(0)
        return WaveComponents(empty, empty, empty, empty, empty, empty)
    band = default_band(target) if band is None else band
    omega, dw, amp = _frequencies(target, count, band, method, rng)

    strata = (np.arange(count) + rng.random(count)) / count
    relative = spreading.inverse_cdf(strata, spreading_kind, spreading_exponent)
    if assignment == "paper":
        by_amplitude = np.argsort(-amp, kind="stable")
        nearest_first = relative[np.argsort(np.abs(relative), kind="stable")]
        relative = np.empty(count)
        relative[by_amplitude] = nearest_first
    elif assignment == "random":
        relative = rng.permutation(relative)
    else:
        raise ValueError(f"unknown direction assignment {assignment!r}")
    direction = mean_direction + relative

    phase = rng.uniform(0.0, 2.0 * math.pi, count)
    order = np.argsort(-amp, kind="stable")
    return WaveComponents(
        amplitude=amp[order], omega=omega[order], direction=direction[order],
        phase=phase[order], bandwidth=dw[order],
        wavenumber=wavenumber(omega[order], depth, g),
    )
