"""What a run writes: the recorder (rows at the record period), the CSVs (one per model, as in
the paper: vessel, crane, payload, dp; ``time_s`` first, units in the column names, angles
in degrees), environment.json, scenario.json (the scenario as run, loadable again),
summary.json, replay.npz (qpos and wire length per frame, for ``seamujoco render``) and the
plots in plots/."""

from __future__ import annotations

import json
import math
import os
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np


class Recorder:
    """Rows of the vessel's, the crane's and the payload's channels after a step, each made
    by one compiled call (seamujoco.sim._stepping.record_kernel: the columns are its
    RECORD_COLUMNS, with the time first)."""

    def __init__(self, sim, operator) -> None:
        from seamujoco.hydro._lift_kernel import OUTPUT_INDEX
        from seamujoco.sim import _stepping as stepping

        self.sim, self.operator = sim, operator
        m, ld = sim.model, sim.lift
        h = ld.h
        columns = dict(stepping.RECORD_COLUMNS)
        stroke = ld.compensator[0] if ld.compensator is not None else -1
        if stroke >= 0:
            columns["crane"] = (*columns["crane"], stepping.STROKE_COLUMN)
        self.columns = {name: ["time_s", *names] for name, names in columns.items()}
        self._widths = [len(names) for names in columns.values()]
        crane = 1 + self._widths[0]  # the crane's first column in a row (the time first)
        self._hook_columns = (crane + columns["crane"].index("hook_z_m"),
                              crane + columns["crane"].index("hook_heave_m"))
        self._rows: list[np.ndarray] = []
        self.frames: list[np.ndarray] = []
        self.hook_start_z = None  # the hook's height at the first row, m
        self.lengths: list[float] = []
        self.static_tension = ld.p.hanging_mass * -m.opt.gravity[2]
        at = np.zeros(stepping.RECORD_ADDRESSES, dtype=np.int64)
        at[stepping.COG_SITE] = sim.handles.sites["vessel_cog"]
        at[stepping.VESSEL_QPOS] = sim.handles.qpos
        at[[stepping.SLEW_QPOS, stepping.LUFF_QPOS]] = [m.jnt_qposadr[m.actuator_trnid[i, 0]]
                                                         for i in operator.servo]
        at[stepping.TIP_SITE], at[stepping.HOOK_BODY] = h.tip_site, h.hook
        at[stepping.WIRE_SENSOR], at[stepping.TOP_DOF] = h.segment_sensors[0], h.slide_dofs[0]
        at[stepping.SLING_SENSOR:stepping.SLING_SENSOR + 4] = h.sling_sensors
        at[stepping.PAYLOAD_QPOS] = m.jnt_qposadr[m.body_jntadr[h.payload]]
        at[stepping.PAYLOAD_DOF] = h.payload_dof
        at[stepping.STROKE_QPOS] = stroke
        lift_at = np.array([OUTPUT_INDEX[name] for name in (
            "depth_m", "submerged_fraction", "buoyancy_N", "wave_x_N", "wave_y_N", "wave_z_N",
            "drag_x_N", "drag_y_N", "drag_z_N", "added_mass_kg", "slamming_N", "exit_N")])
        d = sim.data
        self._values = np.zeros(6)
        self._kernel = (stepping.mujoco_functions()[3], m._address, d._address)
        self._arrays = (d.qpos, d.qvel, d.qacc, d.sensordata, d.qfrc_applied, d.site_xpos,
                        d.xpos, ld.out, lift_at, at, self._values)
        self._record_kernel = stepping.record_kernel

    def bytes_per_record(self) -> int:
        """Memory a record holds until the run is written: its row, the replay's positions
        and wire length (numpy arrays: 112 bytes each besides their numbers), the tables'
        copy made when they are written, and its CSV cells written a thousand rows at a
        time (nothing per record)."""
        numbers = 1 + sum(self._widths) + self.sim.model.nq + 1
        return 2 * 8 * numbers + 2 * 112

    def record(self) -> str | None:
        """Append a row to each table, or, when a value is not finite, nothing: then the
        name of the first such channel ("table.column")."""
        sim, operator, values = self.sim, self.operator, self._values
        ld = sim.lift
        values[:] = (ld.length, sim.payout_speed, operator.winch_command(),
                     operator.reference_travel, 0.0 if self.hook_start_z is None
                     else self.hook_start_z, ld.h.top_weight[0])
        row = np.empty(1 + sum(self._widths))
        row[0] = sim.data.time
        self._record_kernel(*self._kernel, row[1:], *self._arrays)
        if self.hook_start_z is None:  # the hook's heave is its motion from the first row
            z, heave = self._hook_columns
            self.hook_start_z = row[z]
            row[heave] = row[z] - self.hook_start_z + operator.reference_travel
        if not math.isfinite(row.sum()):
            first = int(np.flatnonzero(~np.isfinite(row))[0]) - 1
            for name, width in zip(self.columns, self._widths, strict=True):
                if first < width:
                    return f"{name}.{self.columns[name][1 + first]}"
                first -= width
        if not math.isfinite(sim.data.qpos.sum()):
            return "replay.qpos"
        self._rows.append(row)
        self.frames.append(sim.data.qpos.copy())
        self.lengths.append(ld.length)
        return None

    def tables(self, dp) -> dict[str, dict[str, np.ndarray]]:
        out = {}
        if self._rows:
            rows = np.array(self._rows)
            first = 1
            for name, width in zip(self.columns, self._widths, strict=True):
                out[name] = {"time_s": rows[:, 0], **{
                    c: rows[:, first + i] for i, c in enumerate(self.columns[name][1:])}}
                first += width
        h = dp.history()
        if len(h["time"]):
            eta, hat, tau, sp = h["eta_measured"], h["eta_hat"], h["tau_command"], h["set_point"]
            # an unstable run's last control instants may have seen its non-finite state
            keep = np.isfinite(eta).all(axis=1) & np.isfinite(hat).all(axis=1) & np.isfinite(
                tau).all(axis=1)
            if "vessel" in out:
                keep &= h["time"] <= out["vessel"]["time_s"][-1] + 1e-9
            eta, hat, tau, sp = eta[keep], hat[keep], tau[keep], sp[keep]
            out["dp"] = {
                "time_s": h["time"][keep],
                "north_measured_m": eta[:, 0], "east_measured_m": eta[:, 1],
                "heading_measured_deg": np.degrees(eta[:, 2]),
                "north_set_m": sp[:, 0], "east_set_m": sp[:, 1],
                "heading_set_deg": np.degrees(sp[:, 2]),
                "north_estimated_m": hat[:, 0], "east_estimated_m": hat[:, 1],
                "heading_estimated_deg": np.degrees(hat[:, 2]),
                "surge_force_command_N": tau[:, 0], "sway_force_command_N": tau[:, 1],
                "yaw_moment_command_N_m": tau[:, 2]}
        return out

    def replay(self) -> dict[str, np.ndarray]:
        return {"time_s": np.array([r[0] for r in self._rows]),
                "qpos": np.array(self.frames), "wire_length_m": np.array(self.lengths)}


PROGRESS_LINE_S = 30.0
"""In a log, the longest wait between progress lines (s of wall time): a long tenth still
says how far it is and how long is left."""


class _Progress:
    """Progress over simulated seconds (or frames: ``verb``, ``unit``): a tqdm bar (a
    terminal), a line at the start, at every tenth of the duration and at least every
    PROGRESS_LINE_S (a log or CI), or nothing."""

    def __init__(self, duration: float, bar, lines: bool = False, verb: str = "simulating",
                 unit: str = "s simulated") -> None:
        self.duration, self.bar, self.lines = duration, bar, lines
        self.verb, self.unit = verb, unit
        self.next_tenth = 1
        self.started = self.last_line = time.perf_counter()
        if lines:
            self._line(0.0)

    def _line(self, t: float) -> None:
        elapsed = time.perf_counter() - self.started
        left = (f", about {elapsed * (self.duration - t) / t:.0f} s left"
                if 0 < t < self.duration - 1e-9 else "")
        done = f"{t:.0f}" if self.duration >= 100 else f"{t:.1f}"
        print(f"{self.verb}: {min(100, int(100 * t / self.duration + 1e-6)):3d} % "
              f"({done} of {self.duration:g} {self.unit}, {elapsed:.1f} s elapsed{left})",
              file=sys.stderr, flush=True)
        self.last_line = time.perf_counter()

    def advance_to(self, t: float) -> None:
        if self.bar is not None:
            self.bar.update(max(0.0, min(t, self.duration) - self.bar.n))
        elif self.lines and (t >= self.next_tenth * self.duration / 10 - 1e-9
                             or time.perf_counter() - self.last_line >= PROGRESS_LINE_S):
            self.next_tenth = int(10 * t / self.duration + 1e-9) + 1
            self._line(t)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def progress_bar(duration: float, enabled: bool | None, verb: str = "simulating",
                 what: str = "s simulated", **bar) -> _Progress:
    """tqdm over simulated seconds (or what ``verb``, ``what`` and the tqdm options ``bar``
    say: a render's frames) with its ETA on stderr when it is a terminal; when it is not
    (``enabled`` None: a log, CI), a line per 10 %; ``enabled`` False: nothing."""
    if enabled is None and not sys.stderr.isatty():
        return _Progress(duration, None, True, verb, what)
    if not enabled and enabled is not None:
        return _Progress(duration, None)
    from tqdm import tqdm

    bar = bar or {"unit": "s sim", "bar_format": "{desc}: {percentage:3.0f}%|{bar}| "
                  "{n:.1f}/{total:.0f} s [{elapsed}<{remaining}, {rate_fmt}]"}
    return _Progress(duration, tqdm(total=duration, desc=verb, **bar))


def summary(sc, env, status, failure, tables, extremes, declarations, *, simulated, cpu, wall,
            static_tension, digest, events, heave_compensation=None,
            statistics_from=(0.0, "")) -> dict:
    """summary.json: status, times, the environment fingerprint and what each model saw,
    the co-simulation's specification level (the lowest any model consumes: the level the
    whole run is synchronised at) and the statistics of the lift."""
    payload = tables.get("payload", {})
    depth = payload.get("payload_depth_m", np.zeros(1))
    wire_max = extremes.wire[1] if math.isfinite(extremes.wire[1]) else None
    stats = {
        "statistics_from_s": statistics_from[0],
        "statistics_from": statistics_from[1],
        "max_wire_tension_N": wire_max,
        "min_wire_tension_N": extremes.wire[0] if math.isfinite(extremes.wire[0]) else None,
        "max_sling_tension_N": extremes.sling[1] if math.isfinite(extremes.sling[1]) else None,
        "min_sling_tension_N": extremes.sling[0] if math.isfinite(extremes.sling[0]) else None,
        "slack_events": extremes.slack_events,
        "max_snap_load_N": extremes.snap,
        "max_slamming_force_N": extremes.slam,
        "max_exit_force_N": -extremes.exit,
        "static_tension_N": static_tension,
        "dynamic_amplification_factor": (wire_max / static_tension) if wire_max else None,
        "splash_zone_time_s": extremes.splash_time,
        "max_payload_depth_m": float(np.max(depth)),
        "landing_velocity_m_s": extremes.landing_velocity,
        "max_contact_force_N": extremes.contact_force,
    }
    stats["crane_tip_heave_std"] = _tip_heave_std(tables.get("crane", {}), statistics_from[0])
    level = min(dec.level for dec in declarations)
    return {
        "status": status, "failure": failure, "title": sc.title, "seed": sc.seed,
        "scenario_sha256": digest,
        "simulated_s": simulated, "cpu_s": cpu, "wall_s": wall,
        "simulated_per_cpu_s": simulated / cpu if cpu > 0 else None,
        "environment_fingerprint": env.fingerprint(),
        "models": [{"name": dec.name, "level": int(dec.level), "level_name": dec.level.name,
                    "fingerprint": dec.fingerprint, "loads": list(dec.loads)}
                   for dec in declarations],
        "cosimulation_level": {"level": int(level), "level_name": level.name},
        "statistics": stats,
        "heave_compensation": heave_compensation,
        "events": events,
    }


def _tip_heave_std(crane: dict, start: float) -> dict | None:
    """Standard deviations of the crane tip's heave (m), vertical velocity (m/s) and
    acceleration (m/s^2) from ``start`` on, by central differences of the recorded height
    (wave periods are many record periods long: at 0.1 s and 4 s the differences err by
    0.4 %); None with fewer than 5 rows."""
    if "crane_tip_z_m" not in crane:
        return None
    t, z = np.asarray(crane["time_s"], float), np.asarray(crane["crane_tip_z_m"], float)
    keep = t >= start - 1e-9
    t, z = t[keep], z[keep]
    if t.size < 5 or not np.all(np.isfinite(z)):
        return None
    velocity = np.gradient(z, t)
    acceleration = np.gradient(velocity, t)
    inner = slice(2, -2)  # the one-sided ends left out
    return {"heave": float(np.std(z)), "velocity": float(np.std(velocity[inner])),
            "acceleration": float(np.std(acceleration[inner]))}


RUN_FILES = ("summary.json", "scenario.json", "environment.json", "replay.npz", "vessel.csv",
             "crane.csv", "payload.csv", "dp.csv", "run.nc", "render.mp4")
"""What a run writes into its folder (plots/*.png besides); summary.json, written last, first."""


def invalidate(out_dir: Path) -> None:
    """Remove the run a folder holds, its summary.json first and made durable before the
    rest goes: a folder without summary.json is an unfinished run, never a finished one."""
    summary_path = out_dir / "summary.json"
    if summary_path.exists():
        summary_path.unlink()
        fd = os.open(out_dir, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
    for name in RUN_FILES[1:]:
        (out_dir / name).unlink(missing_ok=True)
    for leftover in out_dir.glob("*.tmp*"):
        leftover.unlink(missing_ok=True)
    for plot in (out_dir / "plots").glob("*.png"):
        plot.unlink()


@contextmanager
def replacing(path: Path, suffix: str = ".tmp"):
    """A temporary name beside ``path`` to write to, moved onto ``path`` when the block ends
    well and removed when it does not (a full disk leaves neither half a file nor litter)."""
    tmp = path.with_name(path.name + suffix)
    try:
        with naming_failures(path, tmp):
            yield tmp
            os.replace(tmp, path)
    finally:
        if os.path.lexists(tmp):  # (a read-only folder refuses even to unlink what is not)
            tmp.unlink()


@contextmanager
def naming_failures(where, *stand_ins):
    """A failed write says which file it was, as the user knows it: an OSError raised in
    the block that names no file (Python's write() names none) or one of ``stand_ins`` (a
    temporary name) names ``where``."""
    try:
        yield
    except OSError as exc:
        if exc.filename is None or str(exc.filename) in map(str, stand_ins):
            raise OSError(exc.errno, exc.strerror, str(where)) from exc
        raise


def save_figure(fig, path: Path, dpi: int = 100) -> None:
    """A matplotlib figure as a PNG, written whole or not at all (``replacing``)."""
    with replacing(Path(path), ".tmp.png") as tmp:
        fig.savefig(tmp, dpi=dpi, format="png")


def write_atomic(path: Path, text: str) -> None:
    with replacing(path) as tmp:
        tmp.write_text(text)


def write_csv(path: Path, table: dict[str, np.ndarray], digits: int = 10) -> None:
    """Columns in order, floats with ``digits`` significant digits (deterministic text for
    byte-identical reruns; 17 keeps every bit)."""
    names = list(table)
    rows = len(table[names[0]]) if names else 0
    with replacing(path) as tmp, open(tmp, "w") as fh:
        fh.write(",".join(names) + "\n")
        for start in range(0, rows, CSV_CHUNK_ROWS):  # text for a chunk at a time, not all
            columns = [_cells(table[n][start:start + CSV_CHUNK_ROWS], digits) for n in names]
            fh.writelines(",".join(row) + "\n" for row in zip(*columns, strict=True))


CSV_CHUNK_ROWS = 1000
"""Rows a CSV's text is made for at once: its cells take some 60 bytes each as text."""


def _cells(values, digits: int) -> list[str]:
    """A column as CSV cells: numbers (and booleans, as 0/1) with ``digits`` significant
    digits; a column holding text (a study axis such as dp.mode) as quoted-when-needed text."""
    try:
        numbers = np.asarray(values, float)
    except (TypeError, ValueError):
        return [_quoted(str(v)) for v in values]
    return [f"{v:.{digits}g}" for v in numbers.tolist()]  # Python floats: 3x faster


def _quoted(text: str) -> str:
    return f'"{text.replace(chr(34), 2 * chr(34))}"' if any(c in text for c in ',"\n') else text


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """A CSV written by write_csv back as its columns."""
    lines = path.read_text().splitlines()
    names = lines[0].split(",")
    values = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    return {n: values[:, i] for i, n in enumerate(names)}


def write(out_dir: Path, env, tables, summary_: dict, replay: dict, scenario: dict,
          plots: bool = True) -> None:
    write_atomic(out_dir / "scenario.json", json.dumps(scenario, indent=2, default=str) + "\n")
    for name, table in tables.items():
        write_csv(out_dir / f"{name}.csv", table)
    write_atomic(out_dir / "environment.json", env.to_json())
    write_netcdf(out_dir / "run.nc", tables, {
        "title": summary_.get("title", ""), "status": summary_["status"],
        "scenario_sha256": summary_.get("scenario_sha256", ""),
        "environment_fingerprint": env.fingerprint()})
    with replacing(out_dir / "replay.npz", ".tmp.npz") as tmp:
        np.savez(tmp, **replay)  # compressed it is 10 % smaller and 20 times slower to write
    if plots and tables.get("payload"):
        size = scenario.get("payload", {}).get("size_m")
        plot_run(out_dir / "plots", tables, summary_.get("title", ""),
                 payload_height=float(size[2]) if size else None)
        plot_sea(env, out_dir / "plots" / "sea.png", summary_.get("title", ""))
    write_atomic(out_dir / "summary.json", json.dumps(summary_, indent=2) + "\n")


# unit suffixes of the CSV column names, longest first, as CF / UDUNITS writes them
_UNIT_SUFFIXES = (("_N_m", "N m"), ("_m_s", "m/s"), ("_deg", "degree"), ("_rad", "rad"),
                  ("_kg", "kg"), ("_m", "m"), ("_s", "s"), ("_N", "N"))


def cf_units(name: str) -> tuple[str, str]:
    """(units, long name) of a column named with its unit ("wire_tension_N" -> "N",
    "wire tension"); a name without a unit suffix is dimensionless ("1")."""
    for suffix, units in _UNIT_SUFFIXES:
        if name.endswith(suffix):
            return units, name[:-len(suffix)].replace("_", " ")
    return "1", name.replace("_", " ")


def write_netcdf(path: Path, tables: dict[str, dict[str, np.ndarray]], attrs: dict) -> None:
    """The run's tables as one NetCDF dataset (NetCDF-3 written by scipy, CF-1.8 attributes):
    the CSVs' columns under their own names with ``units`` and ``long_name``, on the
    dimension ``time`` (the recorded instants) or, for the DP's, ``dp_time`` (its control
    instants). Written to a temporary name and moved into place. (Not through xarray: its
    writer imports pandas, dask and distributed, half a second of each run.)"""
    from scipy.io import netcdf_file

    variables, coords = {}, {}
    for table, columns in tables.items():
        dim = "dp_time" if table == "dp" else "time"
        for name, values in columns.items():
            units, long_name = cf_units(name)
            if name == "time_s":
                if dim in coords and not np.array_equal(coords[dim][1], values):
                    raise ValueError(f"{table}: its times differ from the other tables'")
                coords[dim] = (dim, np.asarray(values, float),
                               {"units": "s", "long_name": "simulated time",
                                "standard_name": "time"})
                continue
            key = name if name not in variables else f"{table}_{name}"
            variables[key] = (dim, np.asarray(values, float),
                              {"units": units, "long_name": long_name, "table": f"{table}.csv"})
    with replacing(path) as tmp, netcdf_file(tmp, "w", version=2) as f:
        for key, value in {"Conventions": "CF-1.8", "source": "seamujoco", **attrs}.items():
            setattr(f, key, value)
        for key, (dim, values, attributes) in {**coords, **variables}.items():
            if dim not in f.dimensions:
                f.createDimension(dim, len(coords[dim][1]))
            variable = f.createVariable(key, "d", (dim,))
            variable[:] = values
            for name, value in attributes.items():
                setattr(variable, name, value)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    # titles and labels carry the user's text: a "$" is a dollar, never mathtext (whose
    # parse errors would come after the whole simulation)
    matplotlib.rcParams["text.parse_math"] = False
    import matplotlib.pyplot as plt

    return plt


def _coinciding(series: list[np.ndarray], tolerance: float = 0.005) -> list[list[int]]:
    """Groups of the series that agree within ``tolerance`` of the largest value (drawn as
    one curve: the legend says which coincide)."""
    scale = max(float(np.max(np.abs(x))) for x in series) or 1.0
    groups: list[list[int]] = []
    for i, x in enumerate(series):
        for group in groups:
            if np.max(np.abs(series[group[0]] - x)) <= tolerance * scale:
                group.append(i)
                break
        else:
            groups.append([i])
    return groups


def _save_grid(plt, fig, axes, title: str, path: Path) -> None:
    """A grid (or a column) of time plots: grids, time on the bottom row, the title, saved
    and closed."""
    axes = axes.reshape(axes.shape[0], -1)
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(title)
    save_figure(fig, path, 100)
    plt.close(fig)


def _depth_bins(depth: np.ndarray, values: np.ndarray, width: float):
    """Centres, means, minima and maxima of ``values`` in bins of ``width`` m of depth."""
    index = np.floor(depth / width).astype(int)
    centres, means, lows, highs = [], [], [], []
    for k in np.unique(index):
        inside = values[index == k]
        centres.append((k + 0.5) * width)
        means.append(inside.mean())
        lows.append(inside.min())
        highs.append(inside.max())
    return (np.array(centres), np.array(means), np.array(lows), np.array(highs))


def plot_run(folder: Path, tables, title: str, payload_height: float | None = None) -> None:
    """The run's plots, each titled with the scenario:

    - positions.png: the vessel's centre of gravity, the crane tip and the payload about
      their means (motions of a few decimetres stay readable beside a 9 m crane), and the
      payload's centre above the local surface with the band in which it is wet, and the
      winch's commanded and actual speed;
    - vessel.png: the vessel's six motions;
    - dp.png: measured, estimated and set north, east and heading, and the thrust commands;
    - forces_time.png: wire and sling tensions (slings that coincide drawn once and named
      together), the payload's buoyancy, wave, drag and added-mass forces, and slamming and
      exit forces on their own scale with their events marked (paper Figs. 7, 8);
    - forces_depth.png: wave and drag force against depth, mean and envelope per depth bin
      (paper Fig. 9)."""
    plt = _pyplot()
    suffix = f" - {title}" if title else ""
    v, c, p = tables["vessel"], tables["crane"], tables["payload"]

    fig, axes = plt.subplots(5, 1, figsize=(10, 13), sharex=True, constrained_layout=True)
    for ax, axis in zip(axes[:3], "xyz", strict=True):
        for t, x, name in ((v["time_s"], v[f"cog_{axis}_m"], "vessel centre of gravity"),
                           (c["time_s"], c[f"crane_tip_{axis}_m"], "crane tip"),
                           (p["time_s"], p[f"payload_{axis}_m"], "payload")):
            ax.plot(t, x - x.mean(), lw=0.9, label=f"{name} (mean {x.mean():.2f} m)")
        ax.set_ylabel(f"{axis} about the mean [m]")
        ax.legend(loc="upper right", fontsize=8)
    above = -p["payload_depth_m"]
    axes[3].plot(p["time_s"], above, lw=0.9, color="tab:green", label="payload centre")
    if payload_height:
        axes[3].axhspan(-payload_height / 2, payload_height / 2, color="tab:blue", alpha=0.15,
                        label="partly wet (centre within half the height of the surface)")
    axes[3].axhline(0.0, color="tab:blue", lw=0.8)
    axes[3].set_ylabel("above the local surface [m]")
    axes[3].legend(loc="upper right", fontsize=8)
    # the winch: what it was asked for (the heave compensator's command, before the limits)
    # and what it ran at; where they part, its speed or acceleration limit held
    axes[4].plot(c["time_s"], c["winch_command_m_s"], lw=0.9, ls="--", color="tab:grey",
                 label="command")
    axes[4].plot(c["time_s"], c["winch_speed_m_s"], lw=0.9, color="tab:purple",
                 label="actual (> 0 pays out)")
    axes[4].set_ylabel("winch speed [m/s]")
    axes[4].legend(loc="upper right", fontsize=8)
    _save_grid(plt, fig, axes, f"Positions{suffix}", folder / "positions.png")

    fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex=True, constrained_layout=True)
    for ax, (key, label) in zip(axes.T.ravel(), (
            ("north_m", "surge: north [m]"), ("east_m", "sway: east [m]"),
            ("cog_z_m", "heave: centre of gravity z [m]"), ("roll_deg", "roll [deg]"),
            ("pitch_deg", "pitch [deg]"), ("heading_deg", "heading [deg]")), strict=True):
        ax.plot(v["time_s"], v[key], lw=0.9)
        ax.set_ylabel(label)
    _save_grid(plt, fig, axes, f"Vessel motions{suffix}", folder / "vessel.png")

    dp = tables.get("dp")
    if dp and len(dp.get("time_s", ())):
        fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex=True, constrained_layout=True)
        for ax, (name, unit) in zip(axes[:, 0], (("north", "m"), ("east", "m"),
                                                 ("heading", "deg")), strict=True):
            for kind, style in (("measured", "-"), ("estimated", "--"), ("set", ":")):
                ax.plot(dp["time_s"], dp[f"{name}_{kind}_{unit}"], style, lw=0.9, label=kind)
            ax.set_ylabel(f"{name} [{unit}]")
            ax.legend(loc="upper right", fontsize=8)
        for ax, (key, label) in zip(axes[:, 1], (
                ("surge_force_command_N", "surge force command [kN]"),
                ("sway_force_command_N", "sway force command [kN]"),
                ("yaw_moment_command_N_m", "yaw moment command [kN m]")), strict=True):
            ax.plot(dp["time_s"], dp[key] / 1e3, lw=0.9, color="tab:red")
            ax.set_ylabel(label)
        _save_grid(plt, fig, axes, f"Dynamic positioning: pose and commands{suffix}",
                   folder / "dp.png")

    t = p["time_s"]
    fig, axes = plt.subplots(3, 1, figsize=(10, 10), sharex=True, constrained_layout=True)
    axes[0].plot(c["time_s"], c["wire_tension_N"] / 1e3, lw=1.0, label="wire tension (tip)")
    slings = [p[f"sling_{i}_tension_N"] for i in range(1, 5)]
    for group in _coinciding(slings):
        names = " and ".join(str(i + 1) for i in group)
        label = f"slings {names} (coincide)" if len(group) > 1 else f"sling {names}"
        axes[0].plot(t, slings[group[0]] / 1e3, lw=0.7, label=label)
    axes[0].set_ylabel("tension [kN]")
    magnitude = {name: np.sqrt(sum(p[f"{name}_force_{a}_N"] ** 2 for a in "xyz"))
                 for name in ("wave", "drag", "added_mass")}
    axes[1].plot(t, p["buoyancy_N"] / 1e3, label="buoyancy")
    axes[1].plot(t, magnitude["wave"] / 1e3, lw=0.8, label="|wave force|")
    axes[1].plot(t, magnitude["drag"] / 1e3, lw=0.8, label="|drag force|")
    axes[1].plot(t, magnitude["added_mass"] / 1e3, lw=0.8, label="|added-mass force|")
    axes[1].set_ylabel("force on the payload [kN]")
    axes[2].plot(t, p["slamming_force_N"] / 1e3, color="tab:red", label="slamming")
    axes[2].plot(t, p["exit_force_N"] / 1e3, color="tab:purple", label="exit")
    events = t[(p["slamming_force_N"] > 0) & (np.r_[0.0, p["slamming_force_N"][:-1]] <= 0)]
    for k, when in enumerate(events):
        for ax in axes:
            ax.axvline(when, color="tab:red", lw=0.6, alpha=0.5,
                       label="slamming starts" if k == 0 and ax is axes[2] else None)
    axes[2].set_ylabel("splash-zone force [kN]")
    for ax in axes:
        ax.legend(loc="upper right", fontsize=8)
    _save_grid(plt, fig, axes, f"Crane and payload forces{suffix}",
               folder / "forces_time.png")

    fig, ax = plt.subplots(figsize=(8, 6), constrained_layout=True)
    wet = p["submerged_fraction"] > 0
    depth = p["payload_depth_m"][wet]
    if depth.size:
        width = max((depth.max() - depth.min()) / 40.0, 0.05)
        for name, colour in (("wave", "tab:blue"), ("drag", "tab:orange")):
            centre, mean, low, high = _depth_bins(depth, magnitude[name][wet] / 1e3, width)
            ax.fill_betweenx(centre, low, high, color=colour, alpha=0.25,
                             label=f"|{name} force|: envelope per {width:.2g} m")
            ax.plot(mean, centre, color=colour, label=f"|{name} force|: mean")
    else:
        ax.text(0.5, 0.5, "the payload was not in the water", transform=ax.transAxes,
                ha="center", va="center")
    ax.invert_yaxis()
    ax.set_xlabel("force [kN]")
    ax.set_ylabel("payload centre depth below the surface [m]")
    ax.set_title(f"Wave and drag force against depth{suffix}")
    ax.grid(alpha=0.3)
    if depth.size:
        ax.legend(fontsize=8)
    save_figure(fig, folder / "forces_depth.png", 100)
    plt.close(fig)


def plot_sea(env, path: Path, title: str) -> None:
    """The target spectrum with the realised components, and the elevation at the origin."""
    plt = _pyplot()
    waves = env.waves
    target = env.target_spectrum()
    fig, (ax_s, ax_t) = plt.subplots(2, 1, figsize=(9, 7), constrained_layout=True)
    if target is not None and target.kind != "none":
        _lo, hi = target.support()
        top = 1.3 * float(waves.omega.max()) if len(waves) else hi
        w = np.linspace(0.0, min(hi, top), 2000)
        ax_s.plot(w, target.density(w), "k-", label=f"target {target.kind}")
    if len(waves):
        density = waves.amplitude**2 / (2.0 * waves.bandwidth)
        ax_s.bar(waves.omega, density, width=waves.bandwidth, alpha=0.45, color="tab:blue",
                 edgecolor="tab:blue", label=f"{len(waves)} realised components")
    ax_s.set_xlabel("omega [rad/s]")
    ax_s.set_ylabel("S(omega) [m^2 s/rad]")
    ax_s.set_title(f"Wave spectrum{' - ' + title if title else ''}  (Hs realised "
                   f"{waves.hs:.2f} m)")
    ax_s.legend()
    ax_s.grid(alpha=0.3)
    duration = 20.0 * (2.0 * math.pi / float(waves.omega[0])) if len(waves) else 100.0
    t = np.linspace(0.0, duration, 4000)
    zeta = np.array([env.elevation(0.0, 0.0, ti) for ti in t]).ravel()
    ax_t.plot(t, zeta, "tab:blue", lw=0.9)
    ax_t.set_xlabel("time [s]")
    ax_t.set_ylabel("zeta(0, 0, t) [m]")
    ax_t.set_title(f"Surface elevation at the origin  (fingerprint {env.fingerprint()[:12]})")
    ax_t.grid(alpha=0.3)
    save_figure(fig, path, 110)
    plt.close(fig)


def plot_drift(db, path: Path, title: str, length: float, sea_omega=None) -> None:
    """The database's mean drift coefficients against the wave period, one line per heading
    relative to the vessel (WAMIT's convention: 180 deg head seas), in the non-dimensional
    forms of WAMIT's .8 file, D / (rho g L) for surge and sway and D / (rho g L^2) for yaw;
    ``sea_omega`` (K,): a sea's component frequencies, whose periods are shaded."""
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True, constrained_layout=True)
    period = 2.0 * math.pi / db.omega
    wanted = np.radians([0.0, 45.0, 90.0, 135.0, 180.0])
    headings = sorted({int(np.argmin(np.abs(np.angle(np.exp(1j * (db.heading - b))))))
                       for b in wanted})
    scale = (db.rho * db.g * length, db.rho * db.g * length, db.rho * db.g * length**2)
    names = ("surge: D / (rho g L)", "sway: D / (rho g L)", "yaw: D / (rho g L^2)")
    kind = {0: "following", 45: "", 90: "beam, from starboard", 135: "", 180: "head"}
    for k, (ax, name) in enumerate(zip(axes, names, strict=True)):
        for j in headings:
            deg = round(math.degrees(db.heading[j])) % 360
            note = f" ({kind[deg]})" if kind.get(deg) else ""
            ax.plot(period, db.drift[:, j, k] / scale[k],
                    label=f"waves towards {deg} deg{note}")
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    if sea_omega is not None:
        omega = np.asarray(sea_omega, float)
        for ax in axes:
            ax.axvspan(2.0 * math.pi / float(omega.max()), 2.0 * math.pi / float(omega.min()),
                       color="tab:blue", alpha=0.07, lw=0)
        axes[0].text(0.99, 0.95, "shaded: the periods of the scenario's sea", ha="right",
                     va="top", transform=axes[0].transAxes, fontsize=8)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("wave period [s]")
    longest = 25.0 if sea_omega is None else max(25.0, 3.0 * math.pi / float(omega.min()))
    axes[-1].set_xlim(float(period.min()), min(longest, float(period.max())))
    fig.suptitle("Mean wave drift coefficients, vessel axes, per unit amplitude squared"
                 f"{chr(10) + title if title else ''}")
    save_figure(fig, path, 100)
    plt.close(fig)
