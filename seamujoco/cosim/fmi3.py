"""The shared environment as an FMI 3.0 co-simulation FMU with array ports (pythonfmu3's
runtime).

FMI 3 has arrays, so the environment's interface needs no OSP variable groups (the paper's
§5 remark): the wave components are five arrays of K values, the query points an input array
of P positions and output arrays of the flow and elevation there.

Ports (value reference: name [dimensions], unit):

* 0: ``time``, s (independent);
* level 0: ``g``, ``rho_water``, ``rho_air``, ``nu_water``, and ``water_depth`` (inf: deep);
* level 3: ``wave_count`` (Int32) and ``waves.amplitude|omega|wavenumber|direction|phase``
  [K], by descending amplitude, the same values and conventions as the FMI 2 ports
  (:mod:`seamujoco.cosim.ports`);
* levels 1-2: ``points.position`` [P, 3] (input, m, default the origin) and
  ``points.current`` [P, 3], ``points.wind`` [P, 3] (m/s), ``points.elevation`` [P] (m) at
  the FMU's time;
* ``fingerprint`` and ``environment_fingerprint`` (String), as the FMI 2 FMU sends them.

Arrays are row-major (FMI 3 serialises the last dimension fastest): ``points.position``
is x1, y1, z1, x2, ...
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pythonfmu3 import Fmi3Slave

from seamujoco.cosim import ports


@dataclass(frozen=True)
class Port:
    """One FMI 3 variable: its type, causality, variability, unit, description, its shape
    (() for a scalar) and, for Float64, where its values lie in the slave's float buffer."""

    name: str
    kind: str  # "Float64", "Int32" or "String"
    causality: str
    variability: str
    unit: str | None
    description: str
    shape: tuple[int, ...] = ()
    offset: int = 0

    @property
    def size(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))


class EnvironmentSlave3(ports.EnvironmentClock, Fmi3Slave):
    """The shared environment: the realisation in resources/environment.json on FMI 3
    array ports."""

    description = "seamujoco shared sea environment (SEACo levels 0-3), FMI 3 array ports"
    author = "seamujoco"
    license = "MIT"

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        from seamujoco.environment import Environment

        resources = Path(self.resources)
        config = json.loads((resources / "cosim.json").read_text())
        env = Environment.from_json((resources / "environment.json").read_text())
        count = min(int(config.get("components", len(env.waves))), len(env.waves))
        self.env = env if count == len(env.waves) else env.truncate(count)
        self.points = int(config["points"])
        self.table: list[Port] = []
        self._float = np.zeros(0)
        c, w = self.env.constants, self.env.waves
        self._add("time", "Float64", "independent", "continuous", "s", "simulated time")
        for (name, unit, text), value in zip(ports.CONSTANTS,
                                             (c.g, c.rho_water, c.rho_air, c.nu_water),
                                             strict=True):
            self._add(name, "Float64", "output", "discrete", unit, text, value=value)
        for (name, unit, text), value in zip(ports.SEA_SCALARS,
                                             (self.env.water_depth, self.env.build_up),
                                             strict=True):
            self._add(name, "Float64", "output", "discrete", unit, text, value=value)
        self._add("wave_count", "Int32", "output", "discrete", None,
                  "number of wave components sent")
        if count:  # FMI 3 arrays have at least one element
            for field, unit, text in ports.WAVE_FIELDS:
                self._add(f"waves.{field}", "Float64", "output", "discrete", unit,
                          f"wave components by descending amplitude: {text}", (count,),
                          getattr(w, field))
        p = self.points
        self._add("points.position", "Float64", "input", "continuous", "m",
                  "query points, world x, y, z of each", (p, 3))
        self._add("points.current", "Float64", "output", "continuous", "m/s",
                  "current velocity at each query point, world x, y, z", (p, 3))
        self._add("points.wind", "Float64", "output", "continuous", "m/s",
                  "wind velocity at each query point, world x, y, z", (p, 3))
        self._add("points.elevation", "Float64", "output", "continuous", "m",
                  "surface elevation above each query point", (p,))
        self._add("fingerprint", "String", "output", "discrete", None,
                  "fingerprint of the content on the level 0 and 3 ports (what every "
                  "consumer must report)")
        self._add("environment_fingerprint", "String", "output", "discrete", None,
                  "fingerprint of the whole realisation (as seamujoco run records)")
        self._strings = {"fingerprint": ports.environment_port_fingerprint(self.env),
                         "environment_fingerprint": self.env.fingerprint()}
        self._count = count
        self.vr = {port.name: ref for ref, port in enumerate(self.table)}
        self._position = self._view("points.position")
        self._flow = [self._view(n) for n in ("points.current", "points.wind",
                                               "points.elevation")]
        self.time = 0.0
        self._evaluate(0.0)

    def _add(self, name, kind, causality, variability, unit, description, shape=(),
             value=0.0) -> None:
        offset = self._float.size
        port = Port(name, kind, causality, variability, unit, description, shape, offset)
        if kind == "Float64":
            self._float = np.concatenate([self._float, np.ravel(
                np.broadcast_to(np.asarray(value, float), shape or (1,)))])
        self.table.append(port)

    def _view(self, name: str) -> np.ndarray:
        port = self.table[self.vr[name]]
        return self._float[port.offset:port.offset + port.size].reshape(port.shape)

    def _evaluate(self, t: float) -> None:
        self._float[0] = t
        flow = ports.point_flow(self.env, self._position, t)
        current, wind, elevation = self._flow
        current[:], wind[:], elevation[:] = flow[:, 0:3], flow[:, 3:6], flow[:, 6]

    # ---- FMI 3 access (pythonfmu3 calls these with value references) -------------------
    def _ports(self, vrs, kind: str) -> list[Port]:
        found = [self.table[vr] for vr in vrs]
        if any(port.kind != kind for port in found):
            raise TypeError(f"value references {list(vrs)} are not all {kind}")
        return found

    def get_float64(self, vrs):
        return np.concatenate([self._float[p.offset:p.offset + p.size]
                               for p in self._ports(vrs, "Float64")]).tolist()

    def set_float64(self, vrs, values):
        values = np.asarray(values, float)
        at = 0
        for port in self._ports(vrs, "Float64"):
            if port.causality != "input":
                raise TypeError(f"{port.name} is not an input")
            self._float[port.offset:port.offset + port.size] = values[at:at + port.size]
            at += port.size

    def get_int32(self, vrs):
        self._ports(vrs, "Int32")
        return [self._count] * len(vrs)

    def get_string(self, vrs):
        return [self._strings[p.name] for p in self._ports(vrs, "String")]

    def setup_experiment(self, start_time):
        self.time = float(start_time)
