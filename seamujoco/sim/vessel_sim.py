"""Stepping the vessel in MuJoCo with the hull loads: mj_step1 -> added mass and loads ->
mj_step2, no Python callbacks."""

from __future__ import annotations

import mujoco
import numpy as np

from seamujoco.environment import Environment
from seamujoco.hydro.hull_loads import HullLoads, rotation_to_roll_pitch_yaw
from seamujoco.model.vessel import VesselHandles, vessel_spec
from seamujoco.sim.added_mass import AddedMassInjector


class VesselSimulation:
    """The vessel alone on the shared sea (the full lift model builds on the same parts).

    Parameters
    ----------
    vessel : VesselData with database
    env : the shared Environment
    dt : physics time step, s
    """

    def __init__(self, vessel, env: Environment, dt: float = 0.01,
                 integrator: str = "implicitfast") -> None:
        self.vessel = vessel
        self.env = env
        self.model = vessel_spec(vessel, dt, env.constants.g, integrator).compile()
        self.data = mujoco.MjData(self.model)
        self.handles = VesselHandles.resolve(self.model, list(vessel.spec.named_points))
        self.added_mass = AddedMassInjector(self.model, self.handles.body,
                                            vessel.database.added_mass_inf)
        self.loads = HullLoads(vessel, env, dt)
        self.external = np.zeros(6)  # extra force and moment about O, world axes (crane, thrusters)
        self.last_tau = np.zeros(6)
        mujoco.mj_forward(self.model, self.data)

    # ---- state ---------------------------------------------------------------------------
    def rotation(self) -> np.ndarray:
        return self.data.xmat[self.handles.body].reshape(3, 3).copy()

    def position(self) -> np.ndarray:
        return self.data.xpos[self.handles.body].copy()

    def velocity_world(self) -> np.ndarray:
        """Velocity of O and angular velocity, world axes (6,)."""
        d, h = self.data, self.handles
        rot = d.xmat[h.body].reshape(3, 3)
        v = d.qvel[h.dof:h.dof + 6]
        return np.concatenate([v[:3], rot @ v[3:]])

    def motions(self) -> np.ndarray:
        """(x, y, z, roll, pitch, yaw) of O: world position (m) and Euler angles (rad)."""
        return np.concatenate([self.position(), rotation_to_roll_pitch_yaw(self.rotation())])

    def set_displacement(self, dz: float = 0.0, roll: float = 0.0, pitch: float = 0.0) -> None:
        """Start from an offset in heave (m), roll and pitch (rad), at rest."""
        d, h = self.data, self.handles
        d.qpos[h.qpos + 2] += dz
        q = np.zeros(4)
        mujoco.mju_euler2Quat(q, np.array([roll, pitch, 0.0]), "xyz")
        base = d.qpos[h.qpos + 3:h.qpos + 7].copy()
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, base, q)
        d.qpos[h.qpos + 3:h.qpos + 7] = out
        d.qvel[:] = 0.0
        mujoco.mj_forward(self.model, d)

    # ---- stepping ------------------------------------------------------------------------
    def step(self) -> None:
        m, d, h = self.model, self.data, self.handles
        mujoco.mj_step1(m, d)
        rot = d.xmat[h.body].reshape(3, 3)
        pos = d.xpos[h.body]
        axes = self.loads.update_frame(pos, rot)  # seakeeping axes -> world
        self.added_mass.apply(m, d, axes)
        v = d.qvel[h.dof:h.dof + 6]
        nu = np.concatenate([axes.T @ v[:3], axes.T @ (rot @ v[3:])])
        tau = self.loads.generalised_force(d.time, pos, rot, nu)
        force = axes @ tau[:3] + self.external[:3]
        moment = axes @ tau[3:] + self.external[3:]
        self.last_tau = np.concatenate([force, moment])
        # generalised force of the free joint: force in world axes, moment in body axes
        d.qfrc_applied[h.dof:h.dof + 3] = force
        d.qfrc_applied[h.dof + 3:h.dof + 6] = rot.T @ moment
        mujoco.mj_step2(m, d)

    def run(self, duration: float, record=None) -> None:
        """Step for ``duration`` seconds, calling ``record(self)`` after every step."""
        steps = int(round(duration / self.model.opt.timestep))
        for _ in range(steps):
            self.step()
            if record is not None:
                record(self)
