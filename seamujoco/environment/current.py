"""Current: a steady horizontal velocity field varying with depth.

Profiles, with d = -z the depth below the mean water level and v0 the surface speed:

* uniform:      v(d) = v0
* exponential:  v(d) = v0 exp(-a d)                      (paper eq. 4)
* power:        v(d) = v0 ((h - d) / h)^p, p = 1/7 by default  (DNV-RP-C205 §4.1.4)
* table:        (depth, speed, direction) rows, speed and direction interpolated linearly in
                depth (direction along the shorter arc), constant beyond the end rows.

Points above z = 0 get the surface value (the current reaches the instantaneous surface),
points below the seabed the value at the seabed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

PROFILES = ("uniform", "exponential", "power", "table")


@dataclass(frozen=True, eq=False)
class CurrentField:
    """A realised current profile (see the module notes).

    Attributes
    ----------
    profile : str
    speed : float, m/s, the surface speed v0 (uniform, exponential, power)
    direction : float, rad, towards, anticlockwise from +x (uniform, exponential, power)
    decay_per_m : float, 1/m (exponential)
    power_exponent : float (power)
    water_depth : float, m (inf in deep water)
    table_depth, table_speed, table_direction : arrays (M,) in m, m/s, rad (table)
    """

    profile: str
    speed: float = 0.0
    direction: float = 0.0
    decay_per_m: float = 0.0
    power_exponent: float = 1.0 / 7.0
    water_depth: float = math.inf
    table_depth: tuple[float, ...] = ()
    table_speed: tuple[float, ...] = ()
    table_direction: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            raise ValueError(f"current profile must be one of {PROFILES}, got {self.profile!r}")
        if self.profile == "table":
            # unwrap so that linear interpolation follows the shorter arc between rows
            unwrapped = np.unwrap(np.asarray(self.table_direction, dtype=float))
            object.__setattr__(self, "_unwrapped", unwrapped)

    def speed_and_direction(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Speed (m/s) and direction (rad) at heights z (m, any shape)."""
        zz = np.asarray(z, dtype=float)
        depth = np.clip(-zz, 0.0, self.water_depth)
        if self.profile == "uniform":
            speed = np.full_like(depth, self.speed)
        elif self.profile == "exponential":
            speed = self.speed * np.exp(-self.decay_per_m * depth)
        elif self.profile == "power":
            h = self.water_depth
            speed = self.speed * ((h - depth) / h) ** self.power_exponent
        else:
            speed = np.interp(depth, self.table_depth, self.table_speed)
            direction = np.interp(depth, self.table_depth, self._unwrapped)
            return speed, direction
        return speed, np.full_like(depth, self.direction)

    def velocity(self, points: np.ndarray) -> np.ndarray:
        """Current velocity (N, 3) in m/s at points (N, 3) in m (vertical component 0)."""
        pts = np.asarray(points, dtype=float)
        speed, direction = self.speed_and_direction(pts[..., 2])
        out = np.zeros(pts.shape)
        out[..., 0] = speed * np.cos(direction)
        out[..., 1] = speed * np.sin(direction)
        return out

    def to_dict(self) -> dict:
        d = {"profile": self.profile}
        if self.profile == "table":
            d.update(depth_m=list(self.table_depth), speed_m_s=list(self.table_speed),
                     direction_rad=list(self.table_direction))
        else:
            d.update(speed_m_s=self.speed, direction_rad=self.direction)
            if self.profile == "exponential":
                d["decay_per_m"] = self.decay_per_m
            if self.profile == "power":
                d["power_exponent"] = self.power_exponent
        d["water_depth_m"] = None if math.isinf(self.water_depth) else self.water_depth
        return d

    @classmethod
    def from_dict(cls, d: dict) -> CurrentField:
        depth = math.inf if d.get("water_depth_m") is None else float(d["water_depth_m"])
        if d["profile"] == "table":
            return cls("table", water_depth=depth, table_depth=tuple(d["depth_m"]),
                       table_speed=tuple(d["speed_m_s"]),
                       table_direction=tuple(d["direction_rad"]))
        return cls(d["profile"], speed=float(d["speed_m_s"]), direction=float(d["direction_rad"]),
                   decay_per_m=float(d.get("decay_per_m", 0.0)),
                   power_exponent=float(d.get("power_exponent", 1.0 / 7.0)), water_depth=depth)
