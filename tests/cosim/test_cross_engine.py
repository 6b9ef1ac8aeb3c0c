"""The same FMUs in engines we did not write (issue 32): the paper's wave-zone system in OSP
cosim (libcosimpy), in ecos (ecospy, from the system's SSP) and under a plain Jacobi master
written on fmpy's FMU2Slave: the lift's wire tension is the same in all three, step for step,
to 1e-9 N. The FMUs are one implementation run by three masters; what they receive is the
same, so what they compute must be too (the paper's claim that the same binary serves in
different simulation environments)."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from seamujoco import load_scenario
from seamujoco.cosim import build
from seamujoco.cosim.run import read_structure

ROOT = Path(__file__).resolve().parents[2]
WAVEZONE = ROOT / "scenarios" / "paper_wavezone_hs1_tp7.toml"
STEP = 0.01
STEPS = 200  # 2 s: the start and two hundred exchanges

ECOS_MASTER = """
import sys
from ecospy import EcosSimulation

simulation = EcosSimulation(step_size=float(sys.argv[2]), ssp_path=sys.argv[1])
simulation.init()
tensions = []
for _ in range(int(sys.argv[3])):
    simulation.step()
    tensions.append(simulation.get_real("lift::wire_tension"))
simulation.terminate()
simulation.free()  # before the interpreter's exit: ecos's threads stopped, not raced at exit
print(repr(tensions))
"""


@pytest.fixture(scope="module")
def wavezone_system(tmp_path_factory):
    folder = tmp_path_factory.mktemp("wavezone")
    build.system(load_scenario(WAVEZONE), folder, ssp=True)
    return folder


def _libcosim(folder: Path) -> np.ndarray:
    from libcosimpy.CosimExecution import CosimExecution
    from test_fmu_travel import _wire_tensions

    return _wire_tensions(CosimExecution.from_osp_config_file(
        str(folder / "OspSystemStructure.xml")), STEPS)


def _ecos(folder: Path, tmp_path: Path) -> np.ndarray:
    """ecos in a process of its own (an engine's crash is then this test's failure)."""
    script = tmp_path / "ecos_master.py"
    script.write_text(ECOS_MASTER)
    done = subprocess.run([sys.executable, str(script), str(folder / "system.ssp"), str(STEP),
                           str(STEPS)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    return np.array(eval(done.stdout.strip().splitlines()[-1]))  # a list of floats we printed


def _plain_fmpy_master(folder: Path) -> np.ndarray:
    """A textbook Jacobi master on fmpy: instantiate, enter initialisation, exchange every
    connection (all outputs read, then all inputs set) once per model so that each start
    state reaches its consumers, exit initialisation; then at each step every model steps
    from the same inputs and the outputs are exchanged."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    structure = read_structure(folder)
    models, variables = {}, {}
    for name, fmu in structure.simulators.items():
        description = read_model_description(str(fmu))
        model = FMU2Slave(guid=description.guid, unzipDirectory=extract(str(fmu)),
                          modelIdentifier=description.coSimulation.modelIdentifier,
                          instanceName=name)
        model.instantiate()
        model.setupExperiment(startTime=0.0)
        models[name] = model
        variables[name] = {v.name: v for v in description.modelVariables}
    connections = [(models[a], variables[a][va], models[b], variables[b][vb])
                   for a, va, b, vb in structure.connections]

    def exchange() -> None:
        values = [(source.getInteger if v.type == "Integer" else source.getReal)(
            [v.valueReference])[0] for source, v, _target, _w in connections]
        for (_source, v, target, w), value in zip(connections, values, strict=True):
            (target.setInteger if v.type == "Integer" else target.setReal)(
                [w.valueReference], [value])

    for model in models.values():
        model.enterInitializationMode()
    for _ in models:
        exchange()
    for model in models.values():
        model.exitInitializationMode()
    exchange()
    lift, tension = models["lift"], variables["lift"]["wire_tension"].valueReference
    out = []
    for k in range(STEPS):
        for model in models.values():
            model.doStep(currentCommunicationPoint=k * STEP, communicationStepSize=STEP)
        exchange()
        out.append(lift.getReal([tension])[0])
    for model in models.values():
        model.terminate()
        model.freeInstance()
    return np.array(out)


@pytest.mark.slow
def test_the_wave_zone_system_is_the_same_in_three_engines(wavezone_system, tmp_path):
    by_libcosim = _libcosim(wavezone_system)
    by_ecos = _ecos(wavezone_system, tmp_path)
    by_fmpy = _plain_fmpy_master(wavezone_system)
    assert len(by_ecos) == len(by_fmpy) == STEPS
    assert 30e3 < by_libcosim.min() and by_libcosim.max() < 70e3  # hanging, never slack
    np.testing.assert_allclose(by_ecos, by_libcosim, rtol=0, atol=1e-9)
    np.testing.assert_allclose(by_fmpy, by_libcosim, rtol=0, atol=1e-9)
