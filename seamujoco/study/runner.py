"""``seamujoco study STUDY.toml --out DIR``: many runs, in parallel, resumable.

Each case runs as an ordinary run into DIR/cases/<case>/ (plots off); its summary.json is
written last and atomically, so a case folder with a summary is finished and one without is
rerun. Cases go to a local process pool (``workers``) or, with ``dask_address``, to a Dask
distributed scheduler, unchanged. Across cases: cases.csv, extremes.csv (most probable
extremes over seeds), allowable.csv (allowable Hs per Tp / heading / other axes), a heat map
and an operability plot, and DNV's Simplified Method beside the time-domain DAF.
"""

from __future__ import annotations

import json
import math
import os
import re
import signal
import sys
import textwrap
import time
from concurrent.futures import ProcessPoolExecutor, as_completed, wait
from pathlib import Path

import numpy as np

from seamujoco.errors import InputError
from seamujoco.interrupt import pending
from seamujoco.io.files import preparing_out, write_csv
from seamujoco.plots import save_figure
from seamujoco.study import stats
from seamujoco.study.simplified import simplified_method, tz_from_tp
from seamujoco.study.spec import Case, StudySettings, load_study

METRICS = ("max_wire_tension_N", "min_wire_tension_N", "max_sling_tension_N",
           "min_sling_tension_N", "slack_events", "max_snap_load_N", "max_slamming_force_N",
           "dynamic_amplification_factor", "splash_zone_time_s", "landing_velocity_m_s",
           "max_contact_force_N", "max_hull_contact_force_N", "max_position_offset_m")


def run_case(scenario_json: str, folder: str) -> dict:
    """Run one case (in a worker) and return its summary. The scenario travels as JSON so
    that any worker (process pool or Dask) rebuilds it the same way."""
    from seamujoco.runs.runner import run
    from seamujoco.scenario.load import scenario_from_dict

    scenario = scenario_from_dict(json.loads(scenario_json), "case")
    return run(scenario, folder, force=True, progress=False, plots=False).summary


def static_sling_tension(sc) -> float:
    """Each sling's tension (N) with the payload hanging still in air: M g / (4 cos a); on
    a rigging of its own, the least of its slings' as statics shares the weight."""
    import numpy as np

    from seamujoco.model.lift import RiggingStatics
    from seamujoco.plant.from_scenario import lift_parameters

    p = lift_parameters(sc)
    if p.rigging is not None:
        statics = RiggingStatics(p, p.payload_mass * sc.constants.g)
        statics.place(np.zeros(7), np.zeros(3))
        return float(statics.tensions.min())
    return p.payload_mass * sc.constants.g / (4.0 * p.sling_drop / p.sling_length)


CHARACTERISTIC_SIGMAS = 3.6
"""The crane tip's characteristic amplitudes: this many standard deviations of its recorded
motion, as zeta_a = 0.9 Hs is of the surface's (seamujoco.study.simplified)."""


def simplified_for(sc, statistics: dict | None = None) -> dict:
    """The DNV-style screening estimate (seamujoco.study.simplified) for the case's payload,
    sea and lowering speed, with its crane tip's characteristic heave, velocity and
    acceleration from the case's run (``statistics``: its summary's; none: a fixed tip)."""
    from seamujoco.environment.spectra import default_gamma

    sea = sc.sea
    if not sea.hs_m or not sea.tp_s:
        return {}
    gamma = sea.gamma if sea.gamma is not None else default_gamma(sea.hs_m, sea.tp_s)
    speeds = [abs(e.speed_m_s) for e in sc.schedule if e.action == "winch" and e.speed_m_s]
    motion = (statistics or {}).get("crane_tip_heave_std") or {}
    tip = {key: CHARACTERISTIC_SIGMAS * float(motion.get(key) or 0.0)
           for key in ("heave", "velocity", "acceleration")}
    a, b, c = sc.payload.size_m
    res = simplified_method(
        hs=sea.hs_m, tz=tz_from_tp(sea.tp_s, gamma), mass=sc.payload.mass_kg, volume=a * b * c,
        waterplane_area=a * b, projected_area=a * b, slam_area=a * b, depth=c / 2,
        lowering_speed=max(speeds, default=0.0), drag_coefficient=sc.payload.drag[2],
        added_mass_coefficient=sc.payload.added_mass, slamming_coefficient=sc.payload.slamming,
        crane_tip_velocity=tip["velocity"], crane_tip_acceleration=tip["acceleration"],
        crane_tip_heave=tip["heave"], rho=sc.constants.rho_water, g=sc.constants.g)
    return {"dnv_hydrodynamic_force_N": res.hydrodynamic, "dnv_total_force_N": res.total,
            "dnv_daf": res.daf, "dnv_slack": float(res.slack),
            "dnv_crane_tip_velocity_m_s": tip["velocity"],
            "dnv_crane_tip_acceleration_m_s2": tip["acceleration"]}


def case_row(case: Case, summary: dict) -> dict:
    row = {"case": case.index, **{k: v for k, v in case.values.items()},
           "status": summary["status"]}
    st = summary.get("statistics", {})
    for key in METRICS:
        value = st.get(key)
        row[key] = math.nan if value is None else float(value)
    loss = st.get("thrust_loss")  # level 4's, with [dp] jets
    row["mean_thrust_loss"] = math.nan if not loss else float(loss["mean"])
    row["static_sling_tension_N"] = static_sling_tension(case.scenario)
    row["cpu_s"] = summary.get("cpu_s", math.nan)
    row.update(simplified_for(case.scenario, st))
    return row


def _finished(folder: Path, digest: str) -> dict | None:
    """The case's summary if it ran to an end (an interrupted case is run again)."""
    from seamujoco.runs.runner import recorded_summary

    summary = recorded_summary(folder, digest)
    return summary if summary and summary["status"] in ("completed", "unstable", "failed") \
        else None


def run_study(path, out_dir, *, workers: int = 2, dask_address: str | None = None,
              progress: bool | None = None) -> dict:
    """Run (or resume) a study; returns {"cases", "ran", "skipped", "seconds"}. Ctrl-C or
    SIGTERM: raises StudyInterrupted once what finished is written."""
    from tqdm import tqdm

    from seamujoco.runs.runner import scenario_digest
    from seamujoco.scenario.load import scenario_from_dict
    from seamujoco.scenario.schema import to_input_dict

    spec, cases = load_study(path)
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: is a file, not a folder")
    with preparing_out(out):
        (out / "cases").mkdir(parents=True, exist_ok=True)
    rows: dict[int, dict] = {}
    todo, payloads, digests = [], [], {}
    for case in cases:
        # the case as a worker will rebuild it from JSON (degrees <-> radians may move a
        # last bit): its digest is what the worker's summary records
        text = json.dumps(to_input_dict(case.scenario), default=str)
        digest = digests[case.index] = scenario_digest(scenario_from_dict(json.loads(text),
                                                                          case.name))
        done = _finished(out / "cases" / case.name, digest)
        if done is not None:
            rows[case.index] = case_row(case, done)
        else:
            todo.append(case)
            payloads.append((text, str(out / "cases" / case.name)))
    if progress is None:
        progress = sys.stderr.isatty()
    if todo and not dask_address and workers > len(todo):
        print(f"study: --workers {workers}: {len(todo)} case{'s' * (len(todo) > 1)} to run, "
              f"so {len(todo)} worker{'s' * (len(todo) > 1)}", file=sys.stderr)
        workers = len(todo)
    bar = tqdm(total=len(cases), initial=len(rows), unit="case", desc="study",
               disable=not progress)
    t0 = time.perf_counter()

    def finished(case: Case, summary: dict) -> None:
        if summary["status"] != "interrupted":  # an interrupted case runs again on resume
            rows[case.index] = case_row(case, summary)
        bar.update(1)

    try:
        if pending():  # Ctrl-C while loading, swallowed by an import: nothing runs
            raise KeyboardInterrupt
        if todo and dask_address:
            _run_on_dask(dask_address, payloads, todo, finished)
        elif todo:
            _run_local(workers, payloads, todo, finished)
    except KeyboardInterrupt:
        for case in todo:  # what finished, as a resume will find it (also while stopping)
            done = _finished(out / "cases" / case.name, digests[case.index])
            if done is not None:
                rows[case.index] = case_row(case, done)
        table = [rows[i] for i in sorted(rows)]
        if table:
            write_outputs(spec, cases, table, out)
        raise StudyInterrupted(f"{len(rows)} of {len(cases)} cases done (in cases.csv); "
                               "the same command resumes the study") from None
    finally:
        bar.close()
    seconds = time.perf_counter() - t0
    table = [rows[i] for i in sorted(rows)]
    write_outputs(spec, cases, table, out)
    return {"cases": len(cases), "ran": len(todo), "skipped": len(cases) - len(todo),
            "seconds": seconds}


class StudyInterrupted(KeyboardInterrupt):
    """Ctrl-C or SIGTERM during a study: what finished is written, the rest runs on resume."""


ORPHAN_GRACE_S = 2.0
"""How long a worker whose study died may go on: long enough for a stopped run to write its
"interrupted" summary."""


def _worker_init(parent: int) -> None:
    """A worker dies with its study: Linux sends it SIGTERM when the study's process ends,
    however it ends (else an orphan would run on, and hold the pool's resource tracker)."""
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    if os.getppid() != parent:  # the study ended before the line above
        os._exit(1)
    # SIGTERM stops a run in progress, which writes what it has; then the worker would wait
    # on its dead parent's queue: a watchdog ends it ORPHAN_GRACE_S after the parent is gone
    import threading

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.25)
        time.sleep(ORPHAN_GRACE_S)
        os._exit(1)

    threading.Thread(target=watch, name="parent watchdog", daemon=True).start()
    # Ctrl-C reaches the whole process group: between cases a worker ignores it (no
    # traceback from an idle worker) and the study stops it; a run in progress has its own
    # handler and ends "interrupted"
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_local(workers: int, payloads, todo: list[Case], finished) -> None:
    """The cases on a local pool of ``workers`` processes. On Ctrl-C or SIGTERM: no queued
    case starts, the running ones are stopped (their runs end "interrupted") within about
    a second, and no worker outlives the study."""
    import multiprocessing

    os.environ.setdefault("MUJOCO_GL", "osmesa")
    pool = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_worker_init, initargs=(os.getpid(),))
    futures: dict = {}
    try:
        for p, c in zip(payloads, todo, strict=True):
            futures[pool.submit(run_case, *p)] = c
        for future in as_completed(futures):
            finished(futures[future], future.result())
    except KeyboardInterrupt:
        processes = list(pool._processes.values())  # the pool has no public handle on them
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in processes:
            proc.terminate()  # SIGTERM: a run in progress stops at its next step
        # half a second for the stopped runs to write their "interrupted" summaries (a case
        # folder without one is just as safe: it runs again on resume), then no worker
        wait([f for f in futures if not f.cancelled()], timeout=0.5)
        for proc in processes:
            proc.kill()
            proc.join(1.0)
        raise
    pool.shutdown(wait=True)


_DASK_ADDRESS = re.compile(r"^(tcp|tls|ucx|inproc)://[^\s/]+$")


DASK_CONNECT_S = 10.0
"""How long a Dask scheduler has to answer, its handshake included: Dask's own connect
timeout is a little shorter, so that a listener that stays silent is also named in time."""


def _connect(client_type, address: str):
    """A Dask client of the scheduler at ``address``, within DASK_CONNECT_S: one that does not
    answer, answers something else (a listener that is not a scheduler: its junk once asked
    for a 3 EiB buffer) or accepts and stays silent is one line, not a hang."""
    import queue
    import threading

    answer: queue.Queue = queue.Queue()

    def connect() -> None:
        try:
            answer.put((client_type(address, timeout=f"{DASK_CONNECT_S - 2.0:g}s"), None))
        except BaseException as exc:  # handed to the caller, which names it
            answer.put((None, exc))

    # a daemon thread: a handshake that hangs is left behind, and does not hold the exit
    threading.Thread(target=connect, name="dask connect", daemon=True).start()
    try:
        client, exc = answer.get(timeout=DASK_CONNECT_S)
    except queue.Empty:
        raise InputError(f"--dask {address}: accepted the connection but no Dask scheduler "
                         f"answered within {DASK_CONNECT_S:g} s") from None
    if exc is None:
        return client
    if not isinstance(exc, Exception):
        raise exc
    if isinstance(exc, OSError | TimeoutError | ValueError):
        raise InputError(f"--dask {address}: no Dask scheduler answered within "
                         f"{DASK_CONNECT_S:g} s ({type(exc).__name__})")
    # what came back was not a scheduler's: Dask raises many kinds on junk
    raise InputError(f"--dask {address}: is not a Dask scheduler ({type(exc).__name__}: "
                     f"{str(exc)[:120]})")


def _run_on_dask(address: str, payloads, todo: list[Case], finished) -> None:
    from distributed import Client
    from distributed import as_completed as dask_completed

    if "://" not in address:
        address = "tcp://" + address
    if not _DASK_ADDRESS.match(address):
        raise InputError(f"--dask {address!r}: must be a scheduler address, tcp://HOST:PORT")
    if not address.startswith("tcp://"):
        raise InputError(f"--dask {address}: only tcp:// schedulers are supported (tls:// and "
                         "ucx:// need a security or transport set-up of their own)")
    client = _connect(Client, address)
    with client:
        futures = {client.submit(run_case, *p, pure=False): c
                   for p, c in zip(payloads, todo, strict=True)}
        try:
            for future in dask_completed(futures):
                finished(futures[future], future.result())
        except KeyboardInterrupt:
            client.cancel(list(futures))
            raise


def _columns(rows: list[dict]) -> dict[str, list]:
    names: list[str] = []
    for r in rows:
        names += [k for k in r if k not in names]
    out = {}
    for n in names:
        values = [r.get(n, math.nan) for r in rows]
        if n == "status":
            values = [{"completed": 0.0, "unstable": 1.0, "failed": 2.0,
                       "interrupted": 3.0}.get(v, 4.0) for v in values]
            n = "status_code"
        out[n] = values
    return out


def group_extremes(spec: StudySettings, cases: list[Case], rows: list[dict]) -> list[dict]:
    """Per group of cases differing only in seed: most probable extremes and the criteria."""
    axes = [k for k in (cases[0].values if cases else {}) if k != "seed"]
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault(tuple(r.get(k) for k in axes), []).append(r)
    out = []
    for key, members in groups.items():
        ok = [m for m in members if m["status"] == "completed"]
        g = dict(zip(axes, key, strict=True))
        g["seeds"] = len(members)
        g["completed"] = len(ok)
        if ok:
            g["mpm_max_wire_tension_N"] = stats.most_probable_maximum(
                [m["max_wire_tension_N"] for m in ok])
            g["mpm_min_sling_tension_N"] = stats.most_probable_minimum(
                [m["min_sling_tension_N"] for m in ok])
            g["mpm_dynamic_amplification_factor"] = stats.most_probable_maximum(
                [m["dynamic_amplification_factor"] for m in ok])
            g["mpm_max_slamming_force_N"] = stats.most_probable_maximum(
                [m["max_slamming_force_N"] for m in ok])
            g["mpm_max_snap_load_N"] = stats.most_probable_maximum(
                [m["max_snap_load_N"] for m in ok])
            offsets = [m["max_position_offset_m"] for m in ok
                       if not math.isnan(m.get("max_position_offset_m", math.nan))]
            if offsets:  # the DP's station keeping
                g["mpm_max_position_offset_m"] = stats.most_probable_maximum(offsets)
            landed = [m for m in ok if not math.isnan(m.get("landing_velocity_m_s", math.nan))]
            g["landed"] = len(landed)
            if landed:  # impact on the seabed or the deck
                g["mpm_landing_velocity_m_s"] = stats.most_probable_maximum(
                    [m["landing_velocity_m_s"] for m in landed])
                g["mpm_max_contact_force_N"] = stats.most_probable_maximum(
                    [m["max_contact_force_N"] for m in landed])
            static = ok[0]["static_sling_tension_N"]
            g["static_sling_tension_N"] = static
            passes = True
            for name in _METRICS:  # each criterion the study sets, on its most probable value
                limit = _criterion(spec, name, static)
                if limit is not None:  # a landing criterion fails where nothing landed
                    value = g.get("mpm_" + name, math.nan)
                    passes &= value >= limit if name == "min_sling_tension_N" else value <= limit
            g["hull_contacts"] = sum(1 for m in ok if m.get("max_hull_contact_force_N", 0.0) > 0.0)
            if spec.criteria.no_hull_contact:  # no seed's payload may touch the hull
                passes &= g["hull_contacts"] == 0
            g["passes"] = float(passes and len(ok) == len(members))
            for k in ("dnv_daf", "dnv_slack"):  # over the seeds: each its own tip motion
                if k in ok[0]:
                    g[k] = float(np.mean([m[k] for m in ok]))
        else:
            g["passes"] = 0.0
        out.append(g)
    return out


def _largest_passing(groups: list[dict], axes: list[str], axis: str):
    """For every combination of the other axes but the seed: their values, the values of
    ``axis`` swept, and the largest of them that it and every smaller one pass
    (stats.allowable_hs)."""
    others = [k for k in axes if k not in (axis, "seed")]
    table: dict[tuple, list[dict]] = {}
    for g in groups:
        table.setdefault(tuple(g[k] for k in others), []).append(g)
    for key, members in table.items():
        values = np.array([m[axis] for m in members], float)
        yield (dict(zip(others, key, strict=True)), values,
               stats.allowable_hs(values, [bool(m["passes"]) for m in members]))


def allowable_table(groups: list[dict], axes: list[str]) -> list[dict]:
    """Allowable Hs for every combination of the other axes (Tp, heading, ...)."""
    if "sea.hs_m" not in axes:
        return []
    return [{**others, "allowable_hs_m": held}
            for others, _values, held in _largest_passing(groups, axes, "sea.hs_m")]


def capability_table(groups: list[dict], axes: list[str], axis: str | None) -> list[dict]:
    """The DP capability for every combination of the other axes but the seed (dp.jets, a
    heading, ...): the largest value of ``axis`` held, it and every smaller one passing, the
    largest swept, and whether the limit is the grid's."""
    if axis is None or axis not in axes:
        return []
    return [{**others, "capability_axis": axis, "largest_held": held,
             "largest_swept": float(values.max()),
             "limit_is_the_grids": float(held == values.max())}
            for others, values, held in _largest_passing(groups, axes, axis)]


def write_outputs(spec: StudySettings, cases: list[Case], rows: list[dict], out: Path) -> None:
    axes = list(cases[0].values) if cases else []
    write_csv(out / "cases.csv", _columns(rows))
    groups = group_extremes(spec, cases, rows)
    if groups:
        write_csv(out / "extremes.csv", _columns(groups))
    allowable = allowable_table(groups, axes)
    if allowable:
        write_csv(out / "allowable.csv", _columns(allowable))
    capability = capability_table(groups, axes, spec.output.capability_axis)
    if capability:
        write_csv(out / "capability.csv", _columns(capability))
    if spec.output.plots and groups:
        heading = math.degrees(cases[0].scenario.vessel.initial_heading_rad) if cases else 0.0
        plot_study(spec, groups, allowable, axes, out, heading)
        if capability:
            plot_capability(spec, capability, out)


# the metrics a criterion or the heat map can be on: label, unit, scale from SI
_METRICS = {"dynamic_amplification_factor": ("dynamic amplification factor", "-", 1.0),
            "max_wire_tension_N": ("maximum wire tension", "kN", 1e-3),
            "min_sling_tension_N": ("minimum sling tension", "kN", 1e-3),
            "max_slamming_force_N": ("maximum slamming force", "kN", 1e-3),
            "landing_velocity_m_s": ("landing velocity", "m/s", 1.0),
            "max_position_offset_m": ("maximum position offset", "m", 1.0)}


def _criterion(spec: StudySettings, metric: str, static_sling_tension: float | None
               ) -> float | None:
    """The criterion's limit of a metric (SI), where the study sets one: the most probable
    minimum sling tension at least slack_fraction of the static one, the others at most
    their limits."""
    crit = spec.criteria
    if metric == "min_sling_tension_N":
        if static_sling_tension is None:
            return None
        return crit.slack_fraction * static_sling_tension
    return {"dynamic_amplification_factor": crit.max_daf,
            "max_wire_tension_N": crit.safe_working_load_N,
            "max_slamming_force_N": crit.max_slamming_N,
            "landing_velocity_m_s": crit.max_landing_velocity_m_s,
            "max_position_offset_m": crit.max_position_offset_m}.get(metric)


def _static_sling_tension(groups: list[dict]) -> float | None:
    """The static sling tension (N) of a study's groups (the same for all), if any ran."""
    return next((g["static_sling_tension_N"] for g in groups
                 if "static_sling_tension_N" in g), None)


def relative_heading_deg(direction_deg: float, vessel_heading_deg: float) -> float:
    """The wave heading relative to the vessel as engineers give it (the waves' direction of
    travel measured from the bow, anticlockwise, as in WAMIT and OrcaFlex), deg in
    [0, 360): 0 following seas, 90 beam seas from starboard, 180 head seas; from the waves'
    direction of travel and the vessel's heading, both anticlockwise from +x:
    beta = direction - heading."""
    return (direction_deg - vessel_heading_deg) % 360.0


def _sea_name(beta: float) -> str:
    b = min(beta, 360.0 - beta)  # symmetric about the centreline
    if b >= 157.5:
        return "head seas"
    if b > 112.5:
        return "bow quartering"
    if b >= 67.5:
        return "beam seas"
    if b > 22.5:
        return "stern quartering"
    return "following seas"


def plot_study(spec: StudySettings, groups, allowable, axes, out: Path,
               vessel_heading_deg: float = 0.0) -> None:
    """heatmap.png: the most probable value of the chosen metric per (Hs, Tp), the worst over
    the other axes, with units, readable cell labels and the colour scale centred on the
    criterion's limit where there is one; operability.png: the allowable Hs against Tp per
    wave heading relative to the vessel, saying where the limit is the grid's (every case
    passed up to its largest Hs); daf.png: the simulated DAF beside DNV's Simplified
    Method's."""
    from matplotlib.colors import TwoSlopeNorm

    from seamujoco.plots import _pyplot

    plt = _pyplot()
    name = spec.output.heatmap_metric
    label, unit, scale = _METRICS[name]
    metric = "mpm_" + name
    hs_grid = sorted({g["sea.hs_m"] for g in groups if "sea.hs_m" in g})
    if "sea.hs_m" in axes and "sea.tp_s" in axes and groups and metric in groups[0]:
        hs = hs_grid
        tp = sorted({g["sea.tp_s"] for g in groups})
        grid = np.full((len(hs), len(tp)), np.nan)
        ok = np.ones_like(grid)
        worst = np.nanmin if name == "min_sling_tension_N" else np.nanmax
        for g in groups:
            if metric in g:
                i, j = hs.index(g["sea.hs_m"]), tp.index(g["sea.tp_s"])
                grid[i, j] = worst([grid[i, j], g[metric]])  # the worst over other axes
                ok[i, j] = min(ok[i, j], g["passes"])
        values = grid * scale
        limit = _criterion(spec, name, _static_sling_tension(groups))
        fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
        low, high = np.nanmin(values), np.nanmax(values)
        if limit is not None:
            centre = limit * scale
            span = max(abs(high - centre), abs(centre - low), 1e-9 * abs(centre) + 1e-12)
            cmap = "RdYlGn_r" if name != "min_sling_tension_N" else "RdYlGn"
            norm = TwoSlopeNorm(vcenter=centre, vmin=centre - span, vmax=centre + span)
            bar_label = f"{label} [{unit}] (criterion {centre:.3g} at the centre)"
        else:
            cmap = "viridis"
            if name == "dynamic_amplification_factor":
                # no criterion: from 1 (no dynamics) to at least 1.5, so that 1.02 against
                # 1.03 looks as small as it is
                low, high = 1.0, max(high, 1.5)
            norm = plt.Normalize(vmin=low, vmax=max(high, low + 1e-9))
            bar_label = f"{label} [{unit}]"
        im = ax.imshow(values, origin="lower", aspect="auto", cmap=cmap, norm=norm)
        ax.set_xticks(range(len(tp)), [f"{t:g}" for t in tp])
        ax.set_yticks(range(len(hs)), [f"{h:g}" for h in hs])
        for i in range(len(hs)):
            for j in range(len(tp)):
                if not np.isnan(values[i, j]):
                    r, g_, b, _ = im.cmap(im.norm(values[i, j]))
                    dark = 0.299 * r + 0.587 * g_ + 0.114 * b < 0.5
                    ax.text(j, i, f"{values[i, j]:.3g}\n{'pass' if ok[i, j] else 'FAIL'}",
                            ha="center", va="center", fontsize=10, fontweight="bold",
                            color="white" if dark else "black")
        ax.set_xlabel("peak period Tp [s]")
        ax.set_ylabel("significant wave height Hs [m]")
        ax.set_title(_title(f"{spec.title}: most probable {label}"))
        fig.colorbar(im, ax=ax, label=bar_label)
        save_figure(fig, out / "heatmap.png", 100)
        plt.close(fig)
    if allowable and "sea.tp_s" in allowable[0]:
        fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
        heading_key = "sea.direction_deg"
        top = max(hs_grid) if hs_grid else None
        headings = sorted({a.get(heading_key, 0.0) for a in allowable},
                          key=lambda h: relative_heading_deg(h, vessel_heading_deg))
        capped = False
        for h in headings:
            pts = sorted((a["sea.tp_s"], a["allowable_hs_m"]) for a in allowable
                         if a.get(heading_key, 0.0) == h)
            beta = relative_heading_deg(h, vessel_heading_deg)
            x, y = [p[0] for p in pts], [p[1] for p in pts]
            line, = ax.plot(x, y, "o-", label=f"waves towards {beta:g} deg from the bow "
                                           f"({_sea_name(beta)})")
            at_top = [(xi, yi) for xi, yi in zip(x, y, strict=True)
                      if top is not None and yi >= top]
            if at_top:
                capped = True
                ax.plot([p[0] for p in at_top], [p[1] for p in at_top], "^", ms=11,
                        mfc="none", color=line.get_color())
        if capped:
            ax.plot([], [], "^", ms=11, mfc="none", color="grey",
                    label=f"every case passed up to the grid's largest Hs ({top:g} m): "
                          f"the limit is the grid's")
        ax.set_ylim(0.0, (top or 1.0) * 1.15)
        ax.set_xlabel("peak period Tp [s]")
        ax.set_ylabel("allowable Hs [m]")
        ax.set_title(_title(f"{spec.title}: operability (headings relative to the vessel's bow)"))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
        save_figure(fig, out / "operability.png", 100)
        plt.close(fig)
    daf = [g for g in groups if "dnv_daf" in g and "mpm_dynamic_amplification_factor" in g
           and "sea.hs_m" in g]
    if daf:
        fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
        for tag, sel in _series_over_hs(daf, axes).items():
            line, = ax.plot([g["sea.hs_m"] for g in sel],
                            [g["mpm_dynamic_amplification_factor"] for g in sel], "o-",
                            label=f"simulated, most probable ({tag})")
            ax.plot([g["sea.hs_m"] for g in sel], [g["dnv_daf"] for g in sel], "s--",
                    color=line.get_color(), label=f"DNV-style screening estimate ({tag})")
        if spec.criteria.max_daf is not None:
            ax.axhline(spec.criteria.max_daf, color="tab:red", lw=1, label="criterion")
        ax.set_xlabel("significant wave height Hs [m]")
        ax.set_ylabel("dynamic amplification factor [-]")
        ax.set_title(_title(f"{spec.title}: DAF, time domain and a DNV-style screening "
                            "estimate"))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save_figure(fig, out / "daf.png", 100)
        plt.close(fig)
    _plot_criteria(spec, groups, axes, out, plt)


def _title(text: str) -> str:
    """A plot title wrapped to the figure's width (a study's title can be long)."""
    return "\n".join(textwrap.wrap(text, 80))


def _series_over_hs(groups: list[dict], axes: list[str]) -> dict[str, list[dict]]:
    """The groups as lines over Hs: one per combination of the other axes (Tp, compensation,
    ...; not the seed), labelled with it ("all" where there is none), each sorted by Hs."""
    others = [k for k in axes if k not in ("sea.hs_m", "seed")]
    lines: dict[str, list[dict]] = {}
    for g in groups:
        tag = ", ".join(_axis_label(k, g[k]) for k in others) or "all"
        lines.setdefault(tag, []).append(g)
    return {tag: sorted(sel, key=lambda g: g["sea.hs_m"]) for tag, sel in lines.items()}


def _axis_label(key: str, value) -> str:
    """'Tp 7 s', 'compensation active', 'payload.mass_kg 5000': an axis value for a legend."""
    named = {"sea.tp_s": "Tp {:g} s", "sea.direction_deg": "waves towards {:g} deg",
             "winch.compensation": "compensation {}"}
    if key in named:
        return named[key].format(value)
    if key == "dp.jets":
        return f"jets (level 4) {'on' if value else 'off'}"
    return f"{key} {value:g}" if isinstance(value, float | int) else f"{key} {value}"


def _plot_criteria(spec: StudySettings, groups: list[dict], axes: list[str], out: Path,
                   plt) -> None:
    """criteria.png: each criterion the study sets, its most probable value against Hs per
    combination of the other axes, beside its limit; a gap where a group never reached the
    metric (nothing landed)."""
    static = _static_sling_tension(groups)
    limits = {name: _criterion(spec, name, static) for name in _METRICS}
    # (a minimum sling tension of 0 is no criterion: a tension is never negative)
    limits = {k: v for k, v in limits.items() if v is not None
              and not (k == "min_sling_tension_N" and v <= 0.0)}
    if not limits or "sea.hs_m" not in axes:
        return
    fig, panels = plt.subplots(len(limits), 1, figsize=(8, 3.2 * len(limits) + 0.6),
                               constrained_layout=True, squeeze=False)
    for ax, (name, limit) in zip(panels[:, 0], limits.items(), strict=True):
        label, unit, scale = _METRICS[name]
        for tag, sel in _series_over_hs([g for g in groups if "sea.hs_m" in g], axes).items():
            ax.plot([g["sea.hs_m"] for g in sel],
                    [g.get("mpm_" + name, math.nan) * scale for g in sel], "o-", label=tag)
        ax.axhline(limit * scale, color="tab:red", lw=1, ls="--", label="criterion")
        ax.set_ylabel(f"most probable {label} [{unit}]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    panels[-1, 0].set_xlabel("significant wave height Hs [m]")
    panels[0, 0].set_title(_title(f"{spec.title}: the criteria against Hs"))
    save_figure(fig, out / "criteria.png", 100)
    plt.close(fig)


def plot_capability(spec: StudySettings, capability: list[dict], out: Path) -> None:
    """capability.png: the DP capability, the largest value of the capability axis held
    within the criteria, one bar per combination of the other axes (with and without level
    4), hatched where every value swept passed (the limit is then the grid's, not the
    vessel's)."""
    from seamujoco.plots import _pyplot

    plt = _pyplot()
    axis = spec.output.capability_axis
    labels, held, grid = [], [], []
    for row in capability:
        others = [k for k in row if k not in ("capability_axis", "largest_held",
                                              "largest_swept", "limit_is_the_grids")]
        labels.append(", ".join(_axis_label(k, row[k]) for k in others) or "all cases")
        held.append(row["largest_held"])
        grid.append(bool(row["limit_is_the_grids"]))
    fig, ax = plt.subplots(figsize=(max(6.5, 1.6 * len(labels) + 2.5), 4.8),
                           constrained_layout=True)
    bars = ax.bar(range(len(held)), held, color=["tab:green" if not g else "0.75"
                                                for g in grid])
    for bar, value, at_grid in zip(bars, held, grid, strict=True):
        if at_grid:
            bar.set_hatch("//")
        ax.annotate(f"{value:g}{' (grid)' if at_grid else ''}",
                    (bar.get_x() + bar.get_width() / 2, value), ha="center", va="bottom")
    ax.set_xticks(range(len(labels)), labels, rotation=15 if len(labels) > 3 else 0)
    unit = {"current.speed_m_s": "current speed [m/s]", "sea.hs_m": "Hs [m]",
            "wind.speed_m_s": "wind speed [m/s]"}[axis]
    ax.set_ylabel(f"largest {unit} held")
    limit = spec.criteria.max_position_offset_m
    within = f"within {limit:g} m of the set point" if limit is not None else "within the criteria"
    swept = np.unique(np.asarray(spec.sweep.axes.get(axis, []), float))
    step = f", resolution {np.diff(swept).max():g}" if swept.size > 1 else ""
    ax.set_title(f"DP capability {within}{chr(10) + spec.title if spec.title else ''}\n"
                 f"(on the sweep's grid{step}; hatched: every value swept passed)", fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    save_figure(fig, out / "capability.png", 100)
    plt.close(fig)
