"""The PNG plots of a run (positions, forces against time and depth, the vessel, the DP),
of a sea state and of a hull's mean drift, drawn with matplotlib off-screen (Agg) and saved
whole (seamujoco.io.files.replacing)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from seamujoco.io.files import replacing


def save_figure(fig, path: Path, dpi: int = 100) -> None:
    """A matplotlib figure as a PNG, written whole or not at all (``replacing``)."""
    with replacing(Path(path), ".tmp.png") as tmp:
        fig.savefig(tmp, dpi=dpi, format="png")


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


def _near(degrees: np.ndarray, reference: float) -> np.ndarray:
    """Angles (deg) on the branch within 180 deg of ``reference``: a heading about 180 deg
    drawn as one line, not jumping between +180 and -180."""
    return reference + (np.asarray(degrees, float) - reference + 180.0) % 360.0 - 180.0


def plot_run(folder: Path, tables, title: str, payload_height: float | None = None) -> None:
    """The run's plots, each titled with the scenario:

    - positions.png: the vessel's centre of gravity, the crane tip and the payload about
      their means (motions of a few decimetres stay readable beside a 9 m crane), and the
      payload's centre above the local surface with the band in which it is wet, and the
      winch's commanded and actual speed;
    - vessel.png: the vessel's six motions;
    - dp.png: measured, estimated and set north, east and heading, and the thrust commands;
    - forces_time.png: wire, sling and tugger tensions (slings that coincide drawn once and
      named together), the payload's buoyancy, wave, drag and added-mass forces and its
      contact force where it touched, and slamming and exit forces on their own scale with
      their events marked (paper Figs. 7, 8);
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
        values = v[key] if key != "heading_deg" else _near(v[key], v[key][0])
        ax.plot(v["time_s"], values, lw=0.9)
        ax.set_ylabel(label)
    _save_grid(plt, fig, axes, f"Vessel motions{suffix}", folder / "vessel.png")

    dp = tables.get("dp")
    if dp and len(dp.get("time_s", ())):
        fig, axes = plt.subplots(3, 2, figsize=(12, 8), sharex=True, constrained_layout=True)
        for ax, (name, unit) in zip(axes[:, 0], (("north", "m"), ("east", "m"),
                                                 ("heading", "deg")), strict=True):
            for kind, style in (("measured", "-"), ("estimated", "--"), ("set", ":")):
                values = dp[f"{name}_{kind}_{unit}"]
                if name == "heading":
                    values = _near(values, dp["heading_set_deg"][0])
                ax.plot(dp["time_s"], values, style, lw=0.9, label=kind)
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
    slings = [p[name] for name in p if name.startswith("sling_") and name.endswith("_tension_N")]
    for group in _coinciding(slings):
        names = " and ".join(str(i + 1) for i in group)
        label = f"slings {names} (coincide)" if len(group) > 1 else f"sling {names}"
        axes[0].plot(t, slings[group[0]] / 1e3, lw=0.7, label=label)
    for name in p:  # the tugger lines, dashed
        if name.startswith("tugger_") and name.endswith("_tension_N"):
            axes[0].plot(t, p[name] / 1e3, lw=0.8, ls="--",
                         label=f"tugger {name[len('tugger_'):-len('_tension_N')]}")
    axes[0].set_ylabel("tension [kN]")
    magnitude = {name: np.sqrt(sum(p[f"{name}_force_{a}_N"] ** 2 for a in "xyz"))
                 for name in ("wave", "drag", "added_mass")}
    axes[1].plot(t, p["buoyancy_N"] / 1e3, label="buoyancy")
    axes[1].plot(t, magnitude["wave"] / 1e3, lw=0.8, label="|wave force|")
    axes[1].plot(t, magnitude["drag"] / 1e3, lw=0.8, label="|drag force|")
    axes[1].plot(t, magnitude["added_mass"] / 1e3, lw=0.8, label="|added-mass force|")
    if "contact_force_N" in p and np.any(p["contact_force_N"] > 0):  # deck, hull or seabed
        axes[1].plot(t, p["contact_force_N"] / 1e3, lw=0.8, color="tab:brown",
                     label="contact (deck, hull, seabed)")
    axes[1].set_ylabel("force on the payload [kN]")
    axes[2].plot(t, p["slamming_force_N"] / 1e3, color="tab:red", label="slamming")
    axes[2].plot(t, p["exit_force_N"] / 1e3, color="tab:purple", label="exit")
    events = t[(p["slamming_force_N"] > 0) & (np.r_[0.0, p["slamming_force_N"][:-1]] <= 0)]
    for k, when in enumerate(events):
        for ax in axes:
            ax.axvline(when, color="tab:red", lw=0.6, alpha=0.5,
                       label="slamming starts" if k == 0 and ax is axes[2] else None)
    axes[2].set_ylabel("splash-zone force [kN]")
    for ax in axes:  # where they hide least: a payload resting on the seabed is up right
        ax.legend(loc="best", fontsize=8)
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


def plot_payload(meshes, report: dict, path: Path, title: str) -> None:
    """The payload's parts (trimesh meshes in the payload's axes) from the side (x, z) and
    from above (x, y), each the outline of its projection, with the centres of gravity and
    buoyancy."""
    from scipy.spatial import ConvexHull

    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 5), constrained_layout=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (i, j, name) in zip(axes, ((0, 2, "side: x, z"), (0, 1, "plan: x, y")),
                                strict=True):
        for k, mesh in enumerate(meshes):
            points = np.asarray(mesh.vertices)[:, [i, j]]
            try:
                hull = points[ConvexHull(points).vertices]
            except Exception:  # a flat projection (a plate seen edge-on): its extent
                hull = points[[points[:, 0].argmin(), points[:, 0].argmax()]]
            ax.fill(hull[:, 0], hull[:, 1], alpha=0.35, color=colours[k % len(colours)],
                    label=report["parts"][k]["field"] if i == 0 and j == 2 else None)
            ax.plot(*np.vstack([hull, hull[:1]]).T, color=colours[k % len(colours)], lw=1)
        cog, cob = report["centre_of_gravity_m"], report["centre_of_buoyancy_m"]
        ax.plot(cog[i], cog[j], "k+", ms=12, mew=2, label="centre of gravity")
        ax.plot(cob[i], cob[j], "bx", ms=10, mew=2, label="centre of buoyancy")
        ax.set_aspect("equal")
        ax.set_title(name)
        ax.set_xlabel(f"{'xyz'[i]}, m")
        ax.set_ylabel(f"{'xyz'[j]}, m")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    fig.suptitle(f"{title}: {report['mass_kg'] / 1e3:.4g} t, weight in water "
                 f"{report['weight_in_water_N'] / 1e3:.4g} kN")
    save_figure(fig, path)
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


def plot_jets(path: Path, view: dict, dp: dict, title: str) -> None:
    """Level 4 (issue 33): a plan view of the thrusters' jets at the run's last control
    instant (their axes, and the speed the jets add at the thrusters' mean depth, the hull's
    waterline box and the payload) beside each thruster's thrust kept (inflow x submerged
    fraction) over the run. ``view``: time_s, sources (J, SOURCE_WIDTH), names, outline (4, 2)
    m, payload_xy (2,) m or None, current (3,) m/s at that depth; dp: the dp table."""
    from seamujoco.environment.jets import sources_velocity

    plt = _pyplot()
    sources, names = np.asarray(view["sources"], float), view["names"]
    depth = float(sources[:, 2].mean())
    outline = np.asarray(view["outline"], float)
    reach = [outline]
    for row in sources:  # a jet's first 15 diameters in the view
        reach.append([row[:2], row[:2] + 15.0 * row[6] * row[3:5]])
    if view.get("payload_xy") is not None:
        reach.append([view["payload_xy"]])
    reach = np.vstack(reach)
    lo, hi = reach.min(axis=0) - 8.0, reach.max(axis=0) + 8.0
    x, y = np.linspace(lo[0], hi[0], 320), np.linspace(lo[1], hi[1], 320)
    gx, gy = np.meshgrid(x, y)
    added = sources_velocity(sources, np.column_stack([gx.ravel(), gy.ravel(),
                                                       np.full(gx.size, depth)]))
    speed = np.hypot(added[:, 0], added[:, 1]).reshape(gx.shape)

    fig, (ax, ax_t) = plt.subplots(1, 2, figsize=(14, 6.2), constrained_layout=True,
                                   gridspec_kw={"width_ratios": [1.25, 1.0]})
    mesh = ax.pcolormesh(x, y, speed, cmap="viridis", shading="auto")
    fig.colorbar(mesh, ax=ax, label=f"speed the jets add at z = {depth:.2f} m [m/s]")
    ring = np.vstack([outline, outline[:1]])
    ax.plot(ring[:, 0], ring[:, 1], "w-", lw=1.5, label="hull (waterline box)")
    kept = {n: dp[f"{n}_inflow_kept_fraction"] * dp[f"{n}_disc_submerged_fraction"]
            for n in names} if f"{names[0]}_inflow_kept_fraction" in dp else {}
    legend = []
    for i, (name, row, thrust) in enumerate(zip(names, sources, view["delivered_N"],
                                                strict=True)):
        ax.plot(row[0], row[1], "o", color="white", mec="black", ms=7)
        if row[7] > 0.0:
            ax.annotate("", xy=row[:2] + 6.0 * row[6] * row[3:5], xytext=row[:2],
                        arrowprops={"arrowstyle": "->", "color": "white", "lw": 1.5})
        # each disc numbered, its name and thrust in the list (neighbours' labels collide)
        ax.annotate(str(i + 1), row[:2], xytext=(-12, 4), textcoords="offset points",
                    color="white", fontsize=8, fontweight="bold")
        share = f", keeps {100 * kept[name][-1]:.0f} %" if name in kept else ""
        legend.append(f"{i + 1} {name}: {thrust / 1e3:.1f} kN{share}")
    ax.text(0.01, 0.99, "\n".join(legend), transform=ax.transAxes, va="top", ha="left",
            fontsize=8, color="white", bbox={"facecolor": "0.2", "alpha": 0.7, "lw": 0})
    if view.get("payload_xy") is not None:
        ax.plot(*view["payload_xy"], "s", color="tab:red", ms=8, label="payload")
    current = np.asarray(view["current"], float)
    if np.hypot(current[0], current[1]) > 0.0:
        corner = lo + 0.08 * (hi - lo)
        scale = 0.12 * float(np.max(hi - lo)) / np.hypot(current[0], current[1])
        ax.annotate("", xy=corner + scale * current[:2], xytext=corner,
                    arrowprops={"arrowstyle": "->", "color": "orange", "lw": 2})
        ax.annotate(f"current {np.hypot(current[0], current[1]):.2f} m/s", corner,
                    xytext=(0, -14), textcoords="offset points", color="orange", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (world)")
    ax.set_ylabel("y [m] (world)")
    ax.set_title(f"Jets at t = {view['time_s']:.1f} s (arrows: 6 diameters along each jet; "
                 "the thrust each delivers)", fontsize=10)
    ax.legend(loc="upper right", fontsize=8, facecolor="0.35", labelcolor="white")
    t = dp.get("time_s", np.zeros(0))
    for name, share in kept.items():
        ax_t.plot(t, 100.0 * share, lw=1.0, label=name)
    ax_t.set_xlabel("time [s]")
    ax_t.set_ylabel("thrust kept: inflow x submerged fraction [%]")
    ax_t.set_title("Each thruster's thrust kept (level 4)", fontsize=10)
    ax_t.grid(alpha=0.3)
    if kept:
        ax_t.legend(fontsize=8)
    fig.suptitle(title)
    save_figure(fig, path, 100)
    plt.close(fig)
