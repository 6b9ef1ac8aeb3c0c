"""Validated, frozen descriptions of a scenario's environment tables.

Scenario files are TOML; this module defines ``[constants]``, ``[sea]``, ``[current]`` and
``[wind]`` (later parts of the scenario add their own tables). Validation is by pydantic, strict:
unknown keys, wrong types (``true`` is not a number, 2.0 not a count) and values outside the
key's physical range are rejected with the key and the rule. Every float is finite and has a
range (``Range``): wide enough for any vessel, crane and sea this tool models, narrow enough
that 1e308 or 1e-300 never reach the physics.

Angles: fields whose names end in ``_deg`` are read in degrees and stored in radians, once,
in the attribute of the same name ending ``_rad`` (``direction_deg`` -> ``direction_rad``).
"""

from __future__ import annotations

import itertools
import math
from typing import Annotated, Literal

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, model_validator
from pydantic_core import PydanticCustomError

from seamujoco.model.wire import STEEL_DENSITY, explicit_segment_limit, wave_speed


def _number(x: float) -> str:
    return f"{x:g}".replace("e+0", "e").replace("e+", "e").replace("e-0", "e-")


def Range(low: float, high: float, *, above: bool = False):
    """A finite float within [low, high], or (low, high] with ``above``; the error names
    the range."""
    rule = f"must be within {'(' if above else '['}{_number(low)}, {_number(high)}]"

    def check(value: float) -> float:
        if not (low < value if above else low <= value) or value > high:
            raise PydanticCustomError("out_of_range", rule)
        return value

    return Annotated[float, AfterValidator(check)]


def Angle(low: float = -360.0, high: float = 360.0, *, above: bool = False):
    """An angle (or angular rate) in degrees in the file within [low, high] (or (low, high]
    with ``above``), stored in radians."""
    return Annotated[Range(low, high, above=above), AfterValidator(math.radians)]


def _water_depth(value: float) -> float:
    if not (value == math.inf or 0.5 <= value <= 1.2e4):
        raise PydanticCustomError("out_of_range", "must be within [0.5, 12000], or inf for "
                                  "deep water")
    return value


Degrees = Angle()
Coefficient = Range(0.0, 100.0)
"""A dimensionless load coefficient (drag, added mass, slamming)."""
Position = Range(-1.0e4, 1.0e4)
"""A coordinate in a body frame, m."""
Depth = Range(0.0, 1.2e4)
"""A depth below the surface or a wire length, m (the deepest ocean is 11 km)."""


class _Settings(BaseModel):
    # every float finite unless its field says otherwise (the water depth: inf is deep water)
    model_config = ConfigDict(extra="forbid", frozen=True, validate_by_alias=True,
                              validate_by_name=False, serialize_by_alias=False,
                              allow_inf_nan=False, strict=True)


class ConstantsSettings(_Settings):
    """Specification level 0: the constants every model uses."""

    g: Range(1.0, 30.0) = 9.81
    """Acceleration of gravity, m/s^2."""
    rho_water: Range(900.0, 1100.0) = 1025.0
    """Density of sea water, kg/m^3."""
    rho_air: Range(0.5, 2.0) = 1.225
    """Density of air, kg/m^3."""
    nu_water: Range(1.0e-7, 1.0e-4) = 1.19e-6
    """Kinematic viscosity of sea water, m^2/s."""


class SeaSettings(_Settings):
    """Specification level 3: the wave spectrum, spreading and realisation settings."""

    spectrum: Literal["jonswap", "pierson_moskowitz", "torsethaugen", "table", "regular",
                      "none"] = "jonswap"
    hs_m: Range(0.0, 30.0, above=True) | None = None
    """Significant wave height Hs, m (parametric spectra)."""
    tp_s: Range(1.0, 40.0) | None = None
    """Peak period Tp, s (parametric spectra)."""
    gamma: Range(1.0, 20.0) | None = None
    """JONSWAP peak enhancement; default from DNV-RP-C205's Tp/sqrt(Hs) rule."""
    wave_height_m: Range(0.0, 40.0, above=True) | None = None
    """Regular wave: crest-to-trough height H, m (amplitude H/2)."""
    wave_period_s: Range(0.5, 60.0) | None = None
    """Regular wave: period, s."""
    phase_rad: Degrees = Field(0.0, alias="phase_deg")
    """Regular wave: eps in zeta = H/2 sin(omega t - k.x - eps)."""
    table_omega_rad_s: Annotated[list[Range(0.0, 20.0, above=True)],
                                 Field(max_length=10000)] | None = None
    table_density_m2_s_rad: Annotated[list[Range(0.0, 1.0e4)],
                                      Field(max_length=10000)] | None = None
    direction_rad: Degrees = Field(0.0, alias="direction_deg")
    """Mean direction the waves travel towards, anticlockwise from +x."""
    spreading: Literal["none", "cos2", "cosn", "cos2s"] = "cos2"
    spreading_exponent: Range(0.0, 200.0, above=True) | None = None
    """n of cos^n, or s of cos^2s."""
    components: Annotated[int, Field(ge=1, le=10000)] = 24
    discretisation: Literal["random", "random_in_bin", "equal_energy"] = "random"
    direction_assignment: Literal["paper", "random"] = "paper"
    omega_min_rad_s: Range(0.0, 20.0, above=True) | None = None
    omega_max_rad_s: Range(0.0, 20.0, above=True) | None = None
    water_depth_m: Annotated[float, Field(allow_inf_nan=True),
                             AfterValidator(_water_depth)] = math.inf
    """Water depth, m, at least 0.5 m and at most 12 000 m; inf (the default) for deep
    water."""
    build_up_s: Range(0.0, 1.0e4) = 0.0
    """Build-up ramp, s: the waves grow from calm to full over this time, every component's
    amplitude times r(t) = (1 - cos(pi t / T)) / 2 (seamujoco.environment.waves.build_up_factor),
    as OrcaFlex's build-up stage; 0: the full sea from t = 0 (with the vessel on its steady
    state, vessel.start = "steady"). With a ramp the vessel starts at rest, and the statistics
    start after it (from output.statistics_from_s or build_up_s, whichever is later)."""
    stretching: Literal["wheeler", "vertical"] = "wheeler"

    @model_validator(mode="after")
    def _consistent(self) -> SeaSettings:
        if self.spectrum in ("jonswap", "pierson_moskowitz", "torsethaugen"):
            for key in ("hs_m", "tp_s"):
                if getattr(self, key) is None:
                    raise ValueError(f"{key}: required for spectrum {self.spectrum!r}")
        if self.spectrum == "regular":
            for key in ("wave_height_m", "wave_period_s"):
                if getattr(self, key) is None:
                    raise ValueError(f"{key}: required for spectrum 'regular'")
        if self.gamma is not None and self.spectrum != "jonswap":
            raise ValueError(f"gamma: only used by the jonswap spectrum, not {self.spectrum!r}")
        if self.spectrum == "table":
            w, s = self.table_omega_rad_s, self.table_density_m2_s_rad
            if w is None or s is None:
                raise ValueError(
                    "table_omega_rad_s: spectrum 'table' needs table_omega_rad_s and "
                    "table_density_m2_s_rad")
            if len(w) != len(s) or len(w) < 2:
                raise ValueError("table_density_m2_s_rad: must have as many (>= 2) values "
                                 "as table_omega_rad_s")
            if any(b <= a for a, b in itertools.pairwise(w)):
                raise ValueError("table_omega_rad_s: must be strictly increasing")
            if max(s) <= 0:
                raise ValueError("table_density_m2_s_rad: must hold some energy (a value > 0)")
        if self.spreading in ("cosn", "cos2s") and self.spreading_exponent is None:
            raise ValueError(f"spreading_exponent: required for spreading {self.spreading!r}")
        if (self.omega_min_rad_s is not None and self.omega_max_rad_s is not None
                and self.omega_min_rad_s >= self.omega_max_rad_s):
            raise ValueError("omega_max_rad_s: must be greater than omega_min_rad_s")
        return self


class CurrentRow(_Settings):
    """One row of a tabulated current profile."""

    depth_m: Depth
    speed_m_s: Range(0.0, 10.0)
    direction_rad: Degrees = Field(alias="direction_deg")


class CurrentSettings(_Settings):
    """Specification levels 1-2: the current profile (steady in time).

    Profiles, with depth d = -z >= 0 and v0 the surface speed:
    ``uniform`` v = v0; ``exponential`` v = v0 exp(-a d) (paper eq. 4, a = decay_per_m);
    ``power`` v = v0 ((h - d)/h)^p (p = power_exponent, default 1/7, h the water depth);
    ``table`` rows {depth_m, speed_m_s, direction_deg} interpolated linearly in depth
    (speed, and direction along the shorter arc), held constant beyond the first and last.
    """

    profile: Literal["uniform", "exponential", "power", "table"] = "uniform"
    speed_m_s: Range(0.0, 10.0) = 0.0
    direction_rad: Degrees = Field(0.0, alias="direction_deg")
    """Direction the current flows towards, anticlockwise from +x."""
    decay_per_m: Range(0.0, 10.0) = 0.0
    power_exponent: Range(0.0, 2.0, above=True) = 1.0 / 7.0
    table: Annotated[list[CurrentRow], Field(max_length=10000)] | None = None
    """Rows {depth_m, speed_m_s, direction_deg}, depth increasing from the surface."""

    @model_validator(mode="after")
    def _consistent(self) -> CurrentSettings:
        if self.profile == "table":
            if not self.table:
                raise ValueError("table: profile 'table' needs rows {depth_m, speed_m_s, "
                                 "direction_deg}")
            depths = [r.depth_m for r in self.table]
            if any(b <= a for a, b in itertools.pairwise(depths)):
                raise ValueError("table: depth_m must be strictly increasing")
        elif self.table is not None:
            raise ValueError(f"table: only used by profile 'table', not {self.profile!r}")
        return self


class WindSettings(_Settings):
    """Specification levels 1-2: the mean wind, its height profile and its gusts.

    ``speed_m_s`` is the 1-hour mean speed at ``reference_height_m`` (10 m by default).
    Profiles: ``uniform``; ``power`` U(z) = U_ref (z / z_ref)^alpha; ``npd`` (ISO 19901-1,
    DNV-RP-C205 §2.3.2.12) U(z) = U0 (1 + C ln(z/10)), C = 0.0573 sqrt(1 + 0.148 U0), with U0
    the speed at 10 m. Gusts along the mean direction from the ``npd`` (Frøya) spectrum, the
    ``kaimal`` spectrum in IEC 61400-1's form or ``kaimal_dnv`` in DNV-RP-C205's, realised
    as a Fourier series.
    """

    speed_m_s: Range(0.0, 100.0) = 0.0
    direction_rad: Degrees = Field(0.0, alias="direction_deg")
    """Direction the wind blows towards, anticlockwise from +x."""
    reference_height_m: Range(0.1, 1000.0) = 10.0
    profile: Literal["uniform", "power", "npd"] = "npd"
    power_exponent: Range(0.0, 1.0, above=True) = 0.12
    gust_spectrum: Literal["none", "npd", "kaimal", "kaimal_dnv"] = "none"
    turbulence_intensity: Range(0.0, 1.0, above=True) = 0.10
    """Kaimal: sigma_u / U(z)."""
    length_scale_m: Range(0.1, 1.0e5) | None = None
    """Kaimal integral length scale, each in its standard's own sense: for ``kaimal`` IEC
    61400-1's L (default 8.1 Lambda_1: 5.67 z below 60 m, 340.2 m above); for ``kaimal_dnv``
    DNV-RP-C205's L_u, which must be given."""
    gust_components: Annotated[int, Field(ge=1, le=100000)] = 200
    gust_frequency_min_hz: Range(1.0e-6, 100.0) = 1.0 / 3600.0
    gust_frequency_max_hz: Range(1.0e-6, 100.0) = 0.5

    @model_validator(mode="after")
    def _consistent(self) -> WindSettings:
        if self.gust_frequency_min_hz >= self.gust_frequency_max_hz:
            raise ValueError("gust_frequency_max_hz: must be greater than gust_frequency_min_hz")
        if self.profile == "npd" and self.reference_height_m != 10.0:
            raise ValueError("reference_height_m: the npd profile is defined from the 10 m speed")
        if self.gust_spectrum == "kaimal_dnv" and self.length_scale_m is None:
            raise ValueError("length_scale_m: the kaimal_dnv gust spectrum needs DNV's integral "
                             "length scale L_u (IEC's default rule belongs to the kaimal form)")
        if self.gust_spectrum == "npd" and self.reference_height_m != 10.0:
            raise ValueError("reference_height_m: the npd gust spectrum is defined from the "
                             "10 m speed")
        return self


Vector3 = Annotated[list[Position], Field(min_length=3, max_length=3)]


class CoefficientRow(_Settings):
    """Load coefficients at one relative flow angle (the direction the relative flow travels
    towards, in the vessel frame, anticlockwise from the bow)."""

    angle_rad: Degrees = Field(alias="angle_deg")
    cx: Range(-100.0, 100.0)
    cy: Range(-100.0, 100.0)
    cn: Range(-100.0, 100.0)


class FlowLoadSettings(_Settings):
    """Wind or current load on the hull from coefficients and projected areas:

        F_x = 1/2 rho V^2 A_front C_x(alpha),  F_y = 1/2 rho V^2 A_lat C_y(alpha),
        M_z = 1/2 rho V^2 A_lat L C_n(alpha)

    with V and alpha the speed and direction of the flow relative to the hull. Without a
    ``table``, C_x = cx cos(alpha), C_y = cy sin(alpha), C_n = cn sin(2 alpha).
    Unset areas default to the hull's projected areas above (wind) or below (current) the
    waterline; ``height_m`` is where the flow speed is taken (above the waterline for wind,
    below it, as a positive depth, for current).
    """

    frontal_area_m2: Range(0.0, 1.0e5, above=True) | None = None
    lateral_area_m2: Range(0.0, 1.0e5, above=True) | None = None
    height_m: Range(0.0, 1000.0) | None = None
    cx: Range(-100.0, 100.0) = 1.0
    cy: Range(-100.0, 100.0) = 1.0
    cn: Range(-100.0, 100.0) = 0.05
    table: Annotated[list[CoefficientRow], Field(max_length=3600)] | None = None

    @model_validator(mode="after")
    def _angles(self) -> FlowLoadSettings:
        if self.table is not None:
            if len(self.table) < 2:
                raise ValueError("table: needs at least two rows")
            angles = [r.angle_rad for r in self.table]
            if any(b <= a for a, b in itertools.pairwise(angles)):
                raise ValueError("table: angle_deg must be strictly increasing")
        return self


class ThrusterSettings(_Settings):
    """A thruster in the vessel frame (x forward, y to port, z up, from the reference point)."""

    name: Annotated[str, Field(min_length=1, max_length=32, pattern=r"^[A-Za-z0-9_]+$")]
    """Letters, digits and underscores: it names the thruster's columns in dp.csv."""
    kind: Literal["azimuth", "tunnel"]
    x_m: Position
    y_m: Position = 0.0
    z_m: Position | None = None
    """Default: at the keel."""
    max_thrust_N: Range(0.0, 1.0e8, above=True)
    rate_N_s: Range(0.0, 1.0e9, above=True)
    """Largest change of each force component per second."""
    time_constant_s: Range(0.01, 1000.0) = 1.0
    diameter_m: Range(0.05, 20.0) | None = None
    """The propeller's (the actuator disc's) diameter, for its jet and its losses ([dp] jets).
    Default: the disc that takes max_thrust_N at a loading of JET_DISC_LOADING_PA (a choice,
    stated: 100 kPa, an efflux of some 14 m/s at full thrust)."""

    def height(self, draft: float) -> float:
        """z_m, or the keel's -draft (m, vessel frame)."""
        return self.z_m if self.z_m is not None else -draft

    def disc_diameter(self) -> float:
        """diameter_m, or the default's: D = sqrt(4 T_max / (pi q)), q the disc loading."""
        if self.diameter_m is not None:
            return self.diameter_m
        return math.sqrt(4.0 * self.max_thrust_N / (math.pi * JET_DISC_LOADING_PA))


JET_DISC_LOADING_PA = 1.0e5
"""The thrust per disc area (N/m^2) of a thruster whose diameter_m is not given."""

DEFAULT_THRUSTERS = [
    ThrusterSettings(name="azimuth_port", kind="azimuth", x_m=-16.0, y_m=3.0, max_thrust_N=150e3,
                     rate_N_s=50e3, time_constant_s=1.5),
    ThrusterSettings(name="azimuth_starboard", kind="azimuth", x_m=-16.0, y_m=-3.0,
                     max_thrust_N=150e3, rate_N_s=50e3, time_constant_s=1.5),
    ThrusterSettings(name="tunnel_fore", kind="tunnel", x_m=15.0, max_thrust_N=80e3,
                     rate_N_s=40e3, time_constant_s=1.0),
    ThrusterSettings(name="tunnel_aft_of_fore", kind="tunnel", x_m=13.0, max_thrust_N=80e3,
                     rate_N_s=40e3, time_constant_s=1.0),
]


class VesselSettings(_Settings):
    """The vessel: hull shape and size, mass properties, hydrodynamic database, damping.

    Body frame: x forward, y to port, z up, origin midship on the centreline at the calm
    waterline; ``centre_of_gravity_m`` and ``named_points`` are given in it.
    """

    hull: Literal["box", "ship", "mesh"] = "box"
    """"box" (the paper's barge), "ship" (a lofted ship shape) or "mesh" (``mesh_file``)."""
    mesh_file: Annotated[str, Field(min_length=1, max_length=4096)] | None = None
    """For hull "mesh": a closed hull up to its deck in the vessel's axes, metres, any origin
    (STL, OBJ, PLY, OFF; GDF, Nemoh .dat, HST, PNL), relative to the scenario file; it floats
    at the draft its mass gives (seamujoco.hydro.hull_file), and its length, beam and depth
    are the mesh's."""
    length_m: Range(1.0, 1000.0) = 36.25
    beam_m: Range(0.5, 200.0) = 9.6
    depth_m: Range(0.2, 100.0) = 2.7
    mass_kg: Range(100.0, 1.0e9) = 574_000.0
    centre_of_gravity_m: Vector3 | None = None
    """Default: above the centre of buoyancy, at the waterline (z = 0)."""
    radii_of_gyration_m: Annotated[list[Range(0.0, 1000.0, above=True)],
                                   Field(min_length=3, max_length=3)] | None = None
    """Default: 0.35 B, 0.25 L, 0.26 L (typical of barges)."""
    bilge_radius_m: Range(0.0, 100.0) | None = None
    bow_rake_fraction: Range(0.0, 0.5) | None = None
    bow_rake_height_m: Range(0.0, 100.0) | None = None
    panel_size_m: Range(0.01, 100.0) = 1.0
    database: Annotated[str, Field(min_length=1, max_length=4096)] | None = None
    """Hydrodynamic database (NetCDF from ``seamujoco hull build``); default: the one shipped
    in assets/ for the paper's box barge."""
    roll_damping_ratio: Annotated[float, Field(ge=0, lt=1)] = 0.05
    """Linear viscous roll damping as a fraction of critical."""
    roll_damping_quadratic: Range(0.0, 1.0e15) = 0.0
    """Quadratic roll damping B44q in M = -B44q |p| p, N m s^2."""
    radiation_order: Annotated[int, Field(ge=2, le=20, multiple_of=2)] = 12
    """Highest (even) order of each state-space radiation fit."""
    wind: FlowLoadSettings = FlowLoadSettings(cx=0.8, cy=0.9, cn=0.05)
    current: FlowLoadSettings = FlowLoadSettings(cx=1.0, cy=1.0, cn=0.05)
    named_points: Annotated[dict[Annotated[str, Field(min_length=1, max_length=100)], Vector3],
                            Field(max_length=1000)] = {"crane_base": [5.5, -4.5, 1.15]}
    """Points of the vessel frame the models attach to; default: the paper's crane base."""
    thrusters: Annotated[list[ThrusterSettings], Field(max_length=100)] = DEFAULT_THRUSTERS
    """Default: two azimuths aft (150 kN) and two bow tunnels (80 kN): a choice for the
    paper's barge, which the paper does not give; on a hull of other dimensions placed in
    proportion to its length and beam, their thrust in proportion to its displacement to the
    power 2/3 (the areas the wind, current and drift act on; seamujoco.hydro.vessel)."""
    initial_position_m: Annotated[list[Range(-1.0e6, 1.0e6)],
                                  Field(min_length=2, max_length=2)] = [0.0, 0.0]
    initial_heading_rad: Degrees = Field(0.0, alias="initial_heading_deg")
    wave_drift: Literal["mean", "slow", "none"] = "mean"
    """Second-order wave drift on the hull, from the database's mean drift coefficients
    (``seamujoco hull build`` computes them; seamujoco.hydro.hull_loads): "mean", each wave
    component's mean drift; "slow", also the slowly varying drift of every pair of
    components by Newman's approximation; "none", first-order wave loads only."""
    start: Literal["steady", "rest"] = "steady"
    """The vessel at t = 0: on its linear steady-state response to the sea's wave components
    (motions, velocities and radiation states from the frequency domain: no start-up
    transient), or at rest at its initial position and heading (always with a build-up ramp,
    sea.build_up_s)."""

    @model_validator(mode="after")
    def _shape(self) -> VesselSettings:
        names = [t.name for t in self.thrusters]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:  # each names its own columns in dp.csv
            raise ValueError(f"thrusters: the name {twice[0]!r} is given twice")
        if (self.hull == "mesh") != (self.mesh_file is not None):
            raise ValueError("mesh_file: needed for hull 'mesh', and only for it")
        if self.hull == "mesh":
            # (a value equal to its default is what a run's scenario.json writes back)
            for key in ("length_m", "beam_m", "depth_m", "bilge_radius_m", "bow_rake_fraction",
                        "bow_rake_height_m"):
                if getattr(self, key) != type(self).model_fields[key].default:
                    raise ValueError(f"{key}: a mesh hull's dimensions are its mesh's")
            return self
        if self.hull == "box":
            for key in ("bilge_radius_m", "bow_rake_fraction", "bow_rake_height_m"):
                if getattr(self, key):
                    raise ValueError(f"{key}: only for hull 'ship'")
        if self.depth_m >= self.length_m or self.beam_m >= self.length_m:
            raise ValueError("length_m: must exceed the beam and the depth")
        return self


class SetPointSettings(_Settings):
    north_m: Range(-1.0e6, 1.0e6) = 0.0
    east_m: Range(-1.0e6, 1.0e6) = 0.0
    heading_rad: Degrees = Field(0.0, alias="heading_deg")
    """Clockwise from north (NED), degrees in the file."""


class DPSettings(_Settings):
    """Dynamic positioning (seamujoco.control): switches and tuning. NED at the boundary."""

    mode: Literal["filtered", "measured", "off"] = "filtered"
    """filtered: with the wave filter; measured: DP on the raw measurements; off: drifting."""
    allocation: Literal["thrusters", "direct"] = "thrusters"
    """thrusters: allocation to the vessel's thrusters; direct: tau on the hull (the paper)."""
    control_period_s: Range(0.0, 10.0, above=True) = 0.1
    set_point: SetPointSettings | None = None
    """Default: the vessel's initial position and heading."""
    natural_period_s: Annotated[list[Range(1.0, 3600.0)], Field(min_length=3, max_length=3)] = [
        100.0, 100.0, 80.0]
    damping_ratio: Annotated[float, Field(gt=0, le=2)] = 0.8
    integral_ratio: Annotated[float, Field(ge=0, le=1)] = 0.1
    bias_feedforward: bool = False
    warm_start: bool = True
    """Start on station in the steady state against the mean current and wind (observer bias,
    integral and thrust set to balance them), as a DP vessel is when a lift begins; false:
    a cold start from zero thrust."""
    peak_period_s: Range(1.0, 40.0) | None = None
    """Wave filter tuning; default: the sea's Tp (or 10 s in calm water)."""
    heading_priority: Range(1.0e-6, 1.0e12) = 1.0e4
    position_noise_m: Range(0.0, 100.0) = 0.0
    heading_noise_rad: Angle(0.0, 90.0) = Field(0.0, alias="heading_noise_deg")
    jets: bool = False
    """Level 4 (issue 33): each thruster's jet in the shared environment, seen by the payload,
    the wire and the other thrusters, and each thruster's delivered thrust cut by the inflow
    at its disc and by the part of its disc out of the water (seamujoco.environment.jets).
    Needs allocation = "thrusters"; false: today's results, to the bit."""

    @model_validator(mode="after")
    def _jets_need_thrusters(self) -> DPSettings:
        if self.jets and self.allocation != "thrusters":
            raise ValueError('jets: needs allocation = "thrusters" (a direct load has no '
                             'propulsor to throw a jet)')
        return self


class EnvironmentSettings(_Settings):
    """Everything the one shared Environment is realised from."""

    seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    constants: ConstantsSettings = ConstantsSettings()
    sea: SeaSettings = SeaSettings(spectrum="none")
    current: CurrentSettings = CurrentSettings()
    wind: WindSettings = WindSettings()

    @model_validator(mode="after")
    def _consistent(self) -> EnvironmentSettings:
        if self.current.profile == "power" and math.isinf(self.sea.water_depth_m):
            raise ValueError("current.profile: 'power' needs a finite sea.water_depth_m")
        if self.current.profile == "table" and self.current.table:
            deepest = self.current.table[-1].depth_m
            if deepest > self.sea.water_depth_m:
                raise ValueError(f"current.table: deepest row {deepest} m is below the "
                                 f"seabed (sea.water_depth_m = {self.sea.water_depth_m})")
        return self


PayloadSize = Annotated[list[Range(0.01, 100.0)], Field(min_length=3, max_length=3)]


class CraneSettings(_Settings):
    """The crane on the vessel (paper Table 2): column, boom, slew and luff servos; with
    ``jib_length_m`` a knuckle-boom crane, whose jib luffs at the main boom's tip (the
    knuckle). Its parts are bodies on the vessel with their masses (each a uniform rod's
    inertia): the vessel carries and feels them as they slew and luff."""

    base_point: Annotated[str, Field(max_length=100)] = "crane_base"
    """Name of the vessel's named point the crane stands on (vessel frame, m)."""
    height_m: Range(0.5, 300.0) = 8.0
    boom_length_m: Range(0.5, 300.0) = 5.0
    slew_rad: Degrees = Field(-math.pi / 2, alias="slew_deg")  # defaults are stored as given: radians
    """Initial slew, anticlockwise from the vessel's x seen from above: -90 puts the boom over
    the starboard side, where the paper's crane base (y = -4.5 m) stands."""
    luff_rad: Degrees = Field(0.0, alias="luff_deg")
    """Initial luff: 0 = boom horizontal, positive up."""
    slew_rate_rad_s: Angle(0.0, 90.0, above=True) = Field(math.radians(2.0),
                                                           alias="slew_rate_deg_s")
    luff_rate_rad_s: Angle(0.0, 90.0, above=True) = Field(math.radians(1.0),
                                                           alias="luff_rate_deg_s")
    pedestal_mass_kg: Range(0.0, 1.0e7) = 8000.0
    """The column's mass (the slewing part with it), on the slewing axis; default: a choice
    for the paper's crane, which the paper does not give."""
    boom_mass_kg: Range(0.0, 1.0e7) = 3000.0
    """The main boom's mass, spread along it."""
    jib_length_m: Range(0.5, 300.0) | None = None
    """A knuckle-boom crane's jib, hinged at the main boom's tip; the tip is its end."""
    jib_mass_kg: Range(0.0, 1.0e7) = 0.0
    knuckle_rad: Degrees = Field(0.0, alias="knuckle_deg")
    """Initial knuckle angle: the jib's angle to the main boom, positive up (0: in line)."""
    knuckle_rate_rad_s: Angle(0.0, 90.0, above=True) = Field(math.radians(1.0),
                                                              alias="knuckle_rate_deg_s")
    safe_working_load_N: Range(0.0, 1.0e10, above=True) | None = None
    """The crane's safe working load at the tip: a run whose wire tension exceeds it says so
    (summary.json warnings, and on stderr)."""


class WinchSettings(_Settings):
    """The winch: speed commands (from the schedule) reached at ``acceleration_m_s2``, the
    wire length held within [min_length_m, max_length_m]."""

    max_speed_m_s: Range(0.0, 10.0, above=True) = 0.5
    acceleration_m_s2: Range(0.0, 10.0, above=True) = 0.1
    min_length_m: Range(0.1, 1.2e4) = 1.0
    max_length_m: Range(0.1, 1.2e4) | None = None
    """Default: as long as the water depth allows (crane tip height + depth), 500 m in deep
    water."""
    compensation: Literal["none", "active", "passive"] = "none"
    """"active": heave compensation by the winch (seamujoco.control.heave): it pays out the
    crane tip's measured heave on top of the schedule's speed, which becomes the hook's
    reference speed, within max_speed_m_s and acceleration_m_s2. "passive": a gas-spring
    compensator between the crane tip and the wire (the compensator_* settings,
    seamujoco.model._winch_kernel.compensator_kernel)."""
    compensation_gain_per_s: Range(0.0, 10.0) = 0.5
    """Feedback gain on the estimated hook height (tip heave as measured less the wire paid
    out) against its reference, 1/s."""
    mru_lag_s: Range(0.0, 5.0) = 0.05
    """The motion reference unit's delay, s (rounded to whole time steps)."""
    mru_noise_m_s: Range(0.0, 1.0) = 0.0
    """Standard deviation of the white noise on the measured heave rate, m/s (seed stream
    "mru")."""
    compensator_stroke_m: Range(0.1, 20.0) = 4.0
    """The passive compensator's full stroke, m (end stops at +-half of it)."""
    compensator_piston_area_m2: Range(1.0e-4, 10.0) = 0.05
    compensator_gas_volume_m3: Range(1.0e-3, 100.0) = 5.0
    """Gas volume (cylinder and accumulators) at mid-stroke, where it is charged to carry the
    static load in air."""
    compensator_polytropic_index: Range(1.0, 1.67) = 1.3
    """1 isothermal, 1.4 adiabatic air or nitrogen."""
    compensator_damping_N_s_m: Range(0.0, 1.0e8) = 500.0
    compensator_mass_kg: Range(10.0, 1.0e6) = 2000.0
    """Piston, rod and sheave: they move with the wire."""

    @model_validator(mode="after")
    def _gas_left_at_the_end_stop(self):
        swept = self.compensator_piston_area_m2 * self.compensator_stroke_m / 2
        if self.compensation == "passive" and swept >= self.compensator_gas_volume_m3:
            raise ValueError(f"compensator_gas_volume_m3: must exceed the half stroke's swept "
                             f"volume, piston area x stroke / 2 = {swept:g} m^3")
        return self


class CableSettings(_Settings):
    """The crane wire as a chain of links (seamujoco.model.lift)."""

    length_m: Range(0.1, 1.2e4) = 15.0
    """Initial unstretched length from the crane tip to the hook, m."""
    segments: Annotated[int, Field(ge=2, le=200)] = 20
    """Rigid links of the wire (its swing and bending)."""
    axial_segments: Annotated[int, Field(ge=0, le=100)] = 0
    """Elastic segments of the wire's lumped-mass axial model, at most segments / 2; 0: as
    many as the time step resolves explicitly, each at least 2 c dt long (c = sqrt(EA / mu),
    seamujoco.model.wire)."""
    diameter_m: Range(0.001, 1.0) = 0.03
    fill_factor: Range(0.3, 1.0) = 1.0
    """The rope's metallic area over its circle pi d^2 / 4: 1 a solid rod (the default); a
    stranded rope about 0.56 (a 6x7 fibre-core rope: its nominal masses in API Spec 9A,
    Table C.1, 0.345 kg/m at 10 mm, are 0.56 of solid steel's). The wire's buoyancy is that
    of its metallic area (water fills the rest), its drag that of the full diameter."""
    mass_per_length_kg_m: Range(0.001, 1000.0)
    """Default: the metallic area of steel, fill_factor x 7850 kg/m^3 x pi d^2 / 4 (5.55
    kg/m for a solid 0.03 m rod; 3.1 kg/m at a fill factor of 0.56)."""
    ea_N: Range(1.0e3, 1.0e11) = 6.0e7
    damping_ratio: Range(0.0, 10.0) = 0.02
    joint_damping_N_m_s_rad: Range(0.0, 1.0e9) = 100.0
    drag_normal: Coefficient = 1.2
    drag_tangential: Coefficient = 0.01
    """Morison drag of the wire across it (on d) and along it (on pi d), in water and in air."""
    added_mass: Coefficient = 1.0
    """The wire's added mass coefficient across it, on pi d^2 / 4 (a circular cylinder in
    unbounded fluid: 1, Lamb, Hydrodynamics, §92)."""
    hook_mass_kg: Range(1.0, 1.0e6) = 200.0
    hook_volume_m3: Range(0.0, 1.0e3) | None = None
    """The hook's displaced volume; default: its mass of steel (7850 kg/m^3)."""
    hook_drag_area_m2: Range(0.0, 1.0e3) | None = None
    """The hook's C_D A; default: C_D = 1 on the section of the sphere of its volume."""
    hook_added_mass: Coefficient = 0.5
    """The hook's added mass coefficient on its volume (a sphere's 0.5 by default, Lamb §92)."""

    @model_validator(mode="before")
    @classmethod
    def _mass_from_the_metallic_area(cls, data):
        """mass_per_length_kg_m, where not given: steel over the metallic area (the field's
        own checks then hold for it; bad diameters or fill factors are left to theirs)."""
        if isinstance(data, dict) and "mass_per_length_kg_m" not in data:
            d, f = data.get("diameter_m", 0.03), data.get("fill_factor", 1.0)
            if all(isinstance(v, int | float) and not isinstance(v, bool)
                   and math.isfinite(v) for v in (d, f)):
                data = {**data, "mass_per_length_kg_m": f * STEEL_DENSITY * math.pi * d * d / 4}
        return data

    @model_validator(mode="after")
    def _axial_within_links(self):
        if self.axial_segments > self.segments // 2:
            raise ValueError(f"axial_segments: must be at most segments "
                             f"/ 2 = {self.segments // 2} (each elastic segment spans two "
                             f"links or more)")
        return self


class SlingSettings(_Settings):
    """Four slings from the hook to the payload's top corners."""

    length_m: Range(0.05, 100.0) = 2.0
    ea_N: Range(1.0e3, 1.0e11) = 2.0e7


Vector = Annotated[list[Position], Field(min_length=3, max_length=3)]
"""A point or offset in a body's axes, m."""


MAX_SLINGS = 16


class RiggingSlingSettings(_Settings):
    """One sling of ``[[rigging.slings]]``: from the hook to a payload pad-eye, its own length
    and axial stiffness; tension only."""

    pad_eye: Annotated[str, Field(min_length=1, max_length=64)]
    """A name of ``[payload] pad_eyes``."""
    length_m: Range(0.05, 100.0)
    ea_N: Range(1.0e3, 1.0e11) = 2.0e7


class TuggerSettings(_Settings):
    """A tugger line (``[[tuggers]]``): a constant-tension winch at a vessel point to a payload
    pad-eye, holding the payload's heading (seamujoco.model._tugger_kernel)."""

    name: Annotated[str, Field(min_length=1, max_length=32, pattern=r"^[A-Za-z0-9_]+$")]
    vessel_point: Annotated[str, Field(min_length=1, max_length=64)]
    """A [vessel] named_points entry: where the winch stands."""
    pad_eye: Annotated[str, Field(min_length=1, max_length=64)]
    """A name of ``[payload] pad_eyes``."""
    tension_N: Range(1.0, 1.0e7)
    """The tension the winch holds, paying out or hauling in within its speed."""
    max_speed_m_s: Range(0.01, 10.0) = 1.0
    ea_N: Range(1.0e3, 1.0e10) = 1.0e7
    """The line's axial stiffness (a 20 mm fibre-core steel rope, about 1e7 N)."""


class SpreaderSettings(_Settings):
    """A spreader bar (``[rigging.spreader]``): a rigid beam of its own mass along the
    payload's x over its centre of gravity, hung from the hook by two upper slings to its
    ends; the rigging's slings then run from its ends (each from the end on its pad-eye's
    side of the centre of gravity) to the pad-eyes."""

    length_m: Range(0.1, 100.0)
    mass_kg: Range(0.0, 1.0e7)
    upper_sling_length_m: Range(0.05, 100.0)
    upper_sling_ea_N: Range(1.0e3, 1.0e11) = 2.0e7

    @model_validator(mode="after")
    def _reach(self) -> SpreaderSettings:
        if self.upper_sling_length_m <= self.length_m / 2:
            raise ValueError("upper_sling_length_m: must exceed half the spreader's length "
                             "(the slings meet at the hook above it)")
        return self


class RiggingSettings(_Settings):
    """The rigging between the hook and the payload: 1 to 16 slings, each to a pad-eye, of
    unequal lengths where the payload is to hang as statics says, from the hook or from a
    spreader bar's ends; ``[slings]`` is then not used (without ``[rigging]``: four equal
    slings to the top corners or the four pad-eyes)."""

    slings: Annotated[list[RiggingSlingSettings], Field(min_length=1, max_length=MAX_SLINGS)]
    spreader: SpreaderSettings | None = None


class PartSettings(_Settings):
    """One part of the payload (``[[payload.parts]]``), in the payload's axes: a box
    (``size_m`` along its axes), a cylinder (``diameter_m``, ``length_m`` along its axis), a
    plate (a box whose ``size_m`` z is its thickness, ``perforation`` its open area fraction)
    or a closed mesh (``file``, STL or OBJ, read through trimesh, in metres, in the part's
    axes). Its axes are the payload's turned so that z lies along ``axis``, or by
    ``rotation_deg`` = (rx, ry, rz), R = Rz Ry Rx; its centre (a mesh's origin) at
    ``position_m``. ``drag``, ``added_mass`` and ``slamming`` override what is computed."""

    shape: Literal["box", "cylinder", "plate", "mesh"]
    position_m: Vector = [0.0, 0.0, 0.0]
    axis: Literal["x", "y", "z"] | None = None
    rotation_rad: Annotated[list[Degrees], Field(min_length=3, max_length=3)] | None = Field(
        None, alias="rotation_deg")
    size_m: PayloadSize | None = None
    diameter_m: Range(0.01, 100.0) | None = None
    length_m: Range(0.01, 200.0) | None = None
    ends: Literal["closed", "open_bottom", "open_both"] = "closed"
    """A cylinder's ends: open ones let the water in (a suction anchor is open at the bottom,
    its roof vented)."""
    vent_area_m2: Range(0.0, 100.0) = 0.0
    """The roof hatch of an open-bottom cylinder, m^2."""
    vent_discharge_coefficient: Range(0.05, 1.0) = 0.6
    """C_d of the vent, Q = C_d A sqrt(2 dp / rho): 0.6 for a sharp-edged orifice (White,
    Fluid Mechanics, orifice meters); a short pipe or a rounded hatch is nearer 0.8-0.95."""
    wall_thickness_m: Range(0.001, 1.0) = 0.03
    """The steel wall (and roof) of an open cylinder: what it displaces once flooded."""
    perforation: Range(0.0, 0.95) = 0.0
    file: str | None = None
    drag: Annotated[list[Coefficient], Field(min_length=3, max_length=3)] | None = None
    added_mass: Coefficient | None = None
    slamming: Coefficient | None = None

    @model_validator(mode="after")
    def _consistent(self) -> PartSettings:
        needs = {"box": ("size_m",), "plate": ("size_m",), "cylinder": ("diameter_m", "length_m"),
                 "mesh": ("file",)}[self.shape]
        for key in needs:
            if getattr(self, key) is None:
                raise ValueError(f"{key}: required for a {self.shape} part")
        unused = [key for key in ("size_m", "diameter_m", "length_m", "file")
                  if key not in needs and getattr(self, key) is not None]
        if unused:
            raise ValueError(f"{unused[0]}: not used by a {self.shape} part")
        if self.axis is not None and self.rotation_rad is not None:
            raise ValueError("rotation_deg: give axis or rotation_deg, not both")
        if self.shape != "cylinder" and self.ends != "closed":
            raise ValueError(f"ends: only for a cylinder part, not a {self.shape}")
        if self.vent_area_m2 > 0.0:
            if self.shape != "cylinder" or self.ends != "open_bottom":
                raise ValueError('vent_area_m2: only for a cylinder with ends = "open_bottom"')
            if self.vent_area_m2 >= math.pi * self.diameter_m**2 / 4:
                raise ValueError(f"vent_area_m2: must be less than the roof's area "
                                 f"({math.pi * self.diameter_m**2 / 4:.4g} m^2)")
        if self.shape != "plate" and self.perforation > 0.0:
            raise ValueError(f"perforation: only for a plate part, not a {self.shape}")
        if (self.shape == "cylinder" and self.ends != "closed"
                and 2 * self.wall_thickness_m >= self.diameter_m):
            raise ValueError("wall_thickness_m: must be less than the cylinder's radius")
        return self


class PayloadSettings(_Settings):
    """The lifted payload: by default the paper's box (Table 2: 1 x 1 x 1 m, 5 t) with its
    hydrodynamic coefficients; or a structure of ``parts``, each with its own coefficients
    (``size_m``, ``drag``, ``added_mass`` and ``slamming`` here then belong to the box alone,
    which is not there: an included scenario's box does not join the parts)."""

    size_m: PayloadSize = [1.0, 1.0, 1.0]
    mass_kg: Range(1.0, 1.0e7) = 5000.0
    centre_of_gravity_m: Annotated[list[Range(-50.0, 50.0)],
                                   Field(min_length=3, max_length=3)] = [0.0, 0.0, 0.0]
    """In the payload's axes: from the box centre, or the parts' origin."""
    radii_of_gyration_m: Annotated[list[Range(0.01, 100.0)],
                                   Field(min_length=3, max_length=3)] | None = None
    """About the centre of gravity along the payload's axes; default: the parts as uniform
    solids of the payload's mass (the box: a uniform box)."""
    pad_eyes: dict[str, Vector] | None = None
    """Named points of the payload's axes the rigging hooks onto, four (one sling each; the
    slings to the farthest from the hook are slings.length_m, the others cut to hang the
    payload as it sits); default: the top corners of the box (of the parts' bounding box)."""
    start: Literal["hanging", "deck"] = "hanging"
    """Where the payload starts: hanging under the hook, or resting on the deck at
    ``deck_point`` (its footprint's middle on it, level with the deck) with the rigging just
    taut, for a lift-off."""
    deck_point: Annotated[str, Field(min_length=1, max_length=64)] | None = None
    """A [vessel] named_points entry on the deck, for start = "deck"."""
    added_mass_method: Literal["parts", "capytaine"] = "parts"
    """The payload's added mass: "parts", each part's own (the box: C_a rho V, the paper's);
    "capytaine", the whole in unbounded fluid by BEM on the parts' meshes (parts close
    together shield each other, which a sum over parts over-counts)."""
    parts: Annotated[list[PartSettings], Field(min_length=1, max_length=64)] | None = None
    drag: Annotated[list[Coefficient], Field(min_length=3, max_length=3)] = [1.05, 1.05, 1.05]
    """C_d across each body axis (DNV-RP-C205: 1.05 for a cube)."""
    added_mass: Coefficient = 0.68
    """C_a on the box volume (DNV-RP-N103: 0.68 for a cube)."""
    slamming: Coefficient = 5.0
    exit: Coefficient = 0.0
    """Water-exit suction coefficient C_e (no public default; 0 = off)."""
    slam_depth_fraction: Range(0.0, 1.0, above=True) = 0.1
    wind_drag: Coefficient = 1.05

    @model_validator(mode="after")
    def _consistent(self) -> PayloadSettings:
        for name in self.pad_eyes or {}:
            if not name or not name.replace("_", "").isalnum():
                raise ValueError(f"pad_eyes: names are letters, digits and _, not {name!r}")
        return self


class SolverSettings(_Settings):
    timestep_s: Range(1.0e-5, 0.05) = 0.005
    integrator: Literal["implicitfast", "implicit"] = "implicitfast"
    """MuJoCo's integrator. Not RK4: the loads are set between mj_step1 and mj_step2, a
    split that MuJoCo's RK4 does not have (its mj_step2 takes an Euler step). Not Euler:
    the semi-implicit Euler step diverged within 0.03 s on the lift model (stiff wire and
    slings) at every time step tried, 0.005 s down to 0.0005 s."""


class OutputSettings(_Settings):
    record_period_s: Range(0.0, 3600.0, above=True) = 0.1
    """Rows of the CSVs and frames of the replay, every this many seconds."""
    statistics_from_s: Range(0.0, 1.0e6) | None = None
    """The summary's statistics (extremes, slack events, snap loads, DAF) from this time on.
    Default: a settling time of two pendulum periods of the hanging payload, 2 x 2 pi
    sqrt(l / g), l from the crane tip to the payload's centre (the lift starts in static
    equilibrium, but at rest on a vessel that is already moving with the waves), cut to the
    first timed event of the schedule (the operation's statistics are wanted whole) and to
    half the run."""
    plots: bool = True


_CONDITION_VARIABLES = ("time_s", "payload_depth_m", "payload_z_m", "wire_length_m",
                        "wire_tension_N", "submerged_fraction")
_OPERATORS = (">=", "<=", ">", "<")


def parse_condition(text: str) -> tuple[str, str, float]:
    """'payload_depth_m >= 20' -> (variable, operator, value); 'payload_wet' means
    submerged_fraction > 0 and 'payload_dry' submerged_fraction <= 0."""
    words = text.split()
    if len(words) == 1 and words[0] in ("payload_wet", "payload_dry"):
        return ("submerged_fraction", ">" if words[0] == "payload_wet" else "<=", 0.0)
    if len(words) != 3 or words[0] not in _CONDITION_VARIABLES or words[1] not in _OPERATORS:
        raise ValueError(f"must read 'VARIABLE OP VALUE' with VARIABLE one of "
                         f"{', '.join(_CONDITION_VARIABLES)} and OP one of {' '.join(_OPERATORS)}, "
                         f"or 'payload_wet' / 'payload_dry'; got {text!r}")
    try:
        value = float(words[2])
    except ValueError:
        raise ValueError(f"the value in {text!r} is not a number") from None
    return words[0], words[1], value


CRANE_ACTIONS = ("slew", "luff", "knuckle")


class EventSettings(_Settings):
    """One scripted event of the schedule: fires once, at ``at_s`` or when ``when`` first
    holds. Actions: winch (speed_m_s, > 0 pays out, 0 stops), slew / luff / knuckle (to
    angle_deg at the crane's rate; knuckle: a knuckle-boom crane's jib), hold (winch
    stopped, crane held where it is), release (the tugger line ``tugger`` let go, as before
    the splash zone), stop (ends the run)."""

    action: Literal["winch", "slew", "luff", "knuckle", "hold", "release", "stop"]
    at_s: Range(0.0, 1.0e6) | None = None
    when: Annotated[str, Field(max_length=200)] | None = None
    speed_m_s: Range(-10.0, 10.0) | None = None
    angle_rad: Degrees | None = Field(None, alias="angle_deg")
    tugger: Annotated[str, Field(min_length=1, max_length=32)] | None = None

    @model_validator(mode="after")
    def _consistent(self) -> EventSettings:
        if (self.action == "release") != (self.tugger is not None):
            raise ValueError("tugger: a release names its tugger line, and only a release")
        if (self.at_s is None) == (self.when is None):
            raise ValueError("at_s: give exactly one of at_s and when")
        if self.when is not None:
            try:
                parse_condition(self.when)
            except ValueError as exc:
                raise ValueError(f"when: {exc}") from None
        if self.action == "winch" and self.speed_m_s is None:
            raise ValueError("speed_m_s: required for action 'winch'")
        if self.action in CRANE_ACTIONS and self.angle_rad is None:
            raise ValueError(f"angle_deg: required for action {self.action!r}")
        if self.action != "winch" and self.speed_m_s is not None:
            raise ValueError(f"speed_m_s: only for action 'winch', not {self.action!r}")
        if self.action not in CRANE_ACTIONS and self.angle_rad is not None:
            raise ValueError(f"angle_deg: only for actions 'slew', 'luff' and 'knuckle', not "
                             f"{self.action!r}")
        return self


class Scenario(EnvironmentSettings):
    """A scenario file: the environment tables, the vessel and its DP, the lifting system,
    the solver, the schedule and the outputs."""

    title: Annotated[str, Field(max_length=200)] = ""
    """Plain text (never mathtext) on the plots and the summary."""
    duration_s: Range(0.0, 1.0e6, above=True) = 30.0
    vessel: VesselSettings = VesselSettings()
    dp: DPSettings = DPSettings()
    crane: CraneSettings = CraneSettings()
    winch: WinchSettings = WinchSettings()
    cable: CableSettings = CableSettings()
    slings: SlingSettings = SlingSettings()
    rigging: RiggingSettings | None = None
    tuggers: Annotated[list[TuggerSettings], Field(max_length=8)] = []
    payload: PayloadSettings = PayloadSettings()
    solver: SolverSettings = SolverSettings()
    output: OutputSettings = OutputSettings()
    schedule: Annotated[list[EventSettings], Field(max_length=10000)] = []

    def crane_tip(self) -> tuple[float, float]:
        """The crane tip's reach from the slewing axis and height above the calm waterline
        (m) at the initial angles: boom (and jib) as straight rods from the column's top."""
        w = self.crane
        base = self.vessel.named_points[w.base_point]
        reach = w.boom_length_m * math.cos(w.luff_rad)
        height = base[2] + w.height_m + w.boom_length_m * math.sin(w.luff_rad)
        if w.jib_length_m is not None:
            reach += w.jib_length_m * math.cos(w.luff_rad + w.knuckle_rad)
            height += w.jib_length_m * math.sin(w.luff_rad + w.knuckle_rad)
        return reach, height

    def crane_tip_height(self) -> float:
        """Height (m) of the crane tip above the calm waterline at the initial angles."""
        return self.crane_tip()[1]

    def winch_max_length(self) -> float:
        """The winch's longest wire (m): as given, or as long as the water depth allows (the
        tip height plus the depth), 500 m in deep water."""
        if self.winch.max_length_m is not None:
            return self.winch.max_length_m
        depth = self.sea.water_depth_m
        return self.crane_tip_height() + depth if math.isfinite(depth) else 500.0

    def shortest_wire_length(self) -> float:
        """The shortest wire (m) the run can reach: the initial length, or the winch's
        min_length_m if the schedule hauls in (a negative winch speed); with heave
        compensation, which hauls in as the tip rises, half the initial length."""
        if any(e.action == "winch" and e.speed_m_s < 0 for e in self.schedule):
            return min(self.cable.length_m, self.winch.min_length_m)
        if self.winch.compensation == "active":
            return max(0.5 * self.cable.length_m, min(self.cable.length_m,
                                                      self.winch.min_length_m))
        return self.cable.length_m

    def starts_on_steady_state(self) -> bool:
        """Whether the vessel starts on its steady state: vessel.start = "steady" and no
        build-up ramp (with one the sea starts calm, and the vessel at rest)."""
        return self.vessel.start == "steady" and self.sea.build_up_s == 0

    def settling_time(self) -> float:
        """Two pendulum periods of the payload hanging at the start, s (see
        OutputSettings.statistics_from_s)."""
        a, b, c = self.payload.size_m
        sling = self.slings.length_m
        drop = math.sqrt(max(sling**2 - (a * a + b * b) / 4.0, 0.0))
        length = self.cable.length_m + drop + c / 2.0
        return 2.0 * 2.0 * math.pi * math.sqrt(length / self.constants.g)

    def statistics_start(self) -> tuple[float, str]:
        """Where the statistics start, s, and why: output.statistics_from_s (default the
        settling time), and never before the end of the build-up ramp."""
        if self.output.statistics_from_s is not None:
            start, why = self.output.statistics_from_s, "output.statistics_from_s"
        else:
            settling = self.settling_time()
            timed = [e.at_s for e in self.schedule if e.at_s is not None]
            first = min(timed, default=math.inf)
            start = min(settling, first, 0.5 * self.duration_s)
            why = f"settling time: two pendulum periods of the payload, {settling:.1f} s"
            if start == first < settling:
                why += ", cut to the first scheduled event"
            elif start < settling:
                why += ", at most half the run"
        if self.sea.build_up_s > start:
            return self.sea.build_up_s, "the end of the wave build-up (sea.build_up_s)"
        return start, why

    @model_validator(mode="after")
    def _run_consistent(self) -> Scenario:
        p = self.payload
        if p.start == "deck" and p.deck_point not in self.vessel.named_points:
            known = ", ".join(sorted(self.vessel.named_points))
            raise ValueError(f"payload.deck_point: {p.deck_point!r} is not a vessel named point "
                             f"({known}); start = \"deck\" rests the payload on it")
        names = [t.name for t in self.tuggers]
        for i, event in enumerate(self.schedule):
            if event.tugger is not None and event.tugger not in names:
                raise ValueError(f"schedule.{i}.tugger: {event.tugger!r} is not a tugger line "
                                 f"({', '.join(names) or 'none: give [[tuggers]]'})")
        for i, tugger in enumerate(self.tuggers):
            if names.count(tugger.name) > 1:
                raise ValueError(f"tuggers.{i}.name: {tugger.name!r} is given twice")
            if tugger.vessel_point not in self.vessel.named_points:
                raise ValueError(f"tuggers.{i}.vessel_point: {tugger.vessel_point!r} is not a "
                                 f"vessel named point ({', '.join(sorted(self.vessel.named_points))})")
            if tugger.pad_eye not in (p.pad_eyes or {}):
                known = ", ".join(sorted(p.pad_eyes or {})) or "none: give [payload] pad_eyes"
                raise ValueError(f"tuggers.{i}.pad_eye: {tugger.pad_eye!r} is not a payload "
                                 f"pad-eye ({known})")
        if self.rigging is not None and self.rigging.spreader is not None and p.start == "deck":
            raise ValueError("rigging.spreader: a spreader bar starts hanging (payload.start = "
                             "\"hanging\"); a deck start with one is not built yet")
        if self.rigging is not None:
            eyes = self.payload.pad_eyes or {}
            for i, sling in enumerate(self.rigging.slings):
                if sling.pad_eye not in eyes:
                    known = ", ".join(sorted(eyes)) or "none: give [payload] pad_eyes"
                    raise ValueError(f"rigging.slings.{i}.pad_eye: {sling.pad_eye!r} is not a "
                                     f"payload pad-eye ({known})")
        dt = self.solver.timestep_s
        cable = self.cable
        if cable.axial_segments:
            shortest = self.shortest_wire_length()
            most = explicit_segment_limit(shortest, cable.ea_N, cable.mass_per_length_kg_m, dt)
            if cable.axial_segments > most:
                c = wave_speed(cable.ea_N, cable.mass_per_length_kg_m)
                raise ValueError(
                    f"cable.axial_segments: {cable.axial_segments} segments of "
                    f"{shortest / cable.axial_segments:.3g} m (the shortest wire of the run) "
                    f"are too short for "
                    f"solver.timestep_s = {dt} s: each must be at least 1.1 c dt = "
                    f"{1.0954 * c * dt:.3g} m long (c = {c:.0f} m/s, the wire's axial wave "
                    f"speed); use at most {most}, 0 (as many as the step allows) or a shorter "
                    f"time step")
        if self.duration_s < dt:
            raise ValueError(f"duration_s: {self.duration_s} s is less than one time step "
                             f"(solver.timestep_s = {dt} s)")
        for key, period in (("dp.control_period_s", self.dp.control_period_s),
                            ("output.record_period_s", self.output.record_period_s)):
            ratio = period / dt
            if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
                raise ValueError(f"{key}: {period} s must be a whole multiple of "
                                 f"solver.timestep_s = {dt} s")
        if self.sea.build_up_s > 0:
            if self.sea.build_up_s >= self.duration_s:
                raise ValueError(f"sea.build_up_s: {self.sea.build_up_s} s must be less than "
                                 f"duration_s = {self.duration_s} s")
            if "start" in self.vessel.model_fields_set and self.vessel.start == "steady":
                raise ValueError("vessel.start: 'steady' puts the vessel on the full sea's "
                                 "steady state, but sea.build_up_s ramps the sea up from calm; "
                                 "use start = \"rest\" (the default with a build-up)")
        if (self.output.statistics_from_s is not None
                and self.output.statistics_from_s >= self.duration_s):
            raise ValueError(f"output.statistics_from_s: {self.output.statistics_from_s} s must "
                             f"be less than duration_s = {self.duration_s} s")
        if self.crane.jib_length_m is None:
            for key in ("jib_mass_kg", "knuckle_rad", "knuckle_rate_rad_s"):
                if getattr(self.crane, key) != CraneSettings.model_fields[key].default:
                    raise ValueError(f"crane.{key.replace('_rad', '_deg')}: only for a "
                                     "knuckle-boom crane (crane.jib_length_m)")
            for i, event in enumerate(self.schedule):
                if event.action == "knuckle":
                    raise ValueError(f"schedule.{i}.action: 'knuckle' needs a knuckle-boom "
                                     "crane (crane.jib_length_m)")
        if self.crane.base_point not in self.vessel.named_points:
            raise ValueError(f"crane.base_point: {self.crane.base_point!r} is not one of the "
                             f"vessel's named_points ({', '.join(self.vessel.named_points)})")
        w = self.winch
        longest = w.max_length_m if w.max_length_m is not None else math.inf
        if not w.min_length_m <= self.cable.length_m <= longest:
            raise ValueError(f"cable.length_m: {self.cable.length_m} m must lie within the "
                             f"winch's [min_length_m, max_length_m] = [{w.min_length_m}, "
                             f"{longest}] m")
        for event in self.schedule:
            if event.action == "winch" and abs(event.speed_m_s) > w.max_speed_m_s:
                raise ValueError(f"schedule: winch speed_m_s = {event.speed_m_s} exceeds "
                                 f"winch.max_speed_m_s = {w.max_speed_m_s}")
        depth = self.sea.water_depth_m
        if math.isfinite(depth):
            tip = self.crane_tip_height()
            bottom = tip - self.cable.length_m - self.slings.length_m - self.payload.size_m[2]
            if bottom < -depth:
                raise ValueError(f"cable.length_m: {self.cable.length_m} m puts the payload "
                                 f"below the seabed (sea.water_depth_m = {depth})")
            if w.max_length_m is not None and w.max_length_m > tip + depth:
                raise ValueError(f"winch.max_length_m: {w.max_length_m} m is longer than the "
                                 f"water depth allows (crane tip {tip:.2f} m above the surface, "
                                 f"sea.water_depth_m = {depth}): at most {tip + depth:.1f} m")
        return self


def to_input_dict(spec: BaseModel) -> dict:
    """The specification as a scenario file would write it: keys as in the file, degrees
    in ``_deg`` (and ``_deg_s``) fields, unset optional values left out. ``model_validate`` of the result
    gives back an equal specification."""
    out: dict = {}
    for name, field in type(spec).model_fields.items():
        value = getattr(spec, name)
        key = field.alias or name
        if isinstance(value, BaseModel):
            out[key] = to_input_dict(value)
        elif isinstance(value, list) and value and isinstance(value[0], BaseModel):
            out[key] = [to_input_dict(v) for v in value]
        elif value is None or (isinstance(value, float) and math.isinf(value)):
            continue  # unset, or the default deep water
        elif key.endswith(("_deg", "_deg_s")):
            # rounded: the degrees as written come back (30, not 29.999999999999996), so
            # that the file loads to the same radians and the same digest
            out[key] = round(math.degrees(value), 12)
        else:
            out[key] = value
    return out
