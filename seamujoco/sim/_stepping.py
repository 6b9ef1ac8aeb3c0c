"""Compiled stepping: the run's per-step extremes, and many physics steps of the vessel with
its lift in one compiled call (``advance_kernel``), with MuJoCo's own C functions called by
address.

Between two control instants nothing the Python loop does changes but the state: the DP's
command, the winch's speed and the schedule are fixed, so the steps can run in compiled code,
in the same order and with the same arithmetic as ``seamujoco.sim.runner`` runs them one by
one (outputs identical to the bit). The run leaves this path wherever a step needs Python: a
control instant, a record, a pending event, a winch speeding up or at its limits, a heave
compensator, the build-up ramp, a heading turned enough for the excitation to be looked up
again, a payload near anything it could touch (MuJoCo's contacts are read in Python).

MuJoCo's ``mj_step1``, ``mj_factorM`` and ``mj_step2`` are called through their addresses in
the library the ``mujoco`` package loaded, passed as integers, so that the compiled code is
cached on disk like every other kernel (an address baked in would change with each process).
"""

from __future__ import annotations

import ctypes
import glob
import math
import os
from functools import lru_cache

import mujoco
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

from seamujoco._compiled import cached_njit
from seamujoco.hydro._hull_kernel import vessel_step_kernel
from seamujoco.hydro._lift_kernel import lift_loads_kernel, winch_kernel
from seamujoco.sim.thrusters import thruster_step_kernel

SNAP_WINDOW = 1.0  # s after a slack wire or sling tightens in which its peak is a snap load

# the run's extremes, one float array (see extremes_kernel): after TAUT five taut flags
# (wire, four slings), then the payload's last vertical speed
(WIRE_MIN, WIRE_MAX, SLING_MIN, SLING_MAX, SLAM, EXIT, SLACK_EVENTS, SPLASH_TIME, SNAP,
 SNAP_UNTIL, TAUT_KNOWN, TAUT) = range(12)
LAST_VZ = TAUT + 5
EXTREMES_SIZE = LAST_VZ + 1


def new_extremes() -> np.ndarray:
    state = np.zeros(EXTREMES_SIZE)
    state[[WIRE_MIN, SLING_MIN]] = math.inf
    state[[WIRE_MAX, SLING_MAX, SNAP_UNTIL]] = -math.inf
    return state


@cached_njit(refcounts=False)
def extremes_kernel(state, tension, s0, s1, s2, s3, slam, leave, fraction, dt, t):
    """After a step at time t (s): the wire's tension (N), the four slings' (N), the payload's
    slamming and exit forces (N) and its submerged fraction, into ``state`` (new_extremes):
    the extremes of the tensions, slamming and exit; slack events (a sling going slack); the
    time in the splash zone; the snap load, the largest wire or sling tension in the
    SNAP_WINDOW seconds after any of them tightens again from slack."""
    if tension < state[WIRE_MIN]:
        state[WIRE_MIN] = tension
    if tension > state[WIRE_MAX]:
        state[WIRE_MAX] = tension
    lo = min(s0, s1, s2, s3)
    hi = max(s0, s1, s2, s3)
    if lo < state[SLING_MIN]:
        state[SLING_MIN] = lo
    if hi > state[SLING_MAX]:
        state[SLING_MAX] = hi
    forces = (tension, s0, s1, s2, s3)
    if state[TAUT_KNOWN] != 0.0:
        tightened = False
        for i in range(5):
            was = state[TAUT + i] != 0.0
            now = forces[i] > 0.0
            if i > 0 and was and not now:
                state[SLACK_EVENTS] += 1.0
            if now and not was:
                tightened = True
        if tightened:
            state[SNAP_UNTIL] = t + SNAP_WINDOW
    for i in range(5):
        state[TAUT + i] = 1.0 if forces[i] > 0.0 else 0.0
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
def mujoco_functions() -> tuple[int, int, int]:
    """The addresses of mj_step1, mj_factorM and mj_step2 in the library ``mujoco`` loaded."""
    folder = os.path.dirname(mujoco.__file__)
    library = ctypes.CDLL(sorted(glob.glob(os.path.join(folder, "libmujoco*")))[0])
    return tuple(ctypes.cast(getattr(library, name), ctypes.c_void_p).value
                 for name in ("mj_step1", "mj_factorM", "mj_step2"))


# why advance_kernel stopped before its n steps
DONE, HEADING, WINCH_LIMIT, NON_FINITE, AT_REST = range(5)


@cached_njit(refcounts=False)
def advance_kernel(n, t, dt, functions, model, data, heading, thrusters, winch, gain,
                   vessel_arguments, lift, checks, extremes):
    """Up to n physics steps from time t (s), each as the run's Python loop takes it between
    control instants (seamujoco.sim.runner), returning (steps taken, why it stopped, the
    time after them).

    functions: addresses of mj_step1, mj_factorM, mj_step2; model, data: the MjModel's and
    MjData's addresses. heading: (slow, x_heading (1,), step): stop before a step once the
    seakeeping frame's heading has turned by ``step`` from where the excitation was looked
    up. thrusters: (on, force, command, decay, load, body_external) for
    thruster_step_kernel. winch: (speed, length (1,), params, segment index, links, max
    length, min length, travel (1,), winch_kernel's arguments): at a nonzero speed each step
    pays out speed * dt (stopping before a step that would pass a length limit) and, after
    the first (which the operator has counted before the call), adds it to the schedule's
    travel. lift: (params, payout index, payout-rate index, last payout
    (1,), lift_loads_kernel's arguments). checks: (qacc, qvel): a non-finite acceleration
    stops before the step counts (NON_FINITE); a state with every velocity exactly zero
    stops once the step is taken, before its extremes and uncounted (AT_REST: MuJoCo resets
    a diverged state, which only Python can tell from its time). extremes: (statistics from
    (s), state, sensordata, wire sensor, sling sensors (4,), top slide dof, top links'
    weight (1,), qfrc_applied, lift outputs, slamming, exit and submerged-fraction indices,
    payload vz dof): extremes_kernel after each step from the statistics' start, and the
    payload's last vertical speed."""
    step1, factor, step2 = functions
    slow, x_heading, heading_step = heading
    on, force, command, decay, load, body_external = thrusters
    speed, length, params, segment, links, longest, shortest, travel, winch_arguments = winch
    lift_params, payout, payout_rate, last_payout, lift_arguments = lift
    qacc, qvel = checks
    (statistics_from, state, sensors, wire_sensor, sling_sensors, top_dof, top_weight,
     qfrc_applied, out, slam_at, exit_at, fraction_at, vz_dof) = extremes
    for i in range(n):
        if not abs(slow[2] - x_heading[0]) < heading_step:
            return i, HEADING, t
        if speed != 0.0:
            paid = length[0] + speed * dt
            if (speed > 0.0 and paid > longest) or (speed < 0.0 and paid < shortest):
                return i, WINCH_LIMIT, t
        if i > 0:  # the first step's travel the operator (LiftOperator.update) has counted
            travel[0] += speed * dt
        if on:
            thruster_step_kernel(force, command, decay, load, body_external)
        if speed != 0.0:
            length[0] = length[0] + speed * dt
            params[segment] = length[0] / links
            winch_kernel(length[0], *winch_arguments)
        _call(step1, model, data)
        vessel_step_kernel(t, gain, *vessel_arguments)
        lift_params[payout] = speed
        lift_params[payout_rate] = (speed - last_payout[0]) / dt
        last_payout[0] = speed
        lift_loads_kernel(t, *lift_arguments)
        _call(factor, model, data)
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
        if t >= statistics_from:
            # seamujoco.model.lift.wire_tension, which the Python steps call
            tension = sensors[wire_sensor] - qfrc_applied[top_dof] + top_weight[0]
            extremes_kernel(state, tension, sensors[sling_sensors[0]],
                            sensors[sling_sensors[1]], sensors[sling_sensors[2]],
                            sensors[sling_sensors[3]], out[slam_at], out[exit_at],
                            out[fraction_at], dt, t)
            state[LAST_VZ] = qvel[vz_dof]
    return n, DONE, t
