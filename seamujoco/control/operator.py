"""The crane operator: a controller that carries out the scenario's schedule, beside the DP
and separate from the plant. Each event fires once, at its time or when its condition first
holds; the winch speed follows its command at the winch's acceleration, the crane's servo
targets move at its slewing and luffing rates, and an active heave compensator (with its
motion reference unit) adds its command to the winch."""

from __future__ import annotations

import math
import operator
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from seamujoco.control.heave import HeaveCompensator, MotionReferenceUnit
from seamujoco.conventions import rng_for
from seamujoco.model import lift
from seamujoco.model._winch_kernel import winch_stops
from seamujoco.scenario.schema import Scenario, parse_condition

if TYPE_CHECKING:  # the plant it drives; the operator needs nothing of its module
    from seamujoco.plant.plant import Plant

_COMPARE = {">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt}


class LiftOperator:
    """The crane driver: carries out the schedule. Each event fires once, at its time or when
    its condition first holds; the winch speed follows the command at the winch's
    acceleration, the servo targets move towards the commanded angles at the crane's rates."""

    def __init__(self, sc: Scenario, sim: Plant) -> None:
        self.sc, self.sim = sc, sim
        # (event, (variable, comparison, value) or None for a timed one), parsed once
        self.pending = [(e, None if e.when is None else parse_condition(e.when))
                        for e in sc.schedule]
        self.speed_command = 0.0
        w = sc.crane
        # the servos' targets by joint: slew, luff and a knuckle-boom crane's knuckle
        joints = ("slew", "luff", "knuckle") if w.jib_length_m is not None else ("slew", "luff")
        self.commands = dict(zip(joints, (w.slew_rad, w.luff_rad, w.knuckle_rad), strict=False))
        self.rates = dict(zip(joints, (w.slew_rate_rad_s, w.luff_rate_rad_s,
                                       w.knuckle_rate_rad_s), strict=False))
        m = sim.model
        self.servo = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{j}_servo")
                      for j in joints]
        self.max_length = sc.winch_max_length()
        self.acceleration, self.min_length = sc.winch.acceleration_m_s2, sc.winch.min_length_m
        sim.wire_limits = (self.min_length, self.max_length)  # the plant stops before them
        self.stop = False
        self.servo_moving = True  # until both servo targets are reached; an event restarts it
        self.compensator = None
        self.reference_speed = 0.0
        self.reference_travel = 0.0  # m of hook travel the schedule has asked for, > 0 down
        w = sc.winch
        if w.compensation == "active":
            mru = MotionReferenceUnit(w.mru_lag_s, w.mru_noise_m_s, m.opt.timestep,
                                      rng_for(sc.seed, "mru"))
            self.compensator = HeaveCompensator(mru, w.compensation_gain_per_s,
                                                w.max_speed_m_s, w.acceleration_m_s2,
                                                m.opt.timestep)
            self._tip_velocity = np.zeros(6)
        self.log: list[dict] = []

    def value(self, name: str) -> float:
        """A schedule condition's variable now (seamujoco.scenario.schema.parse_condition)."""
        d, ld = self.sim.data, self.sim.lift
        if name == "time_s":
            return d.time
        if name == "payload_depth_m":
            return float(ld.outputs["depth_m"][0])
        if name == "submerged_fraction":
            return float(ld.outputs["submerged_fraction"][0])
        if name == "payload_z_m":
            return float(d.xpos[ld.handles.payload][2])
        if name == "wire_length_m":
            return ld.length
        return lift.wire_tension(d, ld.handles)  # wire_tension_N

    def _fire(self, event, now: float) -> None:
        d = self.sim.data
        if event.action == "winch":
            self.speed_command = event.speed_m_s
        elif event.action in self.commands:  # slew, luff, knuckle
            self.commands[event.action] = event.angle_rad
        elif event.action == "hold":
            self.speed_command = 0.0
            for joint, actuator in zip(self.commands, self.servo, strict=True):
                self.commands[joint] = float(d.ctrl[actuator])
        elif event.action == "release":  # the line let go: it pulls no more
            lift_loads = self.sim.lift
            lift_loads.tuggers.ea[lift_loads.parameters.tugger_names.index(event.tugger)] = 0.0
        else:
            self.stop = True
        self.servo_moving = True
        entry = {"time_s": now, "action": event.action,
                 "trigger": event.when if event.when else f"at_s = {event.at_s}"}
        if event.tugger is not None:
            entry["tugger"] = event.tugger
        self.log.append(entry)

    def winch_command(self) -> float:
        """The speed the winch is asked for now (m/s): the compensator's before the winch's
        limits, or the schedule's."""
        return self.speed_command if self.compensator is None else self.compensator.command

    def compensation_summary(self, steps: int) -> dict | None:
        """For summary.json: the mode and the time (s) and fraction of the ``steps`` steps
        run in which the winch's speed or acceleration limit held the active compensator
        back; the time a passive one spent on an end stop."""
        w = self.sc.winch
        if w.compensation == "passive":
            return {"mode": "passive", "stroke_m": w.compensator_stroke_m,
                    "end_stop_s": self.sim.lift.end_stop_steps * self.sim.model.opt.timestep}
        if self.compensator is None:
            return None
        saturated = self.compensator.saturated_steps
        return {"mode": "active", "saturated_s": saturated * self.sim.model.opt.timestep,
                "saturated_fraction": saturated / steps if steps else 0.0,
                "mru_lag_s": w.mru_lag_s, "gain_per_s": w.compensation_gain_per_s}

    # ---- as a step hook of the run (seamujoco.runs.runner._StepLoop) ----------------------
    def before_steps(self, k: int) -> None:
        self.update()

    def steps_free(self, k: int) -> float:
        """One while the operator acts at every step (an event pending, the winch or the
        servos changing speed, heave compensation); else any number: ``update`` before the
        first of them and ``after_steps`` do what it does."""
        each = (bool(self.pending) or self.compensator is not None or self.servo_moving
                or self.sim.payout_speed != self.speed_command)
        return 1 if each else math.inf

    def after_steps(self, k: int, taken: int) -> None:
        """After ``taken`` steps from one ``update``: the schedule's hook travel for the
        steps after the first, which ``update`` counted."""
        speed, dt = self.sim.payout_speed, self.sim.model.opt.timestep
        for _ in range(taken - 1):
            self.reference_travel += speed * dt

    def update(self) -> None:
        """Before a physics step (before each while acts_each_step)."""
        sim, d, dt = self.sim, self.sim.data, self.sim.model.opt.timestep
        for entry in list(self.pending) if self.pending else ():
            event, condition = entry
            if condition is None:
                due = d.time >= event.at_s - 1e-9
            else:
                name, op, value = condition
                due = _COMPARE[op](self.value(name), value)
            if due:
                self._fire(event, d.time)
                self.pending.remove(entry)
        # winch: speed towards the command at the acceleration, stopped at the length limits;
        # with heave compensation that speed is the hook's reference and the compensator's
        # command on top of it is what the winch runs at
        speed = sim.payout_speed if self.compensator is None else self.reference_speed
        if speed != self.speed_command:
            step = self.acceleration * dt
            speed += min(max(self.speed_command - speed, -step), step)
        if self.compensator is not None:
            self.reference_speed = speed
            tip = sim.lift.handles.tip_site
            mujoco.mj_objectVelocity(sim.model, d, mujoco.mjtObj.mjOBJ_SITE, tip,
                                     self._tip_velocity, 0)
            speed = self.compensator.update(float(d.site_xpos[tip, 2]),
                                            float(self._tip_velocity[5]), sim.lift.length,
                                            speed)
        if speed != 0.0 and winch_stops(sim.lift.length, speed, dt, self.max_length,
                                        self.min_length):
            speed = self.speed_command = 0.0
        sim.payout_speed = speed
        # how far the operator means to have moved the hook: the schedule's speed, before
        # the compensation; the hook's heave is its motion about that
        self.reference_travel += (speed if self.compensator is None
                                  else self.reference_speed) * dt
        # crane: servo targets at the slewing and luffing rates
        if self.servo_moving:
            self.servo_moving = False
            for actuator, joint in zip(self.servo, self.commands, strict=True):
                target, rate = self.commands[joint], self.rates[joint]
                now = d.ctrl[actuator]
                if now != target:
                    d.ctrl[actuator] = now + min(max(target - now, -rate * dt), rate * dt)
                    self.servo_moving = True
