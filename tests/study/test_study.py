"""Studies (issue 8): the quick study end to end, resuming after kill -9, the Dask path,
DNV's Simplified Method against a hand calculation, the extreme-value and allowable-sea-state
logic on synthetic case results."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from seamujoco.study import stats
from seamujoco.study.runner import allowable_table, group_extremes, run_study
from seamujoco.study.simplified import simplified_method, tz_from_tp
from seamujoco.study.spec import StudySettings

ROOT = Path(__file__).resolve().parents[2]
QUICK = ROOT / "scenarios" / "study_quick.toml"


def _csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def test_quick_study_end_to_end_with_two_workers(tmp_path):
    done = run_study(QUICK, tmp_path, workers=2)
    assert done == {**done, "cases": 8, "ran": 8, "skipped": 0}
    cases = _csv(tmp_path / "cases.csv")
    assert len(cases) == 8 and (cases["status_code"] == 0).all()
    # the static sling tension in air is M g / (4 cos a): 5 t on four 2 m slings
    cos_a = math.sqrt(4.0 - 0.5) / 2.0
    assert cases["static_sling_tension_N"] == pytest.approx(5000 * 9.81 / (4 * cos_a))
    assert (cases["max_wire_tension_N"] > 0.9 * 5200 * 9.81).all()
    extremes = _csv(tmp_path / "extremes.csv")
    assert len(extremes) == 4 and (extremes["seeds"] == 2).all()
    # more sea, more dynamics: at each Tp the 1.5 m sea's most probable DAF exceeds 0.5 m's
    for tp in (7.0, 9.0):
        at = extremes[extremes["seatp_s"] == tp]
        daf = dict(zip(at["seahs_m"], at["mpm_dynamic_amplification_factor"], strict=True))
        # the 0.5 m sea barely moves the lift from its static load in air (DAF 1; the most
        # probable extreme of a Gumbel fit to two seeds may fall a little below it)
        assert daf[1.5] > daf[0.5] > 0.99
    allowable = _csv(tmp_path / "allowable.csv")
    assert sorted(allowable["seatp_s"]) == [7.0, 9.0]
    for plot in ("heatmap.png", "operability.png", "daf.png"):
        assert (tmp_path / plot).stat().st_size > 10_000
    again = run_study(QUICK, tmp_path, workers=2)  # nothing left to do
    assert again["ran"] == 0 and again["skipped"] == 8


def test_a_killed_study_resumes_without_rerunning_finished_cases(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(QUICK.read_text()
                     .replace('base = "quick.toml"', f'base = "{ROOT}/scenarios/quick.toml"')
                     .replace("seed = [1, 2]", "seed = [1, 2, 3]"))
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "seamujoco", "study", str(study), "--out",
                             str(out), "--workers", "2"], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        finished = list(out.glob("cases/*/summary.json"))
        if finished:
            break
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)  # the study and its workers, mid-study
    proc.wait()
    finished = {p: p.stat().st_mtime_ns for p in out.glob("cases/*/summary.json")}
    assert 0 < len(finished) < 12
    for path in finished:  # nothing half written under its final name (a .tmp may be left)
        assert json.loads(path.read_text())["status"] == "completed"
    done = run_study(study, out, workers=2)
    assert done["skipped"] == len(finished) and done["ran"] == 12 - len(finished)
    for path, mtime in finished.items():
        assert path.stat().st_mtime_ns == mtime  # not rerun
    assert len(_csv(out / "cases.csv")) == 12


def test_the_workers_end_with_a_study_killed_alone(tmp_path):
    """kill -9 of the study's own process (not its group): its workers, whose cases are
    stopped by the parent's death, end within 5 s instead of waiting on it."""
    import psutil

    study = tmp_path / "study.toml"
    study.write_text(QUICK.read_text()
                     .replace('base = "quick.toml"', f'base = "{ROOT}/scenarios/quick.toml"'))
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "seamujoco", "study", str(study), "--out",
                             str(out), "--workers", "2"], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    children = []
    try:
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and not list(out.glob("cases/*/crane.csv")):
            time.sleep(0.1)
        children = psutil.Process(proc.pid).children(recursive=True)
        assert children
        proc.kill()
        proc.wait()
        _gone, alive = psutil.wait_procs(children, timeout=5.0)
        assert not alive, alive
    finally:  # nothing left behind whatever failed
        for leftover in [proc, *children]:
            try:
                leftover.kill()
            except (ProcessLookupError, psutil.NoSuchProcess):
                pass


def test_the_dask_path_with_a_local_cluster(tmp_path):
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        done = run_study(QUICK, tmp_path, dask_address=cluster.scheduler_address)
    assert done["ran"] == 8
    cases = _csv(tmp_path / "cases.csv")
    assert (cases["status_code"] == 0).all()


def test_simplified_method_against_a_hand_calculation():
    """1 m cube, 5 t, Hs 2 m, Tz 6 s, lowering 0.5 m/s, centre 0.5 m down, C_D 1.05,
    C_A 0.68, C_s 5, crane tip still; worked by hand with rho 1025, g 9.81."""
    r = simplified_method(hs=2.0, tz=6.0, mass=5000.0, volume=1.0, waterplane_area=1.0,
                          projected_area=1.0, slam_area=1.0, depth=0.5, lowering_speed=0.5,
                          drag_coefficient=1.05, added_mass_coefficient=0.68,
                          slamming_coefficient=5.0)
    zeta = 1.8                                         # 0.9 Hs
    decay = math.exp(-4 * math.pi**2 * 0.5 / (36 * 9.81))   # 0.945663...
    vw = zeta * (2 * math.pi / 6) * decay              # 1.78254 m/s
    aw = zeta * (2 * math.pi / 6) ** 2 * decay         # 1.86666 m/s^2
    assert r.wave_velocity == pytest.approx(1.78254, rel=1e-4)
    assert r.wave_acceleration == pytest.approx(1.86666, rel=1e-4)
    vr = 0.5 + vw                                      # 2.28254
    assert r.slamming == pytest.approx(0.5 * 1025 * 5 * vr**2)          # 13 351 N
    assert r.drag == pytest.approx(0.5 * 1025 * 1.05 * vr**2)           # 2 804 N
    # the 1.8 m wave would change the displaced volume by 1.8 m^3: never more than the cube
    assert r.varying_buoyancy == pytest.approx(1025 * 9.81 * 1.0)       # 10 055 N
    assert r.mass_force == pytest.approx((1025 + 697.0) * aw)           # 3 214 N
    hyd = math.hypot(r.drag + r.slamming, r.mass_force - r.varying_buoyancy)
    assert r.hydrodynamic == pytest.approx(hyd) and hyd == pytest.approx(17_542, rel=1e-3)
    # slack if F_hyd > 0.9 (M g - rho g V) = 35 096 N: not here
    assert not r.slack and r.daf == pytest.approx(1 + hyd / (5000 * 9.81))
    # the DNV-RP-C205 polynomial at gamma 1: 0.6673 + 0.05037 - 0.00623 + 0.000334 = 0.71177
    assert tz_from_tp(10.0, 1.0) == pytest.approx(7.1177, rel=1e-4)


def test_simplified_method_with_a_moving_crane_tip_by_hand():
    """The same cube under a crane tip heaving 0.3 m at 0.4 m/s and 0.5 m/s^2, Hs 0.4 m:
    v_r = 0.5 + sqrt(0.4^2 + v_w^2), dV = A_wp sqrt(zeta_a^2 + 0.3^2) (under the volume),
    F_M = sqrt(((M + A33) a_ct)^2 + ((rho V + A33) a_w)^2)."""
    r = simplified_method(hs=0.4, tz=6.0, mass=5000.0, volume=1.0, waterplane_area=1.0,
                          projected_area=1.0, slam_area=1.0, depth=0.5, lowering_speed=0.5,
                          drag_coefficient=1.05, added_mass_coefficient=0.68,
                          slamming_coefficient=5.0, crane_tip_velocity=0.4,
                          crane_tip_acceleration=0.5, crane_tip_heave=0.3)
    decay = math.exp(-4 * math.pi**2 * 0.5 / (36 * 9.81))
    vw = 0.36 * (2 * math.pi / 6) * decay              # 0.356508 m/s
    aw = 0.36 * (2 * math.pi / 6) ** 2 * decay         # 0.373332 m/s^2
    vr = 0.5 + math.sqrt(0.16 + vw**2)                 # 1.035877
    assert r.slamming == pytest.approx(0.5 * 1025 * 5 * vr**2, rel=1e-12)
    assert r.varying_buoyancy == pytest.approx(1025 * 9.81 * math.sqrt(0.36**2 + 0.09),
                                               rel=1e-12)
    assert r.mass_force == pytest.approx(math.hypot(5697.0 * 0.5, 1722.0 * aw), rel=1e-12)


def test_most_probable_extremes_from_a_gumbel_fit():
    rng = np.random.default_rng(3)
    mu, beta = 100.0, 8.0
    maxima = mu - beta * np.log(-np.log(rng.random(20000)))   # Gumbel samples
    assert stats.most_probable_maximum(maxima) == pytest.approx(mu, abs=0.3)
    assert stats.most_probable_minimum(-maxima) == pytest.approx(-mu, abs=0.3)
    assert stats.most_probable_maximum([42.0]) == 42.0


def test_allowable_hs_on_synthetic_case_results():
    """Criteria on the most probable values; the allowable Hs is the largest Hs below the
    first failure, per Tp."""
    spec = StudySettings.model_validate({"base": "x.toml", "sweep": {"axes": {"sea.hs_m": [1.0]}},
                                         "criteria": {"slack_fraction": 0.1,
                                                      "safe_working_load_N": 100.0}})
    rows = []
    for tp in (7.0, 10.0):
        for hs in (1.0, 2.0, 3.0):
            for seed in (1, 2):
                # at Tp 7 the slings go slack from Hs 3; at Tp 10 the SWL is passed at Hs 2
                # (while Hs 3 would pass again: not operable above a failure)
                slack_min = 5.0 if (tp == 7.0 and hs == 3.0) else 50.0
                tension = 150.0 if (tp == 10.0 and hs == 2.0) else 80.0
                rows.append({"sea.hs_m": hs, "sea.tp_s": tp, "seed": seed,
                             "status": "completed", "max_wire_tension_N": tension,
                             "min_sling_tension_N": slack_min, "static_sling_tension_N": 100.0,
                             "dynamic_amplification_factor": 1.1, "max_slamming_force_N": 0.0,
                             "max_snap_load_N": 0.0})

    class FakeCase:
        def __init__(self):
            self.values = {"sea.hs_m": 0, "sea.tp_s": 0, "seed": 0}

    groups = group_extremes(spec, [FakeCase()], rows)
    allowed = {a["sea.tp_s"]: a["allowable_hs_m"]
               for a in allowable_table(groups, ["sea.hs_m", "sea.tp_s", "seed"])}
    assert allowed == {7.0: 2.0, 10.0: 1.0}
    assert stats.allowable_hs(np.array([1.0, 2.0]), [False, True]) == 0.0


def test_dp_capability_is_the_largest_current_held_within_the_position_limit(tmp_path):
    """output.capability_axis with criteria.max_position_offset_m (issue 33): per value of the
    other axis (dp.jets), the largest current whose most probable offset and every smaller
    current's stay within the limit; a current held above a failing one is not claimed; a
    group whose every current passed says its limit is the grid's. capability.png drawn."""
    from seamujoco.study.runner import capability_table, plot_capability

    spec = StudySettings.model_validate({
        "base": "x.toml", "title": "synthetic",
        "sweep": {"axes": {"current.speed_m_s": [1.0, 1.5, 2.0], "dp.jets": [False, True]}},
        "criteria": {"slack_fraction": 0.0, "max_position_offset_m": 2.0},
        "output": {"capability_axis": "current.speed_m_s"}})
    offsets = {(1.0, False): 0.5, (1.5, False): 1.0, (2.0, False): 1.9,   # all held
               (1.0, True): 0.6, (1.5, True): 2.5, (2.0, True): 1.5}      # lost at 1.5
    rows = [{"current.speed_m_s": u, "dp.jets": jets, "seed": seed, "status": "completed",
             "max_position_offset_m": offset, "max_wire_tension_N": 1.0,
             "min_sling_tension_N": 1.0, "static_sling_tension_N": 1.0,
             "dynamic_amplification_factor": 1.0, "max_slamming_force_N": 0.0,
             "max_snap_load_N": 0.0}
            for (u, jets), offset in offsets.items() for seed in (1, 2)]

    axes = ["current.speed_m_s", "dp.jets", "seed"]
    groups = group_extremes(spec, [SimpleNamespace(values=dict.fromkeys(axes, 0))], rows)
    capability = {row["dp.jets"]: row for row in capability_table(groups, axes,
                                                                   "current.speed_m_s")}
    assert capability[False]["largest_held"] == 2.0
    assert capability[False]["limit_is_the_grids"] == 1.0
    assert capability[True]["largest_held"] == 1.0
    assert capability[True]["limit_is_the_grids"] == 0.0
    plot_capability(spec, list(capability.values()), tmp_path)
    assert (tmp_path / "capability.png").stat().st_size > 10_000
    with pytest.raises(ValueError, match="capability_axis"):
        StudySettings.model_validate({"base": "x.toml", "sweep": {"axes": {"sea.hs_m": [1.0]}},
                                      "output": {"capability_axis": "current.speed_m_s"}})


def test_no_hull_contact_fails_a_group_where_any_seed_touched_the_hull():
    """criteria.no_hull_contact (issue 31): a group with one seed's payload against the hull
    (max_hull_contact_force_N > 0) fails; without the criterion it passes; the count of
    seeds that touched is in extremes.csv (hull_contacts)."""
    rows = [{"sea.hs_m": hs, "seed": seed, "status": "completed", "max_wire_tension_N": 50.0,
             "min_sling_tension_N": 50.0, "static_sling_tension_N": 100.0,
             "dynamic_amplification_factor": 1.1, "max_slamming_force_N": 0.0,
             "max_snap_load_N": 0.0,
             "max_hull_contact_force_N": 2.0e4 if (hs == 2.0 and seed == 2) else 0.0}
            for hs in (1.0, 2.0) for seed in (1, 2)]

    class FakeCase:
        def __init__(self):
            self.values = {"sea.hs_m": 0, "seed": 0}

    for criterion, expected in ((True, [1.0, 0.0]), (False, [1.0, 1.0])):
        spec = StudySettings.model_validate({"base": "x.toml", "sweep": {"axes": {"sea.hs_m": [1.0]}},
                                             "criteria": {"no_hull_contact": criterion}})
        groups = group_extremes(spec, [FakeCase()], rows)
        assert [g["passes"] for g in groups] == expected
        assert [g["hull_contacts"] for g in groups] == [0, 1]


def test_a_landing_speed_limit_gives_the_allowable_hs_of_each_compensation_mode(tmp_path):
    """Issue 15: max_landing_velocity_m_s on the most probable landing speed, per mode of the
    text axis winch.compensation; a group where the payload never landed fails it (the lift
    was not done); criteria.png draws the criterion against Hs, one line per mode."""
    spec = StudySettings.model_validate({"base": "x.toml", "title": "landing",
                                         "sweep": {"axes": {"sea.hs_m": [1.0]}},
                                         "criteria": {"slack_fraction": 0.0,
                                                      "max_landing_velocity_m_s": 0.3}})
    rows = []
    for mode in ("none", "active"):
        for hs in (1.0, 2.0, 3.0):
            for seed in (1, 2):
                speed = 0.2 + (0.1 * hs if mode == "none" else 0.0)  # 0.3, 0.4, 0.5 without
                landed = not (mode == "active" and hs == 3.0)  # never reached the seabed
                rows.append({"sea.hs_m": hs, "winch.compensation": mode, "seed": seed,
                             "status": "completed", "max_wire_tension_N": 50.0,
                             "min_sling_tension_N": 0.0, "static_sling_tension_N": 100.0,
                             "dynamic_amplification_factor": 1.1, "max_slamming_force_N": 0.0,
                             "max_snap_load_N": 0.0,
                             "landing_velocity_m_s": (speed - 0.001 * seed) if landed
                             else math.nan, "max_contact_force_N": 1.0})

    class FakeCase:
        def __init__(self):
            self.values = {"sea.hs_m": 0, "winch.compensation": "", "seed": 0}

    groups = group_extremes(spec, [FakeCase()], rows)
    axes = ["sea.hs_m", "winch.compensation", "seed"]
    allowed = {a["winch.compensation"]: a["allowable_hs_m"]
               for a in allowable_table(groups, axes)}
    assert allowed == {"none": 1.0, "active": 2.0}
    from seamujoco.study.runner import plot_study

    plot_study(spec, groups, allowable_table(groups, axes), axes, tmp_path)
    assert (tmp_path / "criteria.png").stat().st_size > 10_000


@pytest.mark.parametrize("name", ["study_quick.toml", "study_splash_zone.toml",
                                  "study_landing.toml", "study_ahc.toml",
                                  "study_dp_capability.toml"])
def test_ready_studies_load_and_every_case_validates(name):
    from seamujoco.study.spec import load_study

    _spec, cases = load_study(ROOT / "scenarios" / name)
    assert cases and all(c.scenario.duration_s > 0 for c in cases)
    if name == "study_splash_zone.toml":  # holds the paper's two sea states
        pairs = {(c.values["sea.hs_m"], c.values["sea.tp_s"]) for c in cases}
        assert {(1.0, 7.0), (2.5, 10.0)} <= pairs
        assert len({c.values["seed"] for c in cases}) >= 3


@pytest.mark.parametrize("body, message", [
    ('base = "quick.toml"\n[sweep]\naxes = { "schedule.0.speed_m_s" = [0.2], '
     '"schedule.-2.speed_m_s" = [0.4] }\n', "name the same scenario key (schedule.0.speed_m_s)"),
    ('base = "quick.toml"\n[sweep]\naxes = { "sea.hs_m" = [1.0] }\nworkers = 3\n',
     "sweep.workers"),
    ('base = "quick.toml"\n[sweep]\naxes = { "sea.hs_m" = [-1.0] }\n', "case 0"),
    ('base = "quick.toml"\n[sweep]\nmode = "list"\n', "sweep"),
])
def test_bad_study_input_is_one_line_exit_2(tmp_path, capsys, body, message):
    from seamujoco.cli import main

    study = tmp_path / "bad.toml"
    study.write_text(body.replace('"quick.toml"', f'"{ROOT}/scenarios/quick.toml"'))
    assert main(["study", str(study), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err, err


def _study(tmp_path, axes: str, duration: float = 2.0) -> Path:
    study = tmp_path / "study.toml"
    study.write_text(f'base = "{ROOT}/scenarios/quick.toml"\n[overrides]\nduration_s = '
                     f'{duration}\n[sweep]\naxes = {{ {axes} }}\n[output]\nplots = false\n')
    return study


def test_a_study_axis_of_text_writes_cases_csv_and_resumes(tmp_path):
    study = _study(tmp_path, '"dp.mode" = ["filtered", "measured"]')
    done = run_study(study, tmp_path / "out", workers=2)
    assert done["ran"] == 2
    lines = (tmp_path / "out" / "cases.csv").read_text().splitlines()
    header = lines[0].split(",")
    column = header.index("dp.mode")
    assert sorted(line.split(",")[column] for line in lines[1:]) == ["filtered", "measured"]
    again = run_study(study, tmp_path / "out", workers=2)
    assert again["skipped"] == 2 and (tmp_path / "out" / "cases.csv").read_text().splitlines() \
        == lines


def _alive_in_group(pgid: int) -> list[int]:
    """The processes of group ``pgid`` still running (a zombie, dead and waiting for init
    to reap it, is not)."""
    alive = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue  # ended meanwhile
        if int(fields[2]) == pgid and fields[0] != "Z":
            alive.append(int(stat.parent.name))
    return alive


def _group_gone(pgid: int, within: float) -> bool:
    """Whether every process of the group has ended within ``within`` seconds."""
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        if not _alive_in_group(pgid):
            return True
        time.sleep(0.05)
    return False


@pytest.mark.parametrize("how", ["ctrl-c to the group", "sigterm to the study"])
def test_an_interrupted_study_stops_within_two_seconds_and_leaves_no_process(tmp_path, how):
    """Ten cases of 30 s on two workers: once one has finished, Ctrl-C (SIGINT to the
    process group) or SIGTERM to the study's process alone. The study exits 130 within
    2 s saying that rerunning resumes, cases.csv holds the finished cases, no worker is
    left, and the rerun runs only the rest."""
    study = _study(tmp_path, '"sea.hs_m" = [0.5, 1.0, 1.5, 2.0, 2.5], seed = [1, 2]', 30.0)
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "seamujoco", "study", str(study), "--out",
                             str(out), "--workers", "2"], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and not list(out.glob("cases/*/summary.json")):
        time.sleep(0.05)
    time.sleep(0.5)
    if how == "ctrl-c to the group":
        os.killpg(proc.pid, signal.SIGINT)
    else:
        os.kill(proc.pid, signal.SIGTERM)
    sent = time.monotonic()
    _out, err = proc.communicate(timeout=30)
    assert time.monotonic() - sent < 2.0, err
    assert proc.returncode == 130, err
    assert "resumes" in err and "Traceback" not in err, err
    assert _group_gone(proc.pid, 2.0), [Path(f"/proc/{pid}/cmdline").read_bytes()
                                        for pid in _alive_in_group(proc.pid)]
    finished = [p for p in out.glob("cases/*/summary.json")
                if json.loads(p.read_text())["status"] == "completed"]
    assert 1 <= len(finished) < 10
    assert np.atleast_1d(_csv(out / "cases.csv")).size == len(finished)  # one row: 0-d
    from seamujoco.study.spec import load_study

    assert len(load_study(study)[1]) == 10


def test_workers_are_refused_below_one_and_capped_at_the_cases(tmp_path, capsys):
    from seamujoco.cli import main

    study = _study(tmp_path, '"sea.hs_m" = [0.5]', 0.5)
    for bad in ("0", "-1", "two"):
        assert main(["study", str(study), "--out", str(tmp_path / "out"), "--workers", bad]) == 2
        assert "--workers" in capsys.readouterr().err
    assert main(["study", str(study), "--out", str(tmp_path / "out"), "--workers", "1000"]) == 0
    assert "--workers 1000: 1 case to run, so 1 worker" in capsys.readouterr().err


@pytest.mark.parametrize("address", ["not a url", "127.0.0.1:9"])
def test_a_dask_address_that_does_not_answer_is_one_line_exit_2(tmp_path, capsys, address):
    from seamujoco.cli import main

    study = _study(tmp_path, '"sea.hs_m" = [0.5]', 0.5)
    started = time.monotonic()
    assert main(["study", str(study), "--out", str(tmp_path / "out"), "--dask", address]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--dask" in err, err
    assert time.monotonic() - started < 20


def test_a_study_that_is_a_folder_is_one_line_exit_2(tmp_path, capsys):
    from seamujoco.cli import main

    assert main(["study", str(tmp_path), "--out", str(tmp_path / "out")]) == 2
    assert "is a folder" in capsys.readouterr().err


def test_wave_headings_are_given_relative_to_the_bow():
    """The operability plot's headings as WAMIT and OrcaFlex give them (issue 16): the waves'
    direction of travel from the bow, 0 following, 90 beam (from starboard), 180 head seas."""
    from seamujoco.study.runner import _sea_name, relative_heading_deg

    assert relative_heading_deg(0.0, 0.0) == 0.0 and _sea_name(0.0) == "following seas"
    assert relative_heading_deg(180.0, 0.0) == 180.0 and _sea_name(180.0) == "head seas"
    assert relative_heading_deg(30.0, 120.0) == 270.0 and _sea_name(270.0) == "beam seas"
    assert _sea_name(relative_heading_deg(225.0, 90.0)) == "bow quartering"


@pytest.mark.slow  # the whole of study_ahc.toml: 36 cases of 120 s on two workers, 1 min
def test_study_ahc_gives_the_allowable_sea_states_the_docs_state(tmp_path):
    """docs/features.md: landing at 0.2 m/s against a 0.3 m/s limit, allowable Hs 1.0 m without heave
    compensation and the grid's largest, 3.0 m, with it."""
    from seamujoco.cli import main

    out = tmp_path / "ahc"
    assert main(["study", str(ROOT / "scenarios" / "study_ahc.toml"), "--out", str(out),
                 "--workers", "2"]) == 0
    lines = (out / "allowable.csv").read_text().splitlines()
    names = lines[0].split(",")
    rows = [dict(zip(names, line.split(","), strict=True)) for line in lines[1:]]
    allowed = {row["winch.compensation"].strip('"'): float(row["allowable_hs_m"])
               for row in rows}
    assert allowed == {"none": 1.0, "active": 3.0}


@pytest.mark.parametrize("behaviour", ["silent", "junk"])
def test_a_dask_address_that_is_no_scheduler_is_one_line_within_seconds(tmp_path, capsys,
                                                                        behaviour):
    """A listener that accepts and stays silent, or answers junk, is not a scheduler: one
    line and exit 2 within the 10 s of an unreachable one, with a second for the study's own
    start (it hung past a minute, or asked for a 3 EiB buffer)."""
    import socket
    import threading

    from seamujoco.cli import main

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    port = server.getsockname()[1]
    held = []

    def serve() -> None:
        while True:
            try:
                conn, _ = server.accept()
            except OSError:
                return
            held.append(conn)
            if behaviour == "junk":
                try:
                    conn.sendall(b"\xff" * 4096)
                except OSError:
                    pass

    threading.Thread(target=serve, daemon=True).start()
    try:
        start = time.monotonic()
        code = main(["study", str(QUICK), "--out", str(tmp_path / "out"),
                     "--dask", f"tcp://127.0.0.1:{port}"])
        assert code == 2 and time.monotonic() - start < 11.0, time.monotonic() - start
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"--dask tcp://127.0.0.1:{port}" in err, err
    finally:
        server.close()
        for conn in held:
            conn.close()


def test_a_dask_address_of_another_transport_is_refused(tmp_path, capsys):
    from seamujoco.cli import main

    for address in ("tls://127.0.0.1:8786", "ucx://127.0.0.1:8786"):
        assert main(["study", str(QUICK), "--out", str(tmp_path / "out"), "--dask",
                     address]) == 2
        assert "only tcp:// schedulers are supported" in capsys.readouterr().err
