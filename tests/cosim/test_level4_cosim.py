"""Level 4 in the co-simulation (issue 33): the environment FMU's jet slots, a jet published on
them superimposed on the current it sends (against the jet law computed here), the port
fingerprint covering the jet law, and the quick system with [dp] jets detected at level 4
with every model on the shared fingerprint."""

import json

import numpy as np
import pytest
from test_cosim import QUICK, run_structure

from seamujoco import Environment, load_scenario
from seamujoco.cosim import build, ports
from seamujoco.cosim.run import detect_levels, read_structure
from seamujoco.environment import jets
from seamujoco.io.files import read_csv


def test_a_jet_on_the_environments_slot_is_on_the_current_it_sends(tmp_path):
    """The environment FMU with one jet slot alone in OSP cosim, a propulsor's jet given on
    its ports (disc 15 m upstream of the query point, thrown at it): the current sent there is
    the environment's current plus the jet's velocity (jets.jet_velocity) at every step; the
    port fingerprint is the one with the jet law, not the one without."""
    sc = load_scenario(QUICK)
    env = Environment.realise(sc)
    build.environment_fmu(sc, tmp_path / "environment.fmu", points=1, jets=1)
    point = np.array([3.0, -2.0, -3.0])
    origin, axis = point - (15.0, 0.0, 0.0), (1.0, 0.0, 0.0)
    source = jets.jet_source(origin, axis, 80e3, 1.6, sc.constants.rho_water)
    given = dict(zip([ports.point_name(1, a) for a in ports.AXES], point, strict=True))
    given |= dict(zip(ports.jet_names(1), source.tolist(), strict=True))
    build.write_structure(tmp_path / "OspSystemStructure.xml", {"env": "environment.fmu"}, [],
                          0.01, initial_values={"env": given})
    (tmp_path / "system.json").write_text(json.dumps({"duration_s": 0.5}))
    summary = run_structure(tmp_path, tmp_path / "run")
    assert summary["status"] == "completed"
    out = read_csv(tmp_path / "run" / "env.csv")
    jet = jets.jet_velocity([point], origin, axis, 80e3, 1.6, sc.constants.rho_water)[0]
    assert jet[0] > 0.5
    expected = env.current_velocity(point[None, :])[0] + jet
    for i, a in enumerate(ports.AXES):
        np.testing.assert_allclose(out[f"point_1.current_{a}"], expected[i], rtol=0, atol=1e-12)
    assert summary["port_fingerprint"] == ports.environment_port_fingerprint(env, jets=1)
    assert summary["port_fingerprint"] != ports.environment_port_fingerprint(env)


@pytest.fixture(scope="module")
def jets_system(tmp_path_factory):
    folder = tmp_path_factory.mktemp("jets_system")
    sc = load_scenario(QUICK)
    sc = sc.model_copy(update={"dp": sc.dp.model_copy(update={"jets": True})})
    build.system(sc, folder)
    return sc, folder


def test_the_system_with_jets_is_detected_at_level_4(jets_system):
    """The quick system with [dp] jets: the vessel publishes its four jets on the
    environment's slots, both consumers take the flow at their points and the jet law: each
    is at level 4, and so is the co-simulation."""
    _, folder = jets_system
    levels = detect_levels(read_structure(folder))
    assert {n: m["level"] for n, m in levels["models"].items()} == {"vessel": 4, "lift": 4}
    assert levels["cosimulation_level"] == {"level": 4, "level_name": "PROPULSOR_INTERACTION"}


def test_the_system_with_jets_runs_on_the_shared_fingerprint(jets_system, tmp_path):
    """Run in OSP cosim for 0.3 s: completed, each model reports the environment's port
    fingerprint (the jet law in it) and the vessel's thrusters throw jets (their efflux > 0)."""
    sc, folder = jets_system
    summary = run_structure(folder, tmp_path / "run", duration=0.3)
    assert summary["status"] == "completed", summary["failure"]
    assert summary["cosimulation_level"]["level"] == 4
    assert {m["fingerprint_used"] for m in summary["models"].values()} == \
        {summary["port_fingerprint"]}
    assert summary["port_fingerprint"] == ports.environment_port_fingerprint(
        Environment.realise(sc), jets=len(sc.vessel.thrusters))
    vessel = read_csv(tmp_path / "run" / "vessel.csv")
    assert all(vessel[f"jet_{j}.efflux"][-1] > 0.0 for j in range(1, 5))


def test_the_system_with_jets_runs_by_variable_group_connections_alone(jets_system, tmp_path):
    """The jets' groups (each jet_<j> from the vessel to the environment, the jet law to the
    consumers) connect as VariableGroupConnections: the system written with groups alone
    runs in OSP cosim like the one by variables, the wire tension equal to the bit over
    0.2 s."""
    import shutil

    from libcosimpy.CosimExecution import CosimExecution
    from test_fmu_travel import _wire_tensions

    sc, folder = jets_system
    copy = tmp_path / "groups"
    shutil.copytree(folder, copy)
    grouped = copy / "GroupSystemStructure.xml"
    build.write_structure(grouped, {"environment": "environment.fmu", "vessel": "vessel.fmu",
                                    "lift": "lift.fmu"}, [], 0.01,
                          group_connections=build.system_group_connections(
                              len(sc.vessel.thrusters)))
    by_variables = _wire_tensions(CosimExecution.from_osp_config_file(
        str(copy / "OspSystemStructure.xml")), 20)
    by_groups = _wire_tensions(CosimExecution.from_osp_config_file(str(grouped)), 20)
    assert by_variables.min() > 0.0
    np.testing.assert_array_equal(by_groups, by_variables)
