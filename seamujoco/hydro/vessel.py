"""The vessel's data assembled from its specification: geometry, mesh, mass properties,
hydrostatics and the hydrodynamic database."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from scipy import optimize

from seamujoco.errors import InputError
from seamujoco.hydro.bem import HydroDatabase
from seamujoco.hydro.hull import HullGeometry, box_draft, hull_mesh
from seamujoco.hydro.hull_file import floated_hull, mesh_fingerprint, read_hull_mesh
from seamujoco.hydro.hydrostatics import Hydrostatics, hydrostatics
from seamujoco.scenario.schema import DEFAULT_THRUSTERS

#: Ship-shaped defaults: bilge radius, rake fraction and rake height (m, -, m).
SHIP_DEFAULTS = (1.2, 0.15, 1.2)


def assets_dir() -> Path:
    """The repository's assets/ folder (or $SEAMUJOCO_ASSETS)."""
    env = os.environ.get("SEAMUJOCO_ASSETS")
    return Path(env) if env else Path(__file__).resolve().parents[2] / "assets"


SHIPPED_DATABASES = {"box": "box_barge.nc"}
"""The databases shipped in assets/hydro, by hull: the paper's barge only."""


def default_database_path(hull: str) -> Path | None:
    """The shipped database of a hull, None where none is shipped."""
    name = SHIPPED_DATABASES.get(hull)
    return assets_dir() / "hydro" / name if name else None


@dataclass(frozen=True, eq=False)
class VesselData:
    """Everything the hull model needs, in SI units and the vessel body frame.

    mass (kg), centre_of_gravity (3,) m, inertia (3,) kg m^2 about the centre of gravity
    (principal axes along the body axes), geometry, mesh (closed trimesh), hydrostatics,
    database (None when not loaded), settings (the VesselSettings it came from).
    """

    settings: object
    geometry: HullGeometry
    mesh: trimesh.Trimesh
    mass: float
    centre_of_gravity: np.ndarray
    inertia: np.ndarray
    hydrostatics: Hydrostatics
    database: HydroDatabase | None

    @property
    def radii_of_gyration(self) -> np.ndarray:
        """(3,) m, about the centre of gravity: sqrt(inertia / mass)."""
        return np.sqrt(self.inertia / self.mass)

    def geometry_attrs(self) -> dict:
        g = self.geometry
        attrs = {"hull": self.settings.hull, "length_m": g.length, "beam_m": g.beam,
                 "depth_m": g.depth, "draft_m": g.draft, "bilge_radius_m": g.bilge_radius,
                 "bow_rake_fraction": g.bow_rake_fraction,
                 "bow_rake_height_m": g.bow_rake_height}
        if self.settings.hull == "mesh":
            attrs["mesh_sha256"] = mesh_fingerprint(self.mesh)
        return attrs


def _geometry(spec, rho: float) -> HullGeometry:
    L, B, D = spec.length_m, spec.beam_m, spec.depth_m
    if spec.hull == "box":
        draft = box_draft(spec.mass_kg, L, B, rho)
        if draft >= D:
            raise InputError(f"vessel.mass_kg = {spec.mass_kg:g}: a box of {L} x {B} m sinks "
                             f"deeper than its depth {D} m (draft {draft:.2f} m)")
        return HullGeometry(L, B, D, draft)
    r, frac, rake = (v if v is not None else d for v, d in zip(
        (spec.bilge_radius_m, spec.bow_rake_fraction, spec.bow_rake_height_m), SHIP_DEFAULTS,
        strict=True))
    target = spec.mass_kg / rho

    def excess(draft: float) -> float:
        geom = HullGeometry(L, B, D, draft, r, frac, rake)
        mesh = hull_mesh(geom, spec.panel_size_m)
        return hydrostatics(mesh, spec.mass_kg, np.zeros(3), rho).volume - target

    lo, hi = 0.05 * D, 0.98 * D
    if excess(hi) < 0:
        raise InputError(f"vessel.mass_kg = {spec.mass_kg:g}: the ship-shaped hull sinks "
                         f"deeper than its depth {D} m")
    draft = optimize.brentq(excess, lo, hi, xtol=1e-6)
    return HullGeometry(L, B, D, draft, r, frac, rake)


def _mesh_hull(spec, rho: float) -> tuple[HullGeometry, trimesh.Trimesh]:
    """A mesh hull floated at its draft, and its main dimensions from the mesh's bounds."""
    mesh = read_hull_mesh(Path(spec.mesh_file))
    if len(mesh.faces) > MAX_PANELS:
        raise InputError(f"vessel.mesh_file = {spec.mesh_file!r}: {len(mesh.faces)} faces, more "
                         f"than {MAX_PANELS}; coarsen the mesh")
    mesh, draft = floated_hull(mesh, spec.mass_kg, rho)
    size = mesh.bounds[1] - mesh.bounds[0]
    if not (size[0] > size[1] and size[0] > size[2]):
        raise InputError(f"vessel.mesh_file = {spec.mesh_file!r}: {size[0]:.3g} m long, "
                         f"{size[1]:.3g} m wide and {size[2]:.3g} m deep; its length must be "
                         "along x and exceed its beam and depth")
    return HullGeometry(*(float(v) for v in size), draft), mesh


PAPER_BARGE = (36.25, 9.6, 2.7, 574_000.0)
"""Length, beam, depth (m) and mass (kg) of the paper's barge, which the default thrusters
are drawn for."""


def _sized_defaults(spec, geom: HullGeometry) -> dict:
    """Settings the vessel takes from its own dimensions: a mesh hull's length, beam and depth;
    on a hull of other length, beam or depth than the paper's barge, the default thrusters
    moved in proportion to its length and beam, their thrust and its rate in proportion to
    the displacement to the power 2/3. (The radii of gyration's default is in proportion to
    the hull already; the named points are the user's.)"""
    update = {"length_m": geom.length, "beam_m": geom.beam, "depth_m": geom.depth}
    L0, B0, D0, m0 = PAPER_BARGE  # a mesh of the barge in single precision (STL) is it
    if np.allclose((geom.length, geom.beam, geom.depth), (L0, B0, D0), rtol=1e-6, atol=0.0):
        return update
    sx, sy = geom.length / L0, geom.beam / B0
    force = (spec.mass_kg / m0) ** (2.0 / 3.0)
    if spec.thrusters == DEFAULT_THRUSTERS:  # (a run's scenario.json writes them back)
        update["thrusters"] = [t.model_copy(update={
            "x_m": t.x_m * sx, "y_m": t.y_m * sy, "max_thrust_N": t.max_thrust_N * force,
            "rate_N_s": t.rate_N_s * force}) for t in spec.thrusters]
    return update


MAX_PANELS = 20000
"""The most panels a hull mesh may have (the shipped barge has about 1000 at 1 m)."""


def _check_extent(spec, mesh_hull: bool = False, points: bool = True) -> None:
    """Points of the vessel frame lie on or in the hull: within its length and beam, between
    the keel and a hull length above the waterline (a 10 km offset is a typing error, not a
    vessel); the radii of gyration within the hull's length; a mesh of bounded size (only
    that where not ``points``: before the defaults that follow the hull are known)."""
    L, B, D = spec.length_m, spec.beam_m, spec.depth_m
    panels = 2.0 * (L * B + L * D + B * D) / spec.panel_size_m**2
    if not mesh_hull and (panels > MAX_PANELS or spec.panel_size_m > min(B, D) / 2):
        raise InputError(f"vessel.panel_size_m = {spec.panel_size_m:g}: must be at most half "
                         f"the smaller of beam and depth ({min(B, D) / 2:g} m) and give at "
                         f"most {MAX_PANELS} panels (this gives {panels:.0f})")
    if not points:
        return
    low, high = np.array([-L / 2, -B / 2, -D]), np.array([L / 2, B / 2, L])

    def check(key: str, point) -> None:
        if point is not None and not np.all((low <= point) & (point <= high)):
            raise InputError(f"{key} = {list(map(float, point))}: must lie on the hull: x within "
                             f"±{L / 2:g} m, y within ±{B / 2:g} m, z from -{D:g} to {L:g} m")

    check("vessel.centre_of_gravity_m", spec.centre_of_gravity_m)
    for name, point in spec.named_points.items():
        check(f"vessel.named_points.{name}", point)
    for i, t in enumerate(spec.thrusters):
        check(f"vessel.thrusters.{i}", [t.x_m, t.y_m, -D if t.z_m is None else t.z_m])
    if spec.radii_of_gyration_m is not None and max(spec.radii_of_gyration_m) > L:
        raise InputError(f"vessel.radii_of_gyration_m = {list(spec.radii_of_gyration_m)}: "
                         f"each must be at most the hull's length {L:g} m")


def vessel_data(spec, rho: float = 1025.0, g: float = 9.81, water_depth: float = math.inf,
                load_database: bool = True, base_dir: Path | None = None) -> VesselData:
    """Assemble the vessel of a :class:`~seamujoco.scenario.schema.VesselSettings`; its
    ``settings`` are the spec with what the hull's dimensions decide filled in
    (``_sized_defaults``)."""
    if spec.hull == "mesh":
        geom, mesh = _mesh_hull(spec, rho)
        spec = spec.model_copy(update=_sized_defaults(spec, geom))
        _check_extent(spec, mesh_hull=True)
    else:
        _check_extent(spec, points=False)
        geom = _geometry(spec, rho)
        spec = spec.model_copy(update=_sized_defaults(spec, geom))
        _check_extent(spec)
        mesh = hull_mesh(geom, spec.panel_size_m)
    hs0 = hydrostatics(mesh, spec.mass_kg, np.zeros(3), rho, g)
    cog = (np.array(spec.centre_of_gravity_m, float) if spec.centre_of_gravity_m is not None
           else np.array([hs0.centre_of_buoyancy[0], 0.0, 0.0]))
    radii = (np.array(spec.radii_of_gyration_m, float) if spec.radii_of_gyration_m is not None
             else np.array([0.35 * spec.beam_m, 0.25 * spec.length_m, 0.26 * spec.length_m]))
    hs = hydrostatics(mesh, spec.mass_kg, cog, rho, g)
    if hs.gm_t <= 0 or hs.gm_l <= 0:
        raise InputError(f"vessel.centre_of_gravity_m = {cog.tolist()}: the hull is unstable "
                         f"(GM_T = {hs.gm_t:.2f} m, GM_L = {hs.gm_l:.2f} m)")
    data = VesselData(spec, geom, mesh, spec.mass_kg, cog, spec.mass_kg * radii**2, hs, None)
    if not load_database:
        return data
    path = Path(spec.database) if spec.database else default_database_path(spec.hull)
    if path is None:
        raise InputError(f"vessel.database: no database is shipped for the {spec.hull} hull; "
                         "build one with `seamujoco hull build SCENARIO.toml` (it writes "
                         "SCENARIO.hydro.nc) and name it in [vessel] database")
    if base_dir is not None and not path.is_absolute() and spec.database:
        path = base_dir / path
    if not path.exists():
        raise InputError(f"vessel.database = {str(path)!r}: file not found; build it with "
                         f"`seamujoco hull build SCENARIO.toml --out {path}`")
    if not path.is_file() or path.stat().st_size == 0:
        raise InputError(f"vessel.database = {str(path)!r}: not a file with a database in it "
                         "(a NetCDF file from `seamujoco hull build`)")
    try:
        db = HydroDatabase.load(path)
    except Exception as exc:  # xarray and scipy raise many kinds on a file that is not theirs
        raise InputError(f"vessel.database = {str(path)!r}: not a seamujoco hydrodynamic "
                         f"database ({type(exc).__name__}: {exc})") from None
    check_database(db, data, rho, water_depth, path)
    return VesselData(spec, geom, mesh, spec.mass_kg, cog, data.inertia, hs, db)


DRIFT_TOLERANCE = 1e-3
"""Relative agreement (of the hull's length, for points) that the drift's mass properties and
roll damping need with the vessel's: the drift follows the motions, and a 0.1 % change of a
radius of gyration moves them far less than the panel discretisation does."""


def _check_drift_inputs(db: HydroDatabase, data: VesselData, path: Path) -> None:
    """The mean drift comes from the motions of the hull as built: its centre of gravity,
    radii of gyration and roll damping must be the vessel's (within DRIFT_TOLERANCE)."""
    want = {"centre_of_gravity_m": (data.centre_of_gravity, data.geometry.length),
            "radii_of_gyration_m": (data.radii_of_gyration, None),
            "roll_damping_ratio": (np.array([data.settings.roll_damping_ratio]), 1.0)}
    have = {"centre_of_gravity_m": db.attrs.get("centre_of_gravity_m"),
            "radii_of_gyration_m": db.attrs.get("radii_of_gyration_m"),
            "roll_damping_ratio": db.attrs.get("roll_damping_ratio",
                                               db.attrs.get("drift_roll_damping_ratio"))}
    for key, (value, scale) in want.items():
        stored = have[key]
        if stored is None:
            raise InputError(f"vessel.database = {str(path)!r}: does not record the {key} its "
                             "mean drift was computed with; rebuild it with `seamujoco hull "
                             "build`, or set vessel.wave_drift = \"none\"")
        stored = np.atleast_1d(np.asarray(stored, float))
        tol = DRIFT_TOLERANCE * (scale if scale is not None else np.abs(value))
        if stored.shape != value.shape or np.any(np.abs(stored - value) > tol):
            shown = ", ".join(f"{v:.6g}" for v in stored)
            mine = ", ".join(f"{v:.6g}" for v in value)
            raise InputError(f"vessel.{key} = [{mine}]: the database {str(path)!r} holds the "
                             f"mean drift of [{shown}]; rebuild it with `seamujoco hull build` "
                             "or set vessel.wave_drift = \"none\"")


def check_database(db: HydroDatabase, data: VesselData, rho: float, water_depth: float,
                   path: Path) -> None:
    """The database must belong to this hull, density and (roughly) depth."""
    if not math.isclose(db.rho, rho, rel_tol=1e-9):
        raise InputError(f"constants.rho_water = {rho:g}: the database was built for "
                         f"{db.rho:g}")

    def shown(value) -> str:
        return value if isinstance(value, str) else f"{float(value):.6g}"

    want = data.geometry_attrs()
    for key in want:
        have = db.attrs.get(key)
        if have is None:
            raise InputError(f"vessel.database = {str(path)!r}: lacks attribute {key}")
        ok = have == want[key] if isinstance(want[key], str) else math.isclose(
            float(have), float(want[key]), rel_tol=1e-6, abs_tol=1e-9)
        if not ok:
            raise InputError(f"vessel.database = {str(path)!r}: built for {key} = "
                             f"{shown(have)}, the vessel has {shown(want[key])}; rebuild it "
                             "with `seamujoco hull build`")
    if db.drift is not None and getattr(data.settings, "wave_drift", "none") != "none":
        _check_drift_inputs(db, data, path)
    # a deep-water database serves depths beyond half the longest wave it holds (2 pi g / w^2)
    if math.isinf(db.water_depth) and not math.isinf(water_depth):
        longest = 2 * math.pi * db.g / db.omega[0] ** 2
        deep_enough = min(longest / 2, 20 * data.geometry.draft)
        if water_depth < deep_enough:
            raise InputError(f"sea.water_depth_m = {water_depth:g}: the deep-water database needs "
                             f"at least {deep_enough:.0f} m; build one for this depth")
    elif not math.isinf(db.water_depth) and not math.isclose(db.water_depth, water_depth,
                                                              rel_tol=1e-6):
        raise InputError(f"sea.water_depth_m = {water_depth:g}: the database was built for "
                         f"{db.water_depth:g} m")
