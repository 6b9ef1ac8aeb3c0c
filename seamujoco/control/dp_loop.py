"""The vessel on DP: the plant (MuJoCo vessel + thrusters) stepped at the physics time step,
the controller (seamujoco.control.dp) sampled at its control period. The controller sees only
the measured pose (with the scenario's sensor noise, from the seed's "sensors" stream) and
returns forces; the thrusters deliver them with their own dynamics."""

from __future__ import annotations

import numpy as np

from seamujoco.control.allocation import ThrustAllocator, Thruster
from seamujoco.control.dp import (
    BIAS,
    ETA_D,
    ETA_HAT,
    FORCES,
    INTEGRAL,
    NU_HAT,
    SATURATED,
    SET_POINT,
    TAU_COMMAND,
    TAU_DELIVERED,
    DPController,
)
from seamujoco.conventions import rng_for, rotation_ned
from seamujoco.environment import SpecLevel
from seamujoco.hydro.rao import low_frequency_model
from seamujoco.plant.lift_loads import current_table
from seamujoco.plant.plant import Plant
from seamujoco.plant.thrusters import (
    AXIAL_INFLOW,
    DELIVERED,
    INFLOW_FACTOR,
    OPEN_WATER,
    SUBMERGENCE_FACTOR,
    JetPublisher,
    ThrusterPlant,
    direct_body_load,
)

WARM_START_PASSES = 12  # of the warm start with losses: leaves < 1e-6 of the loss


def thruster_layout(vessel) -> list[Thruster]:
    """The vessel's thrusters in body FRD (y to starboard) for the allocation."""
    return [Thruster(t.name, t.kind, t.x_m, -t.y_m, t.max_thrust_N, t.rate_N_s)
            for t in vessel.settings.thrusters]


class DPSimulation:
    """Parameters: sim (Plant), dp (DPSettings), peak_period (s) for the wave filter,
    seed for the sensor noise."""

    def __init__(self, sim: Plant, dp, peak_period: float = 10.0, seed: int = 0) -> None:
        self.sim = sim
        self.settings = dp
        vessel = sim.vessel
        dt = sim.model.opt.timestep
        ratio = dp.control_period_s / dt
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(f"dp.control_period_s = {dp.control_period_s}: must be a whole "
                             f"multiple of the physics time step {dt}")
        self.steps_per_control = round(ratio)
        depth = vessel.geometry.draft / 2
        current = sim.env.current_velocity(np.array([[0.0, 0.0, -depth]]))[0]
        mass, damping = low_frequency_model(vessel, float(np.hypot(current[0], current[1])),
                                            sim.env.constants.rho_water)
        eta0 = sim.pose_ned()
        set_point = (None if dp.set_point is None else
                     np.array([dp.set_point.north_m, dp.set_point.east_m, dp.set_point.heading_rad]))
        allocator = None
        self.thrusters = None
        if dp.allocation == "thrusters":
            layout = thruster_layout(vessel)
            allocator = ThrustAllocator(layout, vessel.geometry.length, dp.heading_priority)
            heights = [t.height(vessel.geometry.draft) for t in vessel.settings.thrusters]
            self.thrusters = ThrusterPlant(allocator, [t.time_constant_s for t in
                                                       vessel.settings.thrusters], heights)
            sim.thrusters = self.thrusters  # part of the plant's step from now on
        self.controller = DPController(
            mass, damping, eta0, dp.control_period_s, dp.mode, tuple(dp.natural_period_s),
            dp.damping_ratio, dp.integral_ratio, dp.peak_period_s or peak_period,
            bias_feedforward=dp.bias_feedforward, allocator=allocator, set_point=set_point)
        self.rng = rng_for(seed, "sensors")
        self._noise, self._noise_next = np.zeros((0, 3)), 0  # standard normal, drawn ahead
        self._direct = np.zeros(3)
        self.jets = None  # level 4: the thrusters' jets and losses
        if dp.jets:
            h = sim.handles
            self.jets = JetPublisher(
                self.thrusters, [t.disc_diameter() for t in vessel.settings.thrusters], sim.env,
                sim.data.qpos[h.qpos:h.qpos + 7], sim.data.qvel[h.dof:h.dof + 6],
                current_table(sim.env))
            if sim.lift is not None:
                sim.lift.see_jets(self.jets.sources)
            # the thrusters are the vessel's: its model now throws jets and loses thrust to them
            hull = sim.hull
            hull.declaration = sim.env.declare(hull.name, SpecLevel.PROPULSOR_INTERACTION, (
                *hull.declaration.loads, "thruster jets into the shared environment",
                "thrust lost to the inflow at each disc and to its part out of the water"))
        if dp.warm_start and dp.mode != "off":
            load = self.steady_load_ned()
            start = self.controller.warm_start(load)
            if self.jets is not None:
                start = self._warm_start_with_losses(load, start)
            if self.thrusters is not None:
                self.thrusters.command = start.copy()
                self.thrusters.force[:] = start
            else:
                self._direct = start
        self.measurements: list[np.ndarray] = []
        self.times: list[float] = []
        self.actual_forces: list[np.ndarray] = []
        self.jet_states: list[np.ndarray] = []
        self.jet_sources: list[np.ndarray] = []

    def _warm_start_with_losses(self, load: np.ndarray, start: np.ndarray) -> np.ndarray:
        """The warm start with level 4: the steady state in which the thrust delivered after
        the losses balances the steady load (NED), found by raising the controller's tau by
        what the losses take until it does (a fixed point: each pass leaves the loss's share
        of the error, some 0.1-0.3); the observer's bias then holds the load and the losses
        together, as the running loop's estimate comes to. Returns the thrust forces."""
        rot = rotation_ned(self.controller.eta0[2])
        needed = -rot.T @ load
        tau = needed.copy()
        for _ in range(WARM_START_PASSES):
            self.thrusters.force[:] = start
            self.jets.update(self.sim.data.time)
            tau = tau + needed - self.controller.allocator.b @ self.delivered_forces()
            start = self.controller.warm_start(-rot @ tau)
        return start

    def steady_load_ned(self) -> np.ndarray:
        """The steady environmental load on the hull at its pose now, NED (N, N, N m)."""
        sim = self.sim
        loads = sim.hull
        tau = loads.steady_load(sim.data.time, sim.position(), sim.rotation())
        # seakeeping axes (x forward, y port, z up) at the frame's heading -> NED
        c, s = np.cos(loads.slow[2]), np.sin(loads.slow[2])
        fx, fy = c * tau[0] - s * tau[1], s * tau[0] + c * tau[1]
        return np.array([fx, -fy, -tau[5]])

    def measure(self) -> np.ndarray:
        """The pose the DP sees: NED, with position and heading noise."""
        eta = self.sim.pose_ned()
        s = self.settings
        if s.position_noise_m > 0 or s.heading_noise_rad > 0:
            if self._noise_next == len(self._noise):
                # drawn a block at a time: the same numbers as three at each step
                self._noise = self.rng.normal(0.0, 1.0, (1024, 3))
                self._noise_next = 0
            eta = eta + self._noise[self._noise_next] * np.array(
                [s.position_noise_m, s.position_noise_m, s.heading_noise_rad])
            self._noise_next += 1
        return eta

    def observe(self, k: int) -> None:
        """At physics step ``k`` (a control instant: k a multiple of the control period's
        steps): measure, update the controller and record its row."""
        if k % self.steps_per_control == 0:
            sim = self.sim
            y = self.measure()
            self.measurements.append(y)
            self.times.append(sim.data.time)
            if self.jets is not None:
                self.jets.update(sim.data.time)
                self.jet_states.append(self.jets.state.copy())
                self.jet_sources.append(self.jets.sources.copy())
            out = self.controller.update(sim.data.time, y)
            if self.thrusters is not None:
                self.actual_forces.append(self.delivered_forces())
                self.thrusters.command = out
            else:
                self._direct = out
                self.apply_direct()

    def delivered_forces(self) -> np.ndarray:
        """The force components the thrusters deliver now (N, body FRD): their lagged forces,
        times their thruster's two level-4 factors where jets are on."""
        force = self.thrusters.force.copy()
        if self.jets is not None:
            state = self.jets.state
            force *= (state[:, INFLOW_FACTOR] * state[:, SUBMERGENCE_FACTOR])[
                self.thrusters.allocator.owner]
        return force

    def jets_view(self) -> dict | None:
        """What the jets plot shows of now (seamujoco.plots.plot_jets): the jet sources, each
        thruster's name and delivered thrust, the hull's waterline box and the payload in
        plan, the current at the thrusters' mean depth; None without jets."""
        if self.jets is None:
            return None
        sim, geometry = self.sim, self.sim.vessel.geometry
        half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * 0.5 * np.array(
            [geometry.length, geometry.beam])
        rot, origin = sim.rotation(), sim.position()
        outline = origin[:2] + half @ rot[:2, :2].T
        sources = self.jets.sources.copy()
        depth = float(sources[:, 2].mean())
        payload = (None if sim.lift is None
                   else sim.data.xipos[sim.lift.handles.payload][:2].copy())
        return {"time_s": float(sim.data.time), "sources": sources,
                "names": [t.name for t in sim.vessel.settings.thrusters],
                "delivered_N": self.jets.state[:, DELIVERED].copy(), "outline": outline,
                "payload_xy": payload,
                "current": sim.env.current_velocity(np.array([[*origin[:2], depth]]))[0]}

    # ---- as a step hook of the run (seamujoco.runs.runner._StepLoop) ----------------------
    def before_steps(self, k: int) -> None:
        self.observe(k)

    def steps_free(self, k: int) -> int:
        """The steps to the next control instant."""
        return self.steps_per_control - k % self.steps_per_control

    def after_steps(self, k: int, taken: int) -> None:
        pass

    def step(self, k: int) -> None:
        """Physics step ``k``: the controller where it is a control instant, then the plant
        (its thrusters included)."""
        self.observe(k)
        self.sim.step()

    def apply_direct(self) -> None:
        """With no thrusters: the commanded load on the vessel, held until the next command."""
        force_b, moment_b = direct_body_load(self._direct)
        self.sim.body_external[:3] = force_b
        self.sim.body_external[3:] = moment_b

    def run(self, duration: float) -> None:
        dt = self.sim.model.opt.timestep
        start = round(self.sim.data.time / dt)
        for k in range(start, start + round(duration / dt)):
            self.step(k)

    def history(self) -> dict[str, np.ndarray]:
        """Per control step: time, measured eta, set-point, eta_d (reference), eta_hat, nu_hat,
        bias, tau commanded, tau allocated and tau the thrusters actually gave (their lag and
        level 4's losses), the allocated force components, and each thruster's commanded thrust
        and angle and its delivered thrust (NED / body FRD; a tunnel's thrust signed, to
        starboard); with jets also each thruster's open-water thrust, its two loss factors, the
        axial inflow at its disc and its jet's horizontal direction (travelling towards,
        anticlockwise from +x) and efflux velocity."""
        rows = self.controller.rows
        table = np.array(rows) if rows else np.zeros((0, FORCES))
        part = lambda start: table[:, start:start + 3]  # noqa: E731
        forces = table[:, FORCES:]
        extra = {}
        alloc = self.controller.allocator
        if alloc is not None and rows:
            actual = np.array(self.actual_forces)
            commands = np.array([alloc.thruster_commands(f) for f in forces])
            delivered = np.array([alloc.thruster_commands(f) for f in actual])[:, :, 0]
            extra = {"tau_actual": actual @ alloc.b.T,
                     "thrust_N": commands[:, :, 0], "thrust_angle_rad": commands[:, :, 1],
                     "thrust_delivered_N": delivered}
            if self.jets is not None:
                jets = np.array(self.jet_states)
                extra.update({"thrust_open_water_N": jets[:, :, OPEN_WATER],
                              "inflow_factor": jets[:, :, INFLOW_FACTOR],
                              "submergence_factor": jets[:, :, SUBMERGENCE_FACTOR],
                              "axial_inflow_m_s": jets[:, :, AXIAL_INFLOW]})
                sources = np.array(self.jet_sources)
                extra.update({"jet_direction_rad": np.arctan2(sources[:, :, 4], sources[:, :, 3]),
                              "jet_efflux_m_s": sources[:, :, 7]})
        return {**extra,
            "time": np.array(self.times),
            "eta_measured": np.array(self.measurements),
            "set_point": part(SET_POINT),
            "eta_d": part(ETA_D),
            "eta_hat": part(ETA_HAT),
            "nu_hat": part(NU_HAT),
            "bias": part(BIAS),
            "tau_command": part(TAU_COMMAND),
            "tau_delivered": part(TAU_DELIVERED),
            "forces": forces,
            "saturated": table[:, SATURATED] > 0.5,
            "integral": part(INTEGRAL),
        }

