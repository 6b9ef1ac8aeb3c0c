"""Building seamujoco's FMUs (FMI 2.0 co-simulation, pythonfmu's runtime; the environment
also as FMI 3.0 with array ports, pythonfmu3's runtime, see :mod:`seamujoco.cosim.fmi3`) and
the OSP files that connect them.

An FMU is a zip: ``modelDescription.xml`` (written here from the slave's ports, with units,
descriptions and ModelStructure/InitialUnknowns), ``binaries/linux64/<model>.so``
(pythonfmu's prebuilt wrapper), and ``resources/``: a loader module naming the slave class,
pythonfmu's Python side, ``cosim.json`` and what the model carries (the environment
realisation, or the scenario as run, with every file it names: the vessel's hydrodynamic
database, a mesh hull's and the payload's mesh files, under ``resources/files/``), and
``documentation/index.html`` saying what a host needs. No path of the building machine is in
an FMU: the slaves import seamujoco from the host's Python, which must have this version
installed (a Python host: its own environment; a host that embeds Python: the interpreter
it embeds, with PYTHONPATH where seamujoco is installed). Beside each FMU an
``<model>_OspModelDescription.xml`` lists its variable groups (OSP's extension): the wave
components and each query point, so a cosim user connects groups, not hundreds of ports.
"""

from __future__ import annotations

import json
import math
import shutil
import sysconfig
import tempfile
import zipfile
from pathlib import Path
from xml.dom.minidom import parseString
from xml.etree import ElementTree
from xml.etree.ElementTree import Element, SubElement, tostring

from seamujoco.cosim import ports
from seamujoco.cosim.description import (
    fmi2_model_description,
    fmi3_model_description,
    write_osp_model_description,
    write_xml,
)
from seamujoco.errors import InputError
from seamujoco.io.files import naming_failures, replacing, write_atomic

CLASSES = {"environment": "SeamujocoEnvironment", "vessel": "SeamujocoVessel",
           "lift": "SeamujocoLift"}
_SLAVES = {"SeamujocoEnvironment": "EnvironmentSlave", "SeamujocoVessel": "VesselSlave",
           "SeamujocoLift": "LiftSlave"}


def _runtime(fmi: int) -> Path:
    """The folder of pythonfmu (FMI 2) or pythonfmu3 (FMI 3)."""
    try:
        if fmi == 3:
            import pythonfmu3 as runtime
        else:
            import pythonfmu as runtime
    except ImportError:
        raise InputError("seamujoco fmu: needs the cosim extra (pip install 'seamujoco[cosim]')"
                         ) from None
    return Path(runtime.__file__).parent


def _loader(model: str, fmi: int) -> str:
    # pythonfmu's runtime executes this text again on every instantiation, with __file__
    # that of the first one loaded in the process (whose folder may be gone): it needs no
    # file; seamujoco comes from the host's Python, of the version that built the FMU (no
    # path of the building machine goes into an FMU). Each execution also releases a
    # reference to this module's dict that it never took (pythonfmu 0.7's findClass
    # decrements the borrowed PyModule_GetDict): hold() takes one for it, else the dict is
    # freed under the module and the process crashes when garbage is collected.
    # pythonfmu3 imports the module once and finds the class by a regular expression that
    # wants Fmi3Slave among the bases written on its line.
    slave = _SLAVES[model] if fmi == 2 else "EnvironmentSlave3"
    module = "slaves" if fmi == 2 else "fmi3"
    import seamujoco

    version = seamujoco.__version__
    head = (f'"""Loads seamujoco\'s {slave} as the FMU\'s slave class."""\n'
            f"try:\n    import seamujoco\n    import seamujoco.cosim.{module}\n"
            "except ImportError as _missing:\n"
            "    raise ImportError('this FMU runs in a Python with seamujoco "
            f"{version} installed (pip install seamujoco=={version}); the host\\'s Python "
            "cannot import it: ' + str(_missing)) from None\n"
            f"if seamujoco.__version__ != {version!r}:\n"
            "    raise ImportError('this FMU was built by seamujoco "
            f"{version}; the host\\'s Python has ' + seamujoco.__version__)\n\n")
    if fmi == 3:
        return (head + "from pythonfmu3 import Fmi3Slave\n\n"
                f"from seamujoco.cosim.fmi3 import {slave}\n\n\n"
                f"class {model}({slave}, Fmi3Slave):\n    pass\n")
    return (head + f"from seamujoco.cosim.slaves import {slave}, hold\n\n"
            "hold(globals())\n\n\n"
            f"class {model}({slave}):\n    pass\n")


def _loader_binary(folder: Path, guid: str) -> Path | None:
    """seamujoco's FMI 2 binary (fmi2_shim.c: it loads the Python runtime and pythonfmu's
    binary, so that a host that is not Python can load the FMU), compiled into ``folder``
    with the system's C compiler; None where there is none (the FMU then has pythonfmu's
    binary alone, which only a Python host loads)."""
    import subprocess

    configured = (sysconfig.get_config_var("CC") or "cc").split()[0]
    compiler = shutil.which(configured) or shutil.which("cc")
    if compiler is None:
        return None
    version = sysconfig.get_config_var("LDVERSION") or sysconfig.get_python_version()
    soname = sysconfig.get_config_var("INSTSONAME") or ""
    if not soname.endswith(".so.1.0"):  # a static Python's: the shared library's usual name
        soname = f"libpython{version}.so.1.0"
    out = folder / "seamujoco-fmi2.so"
    source = Path(__file__).with_name("fmi2_shim.c")
    result = subprocess.run([compiler, "-shared", "-fPIC", "-O2", f'-DPYTHON_SONAME="{soname}"',
                             f'-DMODEL_GUID="{guid}"', "-o", str(out), str(source), "-ldl"],
                            capture_output=True, text=True)
    if result.returncode != 0:
        raise InputError(f"seamujoco fmu: the C compiler {compiler} failed on {source.name}: "
                         + " ".join(result.stderr.split())[:300])
    return out


def _documentation(model: str, kind: str) -> str:
    """documentation/index.html: what the FMU is and what a host needs to run it."""
    import seamujoco

    version = seamujoco.__version__
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{model}</title></head><body>
<h1>{model}: seamujoco's {kind} model</h1>
<p>An FMI co-simulation FMU built by seamujoco {version}. Everything the model reads is in
its <code>resources/</code> folder (its configuration, the environment's realisation or the
scenario as run, and the files the scenario names under <code>resources/files/</code>).</p>
<h2>What the host needs</h2>
<ul>
<li>Linux x86-64. <code>binaries/linux64/{model}.so</code> needs only libdl: on the first
FMI call it makes the Python runtime global (the host's own where the host is Python; else
the libpython named by <code>SEAMUJOCO_LIBPYTHON</code>, or by its soname on the library
path, <code>LD_LIBRARY_PATH</code>) and loads pythonfmu's runtime beside it, so C and C++
hosts load the FMU too. The Python it starts there finds its standard library by
<code>PYTHONHOME</code> (that Python's prefix; else by the <code>python3</code> first on
<code>PATH</code>) and seamujoco by <code>PYTHONPATH</code>.</li>
<li>A Python 3.11 or later in which <code>import seamujoco</code> gives version {version}
(<code>pip install seamujoco=={version}</code>, which brings numpy, MuJoCo and the rest).
A Python host (fmpy, libcosimpy, ecospy) uses its own interpreter: install seamujoco in
the environment it runs in. A host that embeds Python uses the interpreter it embeds: set
PYTHONPATH to the site-packages where seamujoco is installed. The FMU holds no path of
the machine that built it; without seamujoco it fails at instantiation and says so.</li>
<li>Set <code>OPENBLAS_NUM_THREADS=1</code> in the host's environment before numpy is
loaded (seamujoco's own <code>cosim</code> command does): engines step their FMUs in
threads of their own, and with OpenBLAS's threads started as well, processes have aborted
at their exit in glibc ("corrupted double-linked list") after completing their run. A
Python host frees its simulation before it exits (ecospy: <code>free()</code>).</li>
</ul>
</body></html>
"""


def build_fmu(kind: str, out: Path, config: dict, payload: dict[str, str], fmi: int = 2,
              files: dict[str, Path] | None = None) -> Path:
    """Write the FMU of ``kind`` ("environment", "vessel", "lift") to ``out`` with
    ``config`` (cosim.json), ``payload`` (resource file name -> text) and ``files``
    (resource file name -> a file copied in), for FMI ``fmi`` (2, or 3 for the
    environment); returns it."""
    if fmi == 3 and kind != "environment":
        raise InputError(f"seamujoco fmu {kind}: FMI 3 is offered for the environment only")
    runtime = _runtime(fmi)
    # the loader module is named after the model, and a process that has imported the
    # FMI 2 one would hand it to pythonfmu3 again: FMI 3 models have names of their own
    model = CLASSES[kind] + ("3" if fmi == 3 else "")
    out = Path(out)
    if out.suffix != ".fmu":
        raise InputError(f"--out {out}: must name a .fmu file")
    if not out.parent.is_dir():
        raise InputError(f"--out {out}: folder {out.parent} does not exist")
    if out.is_dir():
        raise InputError(f"--out {out}: is a folder; name the .fmu file to write")
    with tempfile.TemporaryDirectory(prefix="seamujoco_fmu_") as tmp, \
            naming_failures(f"the temporary folder {tmp}"):
        res = Path(tmp) / "resources"
        res.mkdir()
        (res / "cosim.json").write_text(json.dumps(config, indent=1, allow_nan=False))
        for name, text in payload.items():
            (res / name).write_text(text)
        for name, source in (files or {}).items():
            (res / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source, res / name)
        (res / f"{model.lower()}.py").write_text(_loader(model, fmi))
        (res / "slavemodule.txt").write_text(model.lower())
        shutil.copytree(runtime, res / runtime.name, ignore=shutil.ignore_patterns(
            "__pycache__", "resources", "tests", "pythonfmu-export"))
        if fmi == 3:
            from seamujoco.cosim import fmi3

            slave = fmi3.EnvironmentSlave3(instance_name="description", resources=str(res))
            description = fmi3_model_description(slave, model)
            platform = "x86_64-linux"
        else:
            from seamujoco.cosim import slaves

            slave = getattr(slaves, _SLAVES[model])(instance_name="description",
                                                    resources=str(res))
            description = fmi2_model_description(slave, model)
            platform = "linux64"
        binary = next((runtime / "resources" / "binaries" / platform).glob("*.so"))
        if fmi == 2:  # the binary checks the guid its host read from the description
            guid = ElementTree.fromstring(description).get("guid")
            loader = _loader_binary(Path(tmp), guid)
        else:
            loader = None
        with replacing(out, ".part") as tmp_out, \
                zipfile.ZipFile(tmp_out, "w", zipfile.ZIP_DEFLATED) as fmu:
            fmu.writestr("modelDescription.xml", description)
            fmu.writestr("documentation/index.html", _documentation(model, kind))
            if loader is not None:  # ours in front, pythonfmu's beside it
                fmu.write(loader, f"binaries/{platform}/{model}.so")
                fmu.write(binary, f"binaries/{platform}/pythonfmu-export.so")
            else:
                fmu.write(binary, f"binaries/{platform}/{model}.so")
            for f in sorted(res.rglob("*")):
                if f.is_file() and "__pycache__" not in f.parts:
                    fmu.write(f, (Path("resources") / f.relative_to(res)).as_posix())
        if fmi == 2:  # FMI 3's arrays are the groups
            write_osp_model_description(slave, out.with_name(f"{model}_OspModelDescription.xml"))
    return out


def _scenario_text(sc) -> str:
    from seamujoco.scenario.schema import to_input_dict

    return json.dumps(to_input_dict(sc), indent=1, allow_nan=False)


def environment_fmu(sc, out: Path, points: int = 1, components: int | None = None,
                    env=None, fmi: int = 2, jets: int = 0) -> Path:
    """The environment FMU of a scenario for FMI ``fmi`` (2 or 3) (``env``: its
    realisation, when already made), with ``jets`` level-4 jet slots (FMI 2)."""
    from seamujoco.environment import Environment

    if points < 1 or points > 1000:
        raise InputError(f"--points = {points}: must be between 1 and 1000")
    env = Environment.realise(sc) if env is None else env
    count = len(env.waves) if components is None else components
    least = min(1, len(env.waves))  # of a sea with waves, at least one is sent
    if not least <= count <= len(env.waves):
        raise InputError(f"--components = {components}: must be between {least} and the "
                         f"{len(env.waves)} components the scenario realises")
    if fmi not in (2, 3):
        raise InputError(f"--fmi {fmi}: must be 2 or 3")
    if not 0 <= jets <= 100:
        raise InputError(f"--jets = {jets}: must be between 0 and 100")
    if jets and fmi != 2:
        raise InputError(f"--jets = {jets}: jet slots are on the FMI 2 environment (--fmi 2)")
    return build_fmu("environment", out, {"points": points, "components": count, "jets": jets},
                     {"environment.json": env.to_json()}, fmi)


def _consumer_config(sc, components: int) -> dict:
    from seamujoco.hydro.vessel import vessel_data

    v = vessel_data(sc.vessel, rho=sc.constants.rho_water, g=sc.constants.g, load_database=False)
    wind = sc.vessel.wind
    freeboard = v.geometry.depth - v.geometry.draft
    return {"components": components, "stretching": sc.sea.stretching,
            "jets": ports.scenario_jets(sc),
            "draft": v.geometry.draft,
            "wind_height": wind.height_m if wind.height_m is not None else 0.5 * freeboard}


def consumer_fmu(kind: str, sc, out: Path, components: int) -> Path:
    """The FMU of a model that consumes the environment ("vessel" or "lift"), carrying the
    scenario as run and taking ``components`` wave components: from 0 to as many as the
    scenario's sea realises (more would be ports no environment feeds)."""
    from seamujoco.environment import Environment

    realised = len(Environment.realise(sc).waves)
    if not 0 <= components <= realised:
        raise InputError(f"--components = {components}: must be between 0 and the {realised} "
                         "components the scenario realises")
    carried, files = _carried_files(sc)
    return build_fmu(kind, out, _consumer_config(sc, components),
                     {"scenario.json": _scenario_text(carried)}, files=files)


def _carried_files(sc) -> tuple:
    """The scenario with every file it names replaced by its copy in the FMU's resources
    (``files/...``, relative: seamujoco.cosim.slaves resolves them there): the vessel's
    database (the shipped one where the scenario names none), a mesh hull's mesh and the
    payload's part meshes; and those copies (resource name -> source)."""
    from seamujoco.hydro.vessel import default_database_path

    files: dict[str, Path] = {}

    def carry(path, stem: str) -> str:
        source = Path(path)
        name = f"files/{stem}{source.suffix}"
        files[name] = source
        return name

    vessel = sc.vessel
    database = vessel.database or default_database_path(vessel.hull)
    update = {}
    if database is not None:
        update["database"] = carry(database, "hydro")
    if vessel.mesh_file is not None:
        update["mesh_file"] = carry(vessel.mesh_file, "hull")
    sc = sc.model_copy(update={"vessel": vessel.model_copy(update=update)})
    if sc.payload.parts:
        parts = [part.model_copy(update={"file": carry(part.file, f"part_{i}")})
                 if part.file else part for i, part in enumerate(sc.payload.parts)]
        sc = sc.model_copy(update={"payload": sc.payload.model_copy(update={"parts": parts})})
    return sc, files


# the system: which environment point serves which consumer's flow
SYSTEM_POINTS = {1: ("vessel", "hull_current"), 2: ("vessel", "hull_wind"),
                 3: ("lift", "payload_flow")}


def system(sc, folder: Path, step: float = 0.01, ssp: bool = False) -> Path:
    """All FMUs of a scenario and an OspSystemStructure.xml connecting them as the paper's
    Fig. 3 (the DP inside the vessel FMU): environment -> vessel and lift (constants,
    components, the flow at their query points, which they send), vessel motion -> lift,
    lift's crane-base load -> vessel. ``ssp``: also the system as SSP 1.0 (``system.ssp``)."""
    from seamujoco.environment import Environment

    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise InputError(f"--out {folder}: is a file, not a folder")
    folder.mkdir(parents=True, exist_ok=True)
    env = Environment.realise(sc)
    count = len(env.waves)
    jets = ports.scenario_jets(sc)
    environment_fmu(sc, folder / "environment.fmu", points=len(SYSTEM_POINTS), env=env,
                    jets=jets)
    for kind in ("vessel", "lift"):
        consumer_fmu(kind, sc, folder / f"{kind}.fmu", count)
    connections = environment_connections("environment", "vessel", count,
                                          {p: f for p, (m, f) in SYSTEM_POINTS.items()
                                           if m == "vessel"})
    connections += environment_connections("environment", "lift", count,
                                           {p: f for p, (m, f) in SYSTEM_POINTS.items()
                                            if m == "lift"})
    from seamujoco.cosim.slaves import CRANE_LOAD, MOTION

    connections += [("vessel", n, "lift", n) for n in MOTION]
    connections += [("lift", n, "vessel", n) for n in CRANE_LOAD]
    connections += [("vessel", n, "environment", n) for n in ports.jet_names(jets)]
    if jets:
        connections += [("environment", n, model, n) for model in ("vessel", "lift")
                        for n in ("jet_count", ports.JET_SPREADING[0])]
    simulators = {"environment": "environment.fmu", "vessel": "vessel.fmu",
                  "lift": "lift.fmu"}
    write_structure(folder / "OspSystemStructure.xml", simulators, connections, step)
    if ssp:
        write_ssp(folder, simulators, connections, sc.duration_s)
    write_atomic(folder / "system.json", json.dumps(
        {"duration_s": sc.duration_s, "step_s": step, "title": sc.title,
         "environment_fingerprint": env.fingerprint()}, indent=1))
    return folder / "OspSystemStructure.xml"


SSD = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC = "http://ssp-standard.org/SSP1/SystemStructureCommon"


def write_ssp(folder: Path, simulators: dict[str, str], connections, duration: float) -> Path:
    """The system as SSP 1.0 (``system.ssp`` in ``folder``, beside OspSystemStructure.xml):
    a zip with SystemStructure.ssd (each FMU a Component with the connectors its
    connections use, typed as its modelDescription says; the connections; the default
    experiment) and the FMUs under ``resources/``."""
    folder = Path(folder)
    causality, kinds = {}, {}
    for name, source in simulators.items():
        with zipfile.ZipFile(folder / source) as fmu:
            described = ElementTree.fromstring(fmu.read("modelDescription.xml"))
        for var in described.iter("ScalarVariable"):
            causality[name, var.get("name")] = var.get("causality")
            kinds[name, var.get("name")] = next(iter(var)).tag  # Real, Integer, ...
    used: dict[str, list[str]] = {name: [] for name in simulators}
    for a, va, b, vb in connections:
        used[a].append(va)
        used[b].append(vb)
    root = Element("ssd:SystemStructureDescription", {
        "xmlns:ssd": SSD, "xmlns:ssc": SSC, "version": "1.0", "name": "seamujoco"})
    system = SubElement(root, "ssd:System", {"name": "seamujoco"})
    elements = SubElement(system, "ssd:Elements")
    for name, source in simulators.items():
        component = SubElement(elements, "ssd:Component", {
            "name": name, "type": "application/x-fmu-sharedlibrary",
            "source": f"resources/{source}"})
        connectors = SubElement(component, "ssd:Connectors")
        for var in dict.fromkeys(used[name]):
            connector = SubElement(connectors, "ssd:Connector",
                                   {"name": var, "kind": causality[name, var]})
            SubElement(connector, f"ssc:{kinds[name, var]}")
    links = SubElement(system, "ssd:Connections")
    for a, va, b, vb in connections:
        SubElement(links, "ssd:Connection", {"startElement": a, "startConnector": va,
                                             "endElement": b, "endConnector": vb})
    SubElement(root, "ssd:DefaultExperiment", {"startTime": "0.0",
                                               "stopTime": repr(float(duration))})
    out = folder / "system.ssp"
    with replacing(out, ".part") as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as ssp:
        ssp.writestr("SystemStructure.ssd", parseString(tostring(root, "UTF-8")).toprettyxml(
            encoding="UTF-8"))
        for source in simulators.values():
            ssp.write(folder / source, f"resources/{source}")
    return out


def system_group_connections(jets: int = 0) -> list[tuple[str, str, str, str]]:
    """The connections of :func:`system` as OSP VariableGroupConnections (source simulator,
    group, target simulator, group; seamujoco.cosim.description._groups), each group pairing
    its members in order: what a libcosim user writes instead of the hundreds of variable
    connections. ``jets``: the vessel's jets (level 4) on as many of the environment's
    slots, and the jet law to both consumers."""
    out = [("vessel", f"jet_{j}", "environment", f"jet_{j}") for j in range(1, jets + 1)]
    if jets:
        out += [("environment", "jet_law", model, "jet_law") for model in ("vessel", "lift")]
    for model in ("vessel", "lift"):
        out += [("environment", g, model, g) for g in ("constants", "wave_count", "waves")]
        for p, (owner, flow) in SYSTEM_POINTS.items():
            if owner == model:
                out.append((model, f"{flow}.position", "environment", f"point_{p}.position"))
                out.append(("environment", f"point_{p}.flow", model, f"{flow}.flow"))
    return [*out, ("vessel", "vessel", "lift", "vessel"),
            ("lift", "crane_load", "vessel", "crane_load")]


def environment_connections(env: str, model: str, count: int,
                            points: dict[int, str]) -> list[tuple[str, str, str, str]]:
    """Connections from the environment to a consumer: constants, depth, the component
    count, ``count`` wave components, and for each environment point p the consumer's flow
    port ``points[p]`` (its position out to the point, the current and wind back)."""
    out = [(env, n, model, n) for n, _u, _t in (*ports.CONSTANTS, *ports.SEA_SCALARS)]
    out.append((env, "wave_count", model, "wave_count"))
    for k in range(1, count + 1):
        out += [(env, ports.wave_name(k, f), model, ports.wave_name(k, f))
                for f, _u, _t in ports.WAVE_FIELDS]
    for p, flow in points.items():
        out += [(model, f"{flow}.{a}", env, ports.point_name(p, a)) for a in ports.AXES]
        out += [(env, ports.point_name(p, f"{q}_{a}"), model, f"{flow}.{q}_{a}")
                for q in ("current", "wind") for a in ports.AXES]
    return out


def write_structure(path: Path, simulators: dict[str, str], connections, step: float,
                    initial_values: dict | None = None, group_connections=()) -> None:
    """OspSystemStructure.xml: simulators (name -> FMU file relative to the folder), the
    connections (source, variable, target, variable; of any type) and group connections
    (source, group, target, group), Real initial values (simulator -> variable -> value),
    the base step."""
    ns = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"
    root = Element("OspSystemStructure", {"xmlns": ns, "version": "0.1"})
    SubElement(root, "StartTime").text = "0.0"
    SubElement(root, "BaseStepSize").text = repr(float(step))
    SubElement(root, "Algorithm").text = "fixedStep"
    sims = SubElement(root, "Simulators")
    for name, source in simulators.items():
        sim = SubElement(sims, "Simulator", {"name": name, "source": source})
        values = (initial_values or {}).get(name)
        if values:
            node = SubElement(sim, "InitialValues")
            for var, value in values.items():
                iv = SubElement(node, "InitialValue", {"variable": var})
                SubElement(iv, "Real", {"value": repr(float(value))})
    conns = SubElement(root, "Connections")
    for a, va, b, vb in connections:
        c = SubElement(conns, "VariableConnection")
        SubElement(c, "Variable", {"simulator": a, "name": va})
        SubElement(c, "Variable", {"simulator": b, "name": vb})
    for a, ga, b, gb in group_connections:
        c = SubElement(conns, "VariableGroupConnection")
        SubElement(c, "VariableGroup", {"simulator": a, "name": ga})
        SubElement(c, "VariableGroup", {"simulator": b, "name": gb})
    write_xml(path, root)


MAX_COMMUNICATION_STEPS = 10_000_000
"""The most communication steps a co-simulation takes (1e7: a day at 0.01 s)."""


def check_step(duration: float, step: float) -> None:
    """A communication step that divides the duration into at least one and at most
    MAX_COMMUNICATION_STEPS steps; the duration itself finite and positive."""
    if not (math.isfinite(duration) and duration > 0):
        raise InputError(f"--duration = {duration}: must be a positive number of seconds")
    if not (math.isfinite(step) and 0 < step <= duration):
        raise InputError(f"--step = {step}: must be a positive number of seconds, at most the "
                         f"duration {duration:g} s")
    ratio = duration / step
    if ratio > MAX_COMMUNICATION_STEPS:
        raise InputError(f"--step = {step}: {ratio:.3g} steps over {duration:g} s, more than "
                         f"{MAX_COMMUNICATION_STEPS}")
    if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio):
        raise InputError(f"--step = {step}: must divide the duration {duration:g} s")


