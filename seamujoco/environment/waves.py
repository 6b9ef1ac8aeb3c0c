"""Wave components and linear (Airy) kinematics at arbitrary points.

A sea state is a list of K regular components (paper eq. 2):

    zeta(x, y, t) = sum_i a_i sin(omega_i t - kx_i x - ky_i y - eps_i)

with kx_i = k_i cos(beta_i), ky_i = k_i sin(beta_i), beta_i the direction the component
travels towards (anticlockwise from +x) and k_i from the dispersion relation
omega^2 = g k tanh(k h). The velocity potential consistent with this elevation, z up, is

    phi_i = (a_i g / omega_i) cosh k_i (z + h) / cosh k_i h  cos(q_i)      (deep water: e^{k z})

(the paper's eq. 3 writes sin and e^{-kz}, with z positive down; with z up and zeta = a sin q
the potential that satisfies zeta = -(1/g) d phi/dt at z = 0 is the cosine form above).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from seamujoco.environment import _airy_kernels

#: Stretching methods above the mean water level.
STRETCHING = ("wheeler", "vertical")


def wavenumber(omega: float | np.ndarray, depth: float, g: float = 9.81) -> np.ndarray:
    """Wave number k (rad/m) from omega^2 = g k tanh(k h).

    Parameters
    ----------
    omega : float or array_like
        Angular frequency in rad/s (> 0), any shape.
    depth : float
        Water depth h in m; ``math.inf`` for deep water (k = omega^2 / g).
    g : float
        Acceleration of gravity in m/s^2.

    Returns
    -------
    ndarray of the shape of omega, in rad/m. Solved by Newton iteration to machine precision
    from the explicit approximation of Fenton & McKee (1990).
    """
    w = np.asarray(omega, dtype=float)
    k_deep = w**2 / g
    if math.isinf(depth):
        return k_deep
    # Fenton & McKee (1990): k h ~ k0 h / tanh((k0 h)^(3/4))^(2/3), within 1.5 %.
    k0h = k_deep * depth
    k = k_deep / np.tanh(k0h**0.75) ** (2.0 / 3.0)
    for _ in range(50):
        th = np.tanh(k * depth)
        f = g * k * th - w**2
        df = g * th + g * k * depth * (1.0 - th**2)
        step = f / df
        k = k - step
        if np.all(np.abs(step) <= 1e-15 * np.abs(k)):
            break
    return k


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class WaveComponents:
    """K regular wave components, sorted by descending amplitude.

    Attributes (arrays of shape (K,), read-only)
    ----------
    amplitude : m
    omega : rad/s
    direction : rad, direction of travel, anticlockwise from +x
    phase : rad, eps_i in sin(omega t - k.x - eps)
    bandwidth : rad/s, the frequency band each component represents
        (a_i = sqrt(2 S(omega_i) d omega_i) or the equal-energy share)
    wavenumber : rad/m, from the dispersion relation at the environment's depth
    """

    amplitude: np.ndarray
    omega: np.ndarray
    direction: np.ndarray
    phase: np.ndarray
    bandwidth: np.ndarray
    wavenumber: np.ndarray

    def __post_init__(self) -> None:
        for name in ("amplitude", "omega", "direction", "phase", "bandwidth", "wavenumber"):
            object.__setattr__(self, name, _readonly(getattr(self, name)))
        sizes = {getattr(self, n).shape for n in ("amplitude", "omega", "direction", "phase")}
        if len(sizes) != 1 or len(next(iter(sizes))) != 1:
            raise ValueError("wave component arrays must all have the same shape (K,)")
        kx = self.wavenumber * np.cos(self.direction)
        ky = self.wavenumber * np.sin(self.direction)
        object.__setattr__(self, "kx", _readonly(kx))
        object.__setattr__(self, "ky", _readonly(ky))

    def __len__(self) -> int:
        return int(self.amplitude.shape[0])

    @property
    def m0(self) -> float:
        """Variance of the surface elevation, sum a_i^2 / 2, m^2."""
        return float(np.sum(self.amplitude**2) / 2.0)

    @property
    def hs(self) -> float:
        """Significant wave height of the components, 4 sqrt(m0), m."""
        return 4.0 * math.sqrt(self.m0)

    def truncate(self, count: int) -> WaveComponents:
        """The ``count`` most energetic components (the list is sorted by amplitude)."""
        if count < 1:
            raise ValueError(f"truncate: count must be >= 1, got {count}")
        sl = slice(0, count)
        return WaveComponents(
            self.amplitude[sl], self.omega[sl], self.direction[sl], self.phase[sl],
            self.bandwidth[sl], self.wavenumber[sl],
        )


class Kinematics(NamedTuple):
    """Wave kinematics at N points: velocity (N, 3) m/s, acceleration (N, 3) m/s^2,
    dynamic pressure (N,) Pa."""

    velocity: np.ndarray
    acceleration: np.ndarray
    dynamic_pressure: np.ndarray


def build_up_factor(t: float, duration: float) -> float:
    """The build-up ramp of the wave amplitudes at time t (s) over ``duration`` (s):
    r = (1 - cos(pi t / T)) / 2 for 0 <= t < T, 1 after (and always with T = 0). It rises
    from 0 with zero slope and meets 1 with zero slope, so the waves' forcing starts without
    a jump in it or in its rate. The time derivative of r is left out of the kinematics: over
    a ramp of many wave periods it is a small fraction of w (1/(T w) of it)."""
    if duration <= 0.0 or t >= duration:
        return 1.0
    return 0.5 * (1.0 - math.cos(math.pi * max(t, 0.0) / duration))


class BuildUp:
    """A load model's own row of component amplitudes (updated in place, the row its compiled
    kernel reads) kept on the environment's build-up ramp: ``follow(t)`` before each step
    sets it to the full amplitudes times :func:`build_up_factor`, until the ramp is over."""

    def __init__(self, amplitude_row: np.ndarray, duration: float) -> None:
        self.row = amplitude_row
        self.full = amplitude_row.copy()
        self.duration = float(duration)
        self.done = self.duration <= 0.0
        self.follow(0.0)

    def follow(self, t: float) -> None:
        if self.done:
            return
        factor = build_up_factor(t, self.duration)
        self.row[:] = self.full * factor
        self.done = factor == 1.0


class WaveField:
    """Evaluates the elevation and kinematics of a set of components.

    Parameters
    ----------
    components : WaveComponents
    depth : float
        Water depth in m (``math.inf`` for deep water).
    rho : float
        Water density in kg/m^3 (for the dynamic pressure).
    g : float
        Acceleration of gravity in m/s^2.
    stretching : {"wheeler", "vertical"}
        How kinematics are carried up to the instantaneous surface: Wheeler's stretching
        z' = h (z - zeta)/(h + zeta) (z - zeta in deep water), which maps the instantaneous
        surface to z = 0 and the seabed to itself; or "vertical", linear theory at min(z, 0)
        (the values at the mean water level held constant up to the crest).
    build_up : float
        Duration (s) of the build-up ramp of the amplitudes (:func:`build_up_factor`); 0: none.
    """

    def __init__(
        self, components: WaveComponents, depth: float, rho: float, g: float,
        stretching: str = "wheeler", build_up: float = 0.0,
    ) -> None:
        if stretching not in STRETCHING:
            raise ValueError(f"stretching must be one of {STRETCHING}, got {stretching!r}")
        self.components = components
        self.depth = float(depth)
        self.rho = float(rho)
        self.g = float(g)
        self.stretching = stretching
        c = components
        # the rows of _airy_kernels.WAVE_ROWS
        self._waves = np.array([c.amplitude, c.omega, c.kx, c.ky, c.wavenumber, c.phase])
        self._scratch: dict[int, np.ndarray] = {}
        self._wheeler = stretching == "wheeler"
        self._rho_g = self.rho * self.g
        self.build_up = float(build_up)

    def _waves_at(self, t: float) -> np.ndarray:
        """The components (_airy_kernels.WAVE_ROWS) at time t: amplitudes ramped during the
        build-up."""
        if t < self.build_up:
            waves = self._waves.copy()
            waves[0] *= build_up_factor(t, self.build_up)
            return waves
        return self._waves

    def elevation(self, x: np.ndarray, y: np.ndarray, t: float) -> np.ndarray:
        """Surface elevation zeta(x, y, t) in m; x and y broadcast to any common shape."""
        xb, yb = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        out = np.empty(xb.size)
        a, w, kx, ky, _, eps = self._waves_at(t)
        _airy_kernels.elevation_kernel(
            np.ascontiguousarray(xb).ravel(), np.ascontiguousarray(yb).ravel(), float(t),
            a, w, kx, ky, eps, out,
        )
        return out.reshape(xb.shape)

    def evaluate(
        self, points: np.ndarray, t: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Elevation above each point and the kinematics at it, in one pass.

        Parameters
        ----------
        points : array_like, shape (N, 3)
            World coordinates in m.
        t : float
            Time in s.

        Returns
        -------
        zeta (N,) m, velocity (N, 3) m/s, acceleration (N, 3) m/s^2, dynamic pressure (N,) Pa.
        Points above the instantaneous surface or below the seabed get zero kinematics.
        """
        out = self._rows(points, t)
        return out[0], out[1:4].T, out[4:7].T, out[7]

    def kinematics(self, points: np.ndarray, t: float) -> Kinematics:
        """Particle velocity (N, 3), acceleration (N, 3) and dynamic pressure (N,)."""
        out = self._rows(points, t)
        return Kinematics(out[1:4].T, out[4:7].T, out[7])

    def _rows(self, points: np.ndarray, t: float) -> np.ndarray:
        """kinematics_kernel's out (8, N): the rows of _airy_kernels.KINEMATICS_ROWS."""
        pts = np.ascontiguousarray(points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ValueError(f"points must have shape (N, 3), got {pts.shape}")
        n = pts.shape[0]
        scratch = self._scratch.get(n)
        if scratch is None:
            scratch = _airy_kernels.kinematics_scratch(len(self.components), n)
            self._scratch = {n: scratch}
        out = np.empty((8, n))
        waves = self._waves if t >= self.build_up else self._waves_at(t)
        _airy_kernels.kinematics_kernel(pts, float(t), waves, self.depth, self._wheeler,
                                        self._rho_g, out, scratch)
        return out


def peak_period_of_components(components: WaveComponents) -> float:
    """Period (s) of the component with the highest spectral density a^2 / (2 d omega)
    (of the largest component when the components carry no bandwidth: regular waves)."""
    if np.any(components.bandwidth <= 0):
        return float(2.0 * math.pi / components.omega[int(np.argmax(components.amplitude))])
    density = components.amplitude**2 / (2.0 * components.bandwidth)
    return float(2.0 * math.pi / components.omega[int(np.argmax(density))])

