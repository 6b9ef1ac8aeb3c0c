"""A scenario run end to end: scenario -> Environment -> model -> step loop -> recorder ->
outputs (seamujoco.outputs).

The plant is the vessel with the lift in MuJoCo (seamujoco.sim.plant), built from the
scenario by seamujoco.sim.from_scenario; the DP (seamujoco.sim.dp_loop) and the crane operator
(seamujoco.control.operator) are the controllers.
"""

from __future__ import annotations

import gc
import hashlib
import json
import math
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from seamujoco.control.operator import LiftOperator
from seamujoco.environment import Environment
from seamujoco.errors import InputError, check_memory
from seamujoco.hydro import hull_loads
from seamujoco.interrupt import pending
from seamujoco.model import lift
from seamujoco.scenario.schema import Scenario, to_input_dict
from seamujoco.sim import _stepping
from seamujoco.sim.dp_loop import DPSimulation
from seamujoco.sim.from_scenario import build_plant, dp_for, vessel_for
from seamujoco.sim.plant import Plant
from seamujoco.sim.stability import check_time_step, unstable_remedy


def scenario_digest(sc: Scenario) -> str:
    """SHA-256 of the scenario's content (what decides whether a folder holds this run)."""
    text = json.dumps(to_input_dict(sc), sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass
class RunResult:
    """What a run returns: status ("completed", "interrupted", "unstable", "failed"), the
    output folder, the summary (as written to summary.json) and the recorded tables."""

    status: str
    out_dir: Path
    summary: dict
    tables: dict[str, dict[str, np.ndarray]] = field(repr=False, default_factory=dict)

    @property
    def exit_code(self) -> int:
        return {"completed": 0, "interrupted": 130}.get(self.status, 1)


class _Extremes:
    """Per-step extremes of the tensions and slamming, slack events and time in the splash
    zone (peaks shorter than the record period are not lost), in one array that the compiled
    stepping updates too (seamujoco.sim._stepping.extremes_kernel)."""

    def __init__(self) -> None:
        self.state = _stepping.new_extremes()
        self.landing_velocity = None  # payload's vertical speed (m/s) when it first touched
        self.contact_force = 0.0  # largest normal force (N) on the payload from deck / seabed

    wire = property(lambda self: self.state[[_stepping.WIRE_MIN, _stepping.WIRE_MAX]].tolist())
    sling = property(lambda self: self.state[[_stepping.SLING_MIN,
                                              _stepping.SLING_MAX]].tolist())
    slam = property(lambda self: float(self.state[_stepping.SLAM]))
    exit = property(lambda self: float(self.state[_stepping.EXIT]))
    slack_events = property(lambda self: int(self.state[_stepping.SLACK_EVENTS]))
    splash_time = property(lambda self: float(self.state[_stepping.SPLASH_TIME]))
    snap = property(lambda self: float(self.state[_stepping.SNAP]))

    @property
    def last_vz(self) -> float:
        return float(self.state[_stepping.LAST_VZ])

    @last_vz.setter
    def last_vz(self, vz: float) -> None:
        self.state[_stepping.LAST_VZ] = vz

    def contact(self, m, d, box: int, vz: float) -> None:
        """After a step with contacts: the payload's contact force, its landing speed."""
        force = np.zeros(6)
        total = 0.0
        for i in range(d.ncon):
            c = d.contact[i]
            if c.geom1 == box or c.geom2 == box:
                mujoco.mj_contactForce(m, d, i, force)
                total += force[0]
        if total > 0.0:
            if self.landing_velocity is None:
                self.landing_velocity = abs(self.last_vz)
            self.contact_force = max(self.contact_force, total)
        self.last_vz = vz

    def update(self, tension: float, slings, splash, dt: float, t: float) -> None:
        """After each step at time t: tension (N), the four sling tensions, the payload's
        slamming and exit forces (N) and submerged fraction (seamujoco.sim._stepping
        .extremes_kernel)."""
        _stepping.extremes_kernel(self.state, tension, *slings, *splash, dt, t)


def recorded_summary(out_dir: Path, digest: str) -> dict | None:
    """The summary.json in ``out_dir`` if it is that of the scenario with ``digest`` (written
    last, atomically: its presence means the run ended), else None."""
    try:
        summary = json.loads((out_dir / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    return summary if summary.get("scenario_sha256") == digest else None


def _check_folder(out_dir: Path, digest: str, force: bool) -> None:
    """Refuse a folder that holds another run (or other files) unless forced; touches nothing."""
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(f"--out {out_dir}: is a file, not a folder")
    if out_dir.is_dir() and any(out_dir.iterdir()) and not force:
        if recorded_summary(out_dir, digest) is None:
            raise InputError(f"--out {out_dir}: holds another run (or other files); choose "
                             f"another folder or pass --force to overwrite it")


def _prepare_folder(out_dir: Path) -> None:
    """Make the folder, or invalidate the run it holds before anything new is written: its
    summary.json goes first, so that a folder is either a finished run (summary.json
    present, written last) or recognisably unfinished, whenever the process dies."""
    from seamujoco import outputs

    try:
        (out_dir / "plots").mkdir(parents=True, exist_ok=True)
        outputs.invalidate(out_dir)
    except OSError as exc:
        raise InputError(f"--out {out_dir}: cannot be written ({exc.strerror})") from None


class _WarningLog:
    """MuJoCo's warnings of this run, kept for its summary instead of MuJoCo's default
    MUJOCO_LOG.TXT in the working folder (the handler is process-wide: restored after)."""

    def __init__(self) -> None:
        self.messages: list[str] = []

    def __call__(self, message) -> None:
        text = message.decode(errors="replace") if isinstance(message, bytes) else str(message)
        if len(self.messages) < 20:
            self.messages.append(text.strip())

    def __enter__(self):
        self.previous = mujoco.get_mju_user_warning()
        mujoco.set_mju_user_warning(self)
        return self

    def __exit__(self, *_exc) -> None:
        mujoco.set_mju_user_warning(self.previous)


_RESETTING_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_BADQVEL,
                       mujoco.mjtWarning.mjWARN_BADQACC)


def _was_reset(d) -> bool:
    """Whether MuJoCo has reset the state for a non-finite position, velocity or acceleration."""
    return any(d.warning[w].number for w in _RESETTING_WARNINGS)


def _divergence(m, d, time_s: float, log: _WarningLog, channel: str | None = None,
                step_start: float | None = None) -> dict:
    """The failure of a run whose state or loads became non-finite at ``time_s``: MuJoCo's
    warning (it resets the state on NaN, inf or huge positions, velocities or accelerations)
    with the degree of freedom and its body, or the first non-finite recorded channel.
    ``step_start``: the start of the step in which MuJoCo reset; a bad position or velocity
    is then the state the step started from."""
    failure: dict = {"reason": "non-finite state", "time_s": time_s}
    for kind in _RESETTING_WARNINGS:
        stat = d.warning[kind]
        if stat.number:
            dof = int(stat.lastinfo)
            failure["warning"] = kind.name
            if step_start is not None and kind != mujoco.mjtWarning.mjWARN_BADQACC:
                failure["time_s"] = step_start
            if 0 <= dof < m.nv:
                failure["dof"] = dof
                failure["body"] = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY,
                                                    int(m.dof_bodyid[dof]))
            break
    failure["remedy"] = unstable_remedy(m, failure.get("dof"))
    if channel is not None:
        failure["reason"] = "non-finite value recorded"
        failure["channel"] = channel
    if log.messages:
        failure["mujoco_warning"] = log.messages[-1]
    return failure


def run(scenario: Scenario, out_dir, *, force: bool = False, progress: bool | None = None,
        plots: bool | None = None, compiled: bool = True) -> RunResult:
    """Run ``scenario`` and write its outputs into ``out_dir`` (README: Quick start). ``progress``:
    a progress bar on stderr (default: when stderr is a terminal). SIGINT and SIGTERM, from
    the start (the model build included), end the stepping with status "interrupted".
    ``compiled``: the steps between control instants in compiled code where they can be
    (_CompiledSteps; the outputs are the same to the bit); False: every step in Python."""
    stop = {"signal": None}

    def on_signal(signum, _frame):
        stop["signal"] = signal.Signals(signum).name

    previous = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        try:
            previous[sig] = signal.signal(sig, on_signal)
        except ValueError:  # not the main thread: no handlers
            pass
        else:
            stop["signal"] = stop["signal"] or pending(previous[sig])
    try:
        # a diverging state is caught and reported as "unstable": numpy's warnings on its
        # non-finite values would only be noise on stderr
        with _WarningLog() as log, np.errstate(all="ignore"):
            return _run(scenario, Path(out_dir), force, progress, plots, stop, log, compiled)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


class _CompiledSteps:
    """The steps from a control instant (its controller run) to the next instant or record in
    one compiled call (seamujoco.sim._stepping.advance_kernel) wherever they need nothing of
    Python: no pending event, the winch at its commanded speed, no heave compensator, the
    build-up over, the servos at rest, and the payload clear of everything it can touch (the
    contacts are read in Python)."""

    CLEARANCE = 1.0  # m between the payload and a geom it collides with (0.1 s at 10 m/s)

    def __init__(self, sim: Plant, dp: DPSimulation, driver: LiftOperator,
                 extremes: _Extremes, statistics_from: float, box: int) -> None:
        self.sim, self.dp, self.driver = sim, dp, driver
        m, d, lift_loads, hull = sim.model, sim.data, sim.lift, sim.loads
        h = lift_loads.h
        self.box = box
        self.colliders = np.array([g for g in range(m.ngeom) if g != box
                                   and m.geom_bodyid[g] != m.geom_bodyid[box]
                                   and (m.geom_contype[g] & m.geom_conaffinity[box]
                                        or m.geom_conaffinity[g] & m.geom_contype[box])],
                                  dtype=np.int64)
        half = m.geom_size[box]
        self.corners = np.array([[sx * half[0], sy * half[1], sz * half[2]]
                                 for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        self.length, self.last_payout, self.travel = np.zeros(1), np.zeros(1), np.zeros(1)
        self.x_heading = np.zeros(1)
        self.functions = _stepping.mujoco_functions()
        self._no_thrusters = (False, np.zeros(0), np.zeros(0), np.zeros(0), np.zeros((0, 6)),
                              sim.body_external)
        self._heading = (hull.slow, self.x_heading, hull_loads.HEADING_STEP)
        self._lift = (lift_loads.params, self.last_payout, lift_loads.kernel_arguments)
        self._blocks = (sim.blocks.exact, *sim.blocks.arguments)
        self._checks = (d.qacc, d.qvel)
        self._extremes = (statistics_from, extremes.state, d.sensordata,
                          int(h.segment_sensors[0]), np.array(h.sling_sensors, dtype=np.int64),
                          int(h.slide_dofs[0]), h.top_weight, d.qfrc_applied,
                          lift_loads.outputs, h.payload_dof + 2)

    def ready(self) -> bool:
        """Whether the steps to come need nothing but the state."""
        sim, driver = self.sim, self.driver
        return (not driver.pending and driver.compensator is None and not driver.servo_moving
                and sim.lift.compensator is None and sim.payout_speed == driver.speed_command
                and sim.loads.build_up.done and sim.lift.build_up.done
                and sim.data.ncon == 0 and self._clear())

    def _clear(self) -> bool:
        """The payload's box at least CLEARANCE from every geom it collides with
        (_stepping.clear_kernel)."""
        m, d = self.sim.model, self.sim.data
        return _stepping.clear_kernel(d.geom_xpos, d.geom_xmat, m.geom_aabb, self.box,
                                      self.corners, self.colliders, self.CLEARANCE)

    def advance(self, n: int) -> tuple[int, int, float]:
        """Up to n steps (advance_kernel); returns (steps counted, why it stopped, time)."""
        sim, driver, lift_loads = self.sim, self.driver, self.sim.lift
        m, d = sim.model, sim.data
        self.length[0], self.last_payout[0] = lift_loads.length, lift_loads.last_payout
        self.travel[0] = driver.reference_travel
        self.x_heading[0] = sim.loads.excitation_heading
        thruster_plant = self.dp.thrusters  # its command is a new array at each control instant
        thrusters = (self._no_thrusters if thruster_plant is None else
                     (True, thruster_plant.force, thruster_plant.command,
                      thruster_plant.decay(m.opt.timestep), thruster_plant.load,
                      sim.body_external))
        winch = (sim.payout_speed, self.length, lift_loads.p.segments, driver.max_length,
                 driver.min_length, self.travel, lift_loads.winch_arguments)
        ran, why, after = _stepping.advance_kernel(
            n, d.time, m.opt.timestep, self.functions, m._address, d._address, self._heading,
            thrusters, winch, sim.slow_gain,
            sim.step_arguments, self._lift, self._blocks, self._checks, self._extremes)
        lift_loads.length, lift_loads.last_payout = float(self.length[0]), float(
            self.last_payout[0])
        driver.reference_travel = float(self.travel[0])
        return int(ran), int(why), float(after)


class _StepLoop:
    """The run's steps. At each control instant the operator and the DP act; then the steps
    up to the next control instant or record go in one compiled call where they need
    nothing of Python (_CompiledSteps), else one step in Python. After each: the extremes,
    the record where one is due, and the checks that end a run as unstable. ``status``,
    ``failure`` and ``done`` (the steps completed with a finite state) say how it ended."""

    def __init__(self, sim: Plant, dp: DPSimulation, driver: LiftOperator,
                 recorder, extremes: _Extremes, log: _WarningLog, bar,
                 statistics_from: float, record_every: int, compiled: bool) -> None:
        self.sim, self.dp, self.driver = sim, dp, driver
        self.recorder, self.extremes, self.log, self.bar = recorder, extremes, log, bar
        self.statistics_from, self.record_every = statistics_from, record_every
        m = sim.model
        self.dt = m.opt.timestep
        self.box = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "payload_box")
        self.vz_dof = sim.lift.h.payload_dof + 2
        self.fast = (_CompiledSteps(sim, dp, driver, extremes, statistics_from, self.box)
                     if compiled else None)
        # views into MjData's fixed buffers and the lift's outputs, taken once: MjData's
        # properties make a new array at every access
        d, outputs = sim.data, sim.lift.outputs
        self._sensors, self._qvel, self._qacc = d.sensordata, d.qvel, d.qacc
        self._slings = tuple(int(a) for a in sim.lift.h.sling_sensors)
        self._splash = (outputs["slamming_N"], outputs["exit_N"], outputs["submerged_fraction"])
        self.status, self.failure = "completed", None
        self.done = 0

    def _unstable(self, failure: dict) -> None:
        self.status, self.failure = "unstable", failure

    def _after_step(self, now: float) -> None:
        """The extremes after a step, from the statistics' start."""
        if now < self.statistics_from:
            return
        d, sensors = self.sim.data, self._sensors
        a0, a1, a2, a3 = self._slings
        slam, exit_force, fraction = self._splash
        self.extremes.update(lift.wire_tension(d, self.sim.lift.h), (sensors[a0], sensors[a1],
                             sensors[a2], sensors[a3]), (slam[0], exit_force[0], fraction[0]),
                             self.dt, now)
        if d.ncon:
            self.extremes.contact(self.sim.model, d, self.box, self._qvel[self.vz_dof])
        else:
            self.extremes.last_vz = self._qvel[self.vz_dof]

    def _record_after(self, k: int) -> bool:
        """The record after step k where one is due; False (and the failure) if it found one."""
        if (k + 1) % self.record_every == 0:
            m, d = self.sim.model, self.sim.data
            bad = self.recorder.record()
            # a reset in the very first step leaves the time at dt as usual: the count
            if bad is not None or _was_reset(d):
                self._unstable(_divergence(m, d, d.time, self.log, bad))
                return False
            self.bar.advance_to(d.time)
        return True

    def run(self, steps: int, stop: dict) -> None:
        m, d = self.sim.model, self.sim.data
        bad = self.recorder.record()  # the start, as sim.forward() left it (the step redoes it)
        if bad is not None:
            self._unstable(_divergence(m, d, d.time, self.log, bad))
        total = steps if self.failure is None else 0
        k = 0
        while k < total:
            if stop["signal"]:
                self.status = "interrupted"
                self.failure = {"signal": stop["signal"], "time_s": d.time}
                break
            self.driver.update()
            self.dp.observe(k)  # at a control instant: measure and command
            if self.fast is not None and self.fast.ready():
                k, then = self._compiled_steps(k, total)
                if then == "stop":
                    break
                if then == "next":
                    continue
                # "python": this very step needs Python (a heading update, a winch limit)
            if not self._python_step(k):
                break
            self.done = k = k + 1
            if self.driver.stop:
                break
        if self.failure is None and (_was_reset(d) or not (math.isfinite(d.qpos.sum())
                                                           and math.isfinite(d.qvel.sum()))):
            self._unstable(_divergence(m, d, d.time, self.log))
            self.done -= 1
        if self.status in ("completed", "interrupted"):
            self.dp.observe(self.done)  # the controller's row at the last instant, as the others

    def _compiled_steps(self, k: int, total: int) -> tuple[int, str]:
        """The steps up to the next control instant or record, in one compiled call; the
        step count after them and what comes next: "next" (the next control instant),
        "python" (this step needs Python) or "stop" (a failure)."""
        d, dp, dt = self.sim.data, self.dp, self.dt
        n = min(dp.steps_per_control - k % dp.steps_per_control,
                self.record_every - k % self.record_every, total - k)
        if dp.thrusters is None:
            dp.apply_direct()
        ran, why, after = self.fast.advance(n)
        k += ran
        # as in the Python steps, a step counts once its record (where one is due) passed
        self.done = k - 1 if why == _stepping.DONE else k
        if why == _stepping.NON_FINITE:
            self._unstable(_divergence(self.sim.model, d, after + dt, self.log,
                                       step_start=after))
            return k, "stop"
        if why in (_stepping.HEADING, _stepping.WINCH_LIMIT):
            # the next step needs Python: the next pass takes it, or this one if none ran
            return k, "next" if ran else "python"
        if why == _stepping.AT_REST:  # taken, not yet counted: a reset, or at rest
            if d.time < after - 0.5 * dt:
                self._unstable(_divergence(self.sim.model, d, after, self.log,
                                           step_start=after - dt))
                return k, "stop"
            self._after_step(d.time)
            k += 1
        if not self._record_after(k - 1):
            return k, "stop"
        self.done = k
        return k, "next"

    def _python_step(self, k: int) -> bool:
        """Step k in Python (the DP's thrusters, the plant's step); False on a failure."""
        d = self.sim.data
        started = d.time
        self.dp.step_plant()
        # MuJoCo resets a non-finite state (time back to 0) and warns; a non-finite
        # acceleration is caught here before it reaches the state
        now = d.time
        if now < started + 0.5 * self.dt or not math.isfinite(self._qacc[0]):
            self._unstable(_divergence(self.sim.model, d, started + self.dt, self.log,
                                       step_start=started))
            return False
        self._after_step(now)
        return self._record_after(k)


def _run(scenario: Scenario, out_dir: Path, force: bool, progress: bool | None,
         plots: bool | None, stop: dict, log: _WarningLog, compiled: bool) -> RunResult:
    from seamujoco import outputs

    digest = scenario_digest(scenario)
    _check_folder(out_dir, digest, force)
    sc = scenario
    env = Environment.realise(sc)
    vessel = vessel_for(sc, env)
    dt = sc.solver.timestep_s
    sim = build_plant(sc, env, vessel=vessel)
    if sc.starts_on_steady_state():
        sim.start_on_steady_state()
    dp = dp_for(sc, sim)
    driver = LiftOperator(sc, sim)
    recorder = outputs.Recorder(sim, driver)
    sim.forward()  # the loads at the start: for the stability check and the first row

    def build(step: float):
        trial = build_plant(sc, env, step, vessel)
        trial.forward()
        return trial.model, trial.data

    check_time_step(sim.model, sim.data, dt, build)
    extremes = _Extremes()
    declarations = [sim.loads.declaration, sim.lift.declaration]
    fingerprint = env.fingerprint()
    steps = round(sc.duration_s / dt)
    record_every = round(sc.output.record_period_s / dt)
    records = steps // record_every + 1
    check_memory(records * recorder.bytes_per_record(),
                 f"duration_s = {sc.duration_s:g}: {records:.3g} records "
                 f"(output.record_period_s = {sc.output.record_period_s:g})",
                 "raise output.record_period_s or split the run")
    if stop["signal"]:  # interrupted before a step: the folder is left as it was
        raise KeyboardInterrupt
    _prepare_folder(out_dir)  # only now: bad input found while building leaves it untouched

    cpu0, wall0 = time.process_time(), time.perf_counter()
    bar = outputs.progress_bar(sc.duration_s, progress)
    statistics_start, statistics_reason = sc.statistics_start()
    loop = _StepLoop(sim, dp, driver, recorder, extremes, log, bar, statistics_start - 1e-9,
                     record_every, compiled)
    # Python's cycle collector would scan the growing record tables over and over (3 % of
    # a long run) for cycles the loop does not make: off while stepping
    collecting = gc.isenabled()
    gc.disable()
    try:
        loop.run(steps, stop)
    finally:
        bar.close()
        if collecting:
            gc.enable()
    status, failure, done = loop.status, loop.failure, loop.done
    cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0

    seen = [dec for dec in declarations if dec.fingerprint != fingerprint]
    if seen and status == "completed":
        status = "failed"
        failure = {"reason": "a model saw another environment",
                   "models": [dec.name for dec in seen]}
    tables = recorder.tables(dp)
    summary = outputs.summary(sc, env, status, failure, tables, extremes, declarations,
                              simulated=done * dt, cpu=cpu, wall=wall,
                              static_tension=recorder.static_tension, digest=digest,
                              events=driver.log,
                              heave_compensation=driver.compensation_summary(done),
                              statistics_from=(statistics_start, statistics_reason))
    outputs.write(out_dir, env, tables, summary, recorder.replay(), to_input_dict(sc),
                  plots=sc.output.plots if plots is None else plots)
    return RunResult(status, out_dir, summary, tables)
