"""What a run writes: the recorder (rows at the record period), the CSVs (one per model, as in
the paper: vessel, crane, payload, dp; ``time_s`` first, units in the column names, angles
in degrees), environment.json, scenario.json (the scenario as run, loadable again),
summary.json, replay.npz (qpos and wire length per frame, for ``seamujoco render``) and the
plots in plots/ (seamujoco.plots), each written whole (seamujoco.io.files)."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np

from seamujoco.io.files import replacing, write_atomic, write_csv, write_netcdf
from seamujoco.plots import plot_jets, plot_run, plot_sea


def payload_contact_force(m, d, payload: int, vessel: int = -1) -> tuple[float, float]:
    """The normal force (N) of the contacts on the payload's geoms (body ``payload``), summed;
    and of those with the body ``vessel``'s geoms (its hull)."""
    import mujoco

    force = np.zeros(6)
    total = hull = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        one, two = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
        if one == payload or two == payload:
            mujoco.mj_contactForce(m, d, i, force)
            total += force[0]
            if one == vessel or two == vessel:
                hull += force[0]
    return total, hull


class Recorder:
    """Rows of the vessel's, the crane's and the payload's channels after a step, each made
    by one compiled call (seamujoco.plant._step_kernel.record_kernel: the columns are its
    RECORD_COLUMNS, with the time first)."""

    def __init__(self, sim, operator) -> None:
        import mujoco

        from seamujoco.hydro._lift_kernel import OUTPUT_INDEX
        from seamujoco.plant import _step_kernel as stepping

        self.sim, self.operator = sim, operator
        m, ld = sim.model, sim.lift
        h = ld.handles
        columns = dict(stepping.RECORD_COLUMNS)
        slings = len(h.sling_sensors)  # the payload's columns begin with one a sling
        columns["payload"] = (*(f"sling_{i + 1}_tension_N" for i in range(slings)),
                              *(f"spreader_sling_{k + 1}_tension_N"
                                for k in range(len(h.spreader_sensors))),
                              *columns["payload"][4:])
        stroke = ld.compensator.stroke_qpos if ld.compensator is not None else -1
        if stroke >= 0:
            columns["crane"] = (*columns["crane"], stepping.STROKE_COLUMN)
        knuckle = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "knuckle")
        if knuckle >= 0:
            columns["crane"] = (*columns["crane"], stepping.KNUCKLE_COLUMN)
        interior = bool((ld.parts.interior[:, 0] > 0.0).any())
        if interior:
            columns["payload"] = (*columns["payload"], *stepping.INTERIOR_COLUMNS)
        columns["payload"] = (*columns["payload"], *(f"tugger_{name}_tension_N"
                                                     for name in ld.parameters.tugger_names))
        self.columns = {name: ["time_s", *names] for name, names in columns.items()}
        self._widths = [len(names) for names in columns.values()]
        crane = 1 + self._widths[0]  # the crane's first column in a row (the time first)
        self._hook_columns = (crane + columns["crane"].index("hook_z_m"),
                              crane + columns["crane"].index("hook_heave_m"))
        self._rows: list[np.ndarray] = []
        self.frames: list[np.ndarray] = []
        self.hook_start_z = None  # the hook's height at the first row, m
        self.lengths: list[float] = []
        self.static_tension = ld.parameters.hanging_mass * -m.opt.gravity[2]
        at = np.zeros(stepping.RECORD_ADDRESSES, dtype=np.int64)
        at[stepping.COG_SITE] = sim.handles.sites["vessel_cog"]
        at[stepping.VESSEL_QPOS] = sim.handles.qpos
        at[[stepping.SLEW_QPOS, stepping.LUFF_QPOS]] = [m.jnt_qposadr[m.actuator_trnid[i, 0]]
                                                         for i in operator.servo[:2]]
        at[stepping.KNUCKLE_QPOS] = m.jnt_qposadr[knuckle] if knuckle >= 0 else -1
        at[stepping.TIP_SITE], at[stepping.HOOK_BODY] = h.tip_site, h.hook
        at[stepping.WIRE_SENSOR], at[stepping.TOP_DOF] = h.segment_sensors[0], h.slide_dofs[0]
        ropes = (*h.sling_sensors, *h.spreader_sensors)  # the columns' order
        at[stepping.SLING_COUNT] = len(ropes)
        at[stepping.SLING_SENSOR:stepping.SLING_SENSOR + len(ropes)] = ropes
        at[stepping.PAYLOAD_QPOS] = m.jnt_qposadr[m.body_jntadr[h.payload]]
        at[stepping.PAYLOAD_DOF] = h.payload_dof
        at[stepping.STROKE_QPOS] = stroke
        at[stepping.INTERIOR] = int(interior)
        lift_at = np.array([OUTPUT_INDEX[name] for name in (
            "depth_m", "submerged_fraction", "buoyancy_N", "wave_x_N", "wave_y_N", "wave_z_N",
            "drag_x_N", "drag_y_N", "drag_z_N", "added_mass_kg", "slamming_N", "exit_N",
            "interior_level_m", "interior_flow_m3_s")])
        d = sim.data
        self._values = np.zeros(7)
        self._kernel = (stepping.mujoco_functions()[3], m._address, d._address)
        self._arrays = (d.qpos, d.qvel, d.qacc, d.sensordata, d.qfrc_applied, d.site_xpos,
                        d.xpos, ld.out, lift_at, at, self._values, ld.parts.added,
                        ld.tuggers.force)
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
        d = sim.data
        values[:] = (ld.length, sim.payout_speed, operator.winch_command(),
                     operator.reference_travel, 0.0 if self.hook_start_z is None
                     else self.hook_start_z, ld.handles.top_weight[0],
                     payload_contact_force(sim.model, d, ld.handles.payload)[0] if d.ncon
                     else 0.0)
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
            if "thrust_N" in h:  # per thruster (a tunnel's thrust signed, to starboard)
                unity = np.ones(int(keep.sum()))
                for i, name in enumerate(t.name for t in dp.sim.vessel.settings.thrusters):
                    out["dp"].update({
                        f"{name}_thrust_commanded_N": h["thrust_N"][keep, i],
                        f"{name}_thrust_delivered_N": h["thrust_delivered_N"][keep, i],
                        # level 4's factors: the thrust kept in the disc's inflow, and the
                        # disc's submerged fraction
                        f"{name}_inflow_kept_fraction": h["inflow_factor"][keep, i]
                        if "inflow_factor" in h else unity,
                        f"{name}_disc_submerged_fraction": h["submergence_factor"][keep, i]
                        if "submergence_factor" in h else unity})
                    if "jet_efflux_m_s" in h:  # the jet it throws (the render draws it)
                        out["dp"][f"{name}_jet_direction_deg"] = np.degrees(
                            h["jet_direction_rad"][keep, i])
                        out["dp"][f"{name}_jet_efflux_m_s"] = h["jet_efflux_m_s"][keep, i]
        return out

    def replay(self) -> dict[str, np.ndarray]:
        return {"time_s": np.array([r[0] for r in self._rows]),
                "qpos": np.array(self.frames), "wire_length_m": np.array(self.lengths)}


def summary(sc, env, status, failure, tables, extremes, declarations, *, simulated, cpu, wall,
            static_tension, digest, events, heave_compensation=None,
            statistics_from=(0.0, ""), warnings=()) -> dict:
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
        "contact_impulse_N_s": extremes.contact_impulse,
        "max_hull_contact_force_N": extremes.hull_contact_force,
    }
    if sc.payload.start == "deck":  # the lift-off: when, and the wire's dynamic load after it
        stats["lift_off_s"] = extremes.lift_off
        stats["lift_off_max_tension_N"] = (extremes.lift_off_tension
                                           if extremes.lift_off is not None else None)
        stats["lift_off_daf"] = (extremes.lift_off_tension / static_tension
                                 if extremes.lift_off is not None else None)
    stats["crane_tip_heave_std"] = _tip_heave_std(tables.get("crane", {}), statistics_from[0])
    stats["max_position_offset_m"] = position_offset(tables.get("vessel", {}),
                                                     tables.get("dp", {}), statistics_from[0])
    if sc.dp.jets:
        stats["thrust_loss"] = thrust_loss(tables.get("dp", {}),
                                           [t.name for t in sc.vessel.thrusters],
                                           statistics_from[0])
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
        "warnings": list(warnings),
    }


def position_offset(vessel: dict, dp: dict, start: float) -> float | None:
    """The vessel's largest horizontal distance (m) from its DP set point from ``start`` (s)
    on: its recorded north and east against the set point the DP held at each record (the
    last control instant's; None without both tables)."""
    if "north_m" not in vessel or "north_set_m" not in dp or not len(dp["time_s"]):
        return None
    t = np.asarray(vessel["time_s"], float)
    keep = t >= start - 1e-9
    if not keep.any():
        return None
    at = np.clip(np.searchsorted(dp["time_s"], t[keep], side="right") - 1, 0, None)
    north = np.asarray(vessel["north_m"], float)[keep] - np.asarray(dp["north_set_m"])[at]
    east = np.asarray(vessel["east_m"], float)[keep] - np.asarray(dp["east_set_m"])[at]
    return float(np.max(np.hypot(north, east)))


def thrust_loss(dp: dict, names: list[str], start: float) -> dict | None:
    """Level 4's thrust loss from ``start`` (s) on, per thruster and over all: the fraction
    1 - inflow factor x submergence factor of the open-water thrust that the environment
    takes, its mean over the control instants and its worst; None without rows."""
    if not names or f"{names[0]}_inflow_kept_fraction" not in dp:
        return None
    keep = np.asarray(dp["time_s"], float) >= start - 1e-9
    if not keep.any():
        return None
    loss = {n: 1.0 - (np.asarray(dp[f"{n}_inflow_kept_fraction"])[keep]
                      * np.asarray(dp[f"{n}_disc_submerged_fraction"])[keep]) for n in names}
    every = np.concatenate(list(loss.values()))
    return {"mean": float(every.mean()), "worst": float(every.max()),
            "worst_thruster": max(loss, key=lambda n: loss[n].max()),
            "per_thruster": {n: {"mean": float(v.mean()), "worst": float(v.max())}
                             for n, v in loss.items()}}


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


def write(out_dir: Path, env, tables, summary_: dict, replay: dict, scenario: dict,
          plots: bool = True, jets: dict | None = None) -> None:
    """The run's files into out_dir, summary.json last; ``jets``: level 4's plan view at the
    end (seamujoco.plots.plot_jets), plotted with the others."""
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
        if jets is not None and tables.get("dp"):
            plot_jets(out_dir / "plots" / "jets.png", jets, tables["dp"], summary_.get("title", ""))
    write_atomic(out_dir / "summary.json", json.dumps(summary_, indent=2) + "\n")
