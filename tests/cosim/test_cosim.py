"""The shared environment and seamujoco's models as FMUs in an FMI co-simulation (issue 12):
FMUs valid for fmpy, the environment FMU's outputs equal the Python Environment's through
fmpy and through OSP cosim (libcosimpy), the paper's wave-zone case co-simulated against the
monolithic run, level detection, the refusal of two environments, a consumer fed another
realisation caught, bad input one line and exit code 2."""

import importlib
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest


def _cosim_module(name: str):
    """The cosim extra's module, or a skip where it is not installed; where the test command
    installs it (make test: SEAMUJOCO_REQUIRE_COSIM=1) a missing one fails instead."""
    if os.environ.get("SEAMUJOCO_REQUIRE_COSIM"):
        return importlib.import_module(name)
    return pytest.importorskip(name)


fmpy = _cosim_module("fmpy")
_cosim_module("libcosimpy")
_cosim_module("pythonfmu")

from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

import seamujoco  # noqa: E402
from seamujoco import Environment, load_scenario  # noqa: E402
from seamujoco.cli import main  # noqa: E402
from seamujoco.cosim import build, ports  # noqa: E402
from seamujoco.cosim.run import detect_levels, read_structure  # noqa: E402
from seamujoco.errors import InputError  # noqa: E402
from seamujoco.io.files import read_csv  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
QUICK = ROOT / "scenarios" / "quick.toml"
WAVEZONE = ROOT / "scenarios" / "paper_wavezone_hs1_tp7.toml"


def run_structure(folder: Path, out: Path, duration: float | None = None) -> dict:
    """``seamujoco cosim`` as a user runs it, in a process of its own; its summary."""
    extra = [] if duration is None else ["--duration", str(duration)]
    done = subprocess.run([sys.executable, "-m", "seamujoco", "cosim", str(folder), "--out",
                           str(out), *extra], capture_output=True, text=True, timeout=900)
    assert done.returncode in (0, 1), done.stderr[-2000:]
    return json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def quick_system(tmp_path_factory):
    folder = tmp_path_factory.mktemp("system")
    build.system(load_scenario(QUICK), folder)
    return folder


def test_every_fmu_passes_fmpy_validation(quick_system):
    for name in ("environment", "vessel", "lift"):
        fmu = quick_system / f"{name}.fmu"
        assert validate_fmu(str(fmu)) == [], name
        md = fmpy.read_model_description(str(fmu))
        reals = [v for v in md.modelVariables if v.type == "Real"]
        assert all(v.unit and v.description for v in reals), name
        assert (quick_system / f"{md.modelName}_OspModelDescription.xml").is_file()


def _slave(fmu: Path, name: str):
    md = fmpy.read_model_description(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(fmu)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    return slave, {v.name: v.valueReference for v in md.modelVariables}


@pytest.mark.parametrize("build_up", [0.0, 1.0])
def test_environment_fmu_in_fmpy_equals_the_python_environment(tmp_path, build_up):
    """Every port as the Python environment has it, over 2 s; with a 1 s build-up ramp the
    FMU sends it on ``wave_build_up`` and its elevations follow it."""
    case = tmp_path / "case.toml"
    case.write_text(f'include = "{QUICK}"\n[sea]\nbuild_up_s = {build_up}\n')
    sc = load_scenario(case)
    env = Environment.realise(sc)
    fmu = build.environment_fmu(sc, tmp_path / "environment.fmu", points=2)
    slave, vr = _slave(fmu, "env")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    c, w = env.constants, env.waves
    got = slave.getReal([vr[n] for n, _u, _t in (*ports.CONSTANTS, *ports.SEA_SCALARS)])
    np.testing.assert_array_equal(got, [c.g, c.rho_water, c.rho_air, c.nu_water,
                                        env.water_depth, build_up])
    assert slave.getInteger([vr["wave_count"]]) == [len(w)]
    for field, values in (("amplitude", w.amplitude), ("omega", w.omega),
                          ("wavenumber", w.wavenumber), ("direction", w.direction),
                          ("phase", w.phase)):
        got = slave.getReal([vr[ports.wave_name(k, field)] for k in range(1, len(w) + 1)])
        np.testing.assert_array_equal(got, values)
    assert np.all(np.diff(w.amplitude) <= 0)  # the k first are the k most energetic
    assert slave.getString([vr["fingerprint"]])[0].decode() == \
        ports.environment_port_fingerprint(env)
    assert slave.getString([vr["environment_fingerprint"]])[0].decode() == env.fingerprint()
    t, h = 0.0, 0.05
    for i in range(40):  # points that move: one along x at the surface, one diving
        p1, p2 = (2.0 * i, -1.0, 0.0), (5.0, 0.5 * i, -0.3 * i)
        slave.setReal([vr[ports.point_name(p, a)] for p in (1, 2) for a in ports.AXES],
                      [*p1, *p2])
        slave.doStep(t, h)
        t += h
        points = np.array([p1, p2])
        expected = np.column_stack([env.current_velocity(points), env.wind_velocity(points, t),
                                    np.ravel(env.elevation(points[:, 0], points[:, 1], t))])
        got = np.array([slave.getReal([vr[ports.point_name(p, f)] for f, _u, _t
                                       in ports.POINT_OUTPUTS]) for p in (1, 2)])
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)
    slave.terminate()
    slave.freeInstance()


def test_fmi3_environment_fmu_with_array_ports_equals_the_python_environment(tmp_path):
    """FMI 3.0 (pythonfmu3): valid for fmpy; the components as arrays of K, the query points
    as a (P, 3) input; through fmpy's FMI 3 slave, points that move give the Environment's
    flow and elevation to 1e-12, and fmpy's own simulate_fmu sees the same."""
    _cosim_module("pythonfmu3")
    from fmpy.fmi3 import FMU3Slave

    sc = load_scenario(QUICK)
    env = Environment.realise(sc)
    k = len(env.waves)
    fmu = build.environment_fmu(sc, tmp_path / "environment3.fmu", points=2, fmi=3)
    assert validate_fmu(str(fmu)) == []
    md = fmpy.read_model_description(str(fmu))
    assert md.fmiVersion == "3.0"
    var = {v.name: v for v in md.modelVariables}
    assert all(v.unit and v.description for v in md.modelVariables if v.type == "Float64")
    assert [d.start for d in var["waves.omega"].dimensions] == [k]
    assert [d.start for d in var["points.position"].dimensions] == [2, 3]
    assert var["points.position"].causality == "input"
    vr = {n: v.valueReference for n, v in var.items()}
    slave = FMU3Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(fmu)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="env")
    slave.instantiate()
    slave.enterInitializationMode(startTime=0.0)
    slave.exitInitializationMode()
    c, w = env.constants, env.waves
    got = slave.getFloat64([vr[n] for n, _u, _t in ports.CONSTANTS] + [vr["water_depth"]])
    np.testing.assert_array_equal(got, [c.g, c.rho_water, c.rho_air, c.nu_water, env.water_depth])
    assert slave.getInt32([vr["wave_count"]]) == [k]
    fields = [f for f, _u, _t in ports.WAVE_FIELDS]
    got = np.reshape(slave.getFloat64([vr[f"waves.{f}"] for f in fields], nValues=5 * k), (5, k))
    np.testing.assert_array_equal(got, [getattr(w, f) for f in fields])
    assert slave.getString([vr["fingerprint"], vr["environment_fingerprint"]]) == [
        ports.environment_port_fingerprint(env), env.fingerprint()]
    t, h = 0.0, 0.05
    flow_refs = [vr["points.current"], vr["points.wind"], vr["points.elevation"]]
    for i in range(40):
        points = np.array([(2.0 * i, -1.0, 0.0), (5.0, 0.5 * i, -0.3 * i)])
        slave.setFloat64([vr["points.position"]], points.ravel().tolist())
        slave.doStep(t, h)
        t += h
        got = np.array(slave.getFloat64(flow_refs, nValues=14))
        expected = ports.point_flow(env, points, t)
        np.testing.assert_allclose(got[0:6], expected[:, 0:3].ravel(), rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[6:12], expected[:, 3:6].ravel(), rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[12:], expected[:, 6], rtol=0, atol=1e-12)
        np.testing.assert_allclose(expected[:, 6], np.ravel(
            env.elevation(points[:, 0], points[:, 1], t)), rtol=0, atol=0)
    slave.terminate()
    slave.freeInstance()
    fixed = np.array([(3.0, -2.0, -1.5), (0.0, 0.0, 0.0)])
    result = fmpy.simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1,
                               start_values={"points.position": fixed.ravel().tolist()},
                               output=["points.elevation", "waves.phase"])
    for row in result:
        np.testing.assert_allclose(row["points.elevation"],
                                   np.ravel(env.elevation(fixed[:, 0], fixed[:, 1], row["time"])),
                                   rtol=0, atol=1e-12)
        np.testing.assert_array_equal(row["waves.phase"], w.phase)


def test_environment_fmu_in_osp_cosim_equals_the_python_environment(tmp_path):
    """Alone in a system structure with its query point given as initial values: OSP
    cosim's outputs over 2 s equal the Environment's at every step."""
    sc = load_scenario(QUICK)
    env = Environment.realise(sc)
    build.environment_fmu(sc, tmp_path / "environment.fmu", points=1)
    point = (3.0, -2.0, -1.5)
    build.write_structure(tmp_path / "OspSystemStructure.xml", {"env": "environment.fmu"}, [],
                          0.01, initial_values={"env": dict(zip(
                              [ports.point_name(1, a) for a in ports.AXES], point, strict=True))})
    (tmp_path / "system.json").write_text(json.dumps({"duration_s": 2.0}))
    summary = run_structure(tmp_path, tmp_path / "run")
    assert summary["status"] == "completed"
    out = read_csv(tmp_path / "run" / "env.csv")
    t = out["time_s"]
    pts = np.array([point])
    np.testing.assert_allclose(out["point_1.elevation"],
                               [env.elevation(3.0, -2.0, ti).item() for ti in t], rtol=0,
                               atol=1e-12)
    np.testing.assert_allclose(out["point_1.wind_x"],
                               [env.wind_velocity(pts, ti)[0, 0] for ti in t], rtol=0, atol=1e-12)
    np.testing.assert_allclose(out["point_1.current_y"], env.current_velocity(pts)[0, 1],
                               atol=1e-12)
    np.testing.assert_array_equal(out["wave_3.omega"], env.waves.omega[2])
    assert summary["port_fingerprint"] == ports.environment_port_fingerprint(env)


@pytest.mark.slow
def test_the_wave_zone_case_co_simulated_matches_the_monolithic_run(tmp_path):
    """The paper's 120 s wave-zone case in OSP cosim at 0.01 s against seamujoco run: wire
    tension mean within 2 %, its standard deviation within 10 %, heave within 10 %
    (after the first 20 s); every model level 3 with the environment's fingerprint."""
    sc = load_scenario(WAVEZONE)
    mono = seamujoco.run(sc, tmp_path / "mono", plots=False)
    assert mono.status == "completed"
    build.system(sc, tmp_path / "system")
    summary = run_structure(tmp_path / "system", tmp_path / "cosim")
    assert summary["status"] == "completed", summary["failure"]
    assert summary["cosimulation_level"]["level"] == 3
    assert {m["fingerprint_used"] for m in summary["models"].values()} == \
        {summary["port_fingerprint"]}
    assert summary["environment_fingerprint"] == mono.summary["environment_fingerprint"]
    crane, vessel = mono.tables["crane"], mono.tables["vessel"]
    lift, hull = (read_csv(tmp_path / "cosim" / f"{n}.csv") for n in ("lift", "vessel"))
    keep_m, keep_c = crane["time_s"] > 20.0, lift["time_s"] > 20.0
    t_m, t_c = crane["wire_tension_N"][keep_m], lift["wire_tension"][keep_c]
    assert t_c.mean() == pytest.approx(t_m.mean(), rel=0.02)
    assert t_c.std() == pytest.approx(t_m.std(), rel=0.10)
    # heave of O (co-simulation) and of the centre of gravity (run): the same rigid heave
    # up to the roll and pitch lever of the CoG, far below the 10 % asked
    assert hull["vessel.z"][keep_c].std() == pytest.approx(
        vessel["cog_z_m"][vessel["time_s"] > 20.0].std(), rel=0.10)


def _consumer_structure(folder: Path, connections, envs=("environment",)) -> None:
    sims = {e: "environment.fmu" for e in envs} | {"vessel": "vessel.fmu"}
    build.write_structure(folder / "OspSystemStructure.xml", sims, connections, 0.01)


@pytest.mark.parametrize("level", [0, 1, 2, 3])
def test_levels_are_detected_from_the_connections(quick_system, tmp_path, level):
    for name in ("environment.fmu", "vessel.fmu"):
        (tmp_path / name).write_bytes((quick_system / name).read_bytes())
    count = len(Environment.realise(load_scenario(QUICK)).waves)  # a level is taken whole
    all_ports = build.environment_connections("environment", "vessel", count,
                                              {1: "hull_current"})
    keep = [c for c in all_ports if c[1] in {n for n, _u, _t in ports.CONSTANTS}]
    if level >= 1:
        keep += [c for c in all_ports if c[0] == "environment" and ".current_" in c[1]]
    if level >= 2:
        keep += [c for c in all_ports if c[0] == "vessel"]
    if level == 3:
        keep += [c for c in all_ports if c[1].startswith("wave_")]
    _consumer_structure(tmp_path, keep)
    found = detect_levels(read_structure(tmp_path))
    assert found["models"]["vessel"]["level"] == level
    assert found["cosimulation_level"]["level"] == level


def test_a_consumer_fed_part_of_the_sea_is_refused(quick_system, tmp_path, capsys):
    """The vessel connected to 2 of the sea's 24 components (the others would read 0, a sea
    with most of it missing): refused before the run, one line, exit 2."""
    for name in ("environment.fmu", "vessel.fmu"):
        (tmp_path / name).write_bytes((quick_system / name).read_bytes())
    partial = build.environment_connections("environment", "vessel", 2, {1: "hull_current"})
    _consumer_structure(tmp_path, partial)
    assert main(["cosim", str(tmp_path), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert "of its" in err and "wave ports from the environment are neither connected" in err
    assert not (tmp_path / "run").exists()


def test_two_environments_are_refused(quick_system, tmp_path, capsys):
    for name in ("environment.fmu", "vessel.fmu"):
        (tmp_path / name).write_bytes((quick_system / name).read_bytes())
    _consumer_structure(tmp_path, build.environment_connections("sea_a", "vessel", 1, {}),
                        envs=("sea_a", "sea_b"))
    with pytest.raises(InputError, match="only one is permissible"):
        detect_levels(read_structure(tmp_path))
    assert main(["cosim", str(tmp_path), "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "sea_a" in err


def test_a_consumer_fed_another_realisation_fails_the_run(quick_system, tmp_path):
    """The lift's wave inputs given the values of another seed's realisation (not
    connected to the environment): its fingerprint differs, the run fails naming it."""
    for name in ("environment.fmu", "vessel.fmu", "lift.fmu"):
        (tmp_path / name).write_bytes((quick_system / name).read_bytes())
    structure = (quick_system / "OspSystemStructure.xml").read_text()
    other = Environment.realise(load_scenario(QUICK), seed=8)
    w = other.waves
    values = {}
    for k in range(1, len(w) + 1):
        for field, array in (("amplitude", w.amplitude), ("omega", w.omega),
                             ("wavenumber", w.wavenumber), ("direction", w.direction),
                             ("phase", w.phase)):
            values[ports.wave_name(k, field)] = float(array[k - 1])
    sc = load_scenario(QUICK)
    count = len(Environment.realise(sc).waves)
    lift_env = [c for c in build.environment_connections("environment", "lift", count,
                                                         {3: "payload_flow"})
                if not (c[1].startswith("wave_") and "." in c[1])]  # wave_count stays
    from seamujoco.cosim.slaves import CRANE_LOAD, MOTION

    connections = (build.environment_connections("environment", "vessel", count,
                                                 {1: "hull_current", 2: "hull_wind"})
                   + lift_env + [("vessel", n, "lift", n) for n in MOTION]
                   + [("lift", n, "vessel", n) for n in CRANE_LOAD])
    build.write_structure(tmp_path / "OspSystemStructure.xml",
                          {"environment": "environment.fmu", "vessel": "vessel.fmu",
                           "lift": "lift.fmu"}, connections, 0.01,
                          initial_values={"lift": values})
    assert "VariableConnection" in structure
    summary = run_structure(tmp_path, tmp_path / "run", duration=0.2)
    assert summary["status"] == "failed"
    assert summary["failure"]["models"] == ["lift"]
    assert summary["simulated_s"] == pytest.approx(0.2)  # every step ran; the check failed it
    assert summary["models"]["lift"]["level"] == 2  # no wave component connected
    assert summary["models"]["vessel"]["fingerprint_used"] == summary["port_fingerprint"]
    # the same system run by OSP cosim's own file observer (not seamujoco cosim): the check
    # of its CSVs gives the same verdict
    _assert_same_verdict(tmp_path, summary, _file_observer_results(tmp_path, tmp_path / "fo"))


def _file_observer_results(folder: Path, out: Path, steps: int = 20) -> Path:
    """The system run as another engine's user would: libcosim with its file observer
    (one CSV per simulator, every variable, strings included), not seamujoco cosim."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver

    out.mkdir()
    execution = CosimExecution.from_osp_config_file(str(folder / "OspSystemStructure.xml"))
    observer = CosimObserver.create_to_dir(str(out))
    execution.add_observer(observer)
    assert execution.step(steps)
    del execution, observer  # the files closed
    return out


def _assert_same_verdict(system: Path, summary: dict, results: Path) -> None:
    from seamujoco.cosim.check import check_results

    verdict = check_results(system, results)
    for key in ("status", "failure", "environment", "environment_fingerprint",
                "port_fingerprint", "models", "cosimulation_level"):
        assert verdict[key] == summary[key], key


def test_cosim_check_gives_the_verdict_of_seamujoco_cosim_on_another_engines_run(
        quick_system, tmp_path, capsys):
    """`seamujoco cosim-check SYSTEM RESULTS` on OSP cosim's file-observer CSVs of the quick
    system: completed, the same levels and fingerprints as `seamujoco cosim`'s summary; in
    ecos's layout (one file, `model::port [STR]` columns) a consumer that reported another
    fingerprint fails the check naming it, exit 1; results without the string outputs are
    refused in one line, exit 2."""
    summary = run_structure(quick_system, tmp_path / "run", duration=0.05)
    assert summary["status"] == "completed"
    results = _file_observer_results(quick_system, tmp_path / "fo", steps=5)
    _assert_same_verdict(quick_system, summary, results)
    assert main(["cosim-check", str(quick_system), str(results)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("completed: every model used the shared environment")
    assert "co-simulation level 3 (WAVES): vessel level 3, lift level 3" in out

    shared = summary["port_fingerprint"]
    ecos = tmp_path / "ecos.csv"
    ecos.write_text("iterations, time, environment::fingerprint[STR], "
                    "vessel::environment_fingerprint_used[STR], "
                    "lift::environment_fingerprint_used[STR]\n"
                    f"1, 0.01, {shared}, {shared}, {shared}\n"
                    f"2, 0.02, {shared}, {shared}, changed during the run\n")
    assert main(["cosim-check", str(quick_system), str(ecos)]) == 1
    err = capsys.readouterr().err
    assert "a model used another environment than the shared one" in err and "lift" in err

    bare = tmp_path / "reals.csv"
    bare.write_text("time, lift::wire_tension\n0.01, 50000\n")
    assert main(["cosim-check", str(quick_system), str(bare)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "environment.fingerprint" in err


@pytest.mark.parametrize("case", ["missing fmu", "unknown port", "step", "fmi 3"])
def test_bad_cosim_input_is_one_line_exit_2(quick_system, tmp_path, capsys, case):
    for name in ("environment.fmu", "vessel.fmu", "lift.fmu", "system.json"):
        (tmp_path / name).write_bytes((quick_system / name).read_bytes())
    text = (quick_system / "OspSystemStructure.xml").read_text()
    args = []
    if case == "missing fmu":
        (tmp_path / "lift.fmu").unlink()
    elif case == "unknown port":
        text = text.replace('name="wave_1.amplitude"', 'name="wave_1.amplitud"', 1)
    elif case == "fmi 3":  # OSP cosim cannot run one (libcosim crashes): refused first
        build.environment_fmu(load_scenario(QUICK), tmp_path / "environment.fmu", fmi=3)
    else:
        args = ["--step", "0.03"]  # 20 s is no whole number of 0.03 s steps
    (tmp_path / "OspSystemStructure.xml").write_text(text)
    assert main(["cosim", str(tmp_path), "--out", str(tmp_path / "run"), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    if case == "fmi 3":
        assert "FMI 3.0 FMU" in err, err


def test_a_cosimulation_whose_rows_cannot_fit_in_memory_is_refused_first(quick_system, tmp_path,
                                                                        capsys, monkeypatch):
    """Every output of every FMU at every step is recorded (8 bytes each): more than the
    free memory holds is one line before a model is loaded or the folder made."""
    from seamujoco import errors
    from seamujoco.cli import main

    monkeypatch.setattr(errors, "free_memory_bytes", lambda: 2**20)
    out = tmp_path / "out"
    assert main(["cosim", str(quick_system), "--out", str(out), "--step", "0.001"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "20000 communication steps of" in err, err
    assert "1.0 MiB are free; take a longer --step" in err and not out.exists()


@pytest.mark.parametrize("kind, components, least", [
    ("environment", "0", 1), ("environment", "25", 1), ("vessel", "-1", 0), ("lift", "25", 0),
    ("lift", "100000", 0),
])
def test_fmu_components_outside_the_realised_sea_are_one_line(tmp_path, capsys, kind,
                                                              components, least):
    """Between 0 (a consumer that takes no waves) or 1 (an environment sends at least one of
    a sea with waves) and the 24 the scenario realises: an environment with --components 0
    was an internal error, --components 100000 ran for minutes at 3.8 GB."""
    from seamujoco.cli import main

    out = tmp_path / f"{kind}.fmu"
    assert main(["fmu", kind, str(QUICK), "--out", str(out), "--components", components]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert f"--components = {components}: must be between {least} and the 24" in err
    assert not list(tmp_path.iterdir())


def test_the_lift_fmus_outputs_are_the_runs_channels_of_the_same_state():
    """DrivenLift.outputs, read straight from the arrays in the order of the lift FMU's
    ports, against the run's own channels (LiftLoads.channels) of the same state after a
    few steps on a moving vessel: the same numbers to the bit, the ports in that order."""
    from seamujoco.cosim import split

    sc = load_scenario(WAVEZONE)
    lift = split.DrivenLift(sc, Environment.realise(sc))
    motion = np.zeros(19)
    motion[3], motion[9], motion[10] = 1.0, 0.2, 0.01  # heaving at 0.2 m/s, rolling
    lift.follow(motion)
    for _ in range(5):
        lift.advance(motion, 0.01)
    out = dict(zip(split.OUTPUTS, lift.outputs(), strict=True))
    channels = lift.lift.channels()
    names = {"wire_tension": "wire_tension_N", "payload.depth": "payload_depth_m",
             "payload.submerged_fraction": "submerged_fraction",
             "payload.buoyancy": "buoyancy_N", "payload.slamming": "slamming_force_N"}
    for axis in "xyz":
        names |= {f"payload.{axis}": f"payload_{axis}_m", f"payload.v{axis}": f"payload_v{axis}_m_s",
                  f"payload.wave_force_{axis}": f"wave_force_{axis}_N",
                  f"crane_tip.{axis}": f"crane_tip_{axis}_m"}
    for port, channel in names.items():
        assert out[port] == channels[channel], port
    assert out["wire_length"] == lift.lift.length
    assert split.OUTPUTS == tuple(name for name, _u, _t in ports.LIFT_OUTPUTS)

