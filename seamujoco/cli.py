"""seamujoco: offshore crane lifts through the splash zone (run, study, render, sea, hull, fmu, cosim,
cosim-check).

Bad input ends with one line on stderr and exit code 2; no traceback.
"""

from __future__ import annotations

import argparse
import errno
import json
import math
import os
import signal
import sys
import threading
from pathlib import Path

from seamujoco.errors import InputError, check_memory
from seamujoco.interrupt import Interrupt


def _sea_summary(env) -> dict:
    """Target and realised statistics of the sea state."""
    from seamujoco.environment.waves import peak_period_of_components

    waves = env.waves
    target = env.target_spectrum()
    realised_m0 = waves.m0
    summary: dict = {"components": len(waves), "fingerprint": env.fingerprint(),
                     "build_up_s": env.build_up}
    if target is not None and target.kind != "none":
        m0 = target.moment(0)
        m2 = target.moment(2)
        summary["target"] = {
            "spectrum": target.kind, "hs_m": 4.0 * math.sqrt(m0),
            "tp_s": target.tp if target.tp else None, "gamma": target.gamma_used,
            "m0_m2": m0, "tz_s": 2.0 * math.pi * math.sqrt(m0 / m2),
        }
    if len(waves):
        m2 = float((waves.omega**2 * waves.amplitude**2 / 2.0).sum())
        summary["realised"] = {
            "hs_m": waves.hs, "tp_s": peak_period_of_components(waves), "m0_m2": realised_m0,
            "tz_s": 2.0 * math.pi * math.sqrt(realised_m0 / m2),
            "omega_min_rad_s": float(waves.omega.min()), "omega_max_rad_s": float(waves.omega.max()),
        }
    return summary


def _print_sea(env, title: str) -> None:
    s = _sea_summary(env)
    print(f"Sea state of {title}" if title else "Sea state")
    t, r = s.get("target"), s.get("realised")
    if t:
        gamma = f", gamma {t['gamma']:.3f}" if t["gamma"] is not None else ""
        print(f"  target    {t['spectrum']}: Hs {t['hs_m']:.3f} m, Tp {t['tp_s']:.2f} s, "
              f"Tz {t['tz_s']:.2f} s, m0 {t['m0_m2']:.4f} m^2{gamma}")
    if r:
        print(f"  realised  {s['components']} components: Hs {r['hs_m']:.3f} m, "
              f"Tp {r['tp_s']:.2f} s, Tz {r['tz_s']:.2f} s, m0 {r['m0_m2']:.4f} m^2, "
              f"omega {r['omega_min_rad_s']:.3f}-{r['omega_max_rad_s']:.3f} rad/s")
    else:
        print("  calm: no wave components")
    depth = "deep water" if math.isinf(env.water_depth) else f"{env.water_depth:g} m"
    print(f"  depth     {depth}, {env.stretching} stretching")
    if env.build_up > 0:
        print(f"  build-up  the amplitudes ramp up from calm over {env.build_up:g} s, "
              f"(1 - cos(pi t / T)) / 2")
    print(f"  fingerprint {s['fingerprint']}")
    if len(env.waves):
        print()
        print(f"  {'#':>3} {'amplitude_m':>11} {'omega_rad_s':>11} {'period_s':>9} "
              f"{'direction_deg':>13} {'phase_deg':>9} {'wavelength_m':>12}")
        w = env.waves
        for i in range(len(w)):
            print(f"  {i + 1:>3} {w.amplitude[i]:>11.4f} {w.omega[i]:>11.4f} "
                  f"{2 * math.pi / w.omega[i]:>9.3f} {math.degrees(w.direction[i]):>13.2f} "
                  f"{math.degrees(w.phase[i]):>9.2f} {2 * math.pi / w.wavenumber[i]:>12.2f}")


def _png_path(value: str) -> Path:
    """A --plot argument: a .png file in a folder that exists."""
    path = Path(value)
    if path.suffix.lower() != ".png":
        raise InputError(f"--plot = {value!r}: must name a .png file")
    if not path.parent.exists():
        raise InputError(f"--plot = {value!r}: folder {path.parent} does not exist")
    return path


def _cmd_sea(args: argparse.Namespace) -> int:
    from seamujoco.environment import Environment
    from seamujoco.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    env = Environment.realise(scenario, seed=args.seed)
    title = scenario.title or Path(args.scenario).stem
    if args.plot:
        plot_path = _png_path(args.plot)
        from seamujoco.plots import plot_sea

        plot_sea(env, plot_path, title)
    if args.json:
        print(json.dumps({"summary": _sea_summary(env), "environment": env.to_dict()},
                         indent=1, allow_nan=False))
    else:
        _print_sea(env, title)
        if args.plot:
            print(f"\n  plot written to {args.plot}")
    return 0


def _hull_build_inputs(data, scenario) -> dict:
    """What a database depends on besides its frequencies and headings, recorded in it so
    that a run can refuse a database built for another vessel (check_database): the geometry,
    the mass, the centre of gravity, the radii of gyration and the roll damping the drift's
    motions were computed with."""
    return {**data.geometry_attrs(), "mass_kg": data.mass,
            "centre_of_gravity_m": [float(v) for v in data.centre_of_gravity],
            "radii_of_gyration_m": [float(v) for v in data.radii_of_gyration],
            "roll_damping_ratio": scenario.vessel.roll_damping_ratio}


def _cmd_hull_build(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from seamujoco.hydro import bem
    from seamujoco.hydro.vessel import vessel_data
    from seamujoco.progress import progress_bar
    from seamujoco.scenario import Scenario, load_scenario

    scenario = load_scenario(args.scenario) if args.scenario else Scenario()
    c = scenario.constants
    depth = scenario.sea.water_depth_m if args.finite_depth else math.inf
    if not (math.isfinite(args.heading_step_deg) and 0.5 <= args.heading_step_deg <= 180.0):
        raise InputError(f"--heading-step-deg = {args.heading_step_deg:g}: must be within "
                         "[0.5, 180] degrees")
    omegas = bem.default_frequencies()
    if args.frequencies:
        lo, hi, n = args.frequencies
        if not (all(math.isfinite(v) for v in (lo, hi, n)) and 0 < lo <= hi <= 20.0
                and n == int(n) and 1 <= n <= 1000):
            raise InputError(f"--frequencies = {lo:g} {hi:g} {n:g}: MIN and MAX in rad/s with "
                             "0 < MIN <= MAX <= 20, N a whole number from 1 to 1000")
        omegas = np.linspace(lo, hi, int(n))
    data = vessel_data(scenario.vessel, c.rho_water, c.g, load_database=False)
    # beside the scenario by default (never inside the package): the file it names
    out = (Path(args.out) if args.out else Path(args.scenario).with_suffix(".hydro.nc")
           if args.scenario else Path(f"{scenario.vessel.hull}.hydro.nc"))
    headings = np.radians(np.arange(0.0, 360.0, args.heading_step_deg))
    body = bem.capytaine_body(data.mesh.vertices, data.mesh.faces, data.centre_of_gravity)
    memory = bem.solver_memory(body)
    what = (f"vessel.mesh_file = {scenario.vessel.mesh_file!r}" if scenario.vessel.hull == "mesh"
            else f"vessel.panel_size_m = {scenario.vessel.panel_size_m:g}")
    check_memory(memory, f"{what}: {body.mesh.nb_faces} wetted panels for the BEM solve",
                 "use larger panels")
    symmetry = type(body.mesh).__name__ == "ReflectionSymmetricMesh"
    estimate = bem.estimated_seconds(body, len(omegas), len(headings), math.isfinite(depth))
    print(f"Capytaine: {body.mesh.nb_faces} wetted panels (+{body.lid_mesh.nb_faces} lid"
          f"{', solved on the mirror half' if symmetry else ''}), {len(omegas)} frequencies "
          "and infinity, "
          f"{len(headings)} headings, depth {depth:g} m; about {memory / 2**20:.0f} MiB and "
          f"{_duration(estimate)} (as on a 2-core machine)", flush=True)
    start = time.monotonic()
    # the frequencies and infinity, each a solve: the run's progress (a bar on a terminal,
    # lines in a log)
    bar = progress_bar(len(omegas) + 1, None, "solving", "frequencies", unit="frequency")
    try:
        ds = bem.solve(body, omegas, headings, depth, c.rho_water, c.g,
                       progress=lambda done, _total: bar.advance_to(done), kochin=True)
    finally:
        bar.close()
    ratio = scenario.vessel.roll_damping_ratio
    ds = bem.with_mean_drift(ds, bem.mean_drift(ds, data, ratio), ratio)
    bem.with_exact_hydrostatics(ds, data.hydrostatics.stiffness)
    attrs = {**_hull_build_inputs(data, scenario), "panel_size_m": scenario.vessel.panel_size_m,
             "conventions": bem.__doc__.split("Conventions")[1].strip()}
    bem.save(ds, out, attrs)
    print(f"written {out} in {time.monotonic() - start:.0f} s; use it with [vessel] database = "
          f"{str(out)!r}")
    return 0


def _duration(seconds: float) -> str:
    """A duration as people say it: s, min or h."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.0f} min" if seconds < 5400 else f"{seconds / 3600:.1f} h"


def _cmd_hull_loft(args: argparse.Namespace) -> int:
    from seamujoco.hydro.hull_file import TRIMESH_FORMATS
    from seamujoco.hydro.offsets import lofted_hull, read_offsets

    if not (math.isfinite(args.panel_size) and 0.05 <= args.panel_size <= 50.0):
        raise InputError(f"--panel-size = {args.panel_size:g}: must be within [0.05, 50] m")
    out = Path(args.out) if args.out else Path(args.offsets).with_suffix(".obj")
    if out.suffix.lower() not in TRIMESH_FORMATS:
        raise InputError(f"--out = {str(out)!r}: must end in one of {', '.join(TRIMESH_FORMATS)}")
    mesh = lofted_hull(read_offsets(Path(args.offsets)), args.panel_size)
    mesh.export(out)
    low, high = mesh.bounds
    print(f"written {out}: {len(mesh.faces)} faces, {high[0] - low[0]:.4g} x "
          f"{high[1] - low[1]:.4g} x {high[2] - low[2]:.4g} m, {mesh.volume:.6g} m^3 to the deck")
    return 0


def _cmd_hull_import(args: argparse.Namespace) -> int:
    from seamujoco.hydro import bem
    from seamujoco.hydro.vessel import vessel_data
    from seamujoco.hydro.wamit import wamit_dataset
    from seamujoco.scenario import Scenario, load_scenario

    scenario = load_scenario(args.scenario) if args.scenario else Scenario()
    c = scenario.constants
    if not (math.isfinite(args.length_scale) and 0 < args.length_scale <= 1e4):
        raise InputError(f"--length-scale = {args.length_scale}: must be within (0, 1e4] m "
                         "(WAMIT's ULEN)")
    data = vessel_data(scenario.vessel, c.rho_water, c.g, load_database=False)
    ds = wamit_dataset(args.prefix, args.length_scale, c.rho_water, c.g)
    attrs = {**_hull_build_inputs(data, scenario), "source": f"WAMIT {args.prefix}"}
    bem.save(ds, Path(args.out), attrs)
    print(f"written {args.out} ({ds.sizes['omega'] - 1} frequencies, "
          f"{ds.sizes['wave_direction']} headings)")
    return 0


def payload_report(scenario, folder: Path) -> dict:
    """``seamujoco payload info``'s numbers (SI; the payload's axes): mass, displaced volume,
    weight in water, centres of gravity and buoyancy, radii of gyration, the 6 x 6 added mass
    about the centre of gravity, the water open-bottom cylinders enclose once full, the parts,
    the natural heave period on the wire submerged (its axial stiffness EA / L, the payload's
    mass, heave added mass and enclosed water) and the pendulum period from the crane tip to
    the centre of gravity, and warnings."""
    import numpy as np

    from seamujoco.hydro import parts as payload_parts

    c = scenario.constants
    pieces = payload_parts.parts_of(scenario.payload, folder)
    props = payload_parts.mass_properties(scenario.payload, pieces, c.rho_water, c.g)
    method = scenario.payload.added_mass_method
    if method == "capytaine":
        added = payload_parts.added_mass_by_bem(pieces, props, c.rho_water)
        sources = ["Capytaine, the assembled parts in unbounded fluid"] * len(pieces)
    else:
        added, sources = payload_parts.added_mass_by_parts(pieces, props, c.rho_water)
    # the water an open-bottom cylinder holds once full to its roof: it moves with it
    enclosed = sum(c.rho_water * math.pi * (p.size[0] / 2 - p.wall_thickness) ** 2
                   * (p.size[2] - p.wall_thickness) for p in pieces
                   if p.shape == "cylinder" and p.ends == "open_bottom")
    stiffness = scenario.cable.ea_N / scenario.cable.length_m
    heave = 2 * math.pi * math.sqrt((props.mass + added[2, 2] + enclosed) / stiffness)
    tops = np.array([p.centre + p.rotation @ (p.size / 2 * s) for p in pieces
                     for s in ((1, 1, 1), (-1, -1, 1), (1, -1, 1), (-1, 1, 1))])
    top = float(tops[:, 2].max()) if scenario.payload.pad_eyes is None else max(
        v[2] for v in scenario.payload.pad_eyes.values())
    hang = scenario.cable.length_m + scenario.slings.length_m + top - props.centre_of_gravity[2]
    warnings = payload_parts.payload_warnings(props, c.rho_water)
    rows = []
    for part, volume, centroid, source in zip(pieces, props.part_volumes,
                                              props.part_centroids, sources, strict=True):
        rows.append({"field": part.field, "shape": part.shape,
                     "position_m": part.centre.tolist(), "size_m": part.size.tolist(),
                     "ends": part.ends if part.shape == "cylinder" else None,
                     "volume_m3": float(volume), "centroid_m": centroid.tolist(),
                     "added_mass_source": source})
    return {"mass_kg": props.mass, "volume_m3": props.volume,
            "weight_in_water_N": props.weight_in_water,
            "centre_of_gravity_m": props.centre_of_gravity.tolist(),
            "centre_of_buoyancy_m": props.centre_of_buoyancy.tolist(),
            "radii_of_gyration_m": props.radii_of_gyration.tolist(),
            "added_mass_method": method, "added_mass_kg": added.tolist(),
            "enclosed_water_kg": enclosed, "parts": rows,
            "natural_heave_period_s": heave,
            "pendulum_period_s": 2 * math.pi * math.sqrt(hang / c.g),
            "warnings": warnings}


def _cmd_payload_info(args: argparse.Namespace) -> int:
    import numpy as np

    from seamujoco.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    if args.plot:
        _png_path(args.plot)
    folder = Path(args.scenario).parent
    report = payload_report(scenario, folder)
    if args.plot:
        from seamujoco.hydro.parts import part_mesh, parts_of
        from seamujoco.plots import plot_payload

        pieces = parts_of(scenario.payload, folder)
        plot_payload([part_mesh(p, float(np.max(p.size)) / 8) for p in pieces], report,
                     Path(args.plot), scenario.title)
    if args.json:
        print(json.dumps(report, indent=1))
        return 0
    mass, volume = report["mass_kg"], report["volume_m3"]
    print(f"Payload: {mass / 1e3:.4g} t, {len(report['parts'])} part"
          f"{'s' if len(report['parts']) > 1 else ''}, displaces {volume:.4g} m^3 flooded; "
          f"weight in water {report['weight_in_water_N'] / 1e3:.4g} kN")

    def point(values):
        return "(" + ", ".join(f"{v:.3g}" for v in values) + ") m"

    print(f"  centre of gravity {point(report['centre_of_gravity_m'])}, of buoyancy "
          f"{point(report['centre_of_buoyancy_m'])}, radii of gyration "
          f"{point(report['radii_of_gyration_m'])} (payload axes)")
    print(f"  {'part':<18} {'shape':<21} {'position m':<22} {'size m':<22} {'volume m3':>10}  "
          "added mass from")
    for row in report["parts"]:
        shape = row["shape"] + ("" if row["ends"] in (None, "closed") else f" {row['ends']}")
        print(f"  {row['field']:<18} {shape:<21} {point(row['position_m'])[:-2]:<22} "
              f"{point(row['size_m'])[:-2]:<22} {row['volume_m3']:>10.4g}  "
              f"{row['added_mass_source']}")
    added = np.array(report["added_mass_kg"])
    print(f"  added mass ({report['added_mass_method']}), about the centre of gravity, "
          "kg | kg m | kg m^2:")
    for line in added:
        print("    " + " ".join(f"{v:11.4g}" for v in line))
    if report["enclosed_water_kg"] > 0.0:
        print(f"  water enclosed once full to the roof {report['enclosed_water_kg'] / 1e3:.4g} t "
              "(moves with the payload)")
    print(f"  natural heave on the wire {report['natural_heave_period_s']:.3g} s, pendulum "
          f"{report['pendulum_period_s']:.3g} s")
    for warning in report["warnings"]:
        print(f"warning: {warning}")
    return 0


def _cmd_hull_info(args: argparse.Namespace) -> int:
    import numpy as np

    from seamujoco import Environment
    from seamujoco.environment.waves import peak_period_of_components
    from seamujoco.hydro import rao
    from seamujoco.hydro.radiation import RadiationModel
    from seamujoco.hydro.vessel import vessel_data
    from seamujoco.scenario import Scenario, load_scenario

    scenario = load_scenario(args.scenario) if args.scenario else Scenario()
    if not (math.isfinite(args.dt) and 1e-5 <= args.dt <= 0.05):
        raise InputError(f"--dt = {args.dt}: must be within [1e-05, 0.05] s (the physics "
                         "step the radiation fit is discretised at)")
    if args.plot:
        _png_path(args.plot)
    c = scenario.constants
    base = Path(args.scenario).parent if args.scenario else None
    v = vessel_data(scenario.vessel, c.rho_water, c.g, scenario.sea.water_depth_m,
                    base_dir=base)
    g, hs = v.geometry, v.hydrostatics
    print(f"Vessel: {scenario.vessel.hull} hull {g.length} x {g.beam} x {g.depth} m, "
          f"{v.mass / 1000:.1f} t, draft {g.draft:.3f} m")
    print(f"  centre of gravity {np.round(v.centre_of_gravity, 3).tolist()} m, radii of gyration "
          f"{np.round(np.sqrt(v.inertia / v.mass), 2).tolist()} m")
    print(f"  displaced volume {hs.volume:.2f} m^3, centre of buoyancy "
          f"{np.round(hs.centre_of_buoyancy, 3).tolist()} m")
    print(f"  waterplane area {hs.waterplane_area:.2f} m^2, GM_T {hs.gm_t:.3f} m, "
          f"GM_L {hs.gm_l:.2f} m, wetted area {hs.wetted_area:.1f} m^2")
    names = ("heave", "roll", "pitch")
    periods = ", ".join(f"{n} {rao.natural_period(v, d):.2f} s" for n, d in zip(names, (2, 3, 4),
                                                                                strict=True))
    print(f"  natural periods (2 pi sqrt((M + A(w_n)) / C)): {periods}")
    db = v.database
    print(f"  database: {len(db.omega)} frequencies {db.omega[0]:.2f}-{db.omega[-1]:.2f} rad/s, "
          f"{len(db.heading)} headings, A_inf heave {db.added_mass_inf[2, 2] / v.mass:.2f} x mass")
    rad = RadiationModel.from_database(db, args.dt, scenario.vessel.radiation_order)
    print(f"  radiation state-space model: {rad.states} states; fit error over the energetic band:")
    for line in rad.report():
        print(f"    {line}")
    if db.drift is None:
        print("  mean wave drift: not in the database (`seamujoco hull build` computes it)")
        if args.plot:
            raise InputError(f"--plot = {args.plot!r}: the database has no mean drift to draw")
    else:
        env = Environment.realise(scenario)
        waves = env.waves
        if len(waves):
            heading = scenario.vessel.initial_heading_rad
            drift = (waves.amplitude ** 2) @ db.drift_coefficients(waves.omega,
                                                                   waves.direction - heading)
            print(f"  mean wave drift in this sea (realised Hs {waves.hs:.2f} m, Tp "
                  f"{peak_period_of_components(waves):.2f} s, at the initial heading; vessel "
                  f"axes): surge {drift[0] / 1e3:.2f} kN, sway {drift[1] / 1e3:.2f} kN, yaw "
                  f"{drift[2] / 1e3:.2f} kN m")
        else:
            print("  mean wave drift: none in a calm sea (the database holds its coefficients)")
        if args.plot:
            from seamujoco.plots import plot_drift

            plot_drift(db, Path(args.plot), scenario.title, g.length,
                       waves.omega if len(waves) else None)
            print(f"\n  drift plot written to {args.plot}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from seamujoco.runs.runner import run
    from seamujoco.scenario import load_scenario
    from seamujoco.scenario.load import require_runnable

    if args.show_scenario:
        from seamujoco.scenario.load import effective_scenario_lines

        print("\n".join(effective_scenario_lines(args.scenario)))
        return 0
    if not args.out:
        raise InputError("--out: required to run (the output folder)")
    scenario = load_scenario(args.scenario)
    require_runnable(scenario, Path(args.scenario).name)
    result = run(scenario, Path(args.out), force=args.force, plots=not args.no_plots)
    if args.render and result.status in ("completed", "interrupted"):
        import subprocess

        # in its own process: the GL back end is chosen when mujoco is first imported
        video = args.render_out or str(Path(args.out) / "render.mp4")
        command = [sys.executable, "-m", "seamujoco", "render", args.out, "--out", video,
                   "--width", str(args.width), "--height", str(args.height), "--fps",
                   str(args.fps), "--camera", args.camera, "--speedup", str(args.speedup),
                   "--workers", str(args.workers)]
        code = subprocess.call(command)
        if code:
            return code
    s = result.summary
    stats = s["statistics"]
    print(f"{result.status}: {s['simulated_s']:.1f} s simulated in {s['cpu_s']:.1f} CPU s "
          f"-> {result.out_dir}")
    if stats["max_wire_tension_N"] is not None and result.status != "unstable":
        print(f"  wire tension {stats['min_wire_tension_N'] / 1e3:.1f} to "
              f"{stats['max_wire_tension_N'] / 1e3:.1f} kN (DAF "
              f"{stats['dynamic_amplification_factor']:.2f}), slack events "
              f"{stats['slack_events']}, max slamming {stats['max_slamming_force_N'] / 1e3:.1f} kN")
        print(f"  statistics from t = {stats['statistics_from_s']:.1f} s "
              f"({stats['statistics_from']})")
    loss = stats.get("thrust_loss")
    if loss:
        print(f"  thrust lost to the jets and the surface (level 4): mean "
              f"{100 * loss['mean']:.1f} %, worst {100 * loss['worst']:.1f} % "
              f"({loss['worst_thruster']})")
    ahc = s.get("heave_compensation") or {}
    if ahc.get("saturated_s", 0.0) > 0:
        print(f"  heave compensation held back by the winch's speed or acceleration limit for "
              f"{ahc['saturated_s']:.1f} s ({100 * ahc['saturated_fraction']:.0f} % of the run)")
    if ahc.get("end_stop_s", 0.0) > 0:
        print(f"  the passive heave compensator was on an end stop for {ahc['end_stop_s']:.1f} s")
    if s["failure"]:
        print(f"  {_failure_line(result.status, s['failure'])}", file=sys.stderr)
    return result.exit_code


def _failure_line(status: str, failure: dict) -> str:
    """A run's failure in one line: when, what, where."""
    f = dict(failure)
    if "signal" in f:
        return (f"interrupted by {f['signal']} at t = {f.get('time_s', 0.0):.3f} s simulated: "
                "what was computed up to then is written")
    when = f" at t = {f.pop('time_s'):.3f} s" if "time_s" in f else ""
    reason = f.pop("reason", f.pop("signal", ""))
    remedy = f.pop("remedy", None)
    rest = ", ".join(f"{k} {v}" for k, v in f.items())
    line = f"{status}{when}: {reason}{' (' + rest + ')' if rest else ''}"
    return f"{line}; {remedy}" if remedy else line


def _render_options(args: argparse.Namespace):
    from seamujoco.render import RenderOptions

    return RenderOptions(width=args.width, height=args.height, fps=args.fps, start=args.start,
                         end=args.end, camera=args.camera, speedup=args.speedup,
                         workers=args.workers)


def _cmd_render(args: argparse.Namespace) -> int:
    from seamujoco.render import gl_backend

    gl_backend()  # before mujoco is imported in this process
    from seamujoco.render import render

    done = render(Path(args.run_dir), Path(args.out), _render_options(args))
    if Path(args.out).suffix.lower() == ".png":
        print(f"the frame at t = {done['time_s']:g} s in {done['seconds']:.1f} s -> {args.out}")
    else:
        print(f"{done['frames']} frames in {done['seconds']:.1f} s ({done['fps_drawn']:.1f} "
              f"frames/s) -> {args.out}")
    return 0


def _add_render_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--width", type=int, default=640,
                   help="frame width, pixels (a multiple of 16, at most 4096)")
    p.add_argument("--height", type=int, default=480,
                   help="frame height, pixels (a multiple of 16, at most 4096)")
    p.add_argument("--fps", type=float, default=30.0,
                   help="frames per second of the video (1 to 240)")
    p.add_argument("--start", type=float, help="first simulated second, s (default: the start)")
    p.add_argument("--end", type=float, help="last simulated second, s (default: the end)")
    p.add_argument("--camera", default="overview", help="overview, follow or underwater")
    p.add_argument("--speedup", type=float, default=1.0,
                   help="simulated seconds per video second")
    p.add_argument("--workers", type=_workers, default=2, help="processes drawing frames")


def _cmd_study(args: argparse.Namespace) -> int:
    from seamujoco.study.runner import run_study

    done = run_study(Path(args.study), Path(args.out), workers=args.workers,
                     dask_address=args.dask)
    print(f"{done['cases']} cases ({done['ran']} run, {done['skipped']} already done) in "
          f"{done['seconds']:.1f} s -> {args.out}")
    return 0


def _cmd_fmu(args: argparse.Namespace) -> int:
    from seamujoco.cosim import build
    from seamujoco.scenario import load_scenario

    scenario = load_scenario(args.scenario)
    if args.fmu_command == "system":
        path = build.system(scenario, Path(args.out), ssp=args.ssp)
        print(f"environment.fmu, vessel.fmu, lift.fmu and {path.name}"
              f"{' and system.ssp (SSP 1.0)' if args.ssp else ''} -> {args.out}")
        return 0
    if args.fmu_command == "environment":
        path = build.environment_fmu(scenario, Path(args.out), points=args.points,
                                     components=args.components, fmi=args.fmi, jets=args.jets)
        if args.fmi == 3:
            print(f"written {path} (FMI 3.0, array ports)")
            return 0
    else:
        from seamujoco.environment import Environment

        count = (len(Environment.realise(scenario).waves) if args.components is None
                 else args.components)
        path = build.consumer_fmu(args.fmu_command, scenario, Path(args.out), count)
    print(f"written {path} (and its OspModelDescription.xml)")
    return 0


def _cmd_cosim(args: argparse.Namespace) -> int:
    from seamujoco.cosim.run import run_structure

    s = run_structure(Path(args.system), Path(args.out), step=args.step, duration=args.duration,
                      force=args.force)
    print(f"{s['status']}: {s['simulated_s']:.1f} s co-simulated at {s['communication_step_s']} s "
          f"steps in {s['cpu_s']:.1f} CPU s -> {args.out}")
    return _levels_and_verdict(s)


def _levels_and_verdict(s: dict) -> int:
    """A co-simulation's levels and failure (seamujoco cosim, cosim-check); its exit code."""
    models = ", ".join(f"{n} level {m['level']}" for n, m in s["models"].items()
                       if m["level"] is not None)
    print(f"  co-simulation level {s['cosimulation_level']['level']} "
          f"({s['cosimulation_level']['level_name']}): {models}")
    if s["failure"]:
        print(f"  {_failure_line(s['status'], s['failure'])}", file=sys.stderr)
    return 0 if s["status"] == "completed" else 1


def _cmd_cosim_check(args: argparse.Namespace) -> int:
    from seamujoco.cosim.check import check_results

    s = check_results(Path(args.system), Path(args.results))
    agree = "every model used" if s["status"] == "completed" else "not every model used"
    print(f"{s['status']}: {agree} the shared environment (simulator {s['environment']}, "
          f"port fingerprint {str(s['port_fingerprint'])[:16]}...) in {args.results}")
    return _levels_and_verdict(s)


def _workers(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"--workers = {text!r}: must be a whole number of "
                                         "processes, at least 1")
    return value


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--seed = {text!r}: must be an integer >= 0") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"--seed = {text!r}: must be an integer >= 0")
    return value


class _HelpFormatter(argparse.HelpFormatter):
    """Every option's help ends with its default, unless it says it itself."""

    def _get_help_string(self, action) -> str:
        text = action.help or ""
        if (action.option_strings and action.default not in (None, False, argparse.SUPPRESS)
                and "default" not in text):
            text += " (default: %(default)s)"
        return text


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # one line, exit code 2
        raise InputError(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="seamujoco", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sea = sub.add_parser("sea", help="print (or plot) the sea state a scenario realises")
    sea.add_argument("scenario", help="scenario file (TOML)")
    sea.add_argument("--json", action="store_true", help="print the realisation as JSON")
    sea.add_argument("--plot", metavar="FILE.png", help="draw spectrum and elevation")
    sea.add_argument("--seed", type=_seed, help="override the scenario's seed (an integer "
                     ">= 0)")
    sea.set_defaults(func=_cmd_sea)

    run = sub.add_parser("run", help="run a scenario: CSVs, summary.json and plots in --out")
    run.add_argument("scenario", help="scenario file (TOML)")
    run.add_argument("--out", help="output folder (required to run)")
    run.add_argument("--show-scenario", action="store_true",
                     help="print the effective scenario, each value with the file it came "
                     "from (or default), and run nothing")
    run.add_argument("--force", action="store_true", help="overwrite a folder holding "
                     "another run")
    run.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    run.add_argument("--render", action="store_true", help="render an MP4 at the end")
    run.add_argument("--render-out", help="the MP4 (default: OUT/render.mp4)")
    _add_render_options(run)
    run.set_defaults(func=_cmd_run)

    study = sub.add_parser("study", help="sweep sea states and operations: allowable Hs")
    study.add_argument("study", help="study file (TOML)")
    study.add_argument("--out", required=True, help="output folder (resumed if it exists)")
    study.add_argument("--workers", type=_workers, default=2, help="local worker processes "
                       "(at most one per case to run)")
    study.add_argument("--dask", metavar="ADDRESS", help="a Dask scheduler to run the cases on")
    study.set_defaults(func=_cmd_study)

    rend = sub.add_parser("render", help="render a recorded run to an MP4, or one frame to a "
                                         "PNG (off-screen)")
    rend.add_argument("run_dir", help="output folder of a run")
    rend.add_argument("--out", required=True,
                      help="MP4 file to write, or a PNG for the one frame at --start")
    _add_render_options(rend)
    rend.set_defaults(func=_cmd_render)

    fmu = sub.add_parser("fmu", help="FMI co-simulation FMUs of a scenario's models "
                         "(FMI 2.0; the environment also 3.0)")
    fmu_sub = fmu.add_subparsers(dest="fmu_command", required=True, parser_class=_Parser)
    for name, text in (("environment", "the shared environment (realisation inside)"),
                       ("vessel", "the vessel with its DP"),
                       ("lift", "the crane, winch, wire, slings and payload")):
        one = fmu_sub.add_parser(name, help=text)
        one.add_argument("scenario", help="scenario file (TOML)")
        one.add_argument("--out", required=True, help="the .fmu file to write")
        if name == "environment":
            one.add_argument("--points", type=int, default=1, help="query points (default 1)")
            one.add_argument("--jets", type=int, default=0,
                             help="level-4 jet slots: jet_<j>.* inputs a propulsor model "
                             "publishes its jet on, superimposed on the current sent (default 0)")
            one.add_argument("--fmi", type=int, choices=(2, 3), default=2,
                             help="FMI version: 2 (scalar ports, OSP variable groups; the "
                             "default) or 3 (array ports)")
        one.add_argument("--components", type=int, help="wave components on the ports "
                         "(default: all the scenario realises, the most energetic first)")
        one.set_defaults(func=_cmd_fmu)
    fsys = fmu_sub.add_parser("system", help="all FMUs and an OspSystemStructure.xml")
    fsys.add_argument("scenario", help="scenario file (TOML)")
    fsys.add_argument("--out", required=True, help="folder to write")
    fsys.add_argument("--ssp", action="store_true",
                      help="also write the system as SSP 1.0 (system.ssp)")
    fsys.set_defaults(func=_cmd_fmu)

    cosim = sub.add_parser("cosim", help="run an OSP system structure in OSP cosim")
    cosim.add_argument("system", help="folder with OspSystemStructure.xml and the FMUs")
    cosim.add_argument("--out", required=True, help="run folder: one CSV per FMU, summary.json")
    cosim.add_argument("--force", action="store_true", help="write into a folder holding "
                       "other files (only this run's CSVs and summary.json are replaced)")
    cosim.add_argument("--step", type=float, help="communication step, s (default: the "
                       "structure's, 0.01)")
    cosim.add_argument("--duration", type=float, help="simulated time, s (default: the "
                       "scenario's)")
    cosim.set_defaults(func=_cmd_cosim)

    check = sub.add_parser("cosim-check", help="the fingerprint verdict and levels of "
                           "seamujoco cosim on a run by another engine (its CSV results)")
    check.add_argument("system", help="folder with OspSystemStructure.xml and the FMUs")
    check.add_argument("results", help="the engine's CSV results: a file, or a folder with "
                       "one per model (OSP cosim's file observer); the string outputs "
                       "recorded")
    check.set_defaults(func=_cmd_cosim_check)

    payload = sub.add_parser("payload", help="the payload: its parts, mass and added mass")
    payload_sub = payload.add_subparsers(dest="payload_command", required=True,
                                         parser_class=_Parser)
    pinfo = payload_sub.add_parser("info", help="mass, volume, weight in water, centres, "
                                   "the parts, the 6 x 6 added mass, natural periods")
    pinfo.add_argument("scenario", help="scenario whose [payload] to describe")
    pinfo.add_argument("--json", action="store_true", help="print the numbers as JSON")
    pinfo.add_argument("--plot", metavar="FILE.png", help="draw the parts, side and plan")
    pinfo.set_defaults(func=_cmd_payload_info)
    hull = sub.add_parser("hull", help="the vessel's hydrodynamic database")
    hull_sub = hull.add_subparsers(dest="hull_command", required=True, parser_class=_Parser)
    build = hull_sub.add_parser("build", help="compute the BEM database with Capytaine")
    build.add_argument("scenario", nargs="?", help="scenario whose [vessel] to use (default: "
                       "the paper's barge)")
    build.add_argument("--out", help="NetCDF file (default: SCENARIO.hydro.nc beside the "
                       "scenario; without one <hull>.hydro.nc in the current folder)")
    build.add_argument("--frequencies", nargs=3, type=float, metavar=("MIN", "MAX", "N"),
                       help="omega range in rad/s and count (default 0.05 to 4 every 0.05)")
    build.add_argument("--heading-step-deg", type=float, default=15.0,
                       help="spacing of the wave headings, degrees")
    build.add_argument("--finite-depth", action="store_true",
                       help="use the scenario's water depth instead of deep water")
    build.set_defaults(func=_cmd_hull_build)
    loft = hull_sub.add_parser("loft", help="a closed hull mesh from an offset table "
                               "(seamujoco.hydro.offsets), for vessel.hull = \"mesh\"")
    loft.add_argument("offsets", help="TOML offset table")
    loft.add_argument("--out", help="mesh file (.obj, .stl, .ply, .off; default: the table's "
                      "name with .obj)")
    loft.add_argument("--panel-size", type=float, default=2.0, help="panel size, m")
    loft.set_defaults(func=_cmd_hull_loft)
    imp = hull_sub.add_parser("import-wamit", help="a database from WAMIT .1/.3 files")
    imp.add_argument("prefix", help="path of the WAMIT output without extension")
    imp.add_argument("scenario", nargs="?", help="scenario whose [vessel] the data belong to")
    imp.add_argument("--length-scale", type=float, required=True, help="WAMIT's ULEN, m")
    imp.add_argument("--out", required=True, help="NetCDF file to write")
    imp.set_defaults(func=_cmd_hull_import)
    info = hull_sub.add_parser("info", help="hydrostatics, natural periods, radiation fit")
    info.add_argument("scenario", nargs="?", help="scenario whose [vessel] to use")
    info.add_argument("--dt", type=float, default=0.01, help="physics time step for the fit, s")
    info.add_argument("--plot", metavar="FILE.png", help="draw the mean drift coefficients")
    info.set_defaults(func=_cmd_hull_info)
    return parser


MAX_MESSAGE = 400
"""The longest error line printed (a value echoed whole could be megabytes)."""


def one_line(text: str) -> str:
    """An error message as one line of at most MAX_MESSAGE characters."""
    text = " ".join(str(text).split())
    return text if len(text) <= MAX_MESSAGE else text[:MAX_MESSAGE - 3] + "..."


def _printable_streams() -> None:
    """Text the terminal's encoding cannot show (a non-ASCII title under LC_ALL=C) is
    escaped, never an error: the streams keep their encoding, with errors backslash-escaped."""
    for stream in (sys.stdout, sys.stderr):
        if hasattr(stream, "reconfigure") and (stream.encoding or "").lower() not in (
                "utf-8", "utf8"):
            stream.reconfigure(errors="backslashreplace")


def main(argv: list[str] | None = None) -> int:
    _printable_streams()
    previous = {}
    installed = signal.getsignal(signal.SIGINT)  # python -m seamujoco's, from its first line
    handler = installed if isinstance(installed, Interrupt) else Interrupt()
    try:
        if threading.current_thread() is threading.main_thread():
            # SIGTERM ends a command as Ctrl-C does ("interrupted", exit 130); a run and a
            # study install their own handlers to stop cleanly and write what they have
            previous = {sig: signal.signal(sig, handler)
                        for sig in (signal.SIGINT, signal.SIGTERM)}
        args = build_parser().parse_args(argv)
        if args.command in ("run", "study", "cosim"):
            # a step's linear algebra is far too small for threads: OpenBLAS's would only
            # spin beside it (2-3 % of a run's CPU time), and a study's workers are the
            # parallelism; set before numpy is first imported, inherited by the workers.
            # In a co-simulation OSP cosim's threads step the FMUs; with OpenBLAS's threads
            # started too, glibc found a thread-local block of an exited worker corrupted
            # when OpenBLAS joined its threads at the process's exit (abort, one run in
            # three of a small system; cause not found, results written before it)
            os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
        code = args.func(args)
        if handler.received:  # came while a module was imported, and was held till now
            raise KeyboardInterrupt
        return code
    except InputError as exc:
        print(f"seamujoco: error: {one_line(exc)}", file=sys.stderr)
        return InputError.exit_code
    except KeyboardInterrupt as exc:  # a study says what it kept
        print(f"seamujoco: interrupted{': ' + str(exc) if str(exc) else ''}", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into a reader that stopped (head, less)
        sys.stdout = open(os.devnull, "w")
        return 0
    except OSError as exc:
        if exc.errno not in _WRITE_FAULTS:
            return _defect(exc, handler)
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"seamujoco: error: {where}cannot be written ({exc.strerror}); what was there "
              "before is kept", file=sys.stderr)
        return InputError.exit_code
    except Exception as exc:  # a defect of ours: one line, the traceback on request
        return _defect(exc, handler)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


_WRITE_FAULTS = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS, errno.EACCES,
                 errno.EPERM)
"""A full disk, a quota, a file-size limit (ulimit -f), a read-only or forbidden folder: the
file system's, not ours."""


def _defect(exc: Exception, handler) -> int:
    """An exception nobody expected: one line, the traceback on request (exit 1)."""
    if handler.received:  # an interrupt broke an import ("initialization failed")
        print("seamujoco: interrupted", file=sys.stderr)
        return 130
    if os.environ.get("SEAMUJOCO_TRACEBACK"):
        raise exc
    print(f"seamujoco: internal error: {one_line(f'{type(exc).__name__}: {exc}')} "
          "(a defect: please report it; SEAMUJOCO_TRACEBACK=1 shows where)", file=sys.stderr)
    return 1
