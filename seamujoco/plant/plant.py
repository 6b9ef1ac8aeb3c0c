"""The plant: the vessel in MuJoCo with its hull loads, alone or carrying the lifting
system; its step is the one of every plant (seamujoco.plant.core: mj_step1 -> added mass and
loads -> mj_step2 in compiled code, no Python callbacks). The controllers (DP, crane
operator) act on it from outside (seamujoco.control)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from seamujoco.conventions import pose_world_to_ned, rotation_to_roll_pitch_yaw
from seamujoco.environment import Environment
from seamujoco.errors import InputError
from seamujoco.hydro import rao
from seamujoco.hydro._hull_kernel import vessel_step_kernel
from seamujoco.hydro.hull_loads import SLOW_STAGE_TIME_CONSTANT, HullLoads
from seamujoco.model import lift
from seamujoco.model.vessel import VesselHandles, vessel_mjspec
from seamujoco.plant.added_mass import AddedMassInjector, RootBlocks
from seamujoco.plant.core import SteppedModel
from seamujoco.plant.lift_loads import LiftLoads

DECK_GAP = 0.01  # m: a payload starting on the deck rests on it within this


class Plant(SteppedModel):
    """The vessel on the shared sea, alone or carrying the lifting system.

    Parameters
    ----------
    vessel : VesselData with database
    env : the shared Environment
    dt : physics time step, s
    lift_params : seamujoco.model.lift.LiftParameters, to put the crane, wire, slings and
        payload on the vessel (its crane_base in the vessel frame). The vessel's mass stays
        the total displacement: the hull body carries the mass not in the lift, with its
        centre of gravity placed so that the whole keeps the vessel's centre of gravity.
    """

    def __init__(self, vessel, env: Environment, dt: float = 0.01,
                 integrator: str = "implicitfast", lift_params=None,
                 lift_coefficients=None, decorate=None) -> None:
        self.vessel = vessel
        self.env = env
        spec = vessel_mjspec(vessel, dt, env.constants.g, integrator)
        if lift_params is not None:
            lift.add_lift(spec, spec.body("vessel"), lift_params)
            lift.add_seabed(spec, env.water_depth)
        if decorate is not None:  # visual additions (the renderer's sea surface, sky)
            decorate(spec)
        try:
            self.model = spec.compile()
        except ValueError as exc:  # geometry MuJoCo refuses: the scenario's, not ours
            raise InputError("the scenario's model cannot be built: MuJoCo: "
                             + " ".join(str(exc).split())) from None
        self.data = mujoco.MjData(self.model)
        self.handles = VesselHandles.resolve(self.model, list(vessel.settings.named_points))
        self.lift = None
        if lift_params is not None:
            self._balance_masses(lift_params)
            lift.place_payload(self.model, self.data, lift_params)
            self.lift = LiftLoads(self.model, self.data, env, lift_params, lift_coefficients)
            self.lift.settle()
            self._float_on_the_lift()
            self._check_payload_clear(lift_params)
        self.added_mass = AddedMassInjector(self.model, self.handles.body,
                                            vessel.database.added_mass_inf)
        # the free joints whose blocks of M take added mass: the hull's, the payload's
        roots = [int(self.model.body_jntadr[self.handles.body])]
        if self.lift is not None:
            roots.append(int(self.model.body_jntadr[self.lift.handles.payload]))
        self.blocks = RootBlocks(self.model, self.data, roots)
        self.hull = HullLoads(vessel, env, dt)
        self.external = np.zeros(6)  # extra force and moment about O, world axes
        self.body_external = np.zeros(6)  # and in the vessel's axes (thrusters)
        self.slow_gain = dt / SLOW_STAGE_TIME_CONSTANT  # the seakeeping frame's filter, a step
        d, h, am = self.data, self.handles, self.added_mass
        self._qfrc = d.qfrc_applied[h.dof:h.dof + 6]  # the kernel writes the hull's forces here
        # views into MjData and the loads' arrays: the same objects every step
        self.step_arguments = (
            d.xpos[h.body], d.xmat[h.body], d.qvel[h.dof:h.dof + 6], d.M, am.index, am.rows,
            am.cols, am.added_mass, self.hull.slow_stage, self.hull.slow,
            *self.hull.kernel_arguments(),
            self.external, self.body_external, self._qfrc)
        self._prepare_stepping()
        mujoco.mj_forward(self.model, self.data)

    def _balance_masses(self, params) -> None:
        """Hull body mass = vessel mass - lift mass; its centre of gravity such that the whole
        (lift in its initial pose, payload hanging) has the vessel's centre of gravity."""
        m, d, h = self.model, self.data, self.handles
        lift.place_payload(m, d, params)
        others = [b for b in range(1, m.nbody) if b != h.body]
        masses = m.body_mass[others]
        rot = d.xmat[h.body].reshape(3, 3)
        local = (d.xipos[others] - d.xpos[h.body]) @ rot  # centres in the vessel frame
        hull_mass = self.vessel.mass - masses.sum()
        if hull_mass <= 0:
            raise InputError(f"payload.mass_kg: the lifting system ({masses.sum() / 1e3:.4g} t "
                             f"with crane, wire and payload) must weigh less than the vessel "
                             f"({self.vessel.mass / 1e3:.4g} t)")
        cog = (self.vessel.mass * self.vessel.centre_of_gravity - masses @ local) / hull_mass
        m.body_mass[h.body] = hull_mass
        m.body_ipos[h.body] = cog
        mujoco.mj_setConst(m, d)

    def _float_on_the_lift(self) -> None:
        """Heave, heel and trim the vessel to its static equilibrium under the lift's start:
        the hull's mass is balanced for the lift hanging dry (_balance_masses), so a payload
        starting in the water relieves the tip by its buoyancy R (with the hook's and the wet
        wire's). A hanging load acts at its point of suspension: C with the pendulum's share
        of the gravity stiffness, -sum m g z where its masses hang, made -T z_tip (T the tip's
        tension), solves C (dz, roll, pitch) = R (1, y_tip, -x_tip); the lift then hangs again
        from the moved tip, world-vertical."""
        m, d, h, loads = self.model, self.data, self.handles, self.lift
        lift_bodies = [*loads.handles.wire_ids, loads.handles.hook, loads.handles.payload]
        for _ in range(2):
            loads.apply(d.time, step=False)
            relief = float(d.xfrc_applied[lift_bodies, 2].sum())
            d.xfrc_applied[:] = 0.0
            if abs(relief) < 1e-9 * float(m.body_mass[lift_bodies].sum()):
                return
            g = -m.opt.gravity[2]
            rot = d.xmat[h.body].reshape(3, 3)
            tip = (d.site_xpos[loads.handles.tip_site] - d.xpos[h.body]) @ rot
            tension = lift.wire_tension(d, loads.handles)
            hanging = g * float(m.body_mass[lift_bodies] @ d.xipos[lift_bodies, 2])
            c = self.vessel.hydrostatics.stiffness[np.ix_([2, 3, 4], [2, 3, 4])].copy()
            suspended = hanging - tension * (tip[2] + d.xpos[h.body][2])
            c[1, 1] += suspended  # roll and pitch alike
            c[2, 2] += suspended
            target = np.linalg.solve(c, relief * np.array([1.0, tip[1], -tip[0]]))
            now = self.motions()[2:5]
            self.set_displacement(*(target - now))
            swing = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "wire_swing")
            if swing >= 0:  # the top link hangs world-vertical from the tilted boom
                parent = m.body_parentid[m.jnt_bodyid[swing]]
                q = np.zeros(4)
                mujoco.mju_mat2Quat(q, d.xmat[parent])
                mujoco.mju_negQuat(q, q)
                adr = m.jnt_qposadr[swing]
                d.qpos[adr:adr + 4] = q
                mujoco.mj_forward(m, d)
            loads.settle()

    def _slacken_deck_rigging(self) -> None:
        """A deck start on the vessel's steady motion: the hook hangs plumb from the tip,
        which the vessel's heel and trim move across the deck by their angle times the tip's
        height over it, and a sling would start stretched against the deck's contact (one
        of a 60 t anchor's at 224 kN, 18 m under the tip, at 0.1 deg of roll). The wire is
        paid out at the start by what keeps every sling lift.DECK_SLACK short of taut, as
        the rigging was set on the calm deck."""
        m, d, loads = self.model, self.data, self.lift
        handles, params = loads.handles, loads.parameters
        lengths = params.sling_lengths
        for _ in range(5):
            spans = d.ten_length[list(handles.slings)]
            excess = float(np.max(spans - (lengths - lift.DECK_SLACK)))
            if excess <= 1e-9:
                return
            # the hook lowered by the excess over the steepest sling's vertical share
            hook = d.site_xpos[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "hook_point")]
            corners = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"corner_{i}")
                       for i in range(len(lengths))]
            shares = (hook[2] - d.site_xpos[corners, 2]) / spans
            loads.set_length(loads.length + 1.05 * excess / float(shares.min()))
            loads.settle()

    def _check_payload_clear(self, params) -> None:
        """Refuse a start with the payload inside the hull (its geoms' boxes against the hull's box:
        a payload lowered into the deck by a short wire got a 54 MN kick and "completed") or
        below the seabed."""
        g = self.vessel.geometry
        d, h = self.data, self.handles
        rot = d.xmat[h.body].reshape(3, 3)
        world = payload_corners(self.model, d, self.lift.handles.payload)
        local = (world - d.xpos[h.body]) @ rot
        low, high = local.min(axis=0), local.max(axis=0)
        hull_low = np.array([-g.length / 2, -g.beam / 2, -g.draft])
        hull_high = np.array([g.length / 2, g.beam / 2, g.depth - g.draft])
        overlap = np.minimum(high, hull_high) - np.maximum(low, hull_low)
        if np.all(overlap > 1e-3):
            span = ", ".join(f"{axis} {lo:.2f} to {hi:.2f} m" for axis, lo, hi in
                             zip("xyz", low, high, strict=True))
            raise InputError(f"cable.length_m = {params.wire_length:g}: the payload starts "
                             f"inside the hull ({span} in the vessel frame, overlapping it by "
                             f"{overlap.min():.2f} m); slew the crane outboard or shorten "
                             "the wire")
        top = g.depth - g.draft
        if params.deck_origin is not None and low[2] > top + DECK_GAP:
            raise InputError(f"payload.deck_point: the payload would start {low[2] - top:.3f} m "
                             f"above the deck (z = {top:.4g} m in the vessel frame); put the "
                             "deck point on the deck")
        depth = self.env.water_depth
        if math.isfinite(depth) and world[:, 2].min() < -depth:
            raise InputError(f"cable.length_m = {params.wire_length:g}: the payload starts "
                             f"{-depth - world[:, 2].min():.2f} m below the seabed "
                             f"({depth:g} m)")

    # ---- state (from qpos / qvel: after mj_step2 the derived xpos, xmat are a step old) ----
    def rotation(self) -> np.ndarray:
        """Body-to-world rotation (3, 3) now."""
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, self.data.qpos[self.handles.qpos + 3:self.handles.qpos + 7])
        return rot.reshape(3, 3)

    def position(self) -> np.ndarray:
        """World position of O now."""
        return self.data.qpos[self.handles.qpos:self.handles.qpos + 3].copy()

    def velocity_world(self) -> np.ndarray:
        """Velocity of O and angular velocity, world axes (6,)."""
        v = self.data.qvel[self.handles.dof:self.handles.dof + 6]
        return np.concatenate([v[:3], self.rotation() @ v[3:]])

    def motions(self) -> np.ndarray:
        """(x, y, z, roll, pitch, yaw) of O: world position (m) and Euler angles (rad)."""
        return np.concatenate([self.position(), rotation_to_roll_pitch_yaw(self.rotation())])

    def pose_ned(self) -> np.ndarray:
        """(north, east, heading) of O: the NED pose the DP works in (m, m, rad); the yaw of
        rotation_to_roll_pitch_yaw, taken alone (the DP reads it every control step)."""
        q, at = self.data.qpos, self.handles.qpos
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, q[at + 3:at + 7])
        return pose_world_to_ned(float(q[at]), float(q[at + 1]), math.atan2(rot[3], rot[0]))

    def set_displacement(self, dz: float = 0.0, roll: float = 0.0, pitch: float = 0.0,
                         yaw: float = 0.0) -> None:
        """Start from an offset in heave (m), roll, pitch and yaw (rad), at rest."""
        d, h = self.data, self.handles
        d.qpos[h.qpos + 2] += dz
        q = np.zeros(4)
        mujoco.mju_euler2Quat(q, np.array([roll, pitch, yaw]), "xyz")
        base = d.qpos[h.qpos + 3:h.qpos + 7].copy()
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, base, q)
        d.qpos[h.qpos + 3:h.qpos + 7] = out
        d.qvel[:] = 0.0
        mujoco.mj_forward(self.model, d)

    def start_on_steady_state(self, extra_stiffness: np.ndarray | None = None) -> None:
        """Put the vessel on its linear steady-state response to the sea's components at
        t = 0 (seamujoco.hydro.rao.steady_state: motions, velocities and radiation states of
        this time-domain model's own frequency response), so that a run starts without the
        transient of a vessel at rest in a developed sea; the lift started on that motion
        (hang_lift_on_vessel). extra_stiffness (6, 6): springs the run adds (a soft
        mooring), which also hold the static offset of the waves' mean drift."""
        d, h = self.data, self.handles
        spec = self.vessel.settings
        heading = spec.initial_heading_rad
        x0, v0, states = rao.steady_state(self.vessel, self.env.waves, heading,
                                          spec.initial_position_m,
                                          self.hull.roll_damping_linear, self.hull.radiation,
                                          extra_stiffness, self.hull.mean_drift())
        c, s = math.cos(heading), math.sin(heading)
        d.qpos[h.qpos:h.qpos + 2] += [c * x0[0] - s * x0[1], s * x0[0] + c * x0[1]]
        self.set_displacement(dz=x0[2], roll=x0[3], pitch=x0[4], yaw=x0[5])
        # the free joint: linear velocity in world axes, angular in the body's
        d.qvel[h.dof:h.dof + 3] = [c * v0[0] - s * v0[1], s * v0[0] + c * v0[1], v0[2]]
        d.qvel[h.dof + 3:h.dof + 6] = v0[3:]
        self.hull.radiation_state[:] = states
        self.hang_lift_on_vessel(v0[3:])

    def hang_lift_on_vessel(self, hull_rate: np.ndarray) -> None:
        """The lift started on the vessel's present motion (its free joint's qpos and qvel
        set; hull_rate (3,) rad/s its angular velocity, body axes): the crane moves rigidly
        with the hull; the wire hangs plumb from the displaced tip and translates with it
        without turning with the hull (its top ball joint takes the hull's angular velocity
        back: a pendulum does not follow motions far above its own frequency); the lift
        settles on its loads and the payload gets the hook's velocity. A payload on the
        deck settles there with its rigging slack, moving with the deck."""
        m, d, h = self.model, self.data, self.handles
        on_deck = self.lift is not None and self.lift.parameters.deck_origin is not None
        if on_deck:  # the payload on the deck, its rigging slack over it: all move as one
            self.lift.settle()
            self._slacken_deck_rigging()
        elif self.lift is not None:
            # the wire hangs plumb from the displaced crane tip: its top ball joint turns it
            # back by the boom's orientation
            swing = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "wire_swing")
            top = int(m.jnt_bodyid[swing])
            boom = int(m.body_parentid[top])
            plumb = np.zeros(4)
            mujoco.mju_negQuat(plumb, d.xquat[boom])
            q = m.jnt_qposadr[swing]
            d.qpos[q:q + 4] = plumb
            self.lift.settle()
            world_rate = d.xmat[h.body].reshape(3, 3) @ hull_rate
            adr = m.jnt_dofadr[swing]
            d.qvel[adr:adr + 3] = -d.xmat[top].reshape(3, 3).T @ world_rate
            mujoco.mj_forward(m, d)
            velocity = np.zeros(6)
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, self.lift.handles.hook,
                                     velocity, 0)
            dof = self.lift.handles.payload_dof
            d.qvel[dof:dof + 3] = velocity[3:]
            bar = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "spreader")
            if bar >= 0:  # the spreader bar with the hook, as the payload
                adr = m.jnt_dofadr[m.body_jntadr[bar]]
                d.qvel[adr:adr + 3] = velocity[3:]
        if on_deck:  # the payload moving with the deck it rests on
            dof, payload = self.lift.handles.payload_dof, self.lift.handles.payload
            mujoco.mj_forward(m, d)
            omega = d.xmat[h.body].reshape(3, 3) @ d.qvel[h.dof + 3:h.dof + 6]
            d.qvel[dof:dof + 3] = d.qvel[h.dof:h.dof + 3] + np.cross(
                omega, d.xpos[payload] - d.xpos[h.body])
            d.qvel[dof + 3:dof + 6] = d.qvel[h.dof + 3:h.dof + 6]  # the same axes
        mujoco.mj_forward(m, d)

    def point_motions(self) -> dict[str, np.ndarray]:
        """World motions of the centre of gravity and each named point, after a step: for each
        name an array (12,) of position (m), velocity (m/s), acceleration (m/s^2) and the
        vessel's roll, pitch, yaw (rad)."""
        m, d, h = self.model, self.data, self.handles
        # after mj_step2 the positions and velocities are new but the derived quantities are
        # those of the step's start: bring them up to date (cacc from the step's qacc)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)
        mujoco.mj_rnePostConstraint(m, d)
        euler = rotation_to_roll_pitch_yaw(self.rotation())
        out = {}
        vel = np.zeros(6)
        acc = np.zeros(6)
        for name, site in h.sites.items():
            if name == "vessel_reference":
                continue
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, site, vel, 0)
            mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_SITE, site, acc, 0)
            out[name.removeprefix("vessel_")] = np.concatenate(
                [d.site_xpos[site], vel[3:], acc[3:], euler])
        return out

    # ---- stepping (advance, step, run: seamujoco.plant.core) -------------------------------
    def forward(self) -> None:
        """The state's forces and accelerations with every load on, without a step: what the
        first record shows. mj_forward alone leaves out the hull's loads, so that the vessel
        falls and the ropes read short of their static tension. The hull kernel is evaluated
        with its stateful parts (the seakeeping frame's stages, the radiation states) kept as
        they were."""
        m, d = self.model, self.data
        mujoco.mj_step1(m, d)
        self.blocks.save()
        self.hull.build_up.follow(d.time)
        stateful = (self.hull.slow_stage, self.hull.slow, self.hull.radiation_state)
        kept = [a.copy() for a in stateful]
        vessel_step_kernel(d.time, 0.0, *self.step_arguments)
        for target, value in zip(stateful, kept, strict=True):
            target[:] = value
        if self.lift is not None:
            self.lift.apply(d.time, self.payout_speed, step=False)
        self.blocks.refactor(m, d)
        mujoco.mj_fwdActuation(m, d)
        mujoco.mj_fwdAcceleration(m, d)
        mujoco.mj_fwdConstraint(m, d)
        mujoco.mj_sensorAcc(m, d)


_UNIT_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)


def geom_box_corners(model: mujoco.MjModel, geom: int) -> np.ndarray:
    """The corners (8, 3) of a geom's bounding box (geom_aabb: centre and half sizes) in the
    geom's own frame."""
    box = model.geom_aabb[geom]
    return np.ascontiguousarray(box[:3] + _UNIT_CORNERS * box[3:])


def geom_world_corners(model: mujoco.MjModel, data: mujoco.MjData, geom: int) -> np.ndarray:
    """Those corners (8, 3) in the world, where the data last placed the geom."""
    return data.geom_xpos[geom] + geom_box_corners(model, geom) @ data.geom_xmat[geom].reshape(
        3, 3).T


def payload_corners(model: mujoco.MjModel, data: mujoco.MjData, payload: int) -> np.ndarray:
    """The world corners (8 G, 3) of the bounding boxes of the payload's G geoms (the box, or
    each part)."""
    return np.vstack([geom_world_corners(model, data, geom)
                      for geom in np.flatnonzero(model.geom_bodyid == payload)])

