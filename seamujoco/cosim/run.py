"""Running an OSP system structure with libcosimpy (OSP cosim itself), and what the paper
proposes in §5 on top: each model's specification level detected from its connections, the
co-simulation's level, the refusal of a second environment, and the fingerprint check.

Level of a model (paper §5): only constants connected from the environment -> 0; current or
wind connected without the model sending the query point's position -> 1; with it -> 2;
wave components connected -> 3. The co-simulation's level is the lowest of the models that
consume the environment; models connected to none of its outputs (controllers) take no part.
"""

from __future__ import annotations

import json
import math
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.etree import ElementTree

from seamujoco.cosim import ports
from seamujoco.environment.environment import SpecLevel
from seamujoco.errors import InputError, check_memory
from seamujoco.io.files import naming_failures, preparing_out
from seamujoco.io.safe_files import check_archive, parse_xml, read_xml_file

_LEVEL_NAMES = {level.value: level.name for level in SpecLevel}
_ENV_INTERFACE = {c[0] for c in ports.CONSTANTS}


def _inside(folder: Path, name: str) -> bool:
    """Whether a relative path names something inside ``folder`` (no .., not absolute)."""
    if Path(name).is_absolute():
        return False
    base = folder.resolve()
    return (base / name).resolve().is_relative_to(base)


def _number(text, where: str) -> float:
    """A finite number from XML or JSON text; InputError naming ``where`` otherwise."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise InputError(f"{where} = {text!r}: not a number") from None
    if not math.isfinite(value):
        raise InputError(f"{where} = {text!r}: must be finite")
    return value


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


@dataclass
class Variable:
    name: str
    reference: int
    kind: str  # Real, Integer, Boolean, String
    causality: str


def read_fmu_variables(path: Path) -> dict[str, Variable]:
    """The variables of an FMU's modelDescription.xml by name."""
    with check_archive(path, "FMU") as archive:
        try:
            text = archive.read("modelDescription.xml")
        except (OSError, KeyError, zipfile.BadZipFile) as exc:
            raise InputError(f"{path}: not a readable FMU ({exc})") from None
    root = parse_xml(text, f"{path}: modelDescription.xml")
    if root.get("fmiVersion") != "2.0":  # libcosim crashes on an FMI 3 FMU
        raise InputError(f"{path}: an FMI {root.get('fmiVersion')} FMU; OSP cosim runs FMI "
                         "2.0 ones (build it without --fmi 3)")
    out = {}
    for sv in root.iter("ScalarVariable"):
        kind = next((_local(c.tag) for c in sv if _local(c.tag) in
                     ("Real", "Integer", "Boolean", "String")), "Real")
        out[sv.get("name")] = Variable(sv.get("name"), int(sv.get("valueReference")), kind,
                                       sv.get("causality", "local"))
    return out


@dataclass
class Structure:
    folder: Path
    step: float
    simulators: dict[str, Path]
    variables: dict[str, dict[str, Variable]]
    connections: list[tuple[str, str, str, str]]  # source, variable, target, variable
    initial_values: dict[str, dict[str, float]]


def read_structure(folder: Path) -> Structure:
    """OspSystemStructure.xml of ``folder``, checked: every FMU present, every connected
    variable an output of its source and an input of its target, types alike."""
    folder = Path(folder)
    path = folder / "OspSystemStructure.xml"
    if not path.is_file():
        raise InputError(f"{folder}: has no OspSystemStructure.xml (seamujoco fmu system "
                         f"writes one)")
    root = read_xml_file(path)
    # libcosim reads each FMU's <name>_OspModelDescription.xml beside it: checked alike
    for described in sorted(folder.glob("*_OspModelDescription.xml")):
        read_xml_file(described)
    step = 0.01
    sims: dict[str, Path] = {}
    initial: dict[str, dict[str, float]] = {}
    connections = []
    for node in root.iter():
        tag = _local(node.tag)
        if tag == "BaseStepSize":
            step = _number(node.text, f"{path}: BaseStepSize")
        elif tag == "Simulator":
            name, source = node.get("name"), node.get("source")
            if not source:
                raise InputError(f"{path}: simulator {name!r}: has no source (its FMU)")
            fmu = folder / source
            if (not _inside(folder, source) or fmu.is_symlink()):
                raise InputError(f"{path}: simulator {name!r}: source {source!r} must name an "
                                 "FMU file inside the system's folder")
            if not fmu.is_file():
                raise InputError(f"{path}: simulator {name!r}: FMU {source!r} does not exist")
            sims[name] = fmu
            for iv in node.iter():
                if _local(iv.tag) == "InitialValue":
                    value = next(iter(iv), None)
                    where = f"{path}: simulator {name!r}: InitialValue {iv.get('variable')!r}"
                    if value is None:
                        raise InputError(f"{where}: has no value")
                    initial.setdefault(name, {})[iv.get("variable")] = _number(
                        value.get("value"), where)
        elif tag == "VariableConnection":
            ends = [v for v in node if _local(v.tag) == "Variable"]
            if len(ends) != 2:
                raise InputError(f"{path}: a VariableConnection joins two Variables, this one "
                                 f"has {len(ends)}")
            a, b = ends
            connections.append((a.get("simulator"), a.get("name"), b.get("simulator"),
                                b.get("name")))
    variables = {name: read_fmu_variables(fmu) for name, fmu in sims.items()}
    for a, va, b, vb in connections:
        for sim, var, causality in ((a, va, "output"), (b, vb, "input")):
            if sim not in variables:
                raise InputError(f"{path}: connection names an unknown simulator {sim!r}")
            found = variables[sim].get(var)
            if found is None:
                raise InputError(f"{path}: connection names an unknown port {sim}.{var}")
            if found.causality != causality:
                raise InputError(f"{path}: {sim}.{var} is an {found.causality}, the "
                                 f"connection needs an {causality}")
        if variables[a][va].kind != variables[b][vb].kind:
            raise InputError(f"{path}: {a}.{va} and {b}.{vb} are of different types")
    for sim, values in initial.items():
        for var in values:
            if var not in variables[sim]:
                raise InputError(f"{path}: initial value for an unknown port {sim}.{var}")
    return Structure(folder, step, sims, variables, connections, initial)


def environments(structure: Structure) -> list[str]:
    """Simulators implementing the environment interface (level 0 outputs)."""
    return [name for name, v in structure.variables.items()
            if _ENV_INTERFACE <= {n for n, var in v.items() if var.causality == "output"}]


def _port_group(port: str) -> str:
    """The group an environment port belongs to: all wave ports together, a point's
    current, wind or elevation (its axes together), each constant alone."""
    if port.startswith("wave_"):
        return "wave"
    for axis in ("_x", "_y", "_z"):
        if port.endswith(axis):
            return port[: -len(axis)]
    return port


def _check_consumer(structure: Structure, env: str, name: str, received: set[str]) -> None:
    """A model that consumes the environment must prove which one it used (an output
    environment_fingerprint_used) and take each group of ports it shares with it (the wave
    components, a point's current or wind, a constant) whole or not at all, connected or
    given an initial value: a wave port left alone reads 0, a sea with a component missing
    and a run that says "completed" (a value given is checked by the fingerprint; a group not
    taken at all is a lower specification level)."""
    ports_of = structure.variables[name]
    used = ports_of.get("environment_fingerprint_used")
    if used is None or used.causality != "output":
        raise InputError(f"simulator {name!r} consumes the environment but has no "
                         "environment_fingerprint_used output: the environment it used cannot "
                         "be verified")
    offered = {n for n, v in structure.variables[env].items() if v.causality == "output"}
    given = structure.initial_values.get(name, {})
    groups: dict[str, list[bool]] = {}
    for port, v in ports_of.items():
        if v.causality == "input" and port in offered:
            groups.setdefault(_port_group(port), []).append(port in received or port in given)
    for group, fed in groups.items():
        if any(fed) and not all(fed):
            raise InputError(f"simulator {name!r}: {fed.count(False)} of its {len(fed)} "
                             f"{group} ports from the environment are neither connected nor "
                             "given a value (each would read 0)")


def detect_levels(structure: Structure) -> dict:
    """Each consumer's specification level from its connections with the environment, the
    co-simulation's (lowest) level; refuses two environments."""
    envs = environments(structure)
    if len(envs) > 1:
        raise InputError(f"{len(envs)} models implement the environment interface "
                         f"({', '.join(envs)}): only one is permissible in a co-simulation")
    if not envs:
        raise InputError("no model implements the environment interface (outputs "
                         "g, rho_water, rho_air, nu_water)")
    env = envs[0]
    # level 4: jets published on the environment's jet_<j> ports by any model
    jets = any(b == env and vb.startswith("jet_") for _a, _va, b, vb in structure.connections)
    levels: dict[str, int] = {}
    for name in structure.simulators:
        if name == env:
            continue
        received = {va for a, va, b, _vb in structure.connections if a == env and b == name}
        sent = {vb for a, _va, b, vb in structure.connections if a == name and b == env}
        if not received:
            continue  # not in the sea environment (a controller)
        _check_consumer(structure, env, name, received)
        level = 0
        for var in received:
            if var.startswith("wave_") and "." in var:  # a component, not wave_count
                level = max(level, 3)
            elif var.startswith("point_") and var.split(".")[1].startswith(("current", "wind")):
                point = var.split(".")[0]
                fed_back = all(f"{point}.{a}" in sent for a in ports.AXES)
                level = max(level, 2 if fed_back else 1)
        if level == 3 and jets and any(v.startswith("point_") for v in received):
            level = 4  # the waves, and the flow at its points with the jets in it
        levels[name] = level
    lowest = min(levels.values()) if levels else 0
    return {"environment": env,
            "models": {n: {"level": lv, "level_name": _LEVEL_NAMES[lv]} for n, lv in levels.items()},
            "cosimulation_level": {"level": lowest, "level_name": _LEVEL_NAMES[lowest]}}


def _is_cosim_run(out: Path) -> bool:
    """Whether a folder holds an earlier co-simulation's results (its summary.json)."""
    try:
        summary = json.loads((out / "summary.json").read_text())
    except (OSError, ValueError):
        return False
    return isinstance(summary, dict) and {"communication_step_s", "port_fingerprint"} <= set(
        summary)


def run_structure(folder: Path, out: Path, step: float | None = None,
                  duration: float | None = None, progress: bool | None = None,
                  force: bool = False) -> dict:
    """Run the system in ``folder`` for ``duration`` s (default: system.json's) at the
    communication ``step`` (default: the structure's); one CSV per FMU in ``out`` (every
    output at every step) and summary.json with levels and the fingerprint check. An ``out``
    holding other files than an earlier co-simulation's is refused unless ``force``; only
    this run's files are replaced in it."""
    structure = read_structure(folder)
    levels = detect_levels(structure)
    info = {}
    system = Path(folder) / "system.json"
    if system.is_file():
        try:
            info = json.loads(system.read_text())
        except (OSError, ValueError) as exc:
            raise InputError(f"{system}: not JSON ({exc})") from None
        if not isinstance(info, dict):
            raise InputError(f"{system}: not a JSON object")
    if duration is None:
        duration = _number(info.get("duration_s"), f"{system}: duration_s")
    step = float(step if step is not None else structure.step)
    from seamujoco.cosim.build import check_step

    check_step(duration, step)
    logged = _logged(structure)
    steps = round(duration / step)
    outputs = sum(1 + len(variables) for variables in logged.values())
    check_memory(8 * steps * outputs, f"--duration {duration:g} at --step {step:g}: "
                 f"{steps} communication steps of {outputs} outputs to record",
                 "take a longer --step or a shorter --duration")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: is a file, not a folder")
    if out.is_dir() and any(out.iterdir()) and not force and not _is_cosim_run(out):
        raise InputError(f"--out {out}: holds other files; choose another folder or pass "
                         "--force (only this run's CSVs and summary.json are replaced)")
    with preparing_out(out):
        out.mkdir(parents=True, exist_ok=True)
        # an earlier run's: its summary first, then the CSVs this run writes (and nothing
        # else: the folder may hold the user's own files)
        (out / "summary.json").unlink(missing_ok=True)
        for name in structure.simulators:
            (out / f"{name}.csv").unlink(missing_ok=True)
    try:
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    except ImportError:
        raise InputError("seamujoco cosim: needs the cosim extra (pip install "
                         "'seamujoco[cosim]')") from None

    log_output_level(CosimLogLevel.WARNING)
    import tempfile

    private = Path(tempfile.mkdtemp(prefix="seamujoco-cosim-"))
    try:
        return _execute(structure, levels, logged, out, step, steps, progress,
                        _with_step(structure, step, private))
    finally:
        import shutil

        shutil.rmtree(private, ignore_errors=True)


def _logged(structure: Structure) -> dict[str, list]:
    """The variables recorded of each simulator: its real outputs."""
    return {name: [v for v in vars_.values() if v.causality == "output" and v.kind == "Real"]
            for name, vars_ in structure.variables.items()}


class _LastValues:
    """The last-value observer's reals of one simulator read straight into the rows of a
    numpy table: libcosimc's cosim_observer_slave_get_real bound once and given addresses
    (libcosimpy's last_real_values binds the C function and builds two ctypes arrays at
    every call, and numpy's .ctypes costs as much again: a third of the co-simulation's
    stepping)."""

    def __init__(self, observer, slave: int, references: list[int], table) -> None:
        import ctypes

        import numpy as np
        from libcosimpy import _internal

        # a CDLL of its own: the argument types set here stay those of this reader
        get = ctypes.CDLL(_internal.libcosimc()._name).cosim_observer_slave_get_real
        get.restype = ctypes.c_int
        get.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p, ctypes.c_size_t,
                        ctypes.c_void_p]
        self._get, self._slave = get, slave
        self._observer = ctypes.cast(observer._CosimObserver__ptr, ctypes.c_void_p).value
        self._refs = np.ascontiguousarray(references, dtype=np.uint32)
        self._refs_at, self._count = self._refs.ctypes.data, len(references)
        # row k's values (after its time) start at first + k * stride: the table is C-ordered
        assert table.flags.c_contiguous and table.dtype == np.float64
        self._table = table  # held: the reader writes into its buffer
        self._first, self._stride = table.ctypes.data + 8, table.strides[0]

    def into_row(self, k: int) -> None:
        """Fill row k of the table (its columns after the first)."""
        if self._get(self._observer, self._slave, self._refs_at, self._count,
                     self._first + k * self._stride) != 0:
            raise RuntimeError("OSP cosim's observer could not return the values")


def _execute(structure: Structure, levels: dict, logged: dict[str, list], out: Path,
             step: float, steps: int, progress: bool | None, structure_for_run: Path) -> dict:
    """Step the system in OSP cosim ``steps`` times and write its CSVs (the ``logged``
    variables at every step) and summary.json into ``out``."""
    import numpy as np
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    try:
        execution = CosimExecution.from_osp_config_file(str(structure_for_run))
    except AssertionError as exc:  # libcosimpy's form of the C library's error: unpacking
        # the FMUs into a full temporary folder, an FMU that does not load
        raise InputError(f"{structure.folder}: OSP cosim could not set up the system "
                         f"({exc})") from None
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    index = {name: execution.slave_index_from_instance_name(name)
             for name in structure.simulators}
    logged_refs = {name: [v.reference for v in variables] for name, variables in logged.items()}
    # the rows of the whole run, made at the start (run_structure checked that they fit):
    # time, then the logged values, each row contiguous for the observer's reader
    rows = {name: np.empty((steps, 1 + len(refs))) for name, refs in logged_refs.items()}
    readers = [_LastValues(observer, index[name], refs, rows[name])
               for name, refs in logged_refs.items() if refs]
    duration = steps * step
    from seamujoco.progress import progress_bar

    bar = progress_bar(duration, progress)
    cpu0, wall0 = time.process_time(), time.perf_counter()
    status, failure = "completed", None
    done = 0  # communication steps completed
    try:
        for k in range(steps):  # (execution.start() would run on in a thread of its own)
            if not execution.step():
                status, failure = "failed", {"reason": "an FMU's step failed",
                                             "time_s": k * step}
                break
            done = k + 1
            t = done * step
            for table in rows.values():
                table[k, 0] = t
            for reader in readers:
                reader.into_row(k)
            bar.advance_to(t)
    except KeyboardInterrupt:  # Ctrl-C or SIGTERM: what was computed is written, then 130
        status, failure = "interrupted", {"signal": "an interrupt", "time_s": done * step}
    finally:
        bar.close()
    cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0
    fingerprints = {}
    for name, vars_ in structure.variables.items():
        for var_name in FINGERPRINT_PORTS:
            var = vars_.get(var_name)
            if var is not None and var.causality == "output":
                value = observer.last_string_values(index[name], [var.reference])[0]
                fingerprints.setdefault(name, {})[var_name] = (
                    value.decode() if isinstance(value, bytes) else str(value))
    from seamujoco.io.files import write_atomic, write_csv

    for name, variables in logged.items():
        if done:
            values = rows[name][:done]
            write_csv(out / f"{name}.csv", {"time_s": values[:, 0], **{
                v.name: values[:, i + 1] for i, v in enumerate(variables)}}, digits=17)
    verdict = fingerprint_verdict(structure, levels, fingerprints, status, failure)
    summary = {"status": verdict.pop("status"), "failure": verdict.pop("failure"),
               "simulated_s": done * step, "communication_step_s": step, "cpu_s": cpu,
               "wall_s": wall, **verdict}
    write_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")  # last
    if status == "interrupted":
        raise KeyboardInterrupt(f"{done * step:g} s co-simulated, written to {out}")
    return summary


FINGERPRINT_PORTS = ("fingerprint", "environment_fingerprint", "environment_fingerprint_used")


def fingerprint_verdict(structure: Structure, levels: dict, fingerprints: dict[str, dict],
                        status: str = "completed", failure: dict | None = None) -> dict:
    """The paper's check on what each model reported (``fingerprints``: by simulator, its
    FINGERPRINT_PORTS' values at the end): a run that completed fails where a consumer's
    environment_fingerprint_used is not the environment's port fingerprint (another
    realisation, or "changed during the run"). Returns status, failure, the environment,
    its fingerprints, each model's level and fingerprint used, the co-simulation's level
    (``levels``: detect_levels)."""
    env = levels["environment"]
    shared = fingerprints.get(env, {}).get("fingerprint")
    mismatched = [name for name, f in fingerprints.items()
                  if "environment_fingerprint_used" in f and f["environment_fingerprint_used"] != shared]
    if mismatched and status == "completed":
        status = "failed"
        failure = {"reason": "a model used another environment than the shared one",
                   "models": mismatched}
    return {
        "status": status, "failure": failure, "environment": env,
        "environment_fingerprint": fingerprints.get(env, {}).get("environment_fingerprint"),
        "port_fingerprint": shared,
        "models": {name: {**levels["models"].get(name, {"level": None,
                                                          "level_name": "not in the sea"}),
                          "fingerprint_used": fingerprints.get(name, {}).get(
                              "environment_fingerprint_used")}
                   for name in structure.simulators if name != env},
        "cosimulation_level": levels["cosimulation_level"],
    }


def _with_step(structure: Structure, step: float, folder: Path) -> Path:
    """A copy of the structure with this base step and its FMUs named by absolute path,
    written into ``folder`` (a private temporary one: never the input folder, whose files,
    and links, are the user's)."""
    root = parse_xml((structure.folder / "OspSystemStructure.xml").read_bytes(),
                     str(structure.folder / "OspSystemStructure.xml"))
    for node in root.iter():
        tag = _local(node.tag)
        if tag == "BaseStepSize":
            node.text = repr(float(step))
        elif tag == "Simulator":
            node.set("source", structure.simulators[node.get("name")].resolve().as_uri())
    ElementTree.register_namespace("", "http://opensimulationplatform.com/MSMI/OSPSystemStructure")
    path = folder / "OspSystemStructure.xml"
    with naming_failures(path):
        path.write_bytes(ElementTree.tostring(root, encoding="UTF-8", xml_declaration=True))
    return path
