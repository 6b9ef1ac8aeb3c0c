"""The one shared sea environment of a simulation (paper §2, Table 1).

An :class:`Environment` is realised once, from the constants, sea, current and wind
descriptions and a seed; it is immutable and answers every model. Its fingerprint is a
hash of the canonical content that the models see (constants, current, the wind
realisation and the wave components), so any reader can verify that all models of a
co-simulation saw the identical sea; ``to_dict`` / ``from_dict`` hand the identical
realisation to an external model (an FMU, another process) without re-drawing it.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from enum import IntEnum
from typing import Any

import numpy as np

from seamujoco.conventions import rng_for
from seamujoco.environment.current import CurrentField
from seamujoco.environment.realisation import TargetSpectrum, default_band, realise_components
from seamujoco.environment.waves import (
    Kinematics,
    WaveComponents,
    WaveField,
    build_up_factor,
    wavenumber,
)
from seamujoco.environment.wind import WindField

FORMAT = "seamujoco.environment/1"


class SpecLevel(IntEnum):
    """Specification levels of a synchronised environment (paper Table 1)."""

    CONSTANTS = 0
    GLOBAL_CURRENT_WIND = 1
    SPATIAL_CURRENT_WIND = 2
    WAVES = 3
    PROPULSOR_INTERACTION = 4  # the propulsors' jets ([dp] jets, issue 33)


@dataclass(frozen=True)
class Constants:
    """Level 0: g (m/s^2), rho_water and rho_air (kg/m^3), nu_water (m^2/s)."""

    g: float = 9.81
    rho_water: float = 1025.0
    rho_air: float = 1.225
    nu_water: float = 1.19e-6


@dataclass(frozen=True)
class ModelDeclaration:
    """What a model states about its use of the environment: its name, the specification
    level it consumes, the fingerprint of the environment it was given, and the loads it
    computes from it (e.g. "first-order wave excitation", "mean wave drift")."""

    name: str
    level: SpecLevel
    fingerprint: str
    loads: tuple[str, ...] = ()


def canonical(value: Any) -> Any:
    """JSON-ready value whose floats are written exactly (float.hex), so that the hash does
    not depend on how a platform prints decimals."""
    if isinstance(value, dict):
        return {k: canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [canonical(v) for v in value]
    if isinstance(value, (bool, np.bool_)) or value is None or isinstance(value, str):
        return value if not isinstance(value, np.bool_) else bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value).hex()
    raise TypeError(f"cannot canonicalise {type(value).__name__}")


class Environment:
    """The shared, immutable environment. Build it with :meth:`realise` or :meth:`from_dict`.

    Attributes
    ----------
    constants : Constants
    current : CurrentField
    wind : WindField
    waves : WaveComponents, sorted by descending amplitude
    water_depth : float, m (inf for deep water)
    stretching : "wheeler" | "vertical"
    build_up : float, s: the waves' build-up ramp (seamujoco.environment.waves.build_up_factor),
        0 for none; part of the content (and of the fingerprint) only when set
    description : dict, what it was realised from (target spectrum, seed); informative
        only: not part of the fingerprint.
    """

    __slots__ = ("_field", "_fingerprint", "build_up", "constants", "current", "description",
                 "stretching", "water_depth", "waves", "wind")

    def __init__(self, constants: Constants, current: CurrentField, wind: WindField,
                 waves: WaveComponents, water_depth: float, stretching: str = "wheeler",
                 description: dict | None = None, build_up: float = 0.0) -> None:
        set_ = object.__setattr__
        set_(self, "constants", constants)
        set_(self, "current", current)
        set_(self, "wind", wind)
        set_(self, "waves", waves)
        set_(self, "water_depth", float(water_depth))
        set_(self, "stretching", stretching)
        set_(self, "description", dict(description or {}))
        set_(self, "build_up", float(build_up))
        set_(self, "_field", WaveField(waves, water_depth, constants.rho_water, constants.g,
                                       stretching, self.build_up))
        set_(self, "_fingerprint", None)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("Environment is immutable")

    # ---- construction -------------------------------------------------------------------
    @classmethod
    def realise(cls, spec: Any = None, seed: int | None = None) -> Environment:
        """Realise the environment of an :class:`~seamujoco.scenario.EnvironmentSettings` (or a
        Scenario, or a dict of its tables as in a scenario file).

        ``seed`` overrides the spec's seed. The waves and the wind gusts draw from separate
        child streams of the seed (:func:`seamujoco.conventions.rng_for`).
        """
        from seamujoco.scenario.schema import EnvironmentSettings, to_input_dict

        if spec is None:
            spec = EnvironmentSettings()
        elif isinstance(spec, dict):
            spec = EnvironmentSettings.model_validate(spec)
        seed = spec.seed if seed is None else int(seed)
        c = spec.constants
        constants = Constants(c.g, c.rho_water, c.rho_air, c.nu_water)
        sea = spec.sea
        depth = sea.water_depth_m

        target = TargetSpectrum(
            sea.spectrum, sea.hs_m, sea.tp_s, sea.gamma,
            tuple(sea.table_omega_rad_s or ()), tuple(sea.table_density_m2_s_rad or ()))
        band = None
        if sea.omega_min_rad_s is not None or sea.omega_max_rad_s is not None:
            default = default_band(target) if sea.spectrum != "none" else (0.0, 0.0)
            band = (sea.omega_min_rad_s or default[0], sea.omega_max_rad_s or default[1])
        if sea.spectrum == "regular":
            omega = 2.0 * math.pi / sea.wave_period_s
            waves = WaveComponents([sea.wave_height_m / 2.0], [omega], [sea.direction_rad],
                                   [sea.phase_rad], [0.0], wavenumber(omega, depth, constants.g)[None])
        else:
            waves = realise_components(
                target, count=sea.components, mean_direction=sea.direction_rad,
                spreading_kind=sea.spreading, spreading_exponent=sea.spreading_exponent,
                method=sea.discretisation, assignment=sea.direction_assignment, band=band,
                depth=depth, g=constants.g, rng=rng_for(seed, "waves"))

        cur = spec.current
        rows = cur.table or []
        current = CurrentField(
            cur.profile, speed=cur.speed_m_s, direction=cur.direction_rad,
            decay_per_m=cur.decay_per_m, power_exponent=cur.power_exponent, water_depth=depth,
            table_depth=tuple(r.depth_m for r in rows), table_speed=tuple(r.speed_m_s for r in rows),
            table_direction=tuple(r.direction_rad for r in rows))

        w = spec.wind
        wind = WindField.realise(
            rng_for(seed, "wind"), components=w.gust_components, f_min=w.gust_frequency_min_hz,
            f_max=w.gust_frequency_max_hz, speed=w.speed_m_s, direction=w.direction_rad,
            reference_height=w.reference_height_m, profile=w.profile,
            power_exponent=w.power_exponent, gust_spectrum=w.gust_spectrum,
            turbulence_intensity=w.turbulence_intensity, length_scale=w.length_scale_m)

        description = {"seed": seed, "input": to_input_dict(spec)}
        description["input"]["seed"] = seed
        return cls(constants, current, wind, waves, depth, sea.stretching, description,
                   sea.build_up_s)

    def truncate(self, count: int) -> Environment:
        """The same environment with only the ``count`` most energetic wave components."""
        return Environment(self.constants, self.current, self.wind, self.waves.truncate(count),
                           self.water_depth, self.stretching,
                           {**self.description, "truncated_to": count}, self.build_up)

    def build_up_factor(self, t: float) -> float:
        """The factor (0..1) on every wave amplitude at time t (s): the build-up ramp."""
        return build_up_factor(t, self.build_up)

    # ---- level 0-3 queries --------------------------------------------------------------
    def elevation(self, x: np.ndarray, y: np.ndarray, t: float) -> np.ndarray:
        """Surface elevation zeta (m) at horizontal positions x, y (m, broadcast), time t (s)."""
        return self._field.elevation(x, y, t)

    def kinematics(self, points: np.ndarray, t: float) -> Kinematics:
        """Wave particle velocity (N, 3) m/s, acceleration (N, 3) m/s^2 and dynamic
        pressure (N,) Pa at points (N, 3) m, time t (s); zero above the instantaneous surface
        and below the seabed. See :class:`~seamujoco.environment.waves.WaveField`."""
        return self._field.kinematics(points, t)

    def wave_state(self, points: np.ndarray, t: float):
        """(zeta (N,), velocity (N, 3), acceleration (N, 3), dynamic pressure (N,)) in one
        pass, for load models that need the surface and the kinematics together."""
        return self._field.evaluate(points, t)

    def current_velocity(self, points: np.ndarray) -> np.ndarray:
        """Current velocity (N, 3) in m/s at points (N, 3) in m."""
        return self.current.velocity(points)

    def wind_velocity(self, points: np.ndarray, t: float) -> np.ndarray:
        """Wind velocity (N, 3) in m/s at points (N, 3) in m, time t (s); 0 in the water."""
        return self.wind.velocity(points, t)

    def target_spectrum(self) -> TargetSpectrum | None:
        """The spectrum the waves were realised from, when the description carries it."""
        sea = self.description.get("input", {}).get("sea")
        if not sea or sea.get("spectrum") == "regular":
            return None
        return TargetSpectrum(sea.get("spectrum", "jonswap"), sea.get("hs_m"), sea.get("tp_s"),
                              sea.get("gamma"), tuple(sea.get("table_omega_rad_s", ())),
                              tuple(sea.get("table_density_m2_s_rad", ())))

    def declare(self, name: str, level: SpecLevel | int,
                loads: tuple[str, ...] = ()) -> ModelDeclaration:
        """Record that model ``name`` consumes this environment at specification ``level``,
        computing ``loads`` from it."""
        return ModelDeclaration(name, SpecLevel(level), self.fingerprint(), tuple(loads))

    # ---- identity and exchange ----------------------------------------------------------
    def content(self) -> dict:
        """The canonical content the models see (what the fingerprint hashes)."""
        wv = self.waves
        ramp = {"build_up_s": self.build_up} if self.build_up > 0 else {}
        return {**ramp,
            "format": FORMAT,
            "constants": {"g": self.constants.g, "rho_water": self.constants.rho_water,
                          "rho_air": self.constants.rho_air, "nu_water": self.constants.nu_water},
            "water_depth_m": None if math.isinf(self.water_depth) else self.water_depth,
            "stretching": self.stretching,
            "current": self.current.to_dict(),
            "wind": self.wind.to_dict(),
            "waves": {
                "amplitude_m": wv.amplitude.tolist(), "omega_rad_s": wv.omega.tolist(),
                "direction_rad": wv.direction.tolist(), "phase_rad": wv.phase.tolist(),
                "bandwidth_rad_s": wv.bandwidth.tolist(),
                "wavenumber_rad_m": wv.wavenumber.tolist(),
            },
        }

    def fingerprint(self) -> str:
        """SHA-256 (hex) of the canonical content: the same realisation gives the same hash
        in any process on any machine; any change of content changes it."""
        if self._fingerprint is None:
            text = json.dumps(canonical(self.content()), separators=(",", ":"))
            object.__setattr__(self, "_fingerprint", hashlib.sha256(text.encode()).hexdigest())
        return self._fingerprint

    def to_dict(self) -> dict:
        """Content, fingerprint and description as plain JSON-able data."""
        return {**self.content(), "fingerprint": self.fingerprint(),
                "description": self.description}

    @classmethod
    def from_dict(cls, data: dict) -> Environment:
        """Rebuild an environment from :meth:`to_dict` output. Raises ValueError without a
        ``fingerprint``, when the content does not match it, or on a wave table that is not
        finite: an environment handed on is only the shared one if it proves it."""
        if data.get("format") != FORMAT:
            raise ValueError(f"not a seamujoco environment (format {data.get('format')!r})")
        if not isinstance(data.get("fingerprint"), str):
            raise ValueError("environment without its fingerprint")
        c = data["constants"]
        w = data["waves"]
        for key in ("amplitude_m", "omega_rad_s", "direction_rad", "phase_rad",
                    "bandwidth_rad_s", "wavenumber_rad_m"):
            if not np.all(np.isfinite(np.asarray(w[key], float))):
                raise ValueError(f"environment waves.{key}: not all finite")
        depth = math.inf if data["water_depth_m"] is None else float(data["water_depth_m"])
        waves = WaveComponents(w["amplitude_m"], w["omega_rad_s"], w["direction_rad"],
                               w["phase_rad"], w["bandwidth_rad_s"], w["wavenumber_rad_m"])
        env = cls(Constants(c["g"], c["rho_water"], c["rho_air"], c["nu_water"]),
                  CurrentField.from_dict(data["current"]), WindField.from_dict(data["wind"]),
                  waves, depth, data["stretching"], data.get("description"),
                  data.get("build_up_s", 0.0))
        expected = data["fingerprint"]
        if expected != env.fingerprint():
            raise ValueError("environment content does not match its fingerprint")
        return env

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1, allow_nan=False)

    @classmethod
    def from_json(cls, text: str) -> Environment:
        return cls.from_dict(json.loads(text))

    def __repr__(self) -> str:
        return (f"Environment({len(self.waves)} wave components, Hs {self.waves.hs:.3g} m, "
                f"depth {self.water_depth:g} m, fingerprint {self.fingerprint()[:12]})")
