"""The lifting system on a fixed crane base, with the payload and wire loads from the shared
Environment (issue 4, in progress: the vessel joins it in the full model).

Per step: mj_step1 -> payload loads (buoyancy against the local surface plane, drag, wave
inertia, slamming; added mass into the mass matrix) and wire loads (buoyancy of the submerged
links, normal/tangential drag in water, wind drag in air) into xfrc_applied -> the wire's axial
damper -> mj_step2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from seamujoco.environment import Environment, SpecLevel
from seamujoco.hydro import payload as pl
from seamujoco.model import lift
from seamujoco.sim.added_mass import AddedMassInjector


def winch(model, data, handles, params, speed: float) -> None:
    """Pay out (speed > 0) or haul in the wire at ``speed`` m/s for one step."""
    if speed != 0.0:
        length = lift.wire_length(model, handles, params) + speed * model.opt.timestep
        lift.set_wire_length(model, data, handles, params, length)


@dataclass(frozen=True)
class PayloadCoefficients:
    """Drag per body axis, added mass, slamming (see seamujoco.hydro.payload); wire drag
    normal and tangential (Morison, on d and pi d per metre)."""

    drag: tuple = (1.05, 1.05, 1.05)
    added_mass: float = 0.68
    slamming: float = 5.0
    slam_depth_fraction: float = 0.1
    wire_drag_normal: float = 1.2
    wire_drag_tangential: float = 0.01
    wind_drag: float = 1.05


class LiftLoads:
    """The payload's and the wire's loads on a compiled model holding the lift (fixed base or
    on the vessel). ``apply(t)`` between mj_step1 and mj_step2 writes xfrc_applied and adds
    the payload's added mass into the mass matrix (the caller re-factorises it)."""

    name = "lifting equipment"
    level = SpecLevel.WAVES

    def __init__(self, model, data, env: Environment, params: lift.LiftParameters,
                 coefficients: PayloadCoefficients | None = None) -> None:
        self.model, self.data, self.env, self.p = model, data, env, params
        self.c = coefficients or PayloadCoefficients()
        self.declaration = env.declare(self.name, self.level)
        self.h = lift.resolve(model, params)
        self.added_mass = AddedMassInjector(model, self.h.payload, np.zeros((6, 6)))
        size = np.array(params.payload_size)
        self.size = size
        self.areas = np.array([size[1] * size[2], size[0] * size[2], size[0] * size[1]])
        self.last = {}

    def apply(self, t: float) -> None:
        self._payload_loads(t)
        self._wire_loads(t)
        self.added_mass.add(self.model, self.data, 0.0)

    def channels(self) -> dict[str, float]:
        """The lift's outputs after a step, names with units: tip tension, sling tensions,
        payload position / velocity / orientation (quaternion), depth of its centre below the
        surface, submerged fraction, buoyancy, wave, drag, added-mass and slamming forces
        (the loads of the step just taken), crane tip position."""
        m, d, h = self.model, self.data, self.h
        q = m.jnt_qposadr[m.body_jntadr[h.payload]]
        pos, quat = d.qpos[q:q + 3], d.qpos[q + 3:q + 7]
        vel = d.qvel[h.payload_dof:h.payload_dof + 3]
        acc = d.qacc[h.payload_dof:h.payload_dof + 3]
        last = self.last
        out = {"wire_tension_N": lift.wire_tension(d, h)}
        for i, adr in enumerate(h.sling_sensors):
            out[f"sling_{i + 1}_tension_N"] = float(d.sensordata[adr])
        for name, values in (("payload", pos), ("payload_v", vel)):
            unit = "m" if name == "payload" else "m_s"
            for axis, v in zip("xyz", values, strict=True):
                out[f"{name}_{axis}_{unit}"] = float(v)
        for k, v in zip(("qw", "qx", "qy", "qz"), quat, strict=True):
            out[f"payload_{k}"] = float(v)
        out["payload_depth_m"] = float(last.get("depth_m", 0.0))
        out["submerged_fraction"] = float(last.get("submerged_fraction", 0.0))
        out["buoyancy_N"] = float(last.get("buoyancy_N", 0.0))
        for name, key in (("wave_force", "wave_force_N"), ("drag_force", "drag_N")):
            vec = last.get(key, np.zeros(3))
            for axis, v in zip("xyz", vec, strict=True):
                out[f"{name}_{axis}_N"] = float(v)
        added = -last.get("added_mass_kg", 0.0) * acc
        for axis, v in zip("xyz", added, strict=True):
            out[f"added_mass_force_{axis}_N"] = float(v)
        out["slamming_force_N"] = float(last.get("slamming_N", 0.0))
        mujoco.mj_kinematics(m, d)  # the tip where it is now, not at the step's start
        for axis, v in zip("xyz", d.site_xpos[h.tip_site], strict=True):
            out[f"crane_tip_{axis}_m"] = float(v)
        return out

    def _surface(self, x: float, y: float, t: float) -> tuple[float, tuple[float, float]]:
        """Elevation and slopes of the surface at (x, y): central differences over 0.5 m."""
        e = 0.25
        xs = np.array([x, x + e, x - e, x, x])
        ys = np.array([y, y, y, y + e, y - e])
        z = self.env.elevation(xs, ys, t)
        return float(z[0]), ((z[1] - z[2]) / (2 * e), (z[3] - z[4]) / (2 * e))

    def _payload_loads(self, t: float) -> None:
        m, d, h, env = self.model, self.data, self.h, self.env
        rho, g = env.constants.rho_water, env.constants.g
        centre = d.xpos[h.payload].copy()
        rot = d.xmat[h.payload].reshape(3, 3).copy()
        zeta0, slope = self._surface(centre[0], centre[1], t)
        sub = pl.box_submergence(centre, rot, self.size, zeta0, slope)
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, h.payload, vel, 0)
        v_body = vel[3:]
        point = sub.centroid
        buoy, wave, slam = np.zeros(3), np.zeros(3), 0.0
        if sub.volume > 0.0:
            _, u_w, a_w, _ = env.wave_state(point[None], t)
            u = u_w[0] + env.current_velocity(point[None])[0]
            buoy = np.array([0.0, 0.0, rho * g * sub.volume])
            drag = pl.drag_force(rho, np.array(self.c.drag), self.areas, sub.fraction, u - v_body,
                                 rot)
            wave = pl.wave_inertia_force(rho, self.c.added_mass, sub.volume, a_w[0])
            slam = pl.slamming_force(rho, self.c.slamming, self.areas[2], u[2] - v_body[2],
                                     sub.lowest_depth, self.c.slam_depth_fraction * self.size[2])
        else:
            air = env.wind_velocity(centre[None], t)[0]
            drag = pl.drag_force(env.constants.rho_air, np.full(3, self.c.wind_drag), self.areas,
                                 1.0, air - v_body, rot)
        com = d.xipos[h.payload]
        d.xfrc_applied[h.payload, :3] = buoy + drag + wave + np.array([0.0, 0.0, slam])
        d.xfrc_applied[h.payload, 3:] = np.cross(point - com, buoy + wave)
        a = rho * self.c.added_mass * sub.volume
        self.added_mass.added_mass[:3, :3] = a * np.eye(3)
        self.last = {"submerged_volume_m3": sub.volume, "submerged_fraction": sub.fraction,
                     "buoyancy_N": buoy[2], "drag_N": drag, "wave_force_N": wave,
                     "slamming_N": slam, "added_mass_kg": a,
                     "depth_m": zeta0 - centre[2]}

    def _wire_loads(self, t: float) -> None:
        """Buoyancy of the submerged links and Morison drag (normal on d, tangential on pi d),
        in water with current + waves, in air with the wind; all links in one pass."""
        m, d, h, env = self.model, self.data, self.h, self.env
        rho, g, d_w = env.constants.rho_water, env.constants.g, self.p.wire_diameter
        seg = lift.wire_length(m, h, self.p) / self.p.segments
        bodies = list(h.wire_bodies)
        centres = d.xipos[bodies]
        axes = d.xmat[bodies][:, [2, 5, 8]]  # each link's z axis in world
        vel = np.empty((len(bodies), 3))
        v6 = np.zeros(6)
        for i, body in enumerate(bodies):
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, body, v6, 0)
            vel[i] = v6[3:]
        zeta, u_wave, _, _ = env.wave_state(centres, t)
        wet = centres[:, 2] < zeta
        fluid = np.where(wet[:, None], u_wave + env.current_velocity(centres),
                         env.wind_velocity(centres, t))
        u = fluid - vel
        ut = np.sum(u * axes, axis=1)[:, None] * axes
        un = u - ut
        density = np.where(wet, rho, env.constants.rho_air)[:, None]
        cn = np.where(wet, self.c.wire_drag_normal, self.c.wind_drag)[:, None]
        ct = np.where(wet, self.c.wire_drag_tangential, 0.0)[:, None]
        force = 0.5 * density * seg * (cn * d_w * np.linalg.norm(un, axis=1)[:, None] * un
                                       + ct * math.pi * d_w * np.linalg.norm(ut, axis=1)[:, None] * ut)
        force[:, 2] += np.where(wet, rho * g * math.pi * d_w**2 / 4 * seg, 0.0)
        d.xfrc_applied[bodies, :3] = force

class LiftSimulation:
    """The lift on a fixed crane base. Parameters: env (the shared Environment), params
    (LiftParameters), coefficients, dt, base (3,) world position of the crane base."""

    def __init__(self, env: Environment, params: lift.LiftParameters | None = None,
                 coefficients: PayloadCoefficients | None = None, dt: float = 0.005,
                 base=(0.0, 0.0, 2.0)) -> None:
        self.env = env
        self.p = params or lift.LiftParameters()
        spec = mujoco.MjSpec()
        spec.compiler.degree = False
        spec.option.timestep = dt
        spec.option.gravity = [0.0, 0.0, -env.constants.g]
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        lift.add_lift(spec, spec.worldbody.add_body(name="base", pos=list(base)), self.p)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        lift.place_payload(self.model, self.data, self.p)
        self.loads = LiftLoads(self.model, self.data, env, self.p, coefficients)
        self.h = self.loads.h
        self.payout_speed = 0.0

    @property
    def last(self) -> dict:
        return self.loads.last

    def step(self) -> None:
        m, d = self.model, self.data
        winch(m, d, self.h, self.p, self.payout_speed)
        mujoco.mj_step1(m, d)
        self.loads.apply(d.time)
        mujoco.mj_factorM(m, d)
        lift.apply_axial_damping(m, d, self.h, self.p, self.payout_speed)
        mujoco.mj_step2(m, d)

    def run(self, duration: float, record=None) -> None:
        for _ in range(round(duration / self.model.opt.timestep)):
            self.step()
            if record is not None:
                record(self)

    def wire_tension(self) -> float:
        return lift.wire_tension(self.data, self.h)

    def sling_tensions(self) -> np.ndarray:
        return self.data.sensordata[list(self.h.sling_sensors)].copy()
