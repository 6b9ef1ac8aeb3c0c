"""The ports of seamujoco's FMUs: names, units, descriptions (one table for the model
descriptions, the OSP variable groups, the system structure and the level detection).

The environment's interface (paper §2-3, Table 1):

* level 0: ``g``, ``rho_water``, ``rho_air``, ``nu_water`` (and ``water_depth``, and
  ``wave_build_up``, s: the build-up ramp every consumer applies to the amplitudes itself,
  seamujoco.environment.waves.build_up_factor; 0, also where it is not connected: none);
* levels 1-2: query points ``point_<p>.x|y|z`` (inputs, m, default the origin) with
  ``point_<p>.current_x|y|z`` and ``point_<p>.wind_x|y|z`` (m/s) and
  ``point_<p>.elevation`` (m) at the FMU's time;
* level 3: ``wave_count`` and, for k = 1..K by descending amplitude,
  ``wave_<k>.amplitude`` (m), ``.omega`` (rad/s), ``.wavenumber`` (rad/m), ``.direction``
  (rad, travelling towards, anticlockwise from +x) and ``.phase`` (rad, eps in
  zeta = sum a sin(omega t - k.x - eps), paper eq. 2);
* level 4 (issue 33; an environment built with jet slots): for j = 1..J the inputs
  ``jet_<j>.x|y|z`` (m, the disc's centre), ``.axis_x|y|z`` (the unit vector the water is
  thrown along), ``.diameter`` (m) and ``.efflux`` (m/s, 0: no jet), which a propulsor model
  publishes; the environment superimposes every jet's velocity on the current it sends at the
  query points (seamujoco.environment.jets), and sends the jet law's ``jet_count`` and
  ``jet_spreading`` (part of the port fingerprint);
* ``fingerprint``: SHA-256 of the content sent on the level 0, 3 and 4 ports
  (:func:`port_fingerprint`), which every consumer recomputes from what it received;
  ``environment_fingerprint``: that of the whole realisation (as ``seamujoco run`` records).

World frame: z up, z = 0 at the mean water level; SI units and radians on every port.
"""

from __future__ import annotations

import hashlib
import json

import numpy as np

from seamujoco.environment._jets_kernel import SOURCE_FIELDS, SPREADING
from seamujoco.environment.environment import canonical
from seamujoco.environment.jets import sources_velocity

CONSTANTS = (("g", "m/s2", "acceleration of gravity"),
             ("rho_water", "kg/m3", "density of sea water"),
             ("rho_air", "kg/m3", "density of air"),
             ("nu_water", "m2/s", "kinematic viscosity of sea water"))
DEPTH = ("water_depth", "m", "water depth (inf: deep water)")
BUILD_UP = ("wave_build_up", "s", "build-up ramp of the wave amplitudes, (1 - cos(pi t / T)) / 2 "
            "up to T (0: none)")
SEA_SCALARS = (DEPTH, BUILD_UP)
WAVE_FIELDS = (("amplitude", "m", "amplitude"),
               ("omega", "rad/s", "angular frequency"),
               ("wavenumber", "rad/m", "wavenumber at the water depth"),
               ("direction", "rad", "direction of travel, anticlockwise from +x"),
               ("phase", "rad", "phase eps in a sin(omega t - k.x - eps)"))
POINT_OUTPUTS = (("current_x", "m/s", "current velocity, x"),
                 ("current_y", "m/s", "current velocity, y"),
                 ("current_z", "m/s", "current velocity, z"),
                 ("wind_x", "m/s", "wind velocity, x"),
                 ("wind_y", "m/s", "wind velocity, y"),
                 ("wind_z", "m/s", "wind velocity, z"),
                 ("elevation", "m", "surface elevation above the point"))
AXES = ("x", "y", "z")
JET_FIELDS = tuple(zip(SOURCE_FIELDS, ("m", "m", "m", "1", "1", "1", "m", "m/s"), (
    "disc centre, world x", "disc centre, world y", "disc centre, world z",
    "direction the water is thrown, world x", "direction the water is thrown, world y",
    "direction the water is thrown, world z", "disc diameter",
    "efflux velocity of the contracted slipstream (0: no jet)"), strict=True))
"""A jet source's ports, in the order of the jet kernel's source rows."""
JET_SPREADING = ("jet_spreading", "1", "half-width spreading rate of the round jets "
                 "superimposed on the current (level 4)")
# the lift FMU's outputs: name, unit, description (seamujoco.cosim.split.DrivenLift.outputs
# gives them in this order)
LIFT_OUTPUTS = (("wire_tension", "N", "wire tension at the crane tip"),
                ("payload.x", "m", "payload centre of gravity, world x"),
                ("payload.y", "m", "payload centre of gravity, world y"),
                ("payload.z", "m", "payload centre of gravity, world z"),
                ("payload.vx", "m/s", "payload velocity, world x"),
                ("payload.vy", "m/s", "payload velocity, world y"),
                ("payload.vz", "m/s", "payload velocity, world z"),
                ("payload.depth", "m", "payload centre depth below the local surface"),
                ("payload.submerged_fraction", "1", "submerged fraction of the payload"),
                ("payload.buoyancy", "N", "buoyancy of the payload"),
                ("payload.wave_force_x", "N", "wave force on the payload, world x"),
                ("payload.wave_force_y", "N", "wave force on the payload, world y"),
                ("payload.wave_force_z", "N", "wave force on the payload, world z"),
                ("payload.slamming", "N", "slamming force on the payload"),
                ("crane_tip.x", "m", "crane tip, world x"),
                ("crane_tip.y", "m", "crane tip, world y"),
                ("crane_tip.z", "m", "crane tip, world z"),
                ("wire_length", "m", "wire paid out"))
LIFT_OUTPUT_NAMES = tuple(name for name, _unit, _text in LIFT_OUTPUTS)

UNITS = {"s": {"s": 1}, "m": {"m": 1}, "m/s": {"m": 1, "s": -1}, "m/s2": {"m": 1, "s": -2},
         "kg/m3": {"kg": 1, "m": -3}, "m2/s": {"m": 2, "s": -1}, "rad": {"rad": 1},
         "rad/s": {"rad": 1, "s": -1}, "rad/s2": {"rad": 1, "s": -2},
         "rad/m": {"rad": 1, "m": -1}, "N": {"kg": 1, "m": 1, "s": -2},
         "N.m": {"kg": 1, "m": 2, "s": -2}, "1": {}, "kg": {"kg": 1}}
"""The units on the ports, as FMI base units (exponents of SI base units; FMI 2 and 3 write
them alike)."""


def cross(a, b) -> np.ndarray:
    """a x b of two (3,) vectors (numpy's cross costs some 20 us a call on such small ones,
    a fifth of a co-simulation step's Python)."""
    return np.array((a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]))


def wave_name(k: int, field: str) -> str:
    return f"wave_{k}.{field}"


def point_name(p: int, field: str) -> str:
    return f"point_{p}.{field}"


def jet_name(j: int, field: str) -> str:
    return f"jet_{j}.{field}"


def scenario_jets(sc) -> int:
    """The jets a scenario's vessel publishes (level 4): one per thruster with [dp] jets."""
    return len(sc.vessel.thrusters) if sc.dp.jets else 0


def jet_names(count: int) -> tuple[str, ...]:
    """The level-4 source ports of ``count`` jets, jet by jet in JET_FIELDS order (the rows
    of seamujoco.environment._jets_kernel's source table)."""
    return tuple(jet_name(j, f) for j in range(1, count + 1) for f, _u, _t in JET_FIELDS)


def port_content(constants, water_depth: float, amplitude, omega, wavenumber, direction,
                 phase, build_up: float = 0.0, jets: tuple[int, float] = (0, 0.0)) -> dict:
    """What the level 0, 3 and 4 ports carry: constants (4,), depth, the K components'
    arrays (K,), the build-up ramp where there is one, and where there are jet slots their
    count and the jets' spreading rate (``jets``)."""
    def listed(values):
        return np.asarray(values, float).ravel().tolist()

    ramp = {"build_up": float(build_up)} if build_up > 0 else {}
    level4 = {"jets": {"count": int(jets[0]), "spreading": float(jets[1])}} if jets[0] else {}
    return {"constants": listed(constants), "water_depth": float(water_depth), **ramp, **level4,
            "waves": {"amplitude": listed(amplitude), "omega": listed(omega),
                      "wavenumber": listed(wavenumber), "direction": listed(direction),
                      "phase": listed(phase)}}


def port_fingerprint(constants, water_depth: float, amplitude, omega, wavenumber, direction,
                     phase, build_up: float = 0.0, jets: tuple[int, float] = (0, 0.0)) -> str:
    """SHA-256 (hex) of :func:`port_content`, its floats written exactly as the
    environment's own fingerprint writes them: the environment FMU sends it, and every
    consumer computes it from the values it received and used; any difference in a bit of
    a constant or a component changes it."""
    content = port_content(constants, water_depth, amplitude, omega, wavenumber, direction,
                           phase, build_up, jets)
    text = json.dumps(canonical(content), separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def environment_port_fingerprint(env, count: int | None = None, jets: int = 0) -> str:
    """:func:`port_fingerprint` of an Environment's first ``count`` components (and ``jets``
    jet slots)."""
    c, w = env.constants, env.waves
    k = len(w) if count is None else count
    return port_fingerprint((c.g, c.rho_water, c.rho_air, c.nu_water), env.water_depth,
                            w.amplitude[:k], w.omega[:k], w.wavenumber[:k], w.direction[:k],
                            w.phase[:k], env.build_up, (jets, SPREADING if jets else 0.0))


def point_flow(env, points, t: float, jets=None) -> np.ndarray:
    """What the environment sends for query points ``points`` (P, 3), m, at time ``t``, s:
    (P, 7) rows of current (3), wind (3), m/s, and the surface elevation above the point, m
    (the order of POINT_OUTPUTS); the current with the jets ``jets`` (J, SOURCE_WIDTH;
    level 4) superimposed."""
    points = np.asarray(points, float).reshape(-1, 3)
    out = np.empty((len(points), 7))
    out[:, 0:3] = env.current_velocity(points)
    if jets is not None and len(jets):
        out[:, 0:3] += sources_velocity(jets, points)
    out[:, 3:6] = env.wind_velocity(points, t)
    out[:, 6] = np.ravel(env.elevation(points[:, 0], points[:, 1], t))
    return out


class EnvironmentClock:
    """The time stepping of both environment slaves (FMI 2 and FMI 3): the outputs at the
    start after initialisation, then at the end of each communication step. The slave
    provides ``_evaluate(t)`` and sets ``time`` in its ``setup_experiment``."""

    time = 0.0

    def exit_initialization_mode(self):
        self._evaluate(self.time)

    def do_step(self, current_time, step_size):
        self.time = current_time + step_size
        self._evaluate(self.time)
        return True
