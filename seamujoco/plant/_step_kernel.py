"""The step, written once: ``advance_kernel`` takes up to n physics steps of any plant in one
compiled call (its stages, in order, in its docstring; seamujoco.plant.core calls it), with
MuJoCo's own C functions called by address; the extremes a run watches after each step; a
record's row; the clearance test that tells a run when the payload could touch something.

From one controller's instant to the next nothing but the state changes: the DP's command,
the winch's speed and the schedule are fixed, so the steps between run in one call. Where a
controller acts at every step (an event pending, the winch or the servos changing speed,
active heave compensation) or MuJoCo's contacts must be read after each step, the run calls
it with n = 1: the same kernel, so the outputs are the same to the bit either way.

MuJoCo's ``mj_step1``, ``mj_factorM``, ``mj_step2``, ``mj_kinematics`` and
``mj_projectConstraint`` are called through their addresses in the library the ``mujoco``
package loaded, passed as integers, so that the compiled code is cached on disk like every
other kernel (an address baked in would change with each process). The stages' arrays come
in named tuples (Thrusters, Winch, Hull, Lift, Drive, Blocks, Watch): a kernel reads
``winch.speed``, not the seventh item of a tuple.
"""

from __future__ import annotations

import ctypes
import glob
import math
import os
from functools import lru_cache
from typing import NamedTuple

import mujoco
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from seamujoco._compiled import cached_njit, wrap_pi
from seamujoco.hydro._hull_kernel import vessel_step_kernel
from seamujoco.hydro._lift_kernel import lift_loads_kernel
from seamujoco.model._winch_kernel import (
    compensator_kernel,
    winch_kernel,
    winch_stops,
    wire_tension_kernel,
)
from seamujoco.plant.added_mass import refactor_blocks, save_blocks
from seamujoco.plant.thrusters import thruster_step_kernel

SNAP_WINDOW = 1.0  # s after a slack wire or sling tightens in which its peak is a snap load

# the run's extremes, one float array (see extremes_kernel): after TAUT the taut flags
# (the wire, up to MAX_SLINGS slings), then the payload's vertical speed after the last step
# and the one before (its landing speed where the last step made a contact)
MAX_SLINGS = 16
(WIRE_MIN, WIRE_MAX, SLING_MIN, SLING_MAX, SLAM, EXIT, SLACK_EVENTS, SPLASH_TIME, SNAP,
 SNAP_UNTIL, TAUT_KNOWN, TAUT) = range(12)
LAST_VZ = TAUT + 1 + MAX_SLINGS
PREVIOUS_VZ = LAST_VZ + 1
EXTREMES_SIZE = PREVIOUS_VZ + 1


def new_extremes() -> np.ndarray:
    state = np.zeros(EXTREMES_SIZE)
    state[[WIRE_MIN, SLING_MIN]] = math.inf
    state[[WIRE_MAX, SLING_MAX, SNAP_UNTIL]] = -math.inf
    return state


@cached_njit(refcounts=False)
def extremes_kernel(state, tension, slings, slam, leave, fraction, dt, t):
    """After a step at time t (s): the wire's tension (N), the slings' (N, (n,)), the
    payload's slamming and exit forces (N) and its submerged fraction, into ``state``
    (new_extremes):
    the extremes of the tensions, slamming and exit; slack events (a sling going slack); the
    time in the splash zone; the snap load, the largest wire or sling tension in the
    SNAP_WINDOW seconds after any of them tightens again from slack."""
    if tension < state[WIRE_MIN]:
        state[WIRE_MIN] = tension
    if tension > state[WIRE_MAX]:
        state[WIRE_MAX] = tension
    lo, hi = slings[0], slings[0]
    for i in range(1, slings.shape[0]):
        lo = min(lo, slings[i])
        hi = max(hi, slings[i])
    if lo < state[SLING_MIN]:
        state[SLING_MIN] = lo
    if hi > state[SLING_MAX]:
        state[SLING_MAX] = hi
    if state[TAUT_KNOWN] != 0.0:
        tightened = False
        for i in range(slings.shape[0] + 1):
            was = state[TAUT + i] != 0.0
            now = (tension if i == 0 else slings[i - 1]) > 0.0
            if i > 0 and was and not now:
                state[SLACK_EVENTS] += 1.0
            if now and not was:
                tightened = True
        if tightened:
            state[SNAP_UNTIL] = t + SNAP_WINDOW
    for i in range(slings.shape[0] + 1):
        state[TAUT + i] = 1.0 if (tension if i == 0 else slings[i - 1]) > 0.0 else 0.0
    state[TAUT_KNOWN] = 1.0
    if t <= state[SNAP_UNTIL]:
        state[SNAP] = max(state[SNAP], tension, hi)
    if slam > state[SLAM]:
        state[SLAM] = slam
    if leave < state[EXIT]:
        state[EXIT] = leave
    if 0.0 < fraction < 1.0:
        state[SPLASH_TIME] += dt


@cached_njit(refcounts=False)
def clear_kernel(geom_xpos, geom_xmat, geom_aabb, box, corners, colliders, clearance):
    """Whether the box geom ``box`` (its corners (8, 3) in its own frame) lies at least
    ``clearance`` (m) from each geom of ``colliders`` along one of that geom's axes: a
    separating axis of the geom's bounding box (geom_aabb: centre offset and half sizes in
    its frame) and the corners, a sufficient test of no contact."""
    rot_b = geom_xmat[box]
    for n in range(colliders.shape[0]):
        g = colliders[n]
        rot = geom_xmat[g]
        lo0 = lo1 = lo2 = math.inf
        hi0 = hi1 = hi2 = -math.inf
        for c in range(8):
            x, y, z = corners[c, 0], corners[c, 1], corners[c, 2]
            # the corner in the world, then in the geom's frame less its box centre
            wx = geom_xpos[box, 0] + rot_b[0] * x + rot_b[1] * y + rot_b[2] * z - geom_xpos[g, 0]
            wy = geom_xpos[box, 1] + rot_b[3] * x + rot_b[4] * y + rot_b[5] * z - geom_xpos[g, 1]
            wz = geom_xpos[box, 2] + rot_b[6] * x + rot_b[7] * y + rot_b[8] * z - geom_xpos[g, 2]
            l0 = rot[0] * wx + rot[3] * wy + rot[6] * wz - geom_aabb[g, 0]
            l1 = rot[1] * wx + rot[4] * wy + rot[7] * wz - geom_aabb[g, 1]
            l2 = rot[2] * wx + rot[5] * wy + rot[8] * wz - geom_aabb[g, 2]
            lo0, lo1, lo2 = min(lo0, l0), min(lo1, l1), min(lo2, l2)
            hi0, hi1, hi2 = max(hi0, l0), max(hi1, l1), max(hi2, l2)
        gap = max(lo0 - geom_aabb[g, 3], -geom_aabb[g, 3] - hi0,
                  lo1 - geom_aabb[g, 4], -geom_aabb[g, 4] - hi1,
                  lo2 - geom_aabb[g, 5], -geom_aabb[g, 5] - hi2)
        if not gap >= clearance:  # also NaN
            return False
    return True


@intrinsic
def _call(typingctx, function, model, data):
    """void function(const mjModel*, mjData*), the three given as integer addresses."""
    signature = types.void(types.int64, types.int64, types.int64)

    def codegen(context, builder, sig, args):
        address, m, d = args
        pointer = ir.IntType(8).as_pointer()
        kind = ir.FunctionType(ir.VoidType(), [pointer, pointer])
        target = builder.inttoptr(address, kind.as_pointer())
        builder.call(target, [builder.inttoptr(m, pointer), builder.inttoptr(d, pointer)])
        return context.get_dummy_value()

    return signature, codegen


@lru_cache(maxsize=1)
def mujoco_functions() -> tuple[int, int, int, int, int]:
    """The addresses of mj_step1, mj_factorM, mj_step2, mj_kinematics and
    mj_projectConstraint in the library ``mujoco`` loaded."""
    folder = os.path.dirname(mujoco.__file__)
    library = ctypes.CDLL(sorted(glob.glob(os.path.join(folder, "libmujoco*")))[0])
    return tuple(ctypes.cast(getattr(library, name), ctypes.c_void_p).value
                 for name in ("mj_step1", "mj_factorM", "mj_step2", "mj_kinematics",
                              "mj_projectConstraint"))


# a record's row (record_kernel), table by table in their columns' order
RECORD_COLUMNS = {
    "vessel": ("cog_x_m", "cog_y_m", "cog_z_m", "roll_deg", "pitch_deg", "yaw_deg", "north_m",
               "east_m", "heading_deg"),
    "crane": ("slew_deg", "luff_deg", "crane_tip_x_m", "crane_tip_y_m", "crane_tip_z_m",
              "wire_length_m", "winch_speed_m_s", "winch_command_m_s", "hook_z_m",
              "hook_heave_m", "wire_tension_N"),  # then compensator_stroke_m where there is one
    "payload": ("sling_1_tension_N", "sling_2_tension_N", "sling_3_tension_N",
                "sling_4_tension_N", "payload_x_m", "payload_y_m", "payload_z_m",
                "payload_vx_m_s", "payload_vy_m_s", "payload_vz_m_s", "payload_qw", "payload_qx",
                "payload_qy", "payload_qz", "payload_depth_m", "submerged_fraction",
                "buoyancy_N", "wave_force_x_N", "wave_force_y_N", "wave_force_z_N",
                "drag_force_x_N", "drag_force_y_N", "drag_force_z_N", "added_mass_force_x_N",
                "added_mass_force_y_N", "added_mass_force_z_N", "slamming_force_N",
                "exit_force_N", "contact_force_N"),
}
STROKE_COLUMN = "compensator_stroke_m"
KNUCKLE_COLUMN = "knuckle_deg"  # a knuckle-boom crane's, after the stroke
INTERIOR_COLUMNS = ("interior_level_m", "interior_flow_m3_s")  # a payload's open cylinders
# record_kernel's addresses (at) and values
(COG_SITE, VESSEL_QPOS, SLEW_QPOS, LUFF_QPOS, TIP_SITE, HOOK_BODY, WIRE_SENSOR, TOP_DOF,
 PAYLOAD_QPOS, PAYLOAD_DOF, STROKE_QPOS, INTERIOR, KNUCKLE_QPOS, SLING_COUNT,
 SLING_SENSOR) = range(15)
RECORD_ADDRESSES = SLING_SENSOR + MAX_SLINGS + 2  # and a spreader bar's two upper slings
(WIRE_LENGTH, PAYOUT_SPEED, WINCH_COMMAND, REFERENCE_TRAVEL, HOOK_START_Z, TOP_WEIGHT,
 CONTACT_FORCE) = range(7)
_DEGREES = 180.0 / math.pi  # math.degrees' factor


@cached_njit(refcounts=False)
def record_kernel(kinematics, model, data, row, qpos, qvel, qacc, sensordata, qfrc_applied,
                  site_xpos, xpos, lift_out, lift_at, at, values, added, tuggers):
    """A record's row after a step (RECORD_COLUMNS: the vessel's, the crane's and the
    payload's channels) into row, as seamujoco.runs.outputs.Recorder defines them: the sites
    brought to the step's end first (mj_kinematics, at address ``kinematics``; after
    mj_step2 the derived positions are the step's start). at: RECORD_ADDRESSES addresses
    (sites, qpos / dof / sensor addresses, body ids; STROKE_QPOS -1: no compensator;
    INTERIOR 1: the interior columns; KNUCKLE_QPOS -1: no knuckle; SLING_COUNT the slings,
    their sensors from SLING_SENSOR); values: the wire length, payout speed, winch command,
    reference travel and hook start height (m, m/s), the top links' weight and the payload's
    contact force (N); lift_at (14,) the lift kernel's outputs in the payload's columns:
    depth, fraction, buoyancy, wave and drag xyz, added mass (kg), slamming, exit, interior
    level and flow; added (6, 6) the payload's added mass in its joint's axes (the
    added-mass force -A qacc); tuggers (n,) the tugger lines' tensions."""
    _call(kinematics, model, data)
    q = at[VESSEL_QPOS]
    w, x, y, z = qpos[q + 3], qpos[q + 4], qpos[q + 5], qpos[q + 6]
    # R = Rz(yaw) Ry(pitch) Rx(roll) from the unit quaternion (w, x, y, z)
    r00 = w * w + x * x - y * y - z * z
    r10 = 2.0 * (x * y + w * z)
    r20 = 2.0 * (x * z - w * y)
    r21 = 2.0 * (y * z + w * x)
    r22 = w * w - x * x - y * y + z * z
    pitch = -math.asin(max(-1.0, min(1.0, r20)))
    roll = math.atan2(r21, r22)
    yaw = math.atan2(r10, r00)
    c = at[COG_SITE]
    row[0], row[1], row[2] = site_xpos[c, 0], site_xpos[c, 1], site_xpos[c, 2]
    row[3], row[4], row[5] = roll * _DEGREES, pitch * _DEGREES, yaw * _DEGREES
    row[6], row[7] = qpos[q], -qpos[q + 1]  # north, east
    row[8] = wrap_pi(-yaw) * _DEGREES
    # the crane
    tip, hook = at[TIP_SITE], at[HOOK_BODY]
    tension = wire_tension_kernel(sensordata, at[WIRE_SENSOR], qfrc_applied, at[TOP_DOF],
                                  values[TOP_WEIGHT])
    row[9], row[10] = qpos[at[SLEW_QPOS]] * _DEGREES, qpos[at[LUFF_QPOS]] * _DEGREES
    row[11], row[12], row[13] = site_xpos[tip, 0], site_xpos[tip, 1], site_xpos[tip, 2]
    row[14], row[15], row[16] = values[WIRE_LENGTH], values[PAYOUT_SPEED], values[WINCH_COMMAND]
    row[17] = xpos[hook, 2]
    row[18] = xpos[hook, 2] - values[HOOK_START_Z] + values[REFERENCE_TRAVEL]
    row[19] = tension
    n = 20
    if at[STROKE_QPOS] >= 0:
        row[n] = qpos[at[STROKE_QPOS]]
        n += 1
    if at[KNUCKLE_QPOS] >= 0:
        row[n] = qpos[at[KNUCKLE_QPOS]] * _DEGREES
        n += 1
    # the payload
    for i in range(at[SLING_COUNT]):
        row[n + i] = sensordata[at[SLING_SENSOR + i]]
    n += at[SLING_COUNT]
    p, v = at[PAYLOAD_QPOS], at[PAYLOAD_DOF]
    for i in range(3):
        row[n + i] = qpos[p + i]
        row[n + 3 + i] = qvel[v + i]
    for i in range(4):
        row[n + 6 + i] = qpos[p + 3 + i]
    n += 10
    for i in range(9):  # depth, fraction, buoyancy, wave and drag forces
        row[n + i] = lift_out[lift_at[i]]
    n += 9
    for i in range(3):
        total = 0.0
        for k in range(6):
            total += added[i, k] * qacc[v + k]
        row[n + i] = -total
    n += 3
    row[n], row[n + 1] = lift_out[lift_at[10]], lift_out[lift_at[11]]
    row[n + 2] = values[CONTACT_FORCE]
    n += 3
    if at[INTERIOR] > 0:
        row[n], row[n + 1] = lift_out[lift_at[12]], lift_out[lift_at[13]]
        n += 2
    for i in range(tuggers.shape[0]):
        row[n + i] = tuggers[i]


# why advance_kernel stopped before its n steps
DONE, HEADING, WINCH_LIMIT, NON_FINITE, AT_REST, PREPARED = range(6)


class Thrusters(NamedTuple):
    """The thrusters' lag (thruster_step_kernel): delivered and commanded force per
    component (N), exp(-dt / T) per component, the load per newton (n, 6), and the delivered
    load on the hull (6,) in the vessel's axes (Plant.body_external), all updated in place."""

    force: np.ndarray
    command: np.ndarray
    decay: np.ndarray
    load: np.ndarray
    body_external: np.ndarray


class Winch(NamedTuple):
    """The winch over the steps: its speed (m/s, > 0 paying out), the unstretched length
    (1,) m it moves, the wire's rigid links, the lengths it stops before passing (m) and
    winch_kernel's arguments after the length (LiftLoads.winch_arguments)."""

    speed: float
    length: np.ndarray
    links: int
    longest: float
    shortest: float
    arguments: tuple


class Hull(NamedTuple):
    """The hull's loads (vessel_step_kernel): the seakeeping frame (slow (3,), its heading
    slow[2]); the heading (1,) the excitation was last looked up at and the turn that needs
    a new look-up (rad, HullLoads.follow_heading, Python); the frame's filter gain a step;
    the kernel's arguments after t and the gain (Plant.step_arguments)."""

    slow: np.ndarray
    excitation_heading: np.ndarray
    heading_step: float
    gain: float
    arguments: tuple


class Lift(NamedTuple):
    """The payload's and the wire's loads (lift_loads_kernel): its LIFT_PARAMETERS record,
    the last step's payout speed (1,) m/s (its rate is the winch's acceleration) and the
    kernel's arguments after t (LiftLoads.kernel_arguments)."""

    record: np.ndarray
    last_payout: np.ndarray
    arguments: tuple


class Drive(NamedTuple):
    """A vessel body made to follow a motion (seamujoco.cosim.split.DrivenLift): its free
    joint's first qpos address and dof, the motion (19,) received at the communication point
    (x, y, z, qw, qx, qy, qz, u, v, w, p, q, r, ax, ay, az, alpha_x, alpha_y, alpha_z of O,
    world axes, the quaternion of unit norm), that point's time (1,) s, the tracking gains
    (kp 1/s2, kv 1/s), MjData's qpos and qvel, the acceleration (6,) it is to have in this
    step (written by drive_reference_kernel), the addresses (6, 6) of its block of M (lower
    triangle, RootBlocks.addresses) and MjData's M, qfrc_bias and qfrc_applied:
    qfrc_applied = M_block qacc + qfrc_bias over its six dofs."""

    qpos_address: int
    dof: int
    motion: np.ndarray
    start: np.ndarray
    gains: tuple[float, float]
    qpos: np.ndarray
    qvel: np.ndarray
    qacc: np.ndarray
    addresses: np.ndarray
    mass_matrix: np.ndarray
    qfrc_bias: np.ndarray
    qfrc_applied: np.ndarray


class Blocks(NamedTuple):
    """The factor of M after the added mass (RootBlocks): exact, then RootBlocks.arguments."""

    exact: bool
    mass_matrix: np.ndarray
    addresses: np.ndarray
    saved: np.ndarray
    factor: np.ndarray
    diagonal_inverse: np.ndarray
    dofs: np.ndarray
    work: np.ndarray


class Watch(NamedTuple):
    """What a run watches after each step from the statistics' start (extremes_kernel):
    the extremes' state (new_extremes), MjData's sensordata and qfrc_applied, the wire's
    sensor, the slings' (n,) and their tensions' work (n,), the top slide's dof, the top
    links' weight (1,), the lift's LIFT_OUTPUTS record and the payload's vertical dof."""

    statistics_from: float
    state: np.ndarray
    sensordata: np.ndarray
    qfrc_applied: np.ndarray
    wire_sensor: int
    sling_sensors: np.ndarray
    slings: np.ndarray
    top_dof: int
    top_weight: np.ndarray
    outputs: np.ndarray
    vz_dof: int


@cached_njit(refcounts=False)
def watch_kernel(watch, qvel, dt, t):
    """After a step that ended at time t (s), from the statistics' start: the extremes
    (extremes_kernel) of the tensions, the slamming and exit forces, and the payload's
    vertical speed (LAST_VZ, the one before it PREVIOUS_VZ)."""
    if t < watch.statistics_from:
        return
    out = watch.outputs[0]
    s = watch.sensordata
    tension = wire_tension_kernel(s, watch.wire_sensor, watch.qfrc_applied, watch.top_dof,
                                  watch.top_weight[0])
    slings = watch.slings
    for i in range(slings.shape[0]):
        slings[i] = s[watch.sling_sensors[i]]
    extremes_kernel(watch.state, tension, slings, out.slamming_N, out.exit_N,
                    out.submerged_fraction, dt, t)
    watch.state[PREVIOUS_VZ] = watch.state[LAST_VZ]
    watch.state[LAST_VZ] = qvel[watch.vz_dof]


@cached_njit(refcounts=False)
def lift_stage_kernel(t, dt, speed, lift, compensator):
    """The lift's stage of a step at time t (s), after mj_step1: the winch's payout speed
    (m/s) and its rate of change since the last step, the payload's and the wire's loads and
    added mass (lift_loads_kernel), then a passive compensator's gas spring (None: none).
    The step (advance_kernel) and LiftLoads.apply (the loads without a step) both call it."""
    p = lift.record[0]
    p.payout_speed = speed
    p.payout_rate = (speed - lift.last_payout[0]) / dt
    lift.last_payout[0] = speed
    lift_loads_kernel(t, *lift.arguments)
    if compensator is not None:
        compensator_kernel(compensator)


@cached_njit(refcounts=False)
def _quat_multiply(a0, a1, a2, a3, b0, b1, b2, b3):
    """The Hamilton product a b of quaternions (w, x, y, z)."""
    return (a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3, a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1, a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0)


@cached_njit(refcounts=False)
def _to_body(q0, q1, q2, q3, x, y, z):
    """R(q)^T v: a world vector in the frame of the unit quaternion q (w, x, y, z)."""
    return ((q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * x + 2.0 * (q1 * q2 + q0 * q3) * y
            + 2.0 * (q1 * q3 - q0 * q2) * z,
            2.0 * (q1 * q2 - q0 * q3) * x + (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * y
            + 2.0 * (q2 * q3 + q0 * q1) * z,
            2.0 * (q1 * q3 + q0 * q2) * x + 2.0 * (q2 * q3 - q0 * q1) * y
            + (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * z)


@cached_njit(refcounts=False)
def drive_reference_kernel(drive, t):
    """The driven body's acceleration in the step from t (s): the received motion
    extrapolated tau = t - start seconds with its own accelerations,

        x = x0 + v0 tau + a0 tau^2 / 2,   v = v0 + a0 tau,
        q = q0 exp(R0^T (w0 tau + alpha0 tau^2 / 2) / 2)   (turned in its own frame),
        omega_body = R^T (w0 + alpha0 tau),   alpha_body = R^T alpha0,

    plus a critically damped correction of the tracking error (gains kp, kv):
    qacc = a + kv (v - v_now) + kp (x - x_now), and for the rotation
    alpha_body + kv (omega_body - omega_now) + kp theta, theta the rotation vector of
    q_now^-1 q (MuJoCo's mju_subQuat, the free joint's angular dofs being in the body
    frame)."""
    m, qpos, qvel, qacc = drive.motion, drive.qpos, drive.qvel, drive.qacc
    kp, kv = drive.gains
    tau = t - drive.start[0]
    p, dof = drive.qpos_address, drive.dof
    w0, w1, w2, w3 = m[3], m[4], m[5], m[6]
    # the turn from the communication point, in the body frame at it
    t0, t1, t2 = _to_body(w0, w1, w2, w3, m[10] * tau + 0.5 * m[16] * tau * tau,
                          m[11] * tau + 0.5 * m[17] * tau * tau,
                          m[12] * tau + 0.5 * m[18] * tau * tau)
    angle = math.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
    if angle > 0.0:
        s = math.sin(0.5 * angle) / angle
        q0, q1, q2, q3 = _quat_multiply(w0, w1, w2, w3, math.cos(0.5 * angle), t0 * s,
                                        t1 * s, t2 * s)
    else:
        q0, q1, q2, q3 = w0, w1, w2, w3
    for i in range(3):
        x = m[i] + m[7 + i] * tau + 0.5 * m[13 + i] * tau * tau
        v = m[7 + i] + m[13 + i] * tau
        qacc[i] = m[13 + i] + kv * (v - qvel[dof + i]) + kp * (x - qpos[p + i])
    wb = _to_body(q0, q1, q2, q3, m[10] + m[16] * tau, m[11] + m[17] * tau,
                  m[12] + m[18] * tau)
    ab = _to_body(q0, q1, q2, q3, m[16], m[17], m[18])
    # theta: q_now^-1 q as a rotation vector (the shorter way round)
    d0, d1, d2, d3 = _quat_multiply(qpos[p + 3], -qpos[p + 4], -qpos[p + 5], -qpos[p + 6],
                                    q0, q1, q2, q3)
    half_sine = math.sqrt(d1 * d1 + d2 * d2 + d3 * d3)
    theta = 2.0 * math.atan2(half_sine, d0)
    if theta > math.pi:
        theta -= 2.0 * math.pi
    scale = theta / half_sine if half_sine > 0.0 else 0.0
    for i in range(3):
        qacc[3 + i] = (ab[i] + kv * (wb[i] - qvel[dof + 3 + i])
                       + kp * scale * (d1, d2, d3)[i])


@cached_njit(refcounts=False)
def drive_kernel(drive):
    """The generalised forces on the driven body's dofs for its acceleration: M_block qacc +
    qfrc_bias (M symmetric, its lower triangle at drive.addresses)."""
    for r in range(6):
        total = 0.0
        for c in range(6):
            at = drive.addresses[r, c] if c <= r else drive.addresses[c, r]
            total += drive.mass_matrix[at] * drive.qacc[c]
        drive.qfrc_applied[drive.dof + r] = total + drive.qfrc_bias[drive.dof + r]


@cached_njit(refcounts=False)
def advance_kernel(n, t, dt, functions, model, data, qacc, qvel, blocks, thrusters, winch,
                   hull, lift, compensator, drive, watch, prepare_only):
    """Up to n physics steps from time t (s): THE step of every plant (seamujoco.plant.plant:
    the vessel alone or with its lift, the lift on a fixed base, the lift on a driven vessel
    body), in this order:

    1. the thrusters' lag, their load on the hull (thrusters);
    2. the winch pays out speed * dt (winch; it stops before a step that would pass a length
       limit, WINCH_LIMIT; the lift's p.segment follows);
    3. mj_step1; the blocks of M that take added mass saved (blocks);
    4. the hull: seakeeping frame, added mass into M, hull loads (hull; stops before a step
       once the frame's heading has turned by heading_step from where the excitation was
       looked up, HEADING, for Python to look it up again);
    5. the lift: payout speed and rate, payload and wire loads, the payload's added mass
       into M (lift); a passive compensator's gas spring (compensator);
    6. the factor of M brought up to date (mj_factorM where not blocks.exact), the
       constraints projected again (RootBlocks.refactor);
    7. a driven body's forces for its received motion (drive);
    8. mj_step2; a non-finite acceleration stops before the step counts (NON_FINITE); a state
       with every velocity exactly zero stops once the step is taken, uncounted and before
       its extremes (AT_REST: MuJoCo resets a diverged state, which only Python can tell
       from its time);
    9. the extremes a run watches (watch) from its statistics' start.

    prepare_only: return before mj_step2 of the first step (PREPARED), for a test that looks
    at the step's factor of M or its constraints.

    A stage given as None is not in the plant (numba compiles the kernel without it).
    functions: mujoco_functions() (mj_kinematics unused); model, data: the MjModel's and
    MjData's addresses; qacc, qvel: MjData's. Returns (steps counted, why it stopped, the
    time after them)."""
    step1, factor, step2, _, project = functions
    for i in range(n):
        if hull is not None and not abs(hull.slow[2] - hull.excitation_heading[0]) < \
                hull.heading_step:
            return i, HEADING, t
        if winch is not None and winch.speed != 0.0 and winch_stops(
                winch.length[0], winch.speed, dt, winch.longest, winch.shortest):
            return i, WINCH_LIMIT, t
        if thrusters is not None:
            thruster_step_kernel(thrusters.force, thrusters.command, thrusters.decay,
                                 thrusters.load, thrusters.body_external)
        if lift is not None and winch.speed != 0.0:
            winch.length[0] = winch.length[0] + winch.speed * dt
            lift.record[0].segment = winch.length[0] / winch.links
            winch_kernel(winch.length[0], *winch.arguments)
        _call(step1, model, data)
        if blocks.exact:
            save_blocks(blocks.mass_matrix, blocks.addresses, blocks.saved)
        if hull is not None:
            vessel_step_kernel(t, hull.gain, *hull.arguments)
        if lift is not None:
            lift_stage_kernel(t, dt, winch.speed, lift, compensator)
        if blocks.exact:
            refactor_blocks(blocks.mass_matrix, blocks.addresses, blocks.saved, blocks.factor,
                            blocks.diagonal_inverse, blocks.dofs, blocks.work)
        else:
            _call(factor, model, data)
        _call(project, model, data)
        if drive is not None:
            drive_reference_kernel(drive, t)
            drive_kernel(drive)
        if prepare_only:
            return 0, PREPARED, t
        _call(step2, model, data)
        if not math.isfinite(qacc[0]):
            return i, NON_FINITE, t
        t = t + dt
        still = True
        for k in range(qvel.shape[0]):
            if qvel[k] != 0.0:
                still = False
                break
        if still:
            return i, AT_REST, t
        if watch is not None:
            watch_kernel(watch, qvel, dt, t)
    return n, DONE, t
