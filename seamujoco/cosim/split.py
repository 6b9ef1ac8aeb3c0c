"""The monolithic model split at the crane base, as in the paper's Fig. 3: the vessel alone
(its hull carrying the mass that is not in the lift, exactly as in ``seamujoco run``) and
the lifting equipment on a vessel body that follows a received motion. Both are built by
the same builders as ``seamujoco run`` (Plant, the lift model, LiftOperator).
"""

from __future__ import annotations

import mujoco
import numpy as np

from seamujoco.control.dp_loop import DPSimulation
from seamujoco.control.operator import LiftOperator
from seamujoco.cosim.ports import LIFT_OUTPUT_NAMES as OUTPUTS
from seamujoco.cosim.ports import cross
from seamujoco.model import lift
from seamujoco.plant import _step_kernel
from seamujoco.plant.from_scenario import build_plant, dp_for, vessel_for
from seamujoco.plant.plant import Plant

# the lift model's vessel body tracks the received motion at this natural frequency (rad/s),
# critically damped, on top of the feed-forward of the received acceleration
_TRACKING = 30.0


def advance_hooked(sim: Plant, hook, k: int, count: int) -> int:
    """``count`` physics steps of ``sim`` from its step ``k``, with a step hook (the DP or
    the lift's operator: before_steps, steps_free, after_steps, as the run's loop calls
    them) acting before the steps where it must, the steps between in one kernel call (the
    same outputs to the bit as one at a time). Returns the step after them; ValueError
    where a step cannot be taken (a state no longer finite)."""
    end = k + count
    while k < end:
        hook.before_steps(k)
        ran, why, _ = sim.advance(int(min(end - k, hook.steps_free(k))))
        taken = ran + (why == _step_kernel.AT_REST)
        if taken == 0:
            raise ValueError(f"the state is no longer finite at t = {sim.data.time:g} s"
                             if why == _step_kernel.NON_FINITE else
                             "the winch stopped at a limit its operator had let pass")
        k += taken
        hook.after_steps(k, taken)
    return k


def vessel_alone(sc, env) -> tuple[Plant, DPSimulation]:
    """The hull without the lift, with the mass and centre of gravity the hull body has in
    the monolithic model (the lift's weight and inertia arrive as the crane-base load), and
    its DP."""
    whole = build_plant(sc, env)
    hull = Plant(vessel_for(sc, env), env, sc.solver.timestep_s, sc.solver.integrator)
    b, wb = hull.handles.body, whole.handles.body
    hull.model.body_mass[b] = whole.model.body_mass[wb]
    hull.model.body_ipos[b] = whole.model.body_ipos[wb]
    mujoco.mj_setConst(hull.model, hull.data)
    mujoco.mj_forward(hull.model, hull.data)
    if sc.starts_on_steady_state():
        hull.start_on_steady_state()
    return hull, dp_for(sc, hull)


class DrivenLift:
    """The lifting equipment of ``seamujoco run`` on a vessel body that follows a motion
    received at communication points: (x, y, z, qw, qx, qy, qz, u, v, w, p, q, r, ax, ay, az,
    alpha_x, alpha_y, alpha_z) of O, world axes. Between them the motion is extrapolated
    with the received acceleration, and generalised forces on the body's free joint
    (M_vv qacc_ref + bias, with a stiff critically damped correction) make it follow, so
    the crane and wire see a smooth base motion, never velocity jumps. (A body made 1e6
    times heavier instead left the mass matrix so ill-conditioned that the wire bounced.)"""

    def __init__(self, sc, env) -> None:
        self.sim = sim = build_plant(sc, env)
        self.lift = sim.lift
        self.operator = LiftOperator(sc, sim)
        m, d, h = sim.model, sim.data, sim.handles
        self.children = [b for b in range(m.nbody) if m.body_parentid[b] == h.body and b != h.body]
        self._base = h.sites[sc.crane.base_point]
        self._outputs = np.zeros(len(OUTPUTS))
        # the state as built, which each start on a motion begins from: a lift placed on
        # one motion and then another before its first step (a master's initialisation
        # iterations) starts as one placed on the last alone, to the bit
        self._built = np.empty(mujoco.mj_stateSize(m, mujoco.mjtState.mjSTATE_INTEGRATION))
        mujoco.mj_getState(m, d, self._built, mujoco.mjtState.mjSTATE_INTEGRATION)
        # the plant's step without the hull's loads (the vessel model has them), with the
        # tracking forces on the vessel's free joint (the first of the plant's RootBlocks)
        self._motion, self._start = np.zeros(19), np.zeros(1)
        self._motion[3] = 1.0
        sim.hull_stage = None
        sim.drive = _step_kernel.Drive(h.qpos, h.dof, self._motion, self._start,
                                       (_TRACKING**2, 2.0 * _TRACKING), d.qpos, d.qvel,
                                       np.zeros(6), sim.blocks.addresses[0], d.M, d.qfrc_bias,
                                       d.qfrc_applied)

    def _receive(self, motion: np.ndarray) -> None:
        """The motion received now, its quaternion made of unit norm."""
        norm = float(np.linalg.norm(motion[3:7]))
        if not norm > 0.0:
            raise ValueError("the received vessel orientation is not a quaternion (all zero)")
        self._motion[:] = motion
        self._motion[3:7] /= norm
        self._start[0] = self.sim.data.time

    def follow(self, motion: np.ndarray) -> None:
        """Start on the motion: the vessel body put on it, the lift hung from it as a run
        starts on a moving vessel (Plant.hang_lift_on_vessel: the wire plumb from the
        displaced tip, settled, the payload with the hook's velocity), so that the first
        steps see no jump of the crane under a payload at rest."""
        m, d, h = self.sim.model, self.sim.data, self.sim.handles
        mujoco.mj_setState(m, d, self._built, mujoco.mjtState.mjSTATE_INTEGRATION)
        self._receive(motion)
        mo = self._motion
        d.qpos[h.qpos:h.qpos + 7] = mo[:7]
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, mo[3:7])
        hull_rate = rot.reshape(3, 3).T @ mo[10:13]
        d.qvel[h.dof:h.dof + 3], d.qvel[h.dof + 3:h.dof + 6] = mo[7:10], hull_rate
        mujoco.mj_forward(m, d)
        self.sim.hang_lift_on_vessel(hull_rate)
        self.lift.apply(d.time, step=False)
        mujoco.mj_rnePostConstraint(m, d)  # the static crane load, for the first exchange

    def advance(self, motion: np.ndarray, step: float) -> None:
        """Step the lift over one communication step with the motion received at its start
        (the kernel extrapolates it at each physics step: _step_kernel.drive_reference_
        kernel), as many steps in one call as the operator lets run free."""
        m, d = self.sim.model, self.sim.data
        self._receive(motion)
        advance_hooked(self.sim, self.operator, 0, round(step / m.opt.timestep))
        mujoco.mj_rnePostConstraint(m, d)

    def crane_load(self) -> np.ndarray:
        """Force (3,) N and moment (3,) N m about the crane base, world axes, of the lifting
        equipment on the vessel: minus the interaction force of the vessel on its children
        (cfrc_int: [torque, force] about the tree's subtree centre of mass)."""
        m, d, h = self.sim.model, self.sim.data, self.sim.handles
        torque, force = np.zeros(3), np.zeros(3)
        for b in self.children:
            torque += d.cfrc_int[b, :3]
            force += d.cfrc_int[b, 3:]
        centre = d.subtree_com[m.body_rootid[h.body]]
        base = d.site_xpos[self._base]
        moment = torque + cross(centre - base, force)
        return -np.concatenate([force, moment])

    def outputs(self) -> np.ndarray:
        """The lift's outputs after a step, in the order of ``OUTPUTS`` (the same numbers as
        the run's channels of those names, read straight from the arrays: building the
        channels' table cost a sixth of the lift's step)."""
        m, d, h = self.sim.model, self.sim.data, self.lift.handles
        o = self.lift.outputs[0]
        q = m.jnt_qposadr[m.body_jntadr[h.payload]]
        mujoco.mj_kinematics(m, d)  # the tip where it is now, not at the step's start
        values = self._outputs
        values[0] = lift.wire_tension(d, h)
        values[1:4] = d.qpos[q:q + 3]
        values[4:7] = d.qvel[h.payload_dof:h.payload_dof + 3]
        values[7:14] = (o["depth_m"], o["submerged_fraction"], o["buoyancy_N"], o["wave_x_N"],
                        o["wave_y_N"], o["wave_z_N"], o["slamming_N"])
        values[14:17] = d.site_xpos[h.tip_site]
        values[17] = self.lift.length
        return values
