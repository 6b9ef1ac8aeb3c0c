"""A scenario run end to end: scenario -> Environment -> model -> step loop -> recorder ->
outputs (seamujoco.runs.outputs).

The plant is the vessel with the lift in MuJoCo (seamujoco.plant.plant), built from the
scenario by seamujoco.plant.from_scenario; the DP (seamujoco.control.dp_loop) and the crane operator
(seamujoco.control.operator) are the controllers.
"""

from __future__ import annotations

import gc
import hashlib
import json
import math
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from seamujoco.control.operator import LiftOperator
from seamujoco.environment import Environment
from seamujoco.errors import InputError, check_memory
from seamujoco.interrupt import pending
from seamujoco.model import lift
from seamujoco.plant import _step_kernel
from seamujoco.plant.from_scenario import build_plant, dp_for, vessel_for
from seamujoco.plant.plant import Plant, geom_box_corners
from seamujoco.plant.stability import check_time_step, unstable_remedy
from seamujoco.progress import progress_bar
from seamujoco.runs.outputs import payload_contact_force
from seamujoco.scenario.schema import Scenario, to_input_dict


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
    stepping updates too (seamujoco.plant._step_kernel.extremes_kernel)."""

    LIFT_OFF_WINDOW = 2.0  # s after lift-off in which the wire's peak is its dynamic load

    def __init__(self, on_deck: bool = False) -> None:
        self.state = _step_kernel.new_extremes()
        self.landing_velocity = None  # payload's vertical speed (m/s) when it first touched
        self.contact_force = 0.0  # largest normal force (N) on the payload from deck / seabed
        self.contact_impulse = 0.0  # the normal force's integral over time (N s)
        self.hull_contact_force = 0.0  # largest normal force (N) from the hull, off the deck
        self.on_deck = on_deck  # started on the deck, not yet lifted off
        self.resting = False  # the deck's contact seen
        self.lift_off = None  # time (s) the payload left the deck
        self.lift_off_tension = 0.0  # the wire's largest tension (N) in the LIFT_OFF_WINDOW

    wire = property(lambda self: self.state[[_step_kernel.WIRE_MIN, _step_kernel.WIRE_MAX]].tolist())
    sling = property(lambda self: self.state[[_step_kernel.SLING_MIN,
                                              _step_kernel.SLING_MAX]].tolist())
    slam = property(lambda self: float(self.state[_step_kernel.SLAM]))
    exit = property(lambda self: float(self.state[_step_kernel.EXIT]))
    slack_events = property(lambda self: int(self.state[_step_kernel.SLACK_EVENTS]))
    splash_time = property(lambda self: float(self.state[_step_kernel.SPLASH_TIME]))
    snap = property(lambda self: float(self.state[_step_kernel.SNAP]))

    def watch(self, sim: Plant, statistics_from: float) -> _step_kernel.Watch:
        """What the plant's step updates these from, after each step from statistics_from
        (s) on."""
        d, lift_loads = sim.data, sim.lift
        h = lift_loads.handles
        return _step_kernel.Watch(statistics_from, self.state, d.sensordata, d.qfrc_applied,
                                  int(h.segment_sensors[0]),
                                  np.array(h.sling_sensors, dtype=np.int64),
                                  np.zeros(len(h.sling_sensors)), int(h.slide_dofs[0]),
                                  h.top_weight, lift_loads.outputs, h.payload_dof + 2)

    def contact(self, m, d, payload: int, total: float, taken: int) -> None:
        """After ``taken`` steps ending with the payload's contact force ``total`` (N, on any
        of its geoms, body ``payload``): its largest, its impulse, its landing speed (its
        vertical speed before the step; a landing after its lift-off from the deck)."""
        self.contact_impulse += total * m.opt.timestep * taken
        if total > 0.0:
            if self.landing_velocity is None and not self.on_deck:
                self.landing_velocity = abs(float(self.state[_step_kernel.PREVIOUS_VZ]))
            self.contact_force = max(self.contact_force, total)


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
    from seamujoco.io.files import preparing_out
    from seamujoco.runs import outputs

    with preparing_out(out_dir):
        (out_dir / "plots").mkdir(parents=True, exist_ok=True)
        outputs.invalidate(out_dir)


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
    ``compiled``: the steps between the controllers' instants many to a call of the plant's
    advance where no controller acts between them (_StepLoop; the outputs are the same to the
    bit); False: one step a call."""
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


class _PayloadContacts:
    """A step hook: the payload's contacts, which MuJoCo's C code finds and Python reads. The
    steps run one a call while the payload is within CLEARANCE of anything it collides with;
    after each, the contact force and the landing speed (_Extremes.contact)."""

    CLEARANCE = 1.0  # m between the payload and a geom it collides with (0.1 s at 10 m/s)

    def __init__(self, sim: Plant, extremes: _Extremes, statistics_from: float) -> None:
        self.sim, self.extremes, self.statistics_from = sim, extremes, statistics_from
        m = sim.model
        payload = self.payload = sim.lift.handles.payload
        self.vessel = sim.handles.body
        self.geoms = [int(g) for g in np.flatnonzero(m.geom_bodyid == payload)]
        # each of the payload's geoms (the box, or each part) with its bounding box's corners
        # and the geoms it collides with
        self.checks = []
        for geom in self.geoms:
            colliders = np.array([g for g in range(m.ngeom) if m.geom_bodyid[g] != payload
                                  and (m.geom_contype[g] & m.geom_conaffinity[geom]
                                       or m.geom_conaffinity[g] & m.geom_contype[geom])],
                                 dtype=np.int64)
            self.checks.append((geom, geom_box_corners(m, geom), colliders))

    def before_steps(self, k: int) -> None:
        pass

    def steps_free(self, k: int) -> float:
        """One while a contact is or could be made: none, and each of the payload's geoms at
        least CLEARANCE from every geom it collides with (_step_kernel.clear_kernel)."""
        m, d = self.sim.model, self.sim.data
        if d.ncon:
            return 1
        for geom, corners, colliders in self.checks:
            if not _step_kernel.clear_kernel(d.geom_xpos, d.geom_xmat, m.geom_aabb, geom,
                                             corners, colliders, self.CLEARANCE):
                return 1
        return math.inf

    def after_steps(self, k: int, taken: int) -> None:
        m, d, ex = self.sim.model, self.sim.data, self.extremes
        total, hull = (payload_contact_force(m, d, self.payload, self.vessel) if d.ncon
                       else (0.0, 0.0))
        if not ex.on_deck:  # against the hull once off the deck (or hanging from the start)
            ex.hull_contact_force = max(ex.hull_contact_force, hull)
        if ex.on_deck and total > 0.0:
            ex.resting = True  # the deck carries it (the contact found its footing)
        elif ex.on_deck and ex.resting:  # off the deck: lift-off
            ex.on_deck, ex.lift_off = False, float(d.time)
        if ex.lift_off is not None and d.time <= ex.lift_off + ex.LIFT_OFF_WINDOW:
            ex.lift_off_tension = max(ex.lift_off_tension,
                                      lift.wire_tension(d, self.sim.lift.handles))
        if d.ncon and d.time >= self.statistics_from:
            ex.contact(m, d, self.payload, total, taken)


class _Records:
    """A step hook: the recorder's row every ``record_every`` steps, the progress bar with
    it; a row that is not finite, or a state MuJoCo has reset, is the run's failure."""

    def __init__(self, sim: Plant, recorder, record_every: int, log: _WarningLog, bar) -> None:
        self.sim, self.recorder, self.record_every = sim, recorder, record_every
        self.log, self.bar = log, bar

    def before_steps(self, k: int) -> None:
        pass

    def steps_free(self, k: int) -> int:
        return self.record_every - k % self.record_every

    def after_steps(self, k: int, taken: int) -> dict | None:
        if k % self.record_every:
            return None
        m, d = self.sim.model, self.sim.data
        bad = self.recorder.record()
        # a reset in the very first step leaves the time at dt as usual: the count
        if bad is not None or _was_reset(d):
            return _divergence(m, d, d.time, self.log, bad)
        self.bar.advance_to(d.time)
        return None


class _StepLoop:
    """The run's steps: the plant's ``advance`` between its step hooks' instants.

    A step hook, as dm_control's composer has them, has ``before_steps(k)`` (act before
    step k), ``steps_free(k)`` (how many steps from k may run before it must act again) and
    ``after_steps(k, taken)`` (after the steps up to k, the last call having taken
    ``taken``; it may return a failure that ends the run as unstable). In order: the crane
    operator (seamujoco.control.operator), the DP (seamujoco.control.dp_loop), the payload's
    contacts and the records. A call of ``advance`` takes as many steps as every hook lets
    run, in one compiled call: one where a hook acts at every step (the operator with an
    event pending or heave compensation; contacts near), up to the next control instant or
    record otherwise. ``compiled`` False: one step a call, the same outputs to the bit.
    ``until()``: whether the run ends now (the schedule's stop). ``status``, ``failure`` and
    ``done`` (the steps completed with a finite state) say how it ended."""

    def __init__(self, sim: Plant, hooks: list, watch: _step_kernel.Watch, log: _WarningLog,
                 compiled: bool, until) -> None:
        self.sim, self.hooks, self.watch, self.log = sim, hooks, watch, log
        self.compiled, self.until = compiled, until
        self.dt = sim.model.opt.timestep
        self.status, self.failure = "completed", None
        self.done = 0

    def _unstable(self, failure: dict) -> None:
        self.status, self.failure = "unstable", failure

    def run(self, steps: int, stop: dict, first_row: str | None) -> None:
        """``steps`` steps, unless ``stop`` gets a signal; first_row: the first record's
        non-finite channel, or None."""
        m, d = self.sim.model, self.sim.data
        if first_row is not None:
            self._unstable(_divergence(m, d, d.time, self.log, first_row))
        total = steps if self.failure is None else 0
        k = 0
        while k < total:
            if stop["signal"]:
                self.status = "interrupted"
                self.failure = {"signal": stop["signal"], "time_s": d.time}
                break
            for hook in self.hooks:
                hook.before_steps(k)
            n = min(total - k, *(hook.steps_free(k) for hook in self.hooks)) \
                if self.compiled else 1
            k = self._advance(k, int(n))
            if self.failure is not None:
                break
            self.done = k
            if self.until():
                break
        if self.failure is None and (_was_reset(d) or not (math.isfinite(d.qpos.sum())
                                                           and math.isfinite(d.qvel.sum()))):
            self._unstable(_divergence(m, d, d.time, self.log))
            self.done -= 1

    def _advance(self, k: int, n: int) -> int:
        """Up to n steps from step k (the plant's advance), then the hooks' after_steps; the
        step count after them (self.failure set where they failed)."""
        sim, d, dt = self.sim, self.sim.data, self.dt
        ran, why, after = sim.advance(n, self.watch)
        # the steps that ended with a finite state; the last of n counts once its record
        # (where one is due) has passed
        self.done = k + ran - (why == _step_kernel.DONE)
        if why == _step_kernel.NON_FINITE:
            self._unstable(_divergence(sim.model, d, after + dt, self.log, step_start=after))
            return k + ran
        # MuJoCo resets a non-finite state (time back to 0) and warns
        if d.time < after - 0.5 * dt:
            self._unstable(_divergence(sim.model, d, after, self.log, step_start=after - dt))
            return k + ran
        taken = ran
        if why == _step_kernel.AT_REST:  # taken, at rest: counted here, its extremes too
            _step_kernel.watch_kernel(self.watch, d.qvel, dt, d.time)
            taken += 1
        elif why == _step_kernel.WINCH_LIMIT and ran == 0:
            raise RuntimeError("the winch stopped at a limit its operator had let pass")
        k += taken
        for hook in self.hooks:
            failure = hook.after_steps(k, taken)
            if failure is not None:
                self._unstable(failure)
                break
        return k


def _crane_warnings(sc: Scenario, tables: dict, extremes: _Extremes) -> list[str]:
    """A line, also on stderr, where the wire's tension exceeded the crane's safe working
    load: its peak (the records' or, past the statistics' start, the steps') and when."""
    limit = sc.crane.safe_working_load_N
    crane = tables.get("crane", {})
    if limit is None or not len(crane.get("wire_tension_N", ())):
        return []
    tension = crane["wire_tension_N"]
    peak = max(float(np.max(tension)), extremes.wire[1] if math.isfinite(extremes.wire[1])
               else 0.0)
    if peak <= limit:
        return []
    first = float(crane["time_s"][np.argmax(tension > limit)]) if np.any(tension > limit) else None
    when = f", first at t = {first:.1f} s" if first is not None else ""
    line = (f"the crane's safe working load was exceeded: the wire reached {peak / 1e3:.4g} kN "
            f"against crane.safe_working_load_N = {limit / 1e3:.4g} kN{when}")
    print(f"warning: {line}", file=sys.stderr)
    return [line]


TUGGER_OVERLOAD = 1.5  # a tugger line pulling more than this times its set tension is said


def _tugger_warnings(sc: Scenario, tables: dict, events: list[dict]) -> list[str]:
    """A line each, also on stderr, for a tugger line that went slack (its winch outrun
    hauling in: the payload came at it faster than its speed) or pulled over TUGGER_OVERLOAD
    times its tension (outrun paying out), from the records up to its release."""
    payload = tables.get("payload", {})
    lines = []
    for tugger in sc.tuggers:
        tension = payload.get(f"tugger_{tugger.name}_tension_N")
        if tension is None or not len(tension):
            continue
        released = [e["time_s"] for e in events if e.get("tugger") == tugger.name]
        if released:
            tension = tension[payload["time_s"] < released[0]]
            if not len(tension):
                continue
        slack = int(np.sum((tension[1:] <= 0.0) & (tension[:-1] > 0.0)))
        if slack:
            lines.append(f"tugger {tugger.name} went slack {slack} time{'s' if slack > 1 else ''}: "
                         f"the payload came at it faster than its winch hauls in "
                         f"({tugger.max_speed_m_s:g} m/s)")
        peak = float(np.max(tension))
        if peak > TUGGER_OVERLOAD * tugger.tension_N:
            lines.append(f"tugger {tugger.name} pulled {peak / 1e3:.4g} kN, over its "
                         f"{tugger.tension_N / 1e3:.4g} kN: the payload left faster than its "
                         f"winch pays out ({tugger.max_speed_m_s:g} m/s)")
    for line in lines:
        print(f"warning: {line}", file=sys.stderr)
    return lines


def _payload_warnings(sc: Scenario) -> list[str]:
    """The payload's warnings (seamujoco.hydro.parts.payload_warnings), each printed as a
    line on stderr before the run steps, and kept for its summary."""
    import sys

    from seamujoco.hydro import parts

    c = sc.constants
    props = parts.mass_properties(sc.payload, parts.parts_of(sc.payload, Path(".")),
                                  c.rho_water, c.g)
    warnings = parts.payload_warnings(props, c.rho_water)
    for line in warnings:
        print(f"warning: {line}", file=sys.stderr, flush=True)
    return warnings


def _run(scenario: Scenario, out_dir: Path, force: bool, progress: bool | None,
         plots: bool | None, stop: dict, log: _WarningLog, compiled: bool) -> RunResult:
    from seamujoco.runs import outputs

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
    warnings = _payload_warnings(sc)
    extremes = _Extremes(on_deck=sc.payload.start == "deck")
    declarations = [sim.hull.declaration, sim.lift.declaration]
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
    bar = progress_bar(sc.duration_s, progress)
    statistics_start, statistics_reason = sc.statistics_start()
    statistics_from = statistics_start - 1e-9
    hooks = [driver, dp, _PayloadContacts(sim, extremes, statistics_from),
             _Records(sim, recorder, record_every, log, bar)]
    loop = _StepLoop(sim, hooks, extremes.watch(sim, statistics_from), log, compiled,
                     until=lambda: driver.stop)
    # Python's cycle collector would scan the growing record tables over and over (3 % of
    # a long run) for cycles the loop does not make: off while stepping
    collecting = gc.isenabled()
    gc.disable()
    try:
        loop.run(steps, stop, recorder.record())  # the first row: the start as forward() left it
        if loop.status in ("completed", "interrupted"):
            dp.observe(loop.done)  # the controller's row at the last instant, as the others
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
    warnings = [*warnings, *_crane_warnings(sc, tables, extremes), *_tugger_warnings(sc, tables, driver.log)]
    summary = outputs.summary(sc, env, status, failure, tables, extremes, declarations,
                              simulated=done * dt, cpu=cpu, wall=wall,
                              static_tension=recorder.static_tension, digest=digest,
                              events=driver.log,
                              heave_compensation=driver.compensation_summary(done),
                              statistics_from=(statistics_start, statistics_reason),
                              warnings=warnings)
    outputs.write(out_dir, env, tables, summary, recorder.replay(), to_input_dict(sc),
                  plots=sc.output.plots if plots is None else plots, jets=dp.jets_view())
    return RunResult(status, out_dir, summary, tables)
