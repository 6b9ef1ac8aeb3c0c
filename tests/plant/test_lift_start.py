"""The lift's start and its time step (issue 27): a lift starts in static equilibrium, so
that its start sets no extreme; a step the model cannot take is refused before the run,
naming the largest stable one; a payload placed inside the hull is refused."""

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest

from seamujoco.cli import main

ROOT = Path(__file__).resolve().parents[2]
G = 9.81


def _calm(tmp_path: Path, payload_kg: float, extra: str = "") -> Path:
    """quick.toml's lift hanging in a calm sea with no current or wind, held for 5 s."""
    path = tmp_path / f"calm_{payload_kg:.0f}.toml"
    path.write_text(f"""include = "{ROOT / 'scenarios' / 'quick.toml'}"
duration_s = 5.0
schedule = []
[sea]
spectrum = "none"
[current]
speed_m_s = 0.0
[wind]
speed_m_s = 0.0
gust_spectrum = "none"
[payload]
mass_kg = {payload_kg}
[output]
record_period_s = 0.05
{extra}""")
    return path


def _tension(out: Path) -> np.ndarray:
    lines = (out / "crane.csv").read_text().splitlines()
    column = lines[0].split(",").index("wire_tension_N")
    return np.array([float(line.split(",")[column]) for line in lines[1:]])


@pytest.mark.parametrize("payload_kg", [5000.0, 20000.0])
def test_a_lift_in_a_calm_sea_starts_and_stays_at_its_static_tension(tmp_path, payload_kg):
    """The tension at the tip, from the first row on, is the weight hanging from it (payload,
    hook and wire, by hand from the scenario) to 0.1 %: the start is in equilibrium."""
    out = tmp_path / "out"
    assert main(["run", str(_calm(tmp_path, payload_kg)), "--out", str(out), "--no-plots"]) == 0
    quick = tomllib.loads((ROOT / "scenarios" / "quick.toml").read_text())
    cable = quick["cable"]
    wire_mass = 7850.0 * np.pi * cable["diameter_m"] ** 2 / 4 * cable["length_m"]
    weight = (payload_kg + cable["hook_mass_kg"] + wire_mass) * G
    tension = _tension(out)
    assert np.abs(tension / weight - 1.0).max() < 1e-3
    summary = json.loads((out / "summary.json").read_text())
    assert summary["statistics"]["dynamic_amplification_factor"] < 1.001


def test_the_default_statistics_leave_out_a_settling_time(tmp_path):
    out = tmp_path / "out"
    assert main(["run", str(_calm(tmp_path, 5000.0)), "--out", str(out), "--no-plots"]) == 0
    stats = json.loads((out / "summary.json").read_text())["statistics"]
    assert stats["statistics_from_s"] == pytest.approx(2.5)  # half the run: 2 periods is 11.6 s
    assert "settling" in stats["statistics_from"]


def test_a_step_too_long_for_a_heavy_lift_is_refused_naming_a_stable_one(tmp_path, capsys):
    """40 t on the paper's wire diverged at 0.3 s at the default step (the wire's lateral
    modes stiffen with the tension): now refused before it runs, exit 2, naming the step;
    at that step it runs, in equilibrium."""
    out = tmp_path / "out"
    assert main(["run", str(_calm(tmp_path, 40000.0)), "--out", str(out), "--no-plots"]) == 2
    line = capsys.readouterr().err.strip().splitlines()[-1]
    assert "solver.timestep_s = 0.005" in line and "largest stable step is about" in line
    assert not out.exists()
    step = float(line.split("about ")[1].split(" s")[0])
    assert step < 0.005
    stable = _calm(tmp_path, 40000.0, f"[solver]\ntimestep_s = {step}\n")
    assert main(["run", str(stable), "--out", str(out), "--no-plots"]) == 0
    tension = _tension(out)
    assert np.abs(tension / tension[0] - 1.0).max() < 1e-3


def test_a_payload_starting_inside_the_hull_is_refused(tmp_path, capsys):
    """quick.toml's crane slewed over the deck: its 6 m wire puts the payload's bottom 0.8 m
    into the deck (tip 9.15 m up, slings 1.87 m high, a 1 m box; deck 1.09 m): refused
    before the run, naming the overlap; it would start with a kick of tens of MN."""
    scenario = _calm(tmp_path, 5000.0, "[crane]\nslew_deg = 0.0\n")
    out = tmp_path / "out"
    assert main(["run", str(scenario), "--out", str(out), "--no-plots"]) == 2
    line = capsys.readouterr().err.strip().splitlines()[-1]
    assert "cable.length_m = 6: the payload starts inside the hull" in line
    assert "overlapping it by 0.8" in line
    assert not out.exists()


def test_a_payload_starting_in_the_water_starts_the_vessel_heeled_in_equilibrium(tmp_path):
    """quick.toml's payload on a 12 m wire, under water from the start: its buoyancy relieves
    the tip, and the vessel starts heeled and heaved where that relief holds it (the hanging
    load acting at the tip): tension, roll and heave constant over the run (to 1e-5 of the
    tension, 1e-3 of the heel); relieved on its starboard side (the crane's, y < 0) the vessel
    heels starboard up: a negative roll about the forward x axis."""
    out = tmp_path / "out"
    scenario = _calm(tmp_path, 5000.0, "[cable]\nlength_m = 12.0\n")
    scenario.write_text(scenario.read_text().replace("duration_s = 5.0", "duration_s = 10.0"))
    assert main(["run", str(scenario), "--out", str(out), "--no-plots"]) == 0
    tension = _tension(out)
    assert np.abs(tension / tension.mean() - 1.0).max() < 1e-5
    lines = (out / "vessel.csv").read_text().splitlines()
    column = lines[0].split(",").index("roll_deg")
    roll = np.array([float(line.split(",")[column]) for line in lines[1:]])
    assert roll[0] < -0.1
    assert np.abs(roll - roll[0]).max() < 1e-3 * abs(roll[0])


def test_a_body_resting_on_another_with_friction_reads_stable():
    """A 5 t cube at rest on a heavy free box (its weight pressing it on, four contacts with
    friction) is stable at 5 ms whatever the box weighs: the linearised step's growth within
    GROWTH_LIMIT. (Differenced across the resting contact, whose friction is not
    differentiable there, it read 187 a step and refused the deck starts of heavy vessels.)"""
    import mujoco

    from seamujoco.model.vessel import set_options
    from seamujoco.plant.stability import GROWTH_LIMIT, step_growth

    for mass in (5.7e5, 1.2e7):
        spec = mujoco.MjSpec()
        set_options(spec.option, 0.005, 0.0)
        box = spec.worldbody.add_body(name="box")
        box.add_freejoint()
        box.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[50, 11, 4.5], pos=[0, 0, -1.5],
                     mass=mass)
        cube = spec.worldbody.add_body(name="payload", pos=[0, 0, 3.5 - 1e-7])
        cube.add_freejoint()
        cube.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 0.5, 0.5], mass=5000.0,
                      friction=[0.3, 0.005, 0.0001])
        model = spec.compile()
        data = mujoco.MjData(model)
        data.xfrc_applied[2, 2] = -5000.0 * 9.81  # its weight, and the box's support of it
        data.xfrc_applied[1, 2] = 5000.0 * 9.81
        mujoco.mj_forward(model, data)
        assert data.ncon == 4
        assert step_growth(model, data)[0] <= GROWTH_LIMIT
