"""A payload of parts (seamujoco.hydro.parts, `seamujoco payload info`): what it displaces,
its mass properties and added mass against hand formulas and independent meshes, and the
command's output; a run refuses what its step does not carry yet."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from seamujoco.cli import main
from seamujoco.hydro import parts as P
from seamujoco.scenario.load import scenario_from_dict

ROOT = Path(__file__).resolve().parents[2]
RHO, G = 1025.0, 9.81
ANCHOR = {"mass_kg": 60000.0, "centre_of_gravity_m": [0.0, 0.0, 3.0],
          "parts": [{"shape": "cylinder", "diameter_m": 5.0, "length_m": 8.0, "axis": "z",
                     "position_m": [0.0, 0.0, 4.0], "ends": "open_bottom",
                     "vent_area_m2": 0.5, "wall_thickness_m": 0.05}]}


def _payload(table):
    return scenario_from_dict({"payload": table}).payload


def _properties(table, folder=Path(".")):
    payload = _payload(table)
    parts = P.parts_of(payload, folder)
    return parts, P.mass_properties(payload, parts, RHO, G)


def test_the_default_payload_is_the_papers_box():
    parts, props = _properties({})
    assert [p.shape for p in parts] == ["box"] and props.volume == pytest.approx(1.0)
    assert props.weight_in_water == pytest.approx((5000.0 - RHO) * G)
    # a uniform cube: k^2 = (b^2 + c^2) / 12
    np.testing.assert_allclose(props.radii_of_gyration, math.sqrt(2 / 12), rtol=1e-12)
    added, _ = P.added_mass_by_parts(parts, props, RHO)
    np.testing.assert_allclose(np.diag(added)[:3], 0.68 * RHO * 1.0, rtol=1e-12)
    assert np.abs(added[3:, 3:]).max() == 0.0


def test_an_open_bottom_cylinder_displaces_its_steel():
    """The flooded anchor displaces its wall and roof: the same volume as the difference of
    two fine cylinder meshes plus the roof disc's inside the wall's top (the wall runs the
    whole 8 m: a roof as wide as the wall would count their corner twice), and its weight in
    water is m g less the buoyancy of that steel."""
    _parts, props = _properties(ANCHOR)
    outer = trimesh.creation.cylinder(radius=2.5, height=8.0, sections=2048).volume
    inner = trimesh.creation.cylinder(radius=2.45, height=8.0, sections=2048).volume
    roof = trimesh.creation.cylinder(radius=2.45, height=0.05, sections=2048).volume
    assert props.volume == pytest.approx(outer - inner + roof, rel=1e-5)
    assert props.weight_in_water == pytest.approx((60000.0 - RHO * props.volume) * G, rel=1e-12)
    assert 7.0 < props.volume < 7.5  # 7.2 m^3 of 5 cm steel for 60 t: 516 kN in water
    # the roof lifts the centre of what is displaced above the tube's middle (z = 4 m)
    assert 4.0 < props.centre_of_buoyancy[2] < 8.0


def test_inertia_of_parts_as_solids_follows_the_parallel_axis_rule():
    """Two equal cubes 4 m apart along x, the centre of gravity between them: about z each
    has m/2 (a^2 + a^2) / 12 + m/2 d^2, d = 2 m."""
    table = {"mass_kg": 2000.0, "parts": [
        {"shape": "box", "size_m": [1.0, 1.0, 1.0], "position_m": [-2.0, 0.0, 0.0]},
        {"shape": "box", "size_m": [1.0, 1.0, 1.0], "position_m": [2.0, 0.0, 0.0]}]}
    _, props = _properties(table)
    izz = 2 * (1000.0 * 2.0 / 12 + 1000.0 * 4.0)
    assert props.inertia[2, 2] == pytest.approx(izz, rel=1e-12)
    assert props.inertia[0, 0] == pytest.approx(2 * 1000.0 * 2.0 / 12, rel=1e-12)


def test_a_part_turned_along_x_turns_its_inertia():
    base = {"mass_kg": 1000.0, "parts": [{"shape": "cylinder", "diameter_m": 1.0,
                                           "length_m": 6.0}]}
    along_z = _properties(base)[1].inertia
    base["parts"][0]["axis"] = "x"
    along_x = _properties(base)[1].inertia
    np.testing.assert_allclose(np.diag(along_x), np.diag(along_z)[[2, 1, 0]], rtol=1e-12)
    base["parts"][0].pop("axis")
    base["parts"][0]["rotation_deg"] = [0.0, 90.0, 0.0]  # the same turn, by angles
    np.testing.assert_allclose(_properties(base)[1].inertia, along_x, atol=1e-9)


def test_added_mass_by_parts_moves_to_the_centre_of_gravity_as_a_rigid_body():
    """A cylinder across its axis has rho pi r^2 L (Lamb §92); hung 3 m above the centre of
    gravity its sway couples with roll, A24 = -a d and A44 = a d^2 for a part at height d."""
    table = {"mass_kg": 5000.0, "parts": [{"shape": "cylinder", "diameter_m": 1.0,
                                           "length_m": 4.0, "position_m": [0.0, 0.0, 3.0]}]}
    parts, props = _properties(table)
    added, sources = P.added_mass_by_parts(parts, props, RHO)
    a = RHO * math.pi * 0.25 * 4.0
    assert added[1, 1] == pytest.approx(a, rel=1e-12)
    assert added[2, 2] == pytest.approx(8 / 3 * RHO * 0.5**3, rel=1e-12)
    assert added[1, 3] == pytest.approx(-a * 3.0, rel=1e-12)
    assert added[3, 3] == pytest.approx(a * 9.0, rel=1e-12)
    assert "Lamb" in sources[0]


def test_parts_close_together_interact_in_the_bem_added_mass():
    """Capytaine on the assembled parts: two cubes far apart have twice one cube's added mass
    in surge (3 %); close together in line with the motion the front one shields the other
    (less than twice, towards the 2:1 prism's 0.36 rho V each, DNV-RP-H103), side by side
    across it they push more water together (more than twice): a sum of part coefficients
    misses both."""
    one = {"mass_kg": 2000.0, "parts": [{"shape": "box", "size_m": [1.0, 1.0, 1.0]}]}
    single = P.added_mass_by_bem(*_properties(one), RHO)[0, 0]
    assert 0.6 * RHO < single < 0.75 * RHO  # DNV's cube value is 0.68 rho V

    def pair(offset):
        table = {"mass_kg": 4000.0, "parts": [
            {"shape": "box", "size_m": [1.0, 1.0, 1.0], "position_m": list(-offset / 2)},
            {"shape": "box", "size_m": [1.0, 1.0, 1.0], "position_m": list(offset / 2)}]}
        return P.added_mass_by_bem(*_properties(table), RHO)[0, 0]

    assert pair(np.array([20.0, 0.0, 0.0])) == pytest.approx(2 * single, rel=0.03)
    # in line, 5 cm apart: nearly the 2:1 square prism, C_a = 0.36 on its volume
    # (DNV-RP-H103 Table A-2, b/a = 2): 0.366 here
    assert pair(np.array([1.05, 0.0, 0.0])) == pytest.approx(0.36 * RHO * 2.0, rel=0.05)
    assert pair(np.array([0.0, 1.05, 0.0])) > 1.1 * 2 * single  # side by side


def test_a_perforated_plate_needs_the_users_added_mass():
    from seamujoco.errors import InputError

    plate = {"shape": "plate", "size_m": [6.0, 4.0, 0.05], "perforation": 0.2}
    with pytest.raises(InputError, match=r"payload.parts.0.added_mass: required"):
        _properties({"parts": [plate]})
    plate["added_mass"] = 0.6
    _parts, props = _properties({"parts": [plate]})
    assert props.volume == pytest.approx(6.0 * 4.0 * 0.05 * 0.8)


def _scenario(tmp_path, payload: str) -> Path:
    path = tmp_path / "case.toml"
    path.write_text(f'include = "{ROOT / "scenarios" / "quick.toml"}"\n{payload}')
    return path


ANCHOR_TOML = '''[payload]
mass_kg = 60000.0
centre_of_gravity_m = [0.0, 0.0, 3.0]
[[payload.parts]]
shape = "cylinder"
diameter_m = 5.0
length_m = 8.0
position_m = [0.0, 0.0, 4.0]
ends = "open_bottom"
vent_area_m2 = 0.5
wall_thickness_m = 0.05
'''


def test_payload_info_prints_the_numbers_and_draws_the_parts(tmp_path, capsys):
    case = _scenario(tmp_path, ANCHOR_TOML)
    plot = tmp_path / "anchor.png"
    assert main(["payload", "info", str(case), "--json", "--plot", str(plot)]) == 0
    report = json.loads(capsys.readouterr().out)
    for key in ("mass_kg", "volume_m3", "weight_in_water_N", "added_mass_kg",
                "centre_of_gravity_m", "centre_of_buoyancy_m", "parts",
                "natural_heave_period_s", "pendulum_period_s", "warnings"):
        assert key in report
    # the steel of a 5 m x 8 m skirt and its roof, 5 cm thick: (m - rho V) g
    steel = math.pi * (2.5**2 - 2.45**2) * 8.0 + math.pi * 2.45**2 * 0.05
    weight = (60000.0 - RHO * steel) * G
    assert report["weight_in_water_N"] == pytest.approx(weight, rel=1e-9)
    assert np.array(report["added_mass_kg"]).shape == (6, 6)
    assert plot.stat().st_size > 10_000
    assert main(["payload", "info", str(case)]) == 0
    text = capsys.readouterr().out
    assert f"weight in water {weight / 1e3:.4g} kN" in text and "open_bottom" in text


def test_a_floating_payload_is_warned_of_in_info_and_in_the_runs_summary(tmp_path, capsys):
    case = _scenario(tmp_path, "duration_s = 0.5\n[payload]\nmass_kg = 800.0\n")
    assert main(["payload", "info", str(case)]) == 0
    assert "warning: the payload floats" in capsys.readouterr().out
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, "-m", "seamujoco", "run", str(case), "--out",
                             str(out), "--no-plots"], capture_output=True, text=True)
    assert result.returncode == 0
    assert "warning: the payload floats: 0.8 t displaces 1.025 t" in result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["warnings"]) == 1 and summary["warnings"][0].startswith("the payload")


@pytest.mark.parametrize("payload, key", [
    ('[payload]\npad_eyes = { a = [0.5, 0.5, 0.5] }\n', "payload.pad_eyes"),
    ('[payload]\nadded_mass_method = "capytaine"\n', "payload.added_mass_method"),
])
def test_a_run_refuses_what_its_step_does_not_carry(tmp_path, payload, key):
    """Other than four pad-eyes and a BEM added mass for the paper's box (not a payload of
    parts) are refused in one line, before anything is written."""
    case = _scenario(tmp_path, payload)
    result = subprocess.run([sys.executable, "-m", "seamujoco", "run", str(case), "--out",
                             str(tmp_path / "out")], capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and key in result.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("name", ["suction_anchor", "manifold_mudmat", "spool"])
def test_the_ready_payloads_read_back_from_what_a_run_writes(name):
    """A run writes its scenario as scenario.json (every key, defaults included: a plate's
    ``ends`` too), which render and cosim read back: the same scenario."""
    from seamujoco.scenario import load_scenario, scenario_from_dict
    from seamujoco.scenario.schema import to_input_dict

    root = Path(__file__).resolve().parents[2]
    sc = load_scenario(root / "scenarios" / f"{name}.toml")
    assert scenario_from_dict(json.loads(json.dumps(to_input_dict(sc))), "scenario.json") == sc
