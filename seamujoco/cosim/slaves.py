"""seamujoco's models as FMI 2.0 co-simulation slaves (pythonfmu), split as in the paper's
Fig. 3: the shared environment, the vessel (hull, Cummins, restoring, excitation from the
received components, with its DP: reference model, wave filter, PID and allocation) and the
lifting equipment (crane, winch, wire, slings and payload in MuJoCo, the model that
``seamujoco run`` builds, driven by the vessel's motion).

Each slave reads what it needs from its FMU's resources folder (``cosim.json`` and the
scenario or the environment realisation), so an FMU needs no file at run time. The
consumers build their sea from the ports only: constants and wave components as received
(level 0 and 3), current and wind at their query points each communication step (level 2);
they output the fingerprint of what they received and used (:mod:`seamujoco.cosim.ports`),
and mark it changed when the received content changes during the run.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

from seamujoco.cosim import ports
from seamujoco.cosim.ports import cross

_OUT, _IN = Fmi2Causality.output, Fmi2Causality.input
_DISCRETE, _CONTINUOUS = Fmi2Variability.discrete, Fmi2Variability.continuous
_CONSTANT_NAMES = tuple(c[0] for c in ports.CONSTANTS)


_HELD: list[dict] = []
MAX_LOGGED = 400  # characters of an error line


def reported(step):
    """A slave's do_step whose exception becomes one logged error line and False (the FMU's
    binary returns fmi2Error), never an exception through pythonfmu's runtime, which makes
    it fmi2Fatal (and ecos crashed in that handling)."""
    import functools

    @functools.wraps(step)
    def guarded(self, current_time, step_size):
        try:
            return step(self, current_time, step_size)
        except Exception as exc:  # a model's error of any kind: the host gets it as a line
            line = " ".join(f"{type(exc).__name__} at t = {current_time!r} s: {exc}".split())
            self.log(line[:MAX_LOGGED], Fmi2Status.error)
            return False

    return guarded


def internal_steps(step_size: float, timestep: float) -> int:
    """The model's time steps in a communication step of ``step_size`` (s): a whole number
    of ``timestep`` (to 1e-9 of it), at least one; else ValueError saying both (the FMUs
    declare canHandleVariableCommunicationStepSize, and a step they cannot take exactly is
    refused, never rounded: 0.0075 s at 0.005 s ran the vessel's clock a third fast)."""
    count = step_size / timestep
    steps = round(count)
    if steps < 1 or abs(count - steps) > 1e-9 * max(1.0, count):
        raise ValueError(f"communication step {step_size!r} s: must be a whole multiple of the "
                         f"model's time step solver.timestep_s = {timestep!r} s")
    return steps


def _freeze_garbage_collection() -> None:
    """Once a model is built: the objects made so far (the models, numba's and MuJoCo's
    modules) left out of Python's garbage collection, which otherwise scans them all at
    each full collection (a tenth of a co-simulation's stepping: the DP's records grow
    each control instant and so call for full collections). gc.freeze: the host's
    objects too, where the host is Python; they are only never scanned, still freed by
    their reference counts."""
    import gc

    gc.freeze()


def _fast_ports_slot(slave) -> tuple | None:
    """(the FMU's binary, this instance's slot in it) where the slave is being made by
    seamujoco's FMI 2 binary (its fmi2Instantiate is running, on this thread), else None
    (pythonfmu's binary alone, a slave made in Python)."""
    import ctypes

    binary = (Path(slave.resources).parent / "binaries" / "linux64"
              / f"{type(slave).__name__}.so")
    if not binary.is_file():
        return None
    try:
        library = ctypes.CDLL(str(binary))  # the host's copy, already loaded
        claim = library.seamujoco_fast_slot
    except (OSError, AttributeError):
        return None
    claim.restype = ctypes.c_int
    slot = claim()
    return (library, slot) if slot >= 0 else None


def hold(namespace: dict) -> None:
    """Keep a reference to an FMU loader's module dict for each time pythonfmu's runtime
    executes the loader (see seamujoco.cosim.build._loader): its findClass releases one
    reference to that dict it does not own."""
    _HELD.append(namespace)


class _PortSlave(Fmi2Slave):
    """Real ports kept in one array indexed by value reference (get/set in one call), with
    a unit per port for the model description."""

    author = "seamujoco"
    license = "MIT"

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.units: dict[int, str] = {}
        self._real = np.zeros(0)
        self._strings: dict[int, str] = {}
        self._integers: dict[int, int] = {}
        self.vr: dict[str, int] = {}
        self._refs: dict[tuple[str, ...], np.ndarray] = {}
        self.config = json.loads((Path(self.resources) / "cosim.json").read_text())
        self._fast = _fast_ports_slot(self)
        # [0] gets and [1] sets in the binary, [2] a set since the slave last looked, [3]
        # such a set leaves the next get to the slave (fmi2_shim.c); all 0 until handed over
        self.fast_flags = np.zeros(4)

    def hand_over_ports(self, sets_leave_gets: bool = False) -> None:
        """From now on the FMU's binary reads and writes the real ports itself, without a
        Python call (fmi2_shim.c's fast ports; nothing where the slave runs without it):
        the buffer stays this one from here on. sets_leave_gets: a set makes the next get
        this slave's (fast_flags[2] says a set happened since it last looked)."""
        if self._fast is None:
            return
        import ctypes

        library, slot = self._fast
        self._is_real = np.zeros(self._real.size, dtype=np.uint8)
        self._is_real[list(self.units)] = 1
        self.fast_flags[:] = (1.0, 1.0, 0.0, 1.0 if sets_leave_gets else 0.0)
        handed = library.seamujoco_fast_ports(
            ctypes.c_int(slot), ctypes.c_void_p(self._real.ctypes.data),
            ctypes.c_void_p(self._is_real.ctypes.data), ctypes.c_size_t(self._real.size),
            ctypes.c_void_p(self.fast_flags.ctypes.data))
        if not handed:
            self._fast = None

    # ---- registration --------------------------------------------------------------------
    def _real_port(self, name, causality, unit, description, start=0.0,
                   variability=_CONTINUOUS) -> int:
        ref = len(self.vars)
        if ref >= self._real.size:  # grown in blocks while the ports are registered
            self._real = np.concatenate([self._real, np.zeros(max(64, ref + 1))])
        self._real[ref] = start
        var = Real(name, causality=causality, variability=variability,
                   description=description, start=start if causality == _IN else None,
                   getter=lambda: self._real[ref],
                   setter=lambda v: self._real.__setitem__(ref, v))
        self.register_variable(var, nested=False)
        self.units[ref] = unit
        self.vr[name] = ref
        return ref

    def _string_port(self, name, causality, description, start="") -> int:
        ref = len(self.vars)
        self._strings[ref] = start
        strings = self._strings
        var = String(name, causality=causality, variability=_DISCRETE, description=description,
                     start=start if causality == _IN else None,
                     getter=lambda: strings[ref], setter=lambda v: strings.__setitem__(ref, v))
        self.register_variable(var, nested=False)
        self.vr[name] = ref
        return ref

    def _integer_port(self, name, causality, description, start=0) -> int:
        ref = len(self.vars)
        self._integers[ref] = start
        ints = self._integers
        var = Integer(name, causality=causality, variability=_DISCRETE, description=description,
                      start=start if causality == _IN else None,
                      getter=lambda: ints[ref], setter=lambda v: ints.__setitem__(ref, int(v)))
        self.register_variable(var, nested=False)
        self.vr[name] = ref
        return ref

    def get_real(self, vrs):
        return self._real[list(vrs)].tolist()

    def set_real(self, vrs, values):
        self._real[list(vrs)] = values

    def refs(self, names: tuple[str, ...]) -> np.ndarray:
        """The value references of ``names`` (a tuple), looked up once."""
        found = self._refs.get(names)
        if found is None:
            found = self._refs[names] = np.array([self.vr[n] for n in names], dtype=np.int64)
        return found

    def value(self, name: str) -> float:
        return float(self._real[self.vr[name]])

    def set_value(self, name: str, value: float) -> None:
        self._real[self.vr[name]] = value

    def values(self, names: tuple[str, ...]) -> np.ndarray:
        return self._real[self.refs(names)]

    def set_values(self, names: tuple[str, ...], values) -> None:
        self._real[self.refs(names)] = values


class _EnvironmentConsumer(_PortSlave):
    """A model that consumes the environment's ports: constants, depth, K wave components,
    and current and wind at query points whose positions it sends (position feedback)."""

    def _consumer_ports(self, components: int, flow_points: tuple[str, ...]) -> None:
        first = len(self.vars)  # the level 0 and 3 ports take the references from here on
        for name, unit, text in (*ports.CONSTANTS, *ports.SEA_SCALARS):
            self._real_port(name, _IN, unit, f"received: {text}", start=0.0,
                            variability=_DISCRETE)
        self._integer_port("wave_count", _IN, "received: number of wave components sent")
        for k in range(1, components + 1):
            for field, unit, text in ports.WAVE_FIELDS:
                self._real_port(ports.wave_name(k, field), _IN, unit,
                                f"received: wave component {k}, {text}", variability=_DISCRETE)
        self._jet_slots = int(self.config.get("jets", 0))  # level 4: told the jet law
        if self._jet_slots:
            self._integer_port("jet_count", _IN, "received: number of jet slots (level 4)")
            name, unit, text = ports.JET_SPREADING
            self._real_port(name, _IN, unit, f"received: {text}", variability=_DISCRETE)
        # their values (wave_count's and jet_count's references zeros among them), compared
        # at each step
        self._content = slice(first, len(self.vars))
        for point in flow_points:
            for axis in ports.AXES:
                self._real_port(f"{point}.{axis}", _OUT, "m",
                                f"position where this model asks for {point.split('_')[0]}, "
                                f"world {axis}")
            for axis in ports.AXES:
                self._real_port(f"{point}.current_{axis}", _IN, "m/s",
                                f"received: current velocity at {point}, world {axis}")
                self._real_port(f"{point}.wind_{axis}", _IN, "m/s",
                                f"received: wind velocity at {point}, world {axis}")
        self._string_port("environment_fingerprint_used", _OUT,
                          "fingerprint of the environment content received and used "
                          "(level 0 and 3 ports)")
        self.components = components
        self._received = None
        self._wave_names = {f: tuple(ports.wave_name(k, f) for k in range(1, components + 1))
                            for f, _u, _t in ports.WAVE_FIELDS}
        self._flow_names = {p: tuple(tuple(f"{p}.{q}_{a}" for a in ports.AXES)
                                     for q in ("current", "wind")) for p in flow_points}

    def missing_inputs(self) -> str | None:
        """A line naming the environment's constants that have not been received (zero: not
        connected, or not set before this step), None when all are there."""
        missing = [n for n, v in zip(_CONSTANT_NAMES, self.values(_CONSTANT_NAMES), strict=True)
                   if n != "nu_water" and not v > 0.0]
        if not missing:
            return None
        return (f"received {', '.join(f'{n} = 0' for n in missing)}: connect the environment's "
                "constants to this model and set them before its first step")

    def _received_counts(self) -> tuple[int, int]:
        """The wave and jet counts received (integers: not among the real ports)."""
        jets = self._integers[self.vr["jet_count"]] if self._jet_slots else 0
        return self._integers[self.vr["wave_count"]], jets

    def _received_content(self) -> tuple:
        k = min(self.components, self._integers[self.vr["wave_count"]])
        fields = {f: self.values(names)[:k] for f, names in self._wave_names.items()}
        constants = self.values(_CONSTANT_NAMES)
        jets = self._received_counts()[1]
        law = (jets, self.value(ports.JET_SPREADING[0]) if jets else 0.0)
        return constants, self.value("water_depth"), self.value(ports.BUILD_UP[0]), fields, law

    def received_environment(self, flow):
        """An Environment of what the ports carry now (constants, depth, components), with a
        uniform current and steady wind (``flow``: current and wind (3,) each, m/s), which
        the step loop updates from the ports. Its port fingerprint is the one used."""
        from seamujoco.environment import Environment
        from seamujoco.environment.current import CurrentField
        from seamujoco.environment.environment import Constants
        from seamujoco.environment.waves import WaveComponents
        from seamujoco.environment.wind import WindField

        constants, depth, build_up, w, jets = self._received_content()
        self._received = (self._real[self._content].copy(), self._received_counts())
        current, wind = flow
        env = Environment(
            Constants(*constants.tolist()),
            CurrentField("uniform", speed=float(math.hypot(current[0], current[1])),
                         direction=float(math.atan2(current[1], current[0])),
                         water_depth=depth),
            WindField(speed=float(math.hypot(wind[0], wind[1])),
                      direction=float(math.atan2(wind[1], wind[0])), profile="uniform"),
            WaveComponents(w["amplitude"], w["omega"], w["direction"], w["phase"],
                           np.zeros_like(w["omega"]), w["wavenumber"]),
            depth, self.config.get("stretching", "wheeler"), build_up=build_up)
        self._strings[self.vr["environment_fingerprint_used"]] = ports.port_fingerprint(
            constants, depth, w["amplitude"], w["omega"], w["wavenumber"], w["direction"],
            w["phase"], build_up, jets)
        return env

    def received_changed(self) -> bool:
        """Whether the content received now differs from the content used."""
        values, counts = self._received
        return not (counts == self._received_counts()
                    and np.array_equal(values, self._real[self._content]))

    def check_received(self) -> None:
        """The content received must stay the content used: else the fingerprint says so."""
        if self.received_changed():
            self._strings[self.vr["environment_fingerprint_used"]] = "changed during the run"

    # ---- the start and the steps (the models' own parts: _prepare, _advance, _publish) -----
    started = False  # whether the first step has been taken
    _unprepared = None  # the line of a start that failed before the first step

    def inputs_ready(self) -> bool:
        """Whether what the model needs to start has been received (the constants)."""
        return self.missing_inputs() is None

    def _prepare(self) -> None:
        """Before the first step, with the inputs ready: the model built on what it has
        received (again where that changed), its outputs its start state."""
        raise NotImplementedError

    def _prepared_quietly(self) -> None:
        """The start prepared as soon as the inputs are there, so that a master reading the
        outputs in initialisation (libcosim iterates set and get there) passes each model's
        start state on to the next, the lift the vessel's motion and the vessel the lift's
        load; an error is logged once and said again at the first step."""
        if self.started or self._unprepared is not None or not self.inputs_ready():
            return
        try:
            self._prepare()
        except Exception as exc:  # said again, as the step's error, at the first step
            self._unprepared = " ".join(f"{type(exc).__name__}: {exc}".split())[:MAX_LOGGED]
            self.log(f"the model could not start: {self._unprepared}", Fmi2Status.error)

    def get_real(self, vrs):
        if not self.started:
            self._prepared_quietly()
        return super().get_real(vrs)

    def exit_initialization_mode(self):
        self._prepared_quietly()

    def refusal(self, step_size: float) -> str | None:
        """The line refusing a step: one the model cannot take exactly, or a first step
        before the constants arrived (a division by a zero density otherwise)."""
        try:
            internal_steps(step_size, self.timestep)
        except ValueError as exc:
            return str(exc)
        return None if self.started else self.missing_inputs()

    @reported
    def do_step(self, current_time, step_size):
        refusal = self.refusal(step_size)
        if refusal is not None:  # one line; pythonfmu returns fmi2Discard, the loader Error
            self.log(refusal, Fmi2Status.error)
            return False
        if not self.started:
            self._prepare()
            _freeze_garbage_collection()
            self.started = True
            self.hand_over_ports()  # the gets no longer prepare the start
        self.check_received()
        self._advance(step_size)
        self.time = current_time + step_size
        self._publish()
        return True

    def flow(self, point: str) -> tuple[np.ndarray, np.ndarray]:
        """Current and wind (3,) each, m/s, received for a query point."""
        current, wind = self._flow_names[point]
        return self.values(current), self.values(wind)


class EnvironmentSlave(ports.EnvironmentClock, _PortSlave):
    """The shared environment: the realisation in resources/environment.json on ports."""

    description = "seamujoco shared sea environment (SEACo levels 0-3)"

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        from seamujoco.environment import Environment

        env = Environment.from_json((Path(self.resources) / "environment.json").read_text())
        self.points = int(self.config["points"])
        count = min(int(self.config.get("components", len(env.waves))), len(env.waves))
        self.env = env if count == len(env.waves) else env.truncate(count)
        c, w = self.env.constants, self.env.waves
        for (name, unit, text), value in zip(ports.CONSTANTS,
                                             (c.g, c.rho_water, c.rho_air, c.nu_water),
                                             strict=True):
            self._real_port(name, _OUT, unit, text, value, _DISCRETE)
        for (name, unit, text), value in zip(ports.SEA_SCALARS,
                                             (self.env.water_depth, self.env.build_up),
                                             strict=True):
            self._real_port(name, _OUT, unit, text, value, _DISCRETE)
        self._integer_port("wave_count", _OUT, "number of wave components sent", count)
        self._integers[self.vr["wave_count"]] = count
        arrays = {"amplitude": w.amplitude, "omega": w.omega, "wavenumber": w.wavenumber,
                  "direction": w.direction, "phase": w.phase}
        for k in range(1, count + 1):
            for field, unit, text in ports.WAVE_FIELDS:
                self._real_port(ports.wave_name(k, field), _OUT, unit,
                                f"wave component {k} (by descending amplitude): {text}",
                                float(arrays[field][k - 1]), _DISCRETE)
        self._inputs = []
        self._outputs = []
        for p in range(1, self.points + 1):
            self._inputs.append([self._real_port(ports.point_name(p, a), _IN, "m",
                                                 f"query point {p}, world {a}")
                                 for a in ports.AXES])
            self._outputs.append([self._real_port(ports.point_name(p, f), _OUT, unit,
                                                  f"{text} at query point {p}")
                                  for f, unit, text in ports.POINT_OUTPUTS])
        self._inputs = np.array(self._inputs, dtype=np.int64).reshape(self.points, 3)
        self._outputs = np.array(self._outputs, dtype=np.int64).reshape(self.points, 7)
        jets = int(self.config.get("jets", 0))  # level 4: the propulsors' jet slots
        self._jets = None
        if jets:
            from seamujoco.environment._jets_kernel import SPREADING

            self._jets = np.array([self._real_port(ports.jet_name(j, f), _IN, unit,
                                                   f"jet {j}: {text}")
                                   for j in range(1, jets + 1)
                                   for f, unit, text in ports.JET_FIELDS],
                                  dtype=np.int64).reshape(jets, len(ports.JET_FIELDS))
            self._integer_port("jet_count", _OUT, "number of jet slots (level 4)", jets)
            self._integers[self.vr["jet_count"]] = jets
            name, unit, text = ports.JET_SPREADING
            self._real_port(name, _OUT, unit, text, SPREADING, _DISCRETE)
        self._string_port("fingerprint", _OUT, "fingerprint of the content on the level 0, 3 "
                          "and 4 ports (what every consumer must report)")
        self._strings[self.vr["fingerprint"]] = ports.environment_port_fingerprint(self.env,
                                                                                   jets=jets)
        self._string_port("environment_fingerprint", _OUT,
                          "fingerprint of the whole realisation (as seamujoco run records)")
        self._strings[self.vr["environment_fingerprint"]] = self.env.fingerprint()
        self.time = 0.0
        self._evaluate(0.0)
        self.hand_over_ports(sets_leave_gets=True)

    def _evaluate(self, t: float) -> None:
        jets = None if self._jets is None else self._real[self._jets]
        self._real[self._outputs] = ports.point_flow(self.env, self._real[self._inputs], t, jets)
        self.fast_flags[2] = 0.0  # the outputs are those of the points' positions now

    @reported
    def do_step(self, current_time, step_size):
        return super().do_step(current_time, step_size)

    def set_real(self, vrs, values):
        """Inputs set; a query point moved makes its outputs due at the current time (they
        depend on its position directly, as the model description declares): computed
        when next read, so that a master's usual set, step, get costs no extra evaluation."""
        super().set_real(vrs, values)
        self.fast_flags[2] = 1.0

    def get_real(self, vrs):
        if self.fast_flags[2] != 0.0:  # a point moved, here or in the binary
            self._evaluate(self.time)
        return super().get_real(vrs)

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.time = float(start_time)


_MOTION = (("x", "m", "position of the vessel's reference point O, world x"),
           ("y", "m", "position of O, world y"), ("z", "m", "position of O, world z"),
           ("qw", "1", "orientation quaternion, w"), ("qx", "1", "orientation quaternion, x"),
           ("qy", "1", "orientation quaternion, y"), ("qz", "1", "orientation quaternion, z"),
           ("u", "m/s", "velocity of O, world x"), ("v", "m/s", "velocity of O, world y"),
           ("w", "m/s", "velocity of O, world z"),
           ("p", "rad/s", "angular velocity, world x"), ("q", "rad/s", "angular velocity, world y"),
           ("r", "rad/s", "angular velocity, world z"),
           ("ax", "m/s2", "acceleration of O, world x"), ("ay", "m/s2", "acceleration of O, y"),
           ("az", "m/s2", "acceleration of O, world z"),
           ("alpha_x", "rad/s2", "angular acceleration, world x"),
           ("alpha_y", "rad/s2", "angular acceleration, world y"),
           ("alpha_z", "rad/s2", "angular acceleration, world z"))
MOTION = tuple(f"vessel.{n}" for n, _u, _t in _MOTION)
_CRANE_BASE = tuple(f"crane_base.{q}{a}" for q in ("", "v") for a in ports.AXES)
CRANE_LOAD = tuple(f"crane_load.{n}" for n in ("fx", "fy", "fz", "mx", "my", "mz"))
_CRANE_LOAD_TEXT = ("force of the lifting equipment on the vessel at the crane base, world x",
                    "... world y", "... world z", "moment about the crane base, world x",
                    "... world y", "... world z")


def _scenario(resources) -> object:
    """The scenario the FMU carries, the files it names (``files/...``, relative) found in
    its resources (seamujoco.cosim.build._carried_files)."""
    from seamujoco.scenario.schema import Scenario

    data = json.loads((Path(resources) / "scenario.json").read_text())

    def anchor(table: dict, key: str) -> None:
        if isinstance(table.get(key), str) and not Path(table[key]).is_absolute():
            table[key] = str(Path(resources) / table[key])

    anchor(data.setdefault("vessel", {}), "database")
    anchor(data["vessel"], "mesh_file")
    for part in data.get("payload", {}).get("parts") or []:
        anchor(part, "file")
    return Scenario.model_validate(data)


class VesselSlave(_EnvironmentConsumer):
    """The vessel: hull in MuJoCo with Cummins' radiation, restoring, first-order excitation
    from the received components, wind and current loads from the flow at its two query
    points, and its DP (reference model, wave filter, PID, allocation) inside. Input: the
    lifting equipment's load at the crane base. Outputs: O's motion and the crane base's."""

    description = "seamujoco vessel with DP (hull, radiation, excitation; SEACo level 3)"

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._consumer_ports(int(self.config["components"]), ("hull_current", "hull_wind"))
        for name, (_n, unit, text) in zip(MOTION, _MOTION, strict=True):
            self._real_port(name, _OUT, unit, text)
        for axis in ports.AXES:
            self._real_port(f"crane_base.{axis}", _OUT, "m", f"crane base position, world {axis}")
        for axis in ports.AXES:
            self._real_port(f"crane_base.v{axis}", _OUT, "m/s",
                            f"crane base velocity, world {axis}")
        for name, text in zip(CRANE_LOAD, _CRANE_LOAD_TEXT, strict=True):
            self._real_port(name, _IN, "N" if ".f" in name else "N.m", text)
        for name, unit, text in (("dp.north_estimated", "m", "DP wave filter: north"),
                                 ("dp.east_estimated", "m", "DP wave filter: east"),
                                 ("dp.heading_estimated", "rad", "DP wave filter: heading"),
                                 ("dp.surge_force", "N", "DP command: surge force"),
                                 ("dp.sway_force", "N", "DP command: sway force"),
                                 ("dp.yaw_moment", "N.m", "DP command: yaw moment")):
            self._real_port(name, _OUT, unit, text)
        sc = _scenario(self.resources)
        # level 4: the thrusters' jets, published for the environment to superimpose
        jets = ports.scenario_jets(sc)
        self._jet_ports = ports.jet_names(jets)
        for j in range(1, jets + 1):
            for field, unit, text in ports.JET_FIELDS:
                self._real_port(ports.jet_name(j, field), _OUT, unit,
                                f"thruster {j}'s jet: {text}")
        self.sim = None
        self.time = 0.0
        self._initial_outputs()

    def _initial_outputs(self) -> None:
        """Before the model is built (at the first step): O at rest at its initial position
        and heading on the calm waterline, and the query points."""
        sc = _scenario(self.resources)
        self.timestep = sc.solver.timestep_s
        x0, y0 = sc.vessel.initial_position_m
        half = 0.5 * sc.vessel.initial_heading_rad
        for name, value in zip(MOTION[:7], (x0, y0, 0.0, math.cos(half), 0.0, 0.0,
                                            math.sin(half)), strict=True):
            self.set_value(name, value)
        self._points = {"hull_current": (x0, y0, -0.5 * self.config["draft"]),
                        "hull_wind": (x0, y0, self.config["wind_height"])}
        self._point_names = tuple(f"{p}.{a}" for p in self._points for a in ports.AXES)
        for point, xyz in self._points.items():
            for axis, value in zip(ports.AXES, xyz, strict=True):
                self.set_value(f"{point}.{axis}", value)

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.time = float(start_time)

    def _prepare(self) -> None:
        from seamujoco.cosim.split import vessel_alone

        if self.sim is not None and not self.received_changed():
            return
        sc = _scenario(self.resources)
        env = self.received_environment(self.flow("hull_current"))
        self.sim, self.dp = vessel_alone(sc, env)
        self._base = self.sim.handles.sites[sc.crane.base_point]
        self._k = 0
        self._publish()

    def _advance(self, step_size: float) -> None:
        from seamujoco.cosim.split import advance_hooked  # mujoco: not in the environment

        sim = self.sim
        current, _ = self.flow("hull_current")
        _, wind = self.flow("hull_wind")
        if self._jet_ports:  # the hull's current load does not see its own jets
            current = current - self._own_jets_at_hull()
        sim.hull.set_flow(current, wind)
        load = self.values(CRANE_LOAD)
        base = sim.data.site_xpos[self._base]
        moment = load[3:] + cross(base - sim.position(), load[:3])
        sim.external[:3], sim.external[3:] = load[:3], moment
        self._k = advance_hooked(sim, self.dp, self._k, internal_steps(step_size,
                                                                       self.timestep))

    def _own_jets_at_hull(self) -> np.ndarray:
        """The velocity (3,) m/s that this vessel's own jets, as last published, add at its
        hull_current point (what the environment superimposed there)."""
        from seamujoco.environment.jets import sources_velocity

        return sources_velocity(self.dp.jets.sources, self.values(self._point_names[:3]))[0]

    def _publish(self) -> None:
        import mujoco

        sim = self.sim
        m, d = sim.model, sim.data
        mujoco.mj_forward(m, d)  # derived quantities of the new state, accelerations included
        h = sim.handles
        pos = d.qpos[h.qpos:h.qpos + 3]
        quat = d.qpos[h.qpos + 3:h.qpos + 7]
        vel, acc = np.zeros(6), np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, h.body, vel, 0)
        mujoco.mj_objectAcceleration(m, d, mujoco.mjtObj.mjOBJ_BODY, h.body, acc, 0)
        motion = np.concatenate([pos, quat, vel[3:], vel[:3], acc[3:], acc[:3]])
        self.set_values(MOTION, motion)
        base_vel = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, self._base, base_vel, 0)
        self.set_values(_CRANE_BASE, np.concatenate([d.site_xpos[self._base], base_vel[3:]]))
        # the query points follow the hull at their depth and height
        self.set_values(self._point_names, np.array([(pos[0], pos[1], z) for _x, _y, z in
                                                     self._points.values()]).ravel())
        if self._jet_ports:
            self.set_values(self._jet_ports, self.dp.jets.sources.ravel())
        c = self.dp.controller
        if c.records:
            r = c.records[-1]
            for name, value in zip(("dp.north_estimated", "dp.east_estimated",
                                    "dp.heading_estimated", "dp.surge_force", "dp.sway_force",
                                    "dp.yaw_moment"), (*r.eta_hat, *r.tau_command), strict=True):
                self.set_value(name, value)



_PAYLOAD_FLOW = tuple(f"payload_flow.{axis}" for axis in ports.AXES)


class LiftSlave(_EnvironmentConsumer):
    """The lifting equipment (the model ``seamujoco run`` builds), its vessel body driven by
    the vessel's motion received on the ``vessel.*`` ports; its schedule (winch, slew, luff)
    from the scenario. Outputs the load on the vessel at the crane base and the lift's
    channels; asks for current and wind at the payload."""

    description = "seamujoco lifting equipment: crane, winch, wire, slings, payload (level 3)"

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._consumer_ports(int(self.config["components"]), ("payload_flow",))
        for name, (_n, unit, text) in zip(MOTION, _MOTION, strict=True):
            self._real_port(name, _IN, unit, f"received: {text}",
                            start=1.0 if name == "vessel.qw" else 0.0)
        for name, text in zip(CRANE_LOAD, _CRANE_LOAD_TEXT, strict=True):
            self._real_port(name, _OUT, "N" if ".f" in name else "N.m", text)
        for name, unit, text in ports.LIFT_OUTPUTS:
            self._real_port(name, _OUT, unit, text)
        self.time = 0.0
        self.lift = None
        self.timestep = _scenario(self.resources).solver.timestep_s

    def setup_experiment(self, start_time, stop_time, tolerance):
        self.time = float(start_time)

    def inputs_ready(self) -> bool:
        return super().inputs_ready() and bool(np.any(self.values(MOTION[3:7])))

    def _prepare(self) -> None:
        """The lift built on what it received (again where that changed), and started on
        the latest received vessel motion (again where that changed)."""
        from seamujoco.cosim.split import DrivenLift

        motion = self.values(MOTION)
        if self.lift is None or self.received_changed():
            self.lift = DrivenLift(_scenario(self.resources),
                                   self.received_environment(self.flow("payload_flow")))
            self._started_on = None
        if self._started_on is None or not np.array_equal(motion, self._started_on):
            self.lift.follow(motion)
            self._started_on = motion
            self._publish()

    def _advance(self, step_size: float) -> None:
        self.lift.lift.set_flow(*self.flow("payload_flow"))
        self.lift.advance(self.values(MOTION), step_size)

    def _publish(self) -> None:
        out = self.lift.outputs()  # in the order of ports.LIFT_OUTPUT_NAMES
        self.set_values(ports.LIFT_OUTPUT_NAMES, out)
        self.set_values(CRANE_LOAD, self.lift.crane_load())
        self.set_values(_PAYLOAD_FLOW, out[1:4])  # asked for where the payload is
