"""FMUs that travel (issue 32): every file a model needs in its resources, no path of the
machine that built it, a documentation of what the host needs; a communication step the
model cannot take exactly refused in one line; the OSP model description of 1.0.1."""

import sys
import zipfile
from pathlib import Path
from xml.etree import ElementTree

import pytest

from seamujoco import load_scenario
from seamujoco.cosim import build, slaves

ROOT = Path(__file__).resolve().parents[2]
QUICK = ROOT / "scenarios" / "quick.toml"


@pytest.fixture(scope="module")
def system_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("travel")
    build.system(load_scenario(QUICK), folder)
    return folder


def _machine_paths() -> list[bytes]:
    """Paths of this machine an FMU must not hold: the checkout, the Python environments."""
    import seamujoco

    found = {str(ROOT), str(Path(seamujoco.__file__).resolve().parents[1]), sys.prefix,
             sys.base_prefix, sys.exec_prefix}
    return [p.encode() for p in found if len(p) > 4]


@pytest.mark.parametrize("name", ["environment", "vessel", "lift"])
def test_an_fmu_holds_no_path_of_the_machine_that_built_it(system_folder, name):
    with zipfile.ZipFile(system_folder / f"{name}.fmu") as fmu:
        for entry in fmu.namelist():
            content = fmu.read(entry)
            for path in _machine_paths():
                assert path not in content, f"{entry} holds {path.decode()}"
        assert "resources/python_path.txt" not in fmu.namelist()
        page = fmu.read("documentation/index.html").decode()
    import seamujoco

    assert f"seamujoco=={seamujoco.__version__}" in page and "PYTHONPATH" in page
    assert "OPENBLAS_NUM_THREADS=1" in page


def test_the_vessel_fmu_carries_its_database_and_reads_it_there(system_folder, tmp_path,
                                                              monkeypatch):
    """The vessel FMU unpacked elsewhere, the checkout's assets out of reach
    (SEAMUJOCO_ASSETS at an empty folder): its scenario names the database in its own
    resources, byte for byte the shipped one, and the vessel loads from it."""
    from seamujoco.hydro.vessel import default_database_path, vessel_data

    shipped = default_database_path("box").read_bytes()
    unpacked = tmp_path / "vessel"
    with zipfile.ZipFile(system_folder / "vessel.fmu") as fmu:
        fmu.extractall(unpacked)
    resources = unpacked / "resources"
    assert (resources / "files" / "hydro.nc").read_bytes() == shipped
    monkeypatch.setenv("SEAMUJOCO_ASSETS", str(tmp_path / "no_assets"))
    sc = slaves._scenario(resources)
    assert Path(sc.vessel.database) == resources / "files" / "hydro.nc"
    data = vessel_data(sc.vessel, sc.constants.rho_water, sc.constants.g,
                       sc.sea.water_depth_m)
    assert data.database is not None and len(data.database.omega) > 10


def test_a_mesh_hull_and_mesh_parts_travel_with_the_fmu(tmp_path):
    """A scenario whose hull and payload part are mesh files: both copied into the lift
    FMU's resources and named there relative to them."""
    sc = load_scenario(ROOT / "scenarios" / "construction_vessel.toml")
    part = tmp_path / "block.stl"
    import trimesh

    trimesh.creation.box(extents=(1.0, 1.0, 1.0)).export(part)
    sc = sc.model_copy(update={"payload": sc.payload.model_validate({
        "mass_kg": 5000.0, "parts": [{"shape": "mesh", "file": str(part)}]})})
    carried, files = build._carried_files(sc)
    assert carried.vessel.mesh_file == "files/hull.obj"
    assert carried.vessel.database == "files/hydro.nc"
    assert carried.payload.parts[0].file == "files/part_0.stl"
    assert files["files/part_0.stl"] == part
    assert Path(files["files/hull.obj"]).read_bytes() == (
        ROOT / "assets" / "vessels" / "construction_vessel.obj").read_bytes()


@pytest.mark.parametrize("kind", ["vessel", "lift"])
@pytest.mark.parametrize("step", [0.0075, 0.002, 0.0])
def test_a_step_the_model_cannot_take_exactly_is_refused_in_one_line(system_folder, tmp_path,
                                                                     kind, step):
    """0.0075 s (1.5 of the model's 0.005 s steps: it ran the vessel's clock 33 % fast) and
    0.002 s (none: it reported "completed" with the vessel frozen) are refused: do_step
    returns False (pythonfmu: fmi2Discard) having logged one error line that names both
    steps; 0.01 s gives two steps."""
    unpacked = tmp_path / kind
    with zipfile.ZipFile(system_folder / f"{kind}.fmu") as fmu:
        fmu.extractall(unpacked)
    cls = slaves.VesselSlave if kind == "vessel" else slaves.LiftSlave
    slave = cls(instance_name="t", resources=str(unpacked / "resources"))
    assert slave.do_step(0.0, step) is False
    messages = [m.msg for m in slave.log_queue]
    assert len(messages) == 1 and "\n" not in messages[0]
    assert f"{step!r} s" in messages[0] and "solver.timestep_s = 0.005 s" in messages[0]
    assert slaves.internal_steps(0.01, 0.005) == 2


def test_the_osp_model_descriptions_are_of_version_1_0_1(system_folder):
    """osp-validator from 0.14 reads OspModelDescription 1.0.1: its namespace, and every
    variable a group names is one of the FMU's."""
    for name, model in (("environment", "SeamujocoEnvironment"), ("vessel", "SeamujocoVessel"),
                        ("lift", "SeamujocoLift")):
        root = ElementTree.parse(system_folder / f"{model}_OspModelDescription.xml").getroot()
        assert root.tag == ("{https://open-simulation-platform.com/OspModelDescription/1.0.1}"
                            "OspModelDescription")
        with zipfile.ZipFile(system_folder / f"{name}.fmu") as fmu:
            described = ElementTree.fromstring(fmu.read("modelDescription.xml"))
        variables = {v.get("name") for v in described.iter("ScalarVariable")}
        refs = {v.get("ref") for v in root.iter() if v.tag.endswith("}Variable")}
        assert refs and refs <= variables


@pytest.mark.parametrize("kind", ["vessel", "lift"])
def test_a_consumer_stepped_without_its_constants_says_so(system_folder, tmp_path, kind):
    """A master that has not set the environment's constants by the first step (fmpy's SSP
    master sets inputs only then; an unconnected port stays 0) gets one logged line naming
    them, and do_step False, not a division by a zero density."""
    unpacked = tmp_path / kind
    with zipfile.ZipFile(system_folder / f"{kind}.fmu") as fmu:
        fmu.extractall(unpacked)
    cls = slaves.VesselSlave if kind == "vessel" else slaves.LiftSlave
    slave = cls(instance_name="t", resources=str(unpacked / "resources"))
    assert slave.do_step(0.0, 0.01) is False
    (message,) = [m.msg for m in slave.log_queue]
    assert "g = 0" in message and "rho_water = 0" in message and "\n" not in message


def test_the_co_simulated_lift_starts_on_the_vessels_start_motion(tmp_path):
    """Each consumer's outputs are its start state as soon as its inputs are there in
    initialisation (libcosim iterates set and get there): the vessel's steady-state start
    reaches the lift before its first step, and the lift's static load the vessel. The
    paper's wave-zone case in OSP cosim then starts as the monolithic run does: the wire
    tension over the first 3 s stays within the run's own range widened by a tenth of its
    mean (before: the lift started under a vessel at rest, which then jumped to its moving
    start: the wire went slack at 185 N and snatched to 198 kN)."""
    import seamujoco
    from seamujoco.cosim.run import run_structure
    from seamujoco.io.files import read_csv

    sc = load_scenario(ROOT / "scenarios" / "paper_wavezone_hs1_tp7.toml").model_copy(
        update={"duration_s": 3.0})
    assert sc.starts_on_steady_state()
    mono = seamujoco.run(sc, tmp_path / "mono", plots=False).tables["crane"]["wire_tension_N"]
    build.system(sc, tmp_path / "system")
    assert run_structure(tmp_path / "system", tmp_path / "cosim",
                         progress=False)["status"] == "completed"
    tension = read_csv(tmp_path / "cosim" / "lift.csv")["wire_tension"]
    band = 0.1 * mono.mean()
    assert mono.min() - band < tension.min() and tension.max() < mono.max() + band


def test_the_model_description_names_its_execution_tool(system_folder):
    import seamujoco

    with zipfile.ZipFile(system_folder / "vessel.fmu") as fmu:
        described = ElementTree.fromstring(fmu.read("modelDescription.xml"))
    assert described.find("CoSimulation").get("needsExecutionTool") == "true"
    assert f"seamujoco {seamujoco.__version__}" in described.get("description")


def _described(system_folder, name):
    with zipfile.ZipFile(system_folder / f"{name}.fmu") as fmu:
        root = ElementTree.fromstring(fmu.read("modelDescription.xml"))
    variables = list(root.iter("ScalarVariable"))
    return root, {i: v for i, v in enumerate(variables, start=1)}


@pytest.mark.parametrize("name", ["environment", "vessel", "lift"])
def test_every_output_declares_its_dependencies(system_folder, name):
    """ModelStructure: every output says which inputs it depends on directly: the
    environment's flow and elevation at a query point on that point's position (x, y, z),
    every other output (a state's, computed at the end of a step) on none, so that a host
    finds no algebraic loop where there is none."""
    root, by_index = _described(system_folder, name)
    index = {v.get("name"): i for i, v in by_index.items()}
    unknowns = list(root.find("ModelStructure/Outputs"))
    assert len(unknowns) == sum(v.get("causality") == "output" for v in by_index.values())
    for unknown in unknowns:
        output = by_index[int(unknown.get("index"))].get("name")
        listed = {by_index[int(i)].get("name") for i in unknown.get("dependencies").split()}
        head, _, field = output.partition(".")
        if name == "environment" and head.startswith("point_") and field not in ("x", "y", "z"):
            assert listed == {f"{head}.x", f"{head}.y", f"{head}.z"}
            assert all(by_index[index[n]].get("causality") == "input" for n in listed)
        else:
            assert listed == set()


def test_the_environment_answers_a_moved_point_before_the_next_step(system_folder, tmp_path):
    """Its point outputs depend on the point's position directly: set a position, read
    the flow and elevation there at once (no step), equal to Environment's at that point
    and time (1e-12)."""
    import numpy as np

    from seamujoco import Environment

    unpacked = tmp_path / "environment"
    with zipfile.ZipFile(system_folder / "environment.fmu") as fmu:
        fmu.extractall(unpacked)
    slave = slaves.EnvironmentSlave(instance_name="t", resources=str(unpacked / "resources"))
    slave.setup_experiment(0.0, None, None)
    slave.exit_initialization_mode()
    assert slave.do_step(0.0, 0.5)
    point = [slave.vr[f"point_1.{a}"] for a in "xyz"]
    slave.set_real(point, [7.0, -3.0, -2.0])
    elevation, current_x = slave.get_real([slave.vr["point_1.elevation"],
                                           slave.vr["point_1.current_x"]])
    env = Environment.from_json((unpacked / "resources" / "environment.json").read_text())
    assert elevation == pytest.approx(float(env.elevation(np.array([7.0]), np.array([-3.0]),
                                                          0.5)[0]), abs=1e-12)
    current = env.current_velocity(np.array([[7.0, -3.0, -2.0]]))
    assert current_x == pytest.approx(float(np.asarray(current).reshape(-1, 3)[0, 0]),
                                      abs=1e-12)


def test_the_fmus_binary_answers_real_ports_itself_and_after_a_reset(system_folder, tmp_path):
    """The environment FMU in fmpy: its binary answers fmi2GetReal and fmi2SetReal from the
    slave's own buffer (fmi2_shim.c's fast ports), a moved query point still answered at
    once; after fmi2Reset (pythonfmu makes the Python slave anew, the old buffer freed) the
    new slave's ports are the ones read: point 1's elevation and current equal
    Environment's to 1e-12 before and after."""
    import numpy as np
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    from seamujoco import Environment

    fmu = str(system_folder / "environment.fmu")
    description = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in description.modelVariables}
    unpacked = extract(fmu, unzipdir=str(tmp_path / "environment"))
    env = Environment.from_json((Path(unpacked) / "resources" / "environment.json").read_text())
    slave = FMU2Slave(guid=description.guid, unzipDirectory=unpacked,
                      modelIdentifier=description.coSimulation.modelIdentifier,
                      instanceName="environment")
    slave.instantiate()
    position = [vr[f"point_1.{a}"] for a in "xyz"]
    answers = [vr["point_1.elevation"], vr["point_1.current_x"]]
    for point in ((7.0, -3.0, -2.0), (-11.0, 4.0, -6.0)):
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        for k, x in enumerate((point[0], point[0] + 1.5)):
            slave.setReal(position, [x, point[1], point[2]])
            t = 0.01 * k
            elevation, current_x = slave.getReal(answers)  # moved: answered at t at once
            assert elevation == pytest.approx(float(env.elevation(
                np.array([x]), np.array([point[1]]), t)[0]), abs=1e-12)
            assert current_x == pytest.approx(float(env.current_velocity(
                np.array([[x, point[1], point[2]]]))[0, 0]), abs=1e-12)
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=0.01)
        slave.reset()
    slave.terminate()
    slave.freeInstance()


def _wire_tensions(execution, steps: int):
    """The lift's wire tension after each of ``steps`` steps of a libcosim execution."""
    import numpy as np
    from libcosimpy.CosimObserver import CosimObserver

    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    lift = execution.slave_index_from_instance_name("lift")
    ref = {v.name.decode(): v.reference for v in execution.slave_variables(lift)}
    out = []
    for _ in range(steps):
        assert execution.step()
        out.append(observer.last_real_values(lift, [ref["wire_tension"]])[0])
    return np.array(out)


def test_every_group_is_connectable_by_a_variable_group_connection(system_folder, tmp_path):
    """The system written with VariableGroupConnections (constants, wave_count, waves, each
    query point's position and flow, the vessel's motion, the crane load) instead of its
    variable connections: OSP cosim (libcosimpy) accepts every one, pairing the groups'
    members in order, and the lift's wire tension over 0.3 s is the same to the bit."""
    import shutil

    import numpy as np

    pytest.importorskip("libcosimpy")
    from libcosimpy.CosimExecution import CosimExecution

    folder = tmp_path / "groups"
    shutil.copytree(system_folder, folder)
    structure = folder / "OspSystemStructure.xml"
    grouped = folder / "GroupSystemStructure.xml"
    build.write_structure(grouped, {"environment": "environment.fmu", "vessel": "vessel.fmu",
                                    "lift": "lift.fmu"}, [], 0.01,
                          group_connections=build.system_group_connections())

    by_variables = _wire_tensions(CosimExecution.from_osp_config_file(str(structure)), 30)
    by_groups = _wire_tensions(CosimExecution.from_osp_config_file(str(grouped)), 30)
    assert by_variables.min() > 0.0
    np.testing.assert_array_equal(by_groups, by_variables)


C_HOST = r"""
/* A plain C master: loads an FMU's binary with RTLD_NOW (every symbol resolved), sets
   point 1's position, initialises, steps once and prints the reals asked for. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*logger_t)(void*, const char*, int, const char*, const char*, ...);
typedef struct {
    logger_t logger;
    void* (*allocate)(size_t, size_t);
    void (*release)(void*);
    void (*step_finished)(void*, int);
    void* environment;
} callbacks_t;

static void logger(void* env, const char* name, int status, const char* category,
                   const char* message, ...)
{
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %d %s] ", name, status, category);
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
}

int main(int argc, char** argv)
{
    /* argv: binary, resources URI, guid, vr x, vr y, vr z, x, y, z, t, vr out... */
    void* fmu = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (fmu == NULL) {
        printf("dlopen failed: %s\n", dlerror());
        return 3;
    }
    void* (*instantiate)(const char*, int, const char*, const char*, const callbacks_t*, int,
                         int) = dlsym(fmu, "fmi2Instantiate");
    int (*setup)(void*, int, double, double, int, double) = dlsym(fmu, "fmi2SetupExperiment");
    int (*enter)(void*) = dlsym(fmu, "fmi2EnterInitializationMode");
    int (*leave)(void*) = dlsym(fmu, "fmi2ExitInitializationMode");
    int (*set_real)(void*, const unsigned*, size_t, const double*) = dlsym(fmu, "fmi2SetReal");
    int (*get_real)(void*, const unsigned*, size_t, double*) = dlsym(fmu, "fmi2GetReal");
    int (*do_step)(void*, double, double, int) = dlsym(fmu, "fmi2DoStep");
    void (*free_instance)(void*) = dlsym(fmu, "fmi2FreeInstance");
    callbacks_t callbacks = {logger, calloc, free, NULL, NULL};
    void* c = instantiate("host", 1, argv[3], argv[2], &callbacks, 0, 1);
    if (c == NULL) {
        printf("instantiate failed\n");
        return 4;
    }
    unsigned point[3] = {atoi(argv[4]), atoi(argv[5]), atoi(argv[6])};
    double where[3] = {atof(argv[7]), atof(argv[8]), atof(argv[9])};
    double t = atof(argv[10]);
    if (setup(c, 0, 0.0, 0.0, 0, 0.0) || enter(c) || set_real(c, point, 3, where) || leave(c)) {
        printf("a call failed\n");
        return 5;
    }
    int status = do_step(c, 0.0, t, 1);
    if (status != 0) {
        printf("doStep status %d\n", status);
        fflush(stdout);
        free_instance(c);
        return 6;
    }
    for (int i = 11; i < argc; i++) {
        unsigned vr = atoi(argv[i]);
        double value;
        get_real(c, &vr, 1, &value);
        printf("%.17g\n", value);
    }
    free_instance(c);
    return 0;
}
"""


def _c_host(tmp_path):
    """The C master compiled, and the environment its Python needs (libpython, home, path)."""
    import shutil
    import subprocess
    import sysconfig

    import seamujoco

    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        pytest.skip("no C compiler")
    host = tmp_path / "host"
    (tmp_path / "host.c").write_text(C_HOST)
    subprocess.run([compiler, "-o", str(host), str(tmp_path / "host.c"), "-ldl"], check=True)
    libpython = Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("INSTSONAME")
    environment = {"PATH": "/usr/bin:/bin", "SEAMUJOCO_LIBPYTHON": str(libpython),
                   "PYTHONHOME": sys.base_prefix,
                   "PYTHONPATH": ":".join([str(Path(seamujoco.__file__).resolve().parents[1]),
                                           *sorted(set(sysconfig.get_paths()[k]
                                                       for k in ("purelib", "platlib")))])}
    return host, environment


def _unpacked(system_folder, tmp_path, name):
    unpacked = tmp_path / name
    with zipfile.ZipFile(system_folder / f"{name}.fmu") as fmu:
        fmu.extractall(unpacked)
        described = ElementTree.fromstring(fmu.read("modelDescription.xml"))
    refs = {v.get("name"): v.get("valueReference") for v in described.iter("ScalarVariable")}
    refs["guid"] = described.get("guid")
    return unpacked, refs


def test_a_model_error_is_fmi2_error_with_its_line_logged(system_folder, tmp_path,
                                                          monkeypatch):
    """An exception inside a model's step is one logged error line and do_step False, not
    an exception through pythonfmu's runtime (fmi2Fatal); in a C host the FMU's DoStep then
    returns fmi2Error (3), its line in the host's log: here the lift stepped before its
    constants were set."""
    import subprocess

    unpacked, _ = _unpacked(system_folder, tmp_path, "vessel")
    slave = slaves.VesselSlave(instance_name="t", resources=str(unpacked / "resources"))
    for name, value in (("g", 9.81), ("rho_water", 1025.0), ("rho_air", 1.225)):
        slave.set_value(name, value)

    def broken(self):
        raise RuntimeError("the hull's database\nwas unreadable")

    monkeypatch.setattr(slaves.VesselSlave, "_prepare", broken)
    assert slave.do_step(0.0, 0.01) is False
    (line,) = [m.msg for m in slave.log_queue]
    assert line == ("RuntimeError at t = 0.0 s: the hull's database was unreadable")
    host, environment = _c_host(tmp_path)
    lift, refs = _unpacked(system_folder, tmp_path, "lift")
    run = subprocess.run([str(host), str(lift / "binaries" / "linux64" / "SeamujocoLift.so"),
                          (lift / "resources").as_uri(), refs["guid"],
                          *(refs[n] for n in ("g", "rho_water", "rho_air")),  # inputs, unset
                          "0", "0", "0", "0.01"], capture_output=True, text=True,
                         env=environment, timeout=120)
    assert run.returncode == 6 and "doStep status 3" in run.stdout, run.stdout + run.stderr
    assert "g = 0" in run.stderr


def test_a_c_host_steps_the_environment_fmu(system_folder, tmp_path):
    """A master written in C, compiled here: pythonfmu's own binary does not load in it
    (RTLD_NOW: the Python C API is left to the host); the FMU's binary does, with the
    libpython named by SEAMUJOCO_LIBPYTHON, its PYTHONHOME and seamujoco on PYTHONPATH as
    its documentation says. Point 1 set at (12, -5, -3), one 0.7 s step: the elevation and
    the current there equal Environment's (1e-12)."""
    import subprocess

    import numpy as np

    from seamujoco import Environment

    host, environment = _c_host(tmp_path)
    unpacked, refs = _unpacked(system_folder, tmp_path, "environment")
    binaries = unpacked / "binaries" / "linux64"
    where, t = (12.0, -5.0, -3.0), 0.7
    arguments = [(unpacked / "resources").as_uri(), refs["guid"],
                 *(refs[f"point_1.{a}"] for a in "xyz"),
                 *map(repr, where), repr(t), refs["point_1.elevation"],
                 refs["point_1.current_x"], refs["point_1.current_y"]]
    plain = subprocess.run([str(host), str(binaries / "pythonfmu-export.so"), *arguments],
                           capture_output=True, text=True, env=environment)
    assert plain.returncode == 3 and "undefined symbol" in plain.stdout
    ours = subprocess.run([str(host), str(binaries / "SeamujocoEnvironment.so"), *arguments],
                          capture_output=True, text=True, env=environment, timeout=120)
    assert ours.returncode == 0, ours.stdout + ours.stderr
    elevation, current_x, current_y = map(float, ours.stdout.split())
    env = Environment.from_json((unpacked / "resources" / "environment.json").read_text())
    expected = float(env.elevation(np.array([where[0]]), np.array([where[1]]), t)[0])
    assert elevation == pytest.approx(expected, abs=1e-12)
    current = np.asarray(env.current_velocity(np.array([where]))).reshape(-1, 3)[0]
    assert (current_x, current_y) == pytest.approx(tuple(current[:2]), abs=1e-12)
    # another guid (another build's description) is refused at instantiation, and said
    wrong = [arguments[0], "{00000000-0000-0000-0000-000000000000}", *arguments[2:]]
    other = subprocess.run([str(host), str(binaries / "SeamujocoEnvironment.so"), *wrong],
                           capture_output=True, text=True, env=environment, timeout=120)
    assert other.returncode == 4 and "is not this FMU's" in other.stderr


def test_the_system_as_ssp_validates_and_runs_in_osp_cosim(tmp_path):
    """`fmu system --ssp` writes system.ssp: its SystemStructure.ssd valid against SSP 1.0's
    schema (fmpy's copy of it), the FMUs inside; OSP cosim runs the .ssp with the lift's wire
    tension equal to the OSP system structure's run to the bit. fmpy's own SSP master starts
    every connector at 0 and passes no initial output: its vessel's first step gets no
    constants, and says so in one line (before: a division by a zero density)."""
    import numpy as np

    pytest.importorskip("libcosimpy")
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssd
    from libcosimpy.CosimExecution import CosimExecution

    from seamujoco.cli import main

    folder = tmp_path / "system"
    assert main(["fmu", "system", str(QUICK), "--out", str(folder), "--ssp"]) == 0
    ssp = folder / "system.ssp"
    ssd = read_ssd(str(ssp), validate=True)
    assert {c.name for c in ssd.system.elements} == {"environment", "vessel", "lift"}

    unpacked = tmp_path / "ssp"
    with zipfile.ZipFile(ssp) as archive:
        archive.extractall(unpacked)
    # libcosimpy takes the step in nanoseconds
    by_ssp = _wire_tensions(CosimExecution.from_ssp_file(str(unpacked), step_size=10_000_000),
                            20)
    by_structure = _wire_tensions(CosimExecution.from_osp_config_file(
        str(folder / "OspSystemStructure.xml")), 20)
    assert by_ssp.min() > 0.0
    np.testing.assert_array_equal(by_ssp, by_structure)
    with pytest.raises(Exception, match=r"fmi2DoStep failed with status 3 \(error\)"):
        simulate_ssp(str(ssp), stop_time=0.02, step_size=0.01)


@pytest.mark.slow
def test_the_fmus_run_elsewhere_with_seamujoco_from_a_wheel(tmp_path):
    """The FMUs of the quick system copied to another folder and co-simulated (OSP cosim,
    `seamujoco cosim`) by a fresh venv holding seamujoco installed from a wheel built from
    this checkout, not editable, run from another working folder: the same summary verdict
    and every CSV column equal to the checkout's own run to 1e-9 (the same code, the files
    the FMUs carry, no path of this checkout)."""
    import shutil
    import subprocess

    import numpy as np

    from seamujoco.io.files import read_csv

    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", str(ROOT),
                    "-w", str(wheels)], check=True, cwd=tmp_path)
    (wheel,) = wheels.glob("seamujoco-*.whl")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", f"{wheel}[cosim]"],
                   check=True, cwd=tmp_path)
    built = tmp_path / "built"
    build.system(load_scenario(QUICK), built)
    elsewhere = tmp_path / "elsewhere" / "system"
    shutil.copytree(built, elsewhere)
    runs = {}
    for name, interpreter, system in (("checkout", sys.executable, built),
                                      ("wheel", str(python), elsewhere)):
        out = tmp_path / f"run_{name}"
        done = subprocess.run([interpreter, "-m", "seamujoco", "cosim", str(system), "--out",
                               str(out), "--duration", "0.3"], capture_output=True, text=True,
                              cwd=tmp_path / "elsewhere", env={"PATH": "/usr/bin:/bin",
                                                               "HOME": str(tmp_path)})
        assert done.returncode == 0, done.stderr[-2000:]
        runs[name] = out
    located = subprocess.run([str(python), "-c", "import seamujoco; print(seamujoco.__file__)"],
                             capture_output=True, text=True, cwd=tmp_path, check=True)
    assert str(ROOT) not in located.stdout and str(venv) in located.stdout
    for table in ("environment.csv", "vessel.csv", "lift.csv"):
        ours, theirs = read_csv(runs["checkout"] / table), read_csv(runs["wheel"] / table)
        assert ours.keys() == theirs.keys()
        for column in ours:
            np.testing.assert_allclose(theirs[column], ours[column], rtol=0, atol=1e-9)
    import json

    verdicts = [json.loads((runs[n] / "summary.json").read_text())["status"] for n in runs]
    assert verdicts == ["completed", "completed"]
