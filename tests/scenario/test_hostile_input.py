"""Hostile input (issue 13): whatever a scenario, study or command line holds, bad input is
one line naming the key or file and its rule, exit code 2, never a traceback; every float of
the schema is finite and within its physical range."""

import json
import math
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seamujoco.cli import MAX_MESSAGE, main
from seamujoco.errors import InputError
from seamujoco.scenario import load_scenario, scenario_from_dict
from seamujoco.scenario.schema import to_input_dict

QUICK = Path(__file__).resolve().parents[2] / "scenarios" / "quick.toml"


def _float_leaves(data: dict, path=()) -> list[tuple]:
    """Dotted paths of the float values (and lists of floats) of a scenario's input dict."""
    out = []
    for key, value in data.items():
        if key == "named_points":
            out += [(*path, key, name) for name in value]
        elif isinstance(value, dict):
            out += _float_leaves(value, (*path, key))
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            for i, item in enumerate(value):
                out += _float_leaves(item, (*path, key, i))
        elif isinstance(value, float) or (isinstance(value, list) and value
                                          and all(isinstance(v, float) for v in value)):
            out.append((*path, key))
    return out


BASE = to_input_dict(load_scenario(QUICK))
LEAVES = _float_leaves(BASE)


def _with(path: tuple, value) -> dict:
    data = json.loads(json.dumps(BASE))
    node = data
    for part in path[:-1]:
        node = node[part]
    old = node[path[-1]]
    node[path[-1]] = [value] * len(old) if isinstance(old, list) else value
    return data


def _dotted(path: tuple) -> str:
    return ".".join(str(p) for p in path)


def test_the_corpus_covers_every_part_of_the_scenario():
    tables = {p[0] for p in LEAVES}
    assert {"constants", "sea", "current", "wind", "vessel", "dp", "crane", "winch", "cable",
            "slings", "payload", "solver", "output", "duration_s"} <= tables
    assert len(LEAVES) > 70


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, 1e308, -1e308, True, "1.5"],
                         ids=["nan", "inf", "-inf", "1e308", "-1e308", "true", "string"])
def test_every_float_key_refuses_non_finite_huge_and_wrong_typed_values(value):
    """Each of the scenario's floats in turn: refused, naming its own key."""
    for path in LEAVES:
        if path[-1] == "water_depth_m" and value == math.inf:
            continue  # deep water
        with pytest.raises(InputError) as err:
            scenario_from_dict(_with(path, value), "s.toml")
        message = str(err.value)
        assert _dotted(path) in message and "\n" not in message, (path, message)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(LEAVES), st.floats(allow_nan=True, allow_infinity=True))
def test_any_float_anywhere_validates_or_is_one_input_error(path, value):
    """Validation never raises anything but InputError, and what it accepts is finite."""
    try:
        sc = scenario_from_dict(_with(path, value), "s.toml")
    except InputError as exc:
        assert "\n" not in str(exc)
        return
    node = to_input_dict(sc)
    for part in path:
        if isinstance(node, dict) and part not in node:  # left out: deep water
            assert path[-1] == "water_depth_m" and sc.sea.water_depth_m == math.inf
            return
        node = node[part]
    for v in node if isinstance(node, list) else [node]:
        assert math.isfinite(v) or (path[-1] == "water_depth_m" and v == math.inf)


def _scenario(tmp_path, text: str, name: str = "s.toml"):
    """quick.toml for 0.2 s without plots, with ``text`` (top-level keys before tables)."""
    path = tmp_path / name
    top = "" if text.startswith("[") else text
    duration = "" if "duration_s" in top else "duration_s = 0.2\n"
    tables = "" if top else text
    path.write_text(f'include = "{QUICK}"\n{duration}{top}[output]\nplots = false\n{tables}')
    return path


def _refused(capsys, argv, *expected) -> str:
    assert main([str(a) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert len(err) <= MAX_MESSAGE + len("seamujoco: error: \n"), len(err)
    for text in expected:
        assert text in err, err
    return err


@pytest.mark.parametrize("text,expected", [
    ("[sea]\nhs_m = true\n", "sea.hs_m = True: must be a valid number"),
    ("[sea]\ncomponents = 24.0\n", "sea.components = 24.0: must be a valid integer"),
    ("seed = true\n", "seed = True"),
    ("duration_s = 1e-4\n", "duration_s = 0.0001: 0.0001 s is less than one time step"),
    ("[sea]\ntp_s = 1e308\n", "sea.tp_s = 1e+308: must be within [1, 40]"),
    ("[sea]\nspectrum = \"regular\"\nwave_height_m = 1.0\nwave_period_s = 1e308\n",
     "sea.wave_period_s"),
    ("[constants]\ng = 1e-300\n", "constants.g = 1e-300: must be within [1, 30]"),
    ("[constants]\nrho_air = 1e308\n", "constants.rho_air"),
    ("[current]\nspeed_m_s = 1e308\n", "current.speed_m_s"),
    ("[[vessel.current.table]]\nangle_deg = 0.0\ncx = inf\ncy = 0\ncn = 0\n", "cx"),
    ("[solver]\nintegrator = \"rk4\"\n", "solver.integrator = 'rk4'"),
    ("[solver]\nintegrator = \"euler\"\n", "solver.integrator = 'euler'"),
    ("[vessel]\ncentre_of_gravity_m = [0.0, 0.0, -9000.0]\n",
     "vessel.centre_of_gravity_m = [0.0, 0.0, -9000.0]: must lie on the hull"),
    ("[vessel]\npanel_size_m = 0.02\n", "vessel.panel_size_m = 0.02"),
    ("[vessel.named_points]\ncrane_base = [5000.0, 0.0, 1.0]\n",
     "vessel.named_points.crane_base"),
    ("title = \"" + "x" * 1_000_000 + "\"\n", "title = 'xxx"),
])
def test_hostile_values_are_one_line_exit_2(tmp_path, capsys, text, expected):
    _refused(capsys, ["run", _scenario(tmp_path, text), "--out", tmp_path / "run"], expected)
    assert not (tmp_path / "run").exists()


def test_both_integrators_offered_run(tmp_path):
    for integrator in ("implicit", "implicitfast"):
        path = _scenario(tmp_path, f'[solver]\nintegrator = "{integrator}"\n')
        assert main(["run", str(path), "--out", str(tmp_path / integrator)]) == 0


def test_an_empty_scenario_does_not_run(tmp_path, capsys):
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    _refused(capsys, ["run", empty, "--out", tmp_path / "run"], "duration_s: required to run")
    sea_only = tmp_path / "sea.toml"
    sea_only.write_text("duration_s = 10.0\n")
    _refused(capsys, ["run", sea_only, "--out", tmp_path / "run"], "sea: required to run")


@pytest.mark.parametrize("kind", ["binary", "utf16", "bad utf8", "folder", "device", "fifo",
                                  "include device", "include fifo", "deep includes",
                                  "deep array", "huge"])
def test_hostile_files_are_one_line_exit_2(tmp_path, capsys, kind):
    path = tmp_path / "s.toml"
    expected = {"binary": "binary file", "utf16": "UTF-16", "bad utf8": "not UTF-8",
                "folder": "is a folder", "device": "not a regular file",
                "fifo": "not a regular file", "include device": "not a regular file",
                "include fifo": "not a regular file", "deep includes": "levels of includes",
                "deep array": "nested too deeply", "huge": "at most 1048576 bytes"}[kind]
    if kind == "binary":
        path.write_bytes(bytes(range(256)) * 4)
    elif kind == "utf16":
        path.write_text(f'include = "{QUICK}"\n', encoding="utf-16")
    elif kind == "bad utf8":
        path.write_bytes(b'title = "\xc3\x28"\n')
    elif kind == "folder":
        path.mkdir()
    elif kind == "device":
        path = "/dev/zero"
    elif kind in ("fifo", "include fifo"):
        fifo = tmp_path / "pipe.toml"
        os.mkfifo(fifo)
        path = fifo if kind == "fifo" else path
        if kind == "include fifo":
            path.write_text(f'include = "{fifo}"\n')
    elif kind == "include device":
        path.write_text('include = "/dev/zero"\n')
    elif kind == "deep includes":
        for i in range(40):
            (tmp_path / f"level{i}.toml").write_text(f'include = "level{i + 1}.toml"\n')
        (tmp_path / "level40.toml").write_text("")
        path = tmp_path / "level0.toml"
    elif kind == "deep array":
        path.write_text("x = " + "[" * 50_000 + "]" * 50_000 + "\n")
    else:
        path.write_text("# " + "x" * (2 << 20) + "\n")
    _refused(capsys, ["run", path, "--out", tmp_path / "run"], expected)


@pytest.mark.parametrize("kind", ["text", "folder", "empty", "device"])
def test_a_database_that_is_not_one_is_refused(tmp_path, capsys, kind):
    target = {"text": tmp_path / "notes.nc", "folder": tmp_path, "empty": tmp_path / "e.nc",
              "device": "/dev/null"}[kind]
    if kind == "text":
        target.write_text("not a database\n")
    elif kind == "empty":
        target.write_bytes(b"")
    path = _scenario(tmp_path, f'[vessel]\ndatabase = "{target}"\n')
    _refused(capsys, ["run", path, "--out", tmp_path / "run"], "vessel.database")


@pytest.mark.parametrize("kind", ["file", "below a file"])
def test_out_that_cannot_be_a_run_folder_is_refused(tmp_path, capsys, kind):
    blocker = tmp_path / "taken"
    blocker.write_text("a file\n")
    out = blocker if kind == "file" else blocker / "run"
    _refused(capsys, ["run", _scenario(tmp_path, ""), "--out", out], "--out")
    assert blocker.read_text() == "a file\n"


def test_a_title_is_text_not_mathtext(tmp_path):
    """Mathtext that would not parse, in every plot title: the run completes with its plots."""
    path = tmp_path / "s.toml"
    path.write_text(f'include = "{QUICK}"\nduration_s = 0.5\ntitle = "cost $\\\\frac{{1"\n')
    assert main(["run", str(path), "--out", str(tmp_path / "run")]) == 0
    assert (tmp_path / "run" / "plots" / "positions.png").is_file()
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["title"] == "cost $\\frac{1"


def test_kernels_compile_where_numba_has_nowhere_to_cache():
    """A function whose file numba cannot keep a cache for (none on disk here; a read-only
    install with no writable home is the same to numba): numba's cache=True refuses it,
    cached_njit compiles it all the same."""
    from numba import njit

    from seamujoco._compiled import cached_njit

    namespace: dict = {}
    exec(compile("def twice(x):\n    return 2.0 * x\n", "<no file>", "exec"), namespace)
    with pytest.raises(RuntimeError, match="cannot cache"):
        njit(cache=True)(namespace["twice"])
    assert cached_njit()(namespace["twice"])(1.5) == 3.0


@pytest.mark.parametrize("key, shown", [("\n", '"\\n"'), ("a b", '"a b"'), ("høyde", '"høyde"')])
def test_a_key_that_is_no_bare_key_is_quoted_in_its_one_line(key, shown):
    """A quoted TOML key may hold a newline: the error names it as the file writes it, on one
    line (hypothesis found a study axis "\\n" whose message broke in two)."""
    from seamujoco.errors import InputError
    from seamujoco.scenario.load import scenario_from_dict

    with pytest.raises(InputError) as caught:
        scenario_from_dict({"sea": {key: 1.0}}, "s.toml")
    message = str(caught.value)
    assert "\n" not in message and message.startswith(f"s.toml: sea.{shown} = 1.0: unknown key")
