"""Scenario files and the ``seamujoco sea`` command: loading, includes, degrees, and the
one-line errors for bad input (exit code 2, no traceback)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from seamujoco import Environment, load_scenario
from seamujoco.cli import main
from seamujoco.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
QUICK = ROOT / "scenarios" / "quick.toml"

GOOD = """
seed = 3
[sea]
hs_m = 2.0
tp_s = 8.0
direction_deg = 90.0
"""


def write(tmp_path, text, name="s.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_quick_scenario_loads():
    sc = load_scenario(QUICK)
    assert sc.sea.hs_m == 1.0 and sc.sea.tp_s == 7.0 and sc.seed == 7
    assert sc.current.direction_rad == pytest.approx(math.radians(30.0))


def test_degrees_are_converted_once_at_load(tmp_path):
    sc = load_scenario(write(tmp_path, GOOD))
    assert sc.sea.direction_rad == pytest.approx(math.pi / 2, rel=1e-15)


def test_include_merges_tables_and_the_variant_wins(tmp_path):
    write(tmp_path, GOOD + "[current]\nspeed_m_s = 0.4\n", "base.toml")
    variant = write(tmp_path, 'include = "base.toml"\n[sea]\nhs_m = 3.5\n', "variant.toml")
    sc = load_scenario(variant)
    assert sc.sea.hs_m == 3.5 and sc.sea.tp_s == 8.0 and sc.current.speed_m_s == 0.4


def test_include_cycle_and_missing_file_are_input_errors(tmp_path):
    write(tmp_path, 'include = "b.toml"\n', "a.toml")
    write(tmp_path, 'include = "a.toml"\n', "b.toml")
    with pytest.raises(InputError, match="cycle"):
        load_scenario(tmp_path / "a.toml")
    with pytest.raises(InputError, match="not found"):
        load_scenario(write(tmp_path, 'include = "nothere.toml"\n', "c.toml"))


BAD = [
    ("[sea]\nhs_m = -1.0\ntp_s = 8.0\n", "sea.hs_m = -1.0", "must be within (0, 30]"),
    ("[sea]\nhs_m = 0.0\ntp_s = 8.0\n", "sea.hs_m = 0.0", "must be within (0, 30]"),
    ("[sea]\nhs_m = 1.0\ntp_s = -3.0\n", "sea.tp_s = -3.0", "must be within [1, 40]"),
    ("[sea]\nhs_m = 1.0\ntp_s = 8.0\ngamma = 0.5\n", "sea.gamma = 0.5", "must be within [1, 20]"),
    ("[sea]\nhs_m = 1.0\ntp_s = 8.0\ncomponents = 0\n", "sea.components = 0",
     "must be greater than or equal to 1"),
    ("[sea]\nhs_m = 1.0\ntp_s = 8.0\nwater_depth_m = 0.0\n", "sea.water_depth_m = 0.0",
     "must be within [0.5, 12000], or inf"),
    ("[sea]\nhs_m = nan\ntp_s = 8.0\n", "sea.hs_m = nan", "finite"),
    ("[sea]\nhs_m = 1.0\ntp_s = 8.0\nwater_depth_m = nan\n", "sea.water_depth_m = nan",
     "must be within [0.5, 12000], or inf"),
    ("[sea]\nhs = 1.0\n", "sea.hs", "unknown key"),
    ("[waves]\nhs_m = 1.0\n", "waves", "unknown key"),
    ("[sea]\nhs_m = \"big\"\ntp_s = 8.0\n", "sea.hs_m = 'big'", "valid number"),
    ("[sea]\ntp_s = 8.0\n", "sea.hs_m", "required for spectrum 'jonswap'"),
    ("[sea]\nhs_m = 1.0\ntp_s = 8.0\nspectrum = \"bretschneider\"\n", "sea.spectrum = 'bretschneider'",
     "jonswap"),
    ("[sea]\nhs_m = 1.0\ntp_s = 8.0\nspreading = \"cos2s\"\n", "sea.spreading_exponent",
     "required"),
    ("[current]\nprofile = \"power\"\nspeed_m_s = 1.0\n", "current.profile = 'power'",
     "finite sea.water_depth_m"),
    ("[wind]\nspeed_m_s = -2.0\n", "wind.speed_m_s = -2.0", "must be within [0, 100]"),
    ("seed = -1\n", "seed = -1", "greater than or equal to 0"),
    ("[constants]\ng = 0\n", "constants.g = 0", "must be within [1, 30]"),
    ("[sea\nhs_m = 1\n", "not valid TOML", ""),
    ("[dp]\njets = true\nallocation = \"direct\"\n", "dp", 'needs allocation = "thrusters"'),
    ("[[vessel.thrusters]]\nname = \"a,b\"\nkind = \"tunnel\"\nx_m = 1.0\n"
     "max_thrust_N = 1e4\nrate_N_s = 1e4\n", "vessel.thrusters.0.name = 'a,b'", "pattern"),
    ("[[vessel.thrusters]]\nname = \"t\"\nkind = \"tunnel\"\nx_m = 1.0\n"
     "max_thrust_N = 1e4\nrate_N_s = 1e4\n[[vessel.thrusters]]\nname = \"t\"\n"
     "kind = \"tunnel\"\nx_m = 2.0\nmax_thrust_N = 1e4\nrate_N_s = 1e4\n",
     "vessel", "the name 't' is given twice"),
]


@pytest.mark.parametrize("text,where,rule", BAD)
def test_bad_input_is_one_line_naming_key_value_and_rule(tmp_path, capsys, text, where, rule):
    path = write(tmp_path, text)
    assert main(["sea", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("seamujoco: error: ")
    assert where in err and rule in err
    assert "Traceback" not in err


def test_bad_input_from_the_console_script_exits_2_without_traceback(tmp_path):
    path = write(tmp_path, "[sea]\nhs_m = -1.0\ntp_s = 7.0\n")
    out = subprocess.run([sys.executable, "-m", "seamujoco", "sea", str(path)],
                         capture_output=True, text=True)
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0 and "sea.hs_m = -1.0" in out.stderr
    assert "Traceback" not in out.stderr
    missing = subprocess.run([sys.executable, "-m", "seamujoco", "sea", "nothere.toml"],
                             capture_output=True, text=True)
    assert missing.returncode == 2 and "not found" in missing.stderr


def test_bad_command_line_values_exit_2(tmp_path, capsys):
    assert main(["sea", str(QUICK), "--seed", "minus"]) == 2
    assert "--seed" in capsys.readouterr().err
    assert main(["sea", str(QUICK), "--plot", str(tmp_path / "x.jpg")]) == 2
    assert "--plot" in capsys.readouterr().err
    assert main(["nonsense"]) == 2


def test_sea_command_prints_the_realisation(capsys):
    assert main(["sea", str(QUICK)]) == 0
    out = capsys.readouterr().out
    env = Environment.realise(load_scenario(QUICK))
    assert env.fingerprint() in out
    assert "target    jonswap: Hs 1.000 m, Tp 7.00 s" in out
    assert f"Hs {env.waves.hs:.3f} m" in out
    table = [line for line in out.splitlines() if line.strip()[:3].strip().isdigit()]
    assert len(table) == 24
    first = table[0].split()
    assert float(first[1]) == pytest.approx(env.waves.amplitude[0], abs=1e-4)


def test_sea_json_hands_over_the_identical_realisation(capsys):
    assert main(["sea", str(QUICK), "--json", "--seed", "99"]) == 0
    data = json.loads(capsys.readouterr().out)
    env = Environment.from_dict(data["environment"])
    assert env.fingerprint() == Environment.realise(load_scenario(QUICK), seed=99).fingerprint()
    assert data["summary"]["realised"]["hs_m"] == pytest.approx(env.waves.hs)
    assert data["summary"]["target"]["hs_m"] == pytest.approx(1.0, rel=1e-3)


def test_sea_plot_writes_a_png(tmp_path, capsys):
    png = tmp_path / "sea.png"
    assert main(["sea", str(QUICK), "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20_000


@pytest.mark.parametrize("args, expected", [
    (["--heading-step-deg", "0"], "--heading-step-deg = 0: must be within [0.5, 180]"),
    (["--heading-step-deg", "1e-7"], "--heading-step-deg = 1e-07"),
    (["--frequencies", "0.1", "4", "1e9"], "--frequencies = 0.1 4 1e+09"),
    (["--frequencies", "-3", "4", "10"], "--frequencies = -3 4 10"),
])
def test_hull_build_refuses_bad_grids_in_one_line(tmp_path, capsys, args, expected):
    from seamujoco.cli import main

    assert main(["hull", "build", "--out", str(tmp_path / "x.nc"), *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err, err
    assert not list(tmp_path.iterdir())


def test_show_scenario_says_where_each_value_comes_from(tmp_path, capsys):
    """An include's values show their file, the case's own its file, the rest (default):
    a 90 m ship including quick.toml shows that its radii come from quick.toml."""
    from seamujoco.cli import main

    quick = Path(__file__).resolve().parents[2] / "scenarios" / "quick.toml"
    ship = tmp_path / "ship.toml"
    ship.write_text(f'include = "{quick}"\n[vessel]\nhull = "ship"\nlength_m = 90.0\n')
    assert main(["run", str(ship), "--show-scenario"]) == 0
    lines = capsys.readouterr().out.splitlines()
    shown = {line.split(" = ")[0]: line for line in lines}
    assert shown["vessel.length_m"].endswith("ship.toml")
    assert shown["vessel.length_m"].startswith("vessel.length_m = 90.0  # ")
    assert shown["vessel.radii_of_gyration_m"].endswith("scenarios/quick.toml")
    assert shown["vessel.thrusters"].endswith("# (default)")
    assert shown["sea.hs_m"].startswith("sea.hs_m = 1.0  # ")
    assert shown["sea.hs_m"].endswith("quick.toml")
    assert not list(tmp_path.glob("*/"))  # nothing run


@pytest.mark.parametrize("key, value", [("centre_of_gravity_m", "[0.0, 0.0, -0.5]"),
                                        ("radii_of_gyration_m", "[3.36, 9.06, 9.6]"),
                                        ("roll_damping_ratio", "0.1")])
def test_a_database_built_for_other_mass_properties_is_refused(tmp_path, capsys, key, value):
    """The mean drift follows the motions of the hull as built: a vessel whose centre of
    gravity, radii of gyration or roll damping differ from those the database records is
    refused in one line naming the key (exit 2, nothing written); without the drift the
    database serves it (its A, B and X do not depend on them)."""
    from seamujoco.cli import main

    quick = Path(__file__).resolve().parents[2] / "scenarios" / "quick.toml"
    case = tmp_path / "case.toml"
    case.write_text(f'include = "{quick}"\nduration_s = 0.5\n[vessel]\n{key} = {value}\n')
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out), "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"vessel.{key} = [" in err and "rebuild it" in err, err
    assert not out.exists()
    case.write_text(case.read_text() + 'wave_drift = "none"\n')
    assert main(["run", str(case), "--out", str(out), "--no-plots"]) == 0


@pytest.mark.parametrize("dt", ["0", "nan", "-1", "1"])
def test_hull_info_refuses_a_step_that_is_none(capsys, dt):
    from seamujoco.cli import main

    assert main(["hull", "info", "--dt", dt]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"--dt = {float(dt)}" in err, err


def test_a_study_out_that_is_a_file_is_one_line(tmp_path, capsys):
    from seamujoco.cli import main

    out = tmp_path / "results"
    out.write_text("mine")
    study = Path(__file__).resolve().parents[2] / "scenarios" / "study_quick.toml"
    assert main(["study", str(study), "--out", str(out)]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err
    assert out.read_text() == "mine"


def test_an_ascii_terminal_shows_a_non_ascii_title_escaped(tmp_path):
    """LC_ALL=C, PYTHONUTF8=0: the title prints with its non-ASCII letters escaped, exit 0
    (it was an internal error)."""
    quick = Path(__file__).resolve().parents[2] / "scenarios" / "quick.toml"
    case = tmp_path / "utf.toml"
    case.write_text(f'include = "{quick}"\ntitle = "L\u00f8ft \u2013 20 t"\n', encoding="utf-8")
    env = {k: v for k, v in __import__("os").environ.items() if k not in ("PYTHONIOENCODING",)}
    env.update(LC_ALL="C", LANG="C", PYTHONUTF8="0")
    done = subprocess.run([sys.executable, "-m", "seamujoco", "sea", str(case)],
                          capture_output=True, env=env, timeout=120)
    assert done.returncode == 0, done.stderr
    assert b"L\\xf8ft \\u2013 20 t" in done.stdout


def test_hull_build_refuses_what_the_memory_cannot_hold_before_solving(tmp_path, capsys,
                                                                       monkeypatch):
    """The BEM solve's dense matrices (bem.solver_memory) against the free memory: a mesh
    too fine for the machine is one line before Capytaine allocates (it was a MemoryError
    after minutes). The free memory is made 20 MiB here: the default mesh needs 28 MiB."""
    from seamujoco import errors
    from seamujoco.cli import main

    monkeypatch.setattr(errors, "free_memory_bytes", lambda: 20 * 2**20)
    assert main(["hull", "build", "--out", str(tmp_path / "x.nc")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "wetted panels for the BEM solve need about" in err, err
    assert "20.0 MiB are free; use larger panels" in err
    assert not list(tmp_path.iterdir())
