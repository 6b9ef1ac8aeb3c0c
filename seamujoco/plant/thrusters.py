"""The thrusters as part of the plant: first-order dynamics from the allocated force to the
delivered force, and the force and moment they put on the hull.

    f' = (f_cmd - f) / T_thruster      (integrated exactly over each physics step)

Forces are given per allocation component in body FRD (the controller's frame); on the hull
they act at the thruster's position (x forward, y to port, z up in the vessel frame).

With level 4 ([dp] jets, issue 33) each thruster also throws its jet into the shared
environment and delivers less than its lagged force where the environment makes it lose
thrust (JetPublisher, at each of the DP's control instants).
"""

from __future__ import annotations

import math

import numpy as np

from seamujoco._compiled import cached_njit
from seamujoco.control.allocation import ThrustAllocator
from seamujoco.environment._airy_kernels import kinematics_kernel, kinematics_scratch
from seamujoco.environment._jets_kernel import (
    SOURCE_WIDTH,
    efflux_velocity,
    inflow_factor,
    jets_over_disc,
    submerged_fraction,
)
from seamujoco.environment.waves import BuildUp
from seamujoco.hydro._lift_kernel import _current


@cached_njit(refcounts=False)
def thruster_step_kernel(force, command, decay, load, out):
    """One physics step of the thrusters' lag, f <- f_cmd + (f - f_cmd) decay (decay =
    exp(-dt / T), the exact solution over a step of constant command), then the delivered
    load out (6,) = sum_i f_i load_i (force and moment about O per newton of each component,
    load (n, 6)): in place, one call per step."""
    for j in range(6):
        out[j] = 0.0
    for i in range(force.shape[0]):
        f = command[i] + (force[i] - command[i]) * decay[i]
        force[i] = f
        for j in range(6):
            out[j] += f * load[i, j]


class ThrusterPlant:
    """allocator: the layout (owner of each force component); time_constants (n_thrusters,) s;
    heights (n_thrusters,): z of each thruster in the vessel frame, m."""

    def __init__(self, allocator: ThrustAllocator, time_constants, heights) -> None:
        self.allocator = allocator
        tc = np.asarray(time_constants, float)
        self.time_constant = tc[allocator.owner]
        self.force = np.zeros(allocator.n)
        self.command = np.zeros(allocator.n)
        # each component's direction and lever in the vessel frame (z up, y to port)
        self.direction = np.zeros((allocator.n, 3))
        self.lever = np.zeros((allocator.n, 3))
        at = 0
        for t, z in zip(allocator.thrusters, heights, strict=True):
            comps = ([(1.0, 0.0), (0.0, 1.0)] if t.kind == "azimuth" else [(0.0, 1.0)])
            for fx, fy in comps:
                self.direction[at] = (fx, -fy, 0.0)  # FRD starboard -> port-positive y
                self.lever[at] = (t.x, -t.y, z)
                at += 1
        self.arm = np.cross(self.lever, self.direction)  # moment per newton of each component
        self.load = np.hstack([self.direction, self.arm])  # (n, 6): force, moment per newton
        self._decay = (None, None)

    def decay(self, dt: float) -> np.ndarray:
        """exp(-dt / T) per force component, for steps of dt s."""
        if self._decay[0] != dt:
            self._decay = (dt, np.exp(-dt / self.time_constant))
        return self._decay[1]

    def step(self, dt: float, out: np.ndarray) -> None:
        """One physics step of dt s; the delivered load (force and moment about O, vessel
        frame, z up) into out (6,)."""
        thruster_step_kernel(self.force, self.command, self.decay(dt), self.load, out)


def direct_body_load(tau_frd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The paper's set-up: tau = [X, Y, N] (body FRD) applied at O as force and moment."""
    return np.array([tau_frd[0], -tau_frd[1], 0.0]), np.array([0.0, 0.0, -tau_frd[2]])


# JetPublisher.state's columns, per thruster
(OPEN_WATER, INFLOW_FACTOR, SUBMERGENCE_FACTOR, DELIVERED, AXIAL_INFLOW, THRUST_X, THRUST_Y,
 THRUST_Z) = range(8)
STATE_WIDTH = 8


@cached_njit(refcounts=False)
def propulsor_kernel(t, qpos, qvel, owner, direction, lever, force, diameter, rho, current,
                     current_z0, current_dz, waves, depth, wheeler, rho_g, points, sea,
                     scratch, sources, state, base_load, load):
    """Level 4 at a control instant t (s), for J thrusters of n force components:

    1. each thruster's open-water thrust F = sum of its components' lagged forces (force (n,)
       N along direction (n, 3), vessel frame; owner (n,) its thruster), its disc at
       x_O + R lever (the vessel's pose qpos (7,): position, quaternion w x y z), its jet
       along -R F / |F| (the water thrown against the thrust), diameter (J,) m;
    2. the axial inflow at each disc, along its jet: V_a = (u_current + u_waves + the other
       jets - v_disc) . a, v_disc = v_O + R (omega x lever) (qvel (6,): the free joint's world
       velocity and body-frame angular velocity), the other jets as at the last instant and
       averaged over the disc (jets_over_disc; the current and waves at its centre);
    3. the factors: momentum theory at the power the open-water thrust takes at bollard
       (inflow_factor), and the submerged fraction of the disc below the local surface
       (submerged_fraction, the disc taken as vertical); delivered = F x both;
    4. each jet's efflux from its delivered thrust, u_0 = sqrt(2 T / (rho A)), into sources
       (J, SOURCE_WIDTH); each component's load per newton (load (n, 6)) = base_load x its
       thruster's two factors, so that the steps to the next instant deliver the losses.

    state (J, STATE_WIDTH): open-water thrust, the two factors, delivered thrust (N), axial
    inflow (m/s), F in the vessel frame. current (Z, 3), waves (6, K): the lift kernel's
    tables (seamujoco.hydro._lift_kernel); points (J, 3), sea (8, J), scratch: the wave
    kinematics' arrays at the discs."""
    w0, w1, w2, w3 = qpos[3], qpos[4], qpos[5], qpos[6]
    r00 = 1.0 - 2.0 * (w2 * w2 + w3 * w3)
    r01 = 2.0 * (w1 * w2 - w0 * w3)
    r02 = 2.0 * (w1 * w3 + w0 * w2)
    r10 = 2.0 * (w1 * w2 + w0 * w3)
    r11 = 1.0 - 2.0 * (w1 * w1 + w3 * w3)
    r12 = 2.0 * (w2 * w3 - w0 * w1)
    r20 = 2.0 * (w1 * w3 - w0 * w2)
    r21 = 2.0 * (w2 * w3 + w0 * w1)
    r22 = 1.0 - 2.0 * (w1 * w1 + w2 * w2)
    n_jets = sources.shape[0]
    for i in range(n_jets):
        state[i, THRUST_X] = state[i, THRUST_Y] = state[i, THRUST_Z] = 0.0
    for c in range(force.shape[0]):
        i = owner[c]
        for k in range(3):
            state[i, THRUST_X + k] += force[c] * direction[c, k]
        lx, ly, lz = lever[c, 0], lever[c, 1], lever[c, 2]
        points[i, 0] = qpos[0] + r00 * lx + r01 * ly + r02 * lz
        points[i, 1] = qpos[1] + r10 * lx + r11 * ly + r12 * lz
        points[i, 2] = qpos[2] + r20 * lx + r21 * ly + r22 * lz
    for i in range(n_jets):
        fx, fy, fz = state[i, THRUST_X], state[i, THRUST_Y], state[i, THRUST_Z]
        thrust = math.sqrt(fx * fx + fy * fy + fz * fz)
        state[i, OPEN_WATER] = thrust
        for k in range(3):
            sources[i, k] = points[i, k]
        if thrust > 0.0:
            sources[i, 3] = -(r00 * fx + r01 * fy + r02 * fz) / thrust
            sources[i, 4] = -(r10 * fx + r11 * fy + r12 * fz) / thrust
            sources[i, 5] = -(r20 * fx + r21 * fy + r22 * fz) / thrust
        sources[i, 6] = diameter[i]
    kinematics_kernel(points, t, waves, depth, wheeler, rho_g, sea, scratch)
    for i in range(n_jets):
        # the disc's velocity: v_O + R (omega_body x lever), its lever the first component's
        c = 0
        while owner[c] != i:
            c += 1
        lx, ly, lz = lever[c, 0], lever[c, 1], lever[c, 2]
        p, q, r = qvel[3], qvel[4], qvel[5]
        bx, by, bz = q * lz - r * ly, r * lx - p * lz, p * ly - q * lx
        vx = qvel[0] + r00 * bx + r01 * by + r02 * bz
        vy = qvel[1] + r10 * bx + r11 * by + r12 * bz
        vz = qvel[2] + r20 * bx + r21 * by + r22 * bz
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        ucx, ucy = _current(current, current_z0, current_dz, min(z, 0.0))
        ax, ay, az = sources[i, 3], sources[i, 4], sources[i, 5]
        jx, jy, jz = jets_over_disc(sources, x, y, z, ax, ay, az, 0.5 * diameter[i], i)
        inflow = ((ucx + sea[1, i] + jx - vx) * ax + (ucy + sea[2, i] + jy - vy) * ay
                  + (sea[3, i] + jz - vz) * az)
        area = 0.25 * math.pi * diameter[i] * diameter[i]
        kept = inflow_factor(state[i, OPEN_WATER], area, rho, inflow)
        wet = submerged_fraction(sea[0, i] - z, 0.5 * diameter[i])
        state[i, AXIAL_INFLOW] = inflow
        state[i, INFLOW_FACTOR] = kept
        state[i, SUBMERGENCE_FACTOR] = wet
        state[i, DELIVERED] = state[i, OPEN_WATER] * kept * wet
    for i in range(n_jets):
        area = 0.25 * math.pi * diameter[i] * diameter[i]
        sources[i, 7] = efflux_velocity(state[i, DELIVERED], area, rho)
    for c in range(force.shape[0]):
        i = owner[c]
        factor = state[i, INFLOW_FACTOR] * state[i, SUBMERGENCE_FACTOR]
        for k in range(6):
            load[c, k] = base_load[c, k] * factor


class JetPublisher:
    """The thrusters' side of level 4 (issue 33): at each control instant (``update``) their
    jets into ``sources`` (the array the lift and any other consumer reads) and their losses
    into the plant's thruster loads (propulsor_kernel, whose docstring gives the model).

    thrusters: the plant's ThrusterPlant; diameters (J,) m; env: the shared Environment
    (constants, waves); qpos (7,), qvel (6,): views of the vessel's free joint; current: its
    current profile as the lift kernel tabulates it (seamujoco.plant.lift_loads.current_table).

    What it leaves out, stated: the jet's deflection by the current and its interaction with
    the hull (the Coanda effect along the bottom, a tunnel's own walls, a jet hitting its own
    hull: the hull's current load does not see its own jets), swirl, the slipstream's change
    with the inflow (the efflux is the bollard one of the delivered thrust), and ventilation
    beyond the dry part of the disc."""

    def __init__(self, thrusters: ThrusterPlant, diameters, env, qpos, qvel, current) -> None:
        j = len(thrusters.allocator.thrusters)
        self.diameter = np.asarray(diameters, float)
        self.sources = np.zeros((j, SOURCE_WIDTH))
        self.sources[:, 6] = self.diameter
        self.state = np.zeros((j, STATE_WIDTH))
        self.state[:, INFLOW_FACTOR] = self.state[:, SUBMERGENCE_FACTOR] = 1.0
        self.base_load = thrusters.load.copy()
        wv, const = env.waves, env.constants
        self.waves = np.ascontiguousarray(np.vstack(
            [wv.amplitude, wv.omega, wv.kx, wv.ky, wv.wavenumber, wv.phase]))
        self.build_up = BuildUp(self.waves[0], env.build_up)
        self.sea = np.zeros((8, j))
        self._arguments = (
            qpos, qvel, np.asarray(thrusters.allocator.owner, np.int64), thrusters.direction,
            thrusters.lever, thrusters.force, self.diameter, const.rho_water, current,
            current[0, 0], current[1, 0] - current[0, 0], self.waves, env.water_depth,
            env.stretching == "wheeler", const.rho_water * const.g, np.zeros((j, 3)), self.sea,
            kinematics_scratch(len(wv), j), self.sources, self.state, self.base_load,
            thrusters.load)

    def update(self, t: float) -> None:
        """The jets and the losses at time t (s), from the vessel's pose and velocity and the
        thrusters' lagged forces now."""
        self.build_up.follow(t)
        propulsor_kernel(t, *self._arguments)
