"""The lifting system on a fixed crane base, with the payload and wire loads from the shared
Environment (on the vessel: seamujoco.plant.plant).

Per step: mj_step1 -> payload loads (buoyancy against the local surface plane, drag, wave
inertia, slamming; added mass into the mass matrix) and wire loads (buoyancy of the submerged
links, normal/tangential drag in water, wind drag in air) into xfrc_applied -> the wire
segments' springs and dampers -> mj_step2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from seamujoco._compiled import named_record
from seamujoco.environment import Environment, SpecLevel
from seamujoco.environment._jets_kernel import SOURCE_WIDTH
from seamujoco.environment.waves import BuildUp
from seamujoco.hydro import _lift_kernel
from seamujoco.hydro.parts import box_part, stepped_parts
from seamujoco.model import _tugger_kernel, _winch_kernel, lift, wire
from seamujoco.model.vessel import set_options
from seamujoco.plant import _step_kernel
from seamujoco.plant.added_mass import AddedMassInjector, RootBlocks
from seamujoco.plant.core import SteppedModel


@dataclass(frozen=True)
class PayloadCoefficients:
    """Drag per body axis, added mass, slamming and water exit (see seamujoco.hydro.payload);
    wire drag normal and tangential (Morison, on d and pi d per metre); the payload's wind
    drag; the wire's added mass coefficient normal to it (on pi d^2 / 4) and the hook's (on its
    volume)."""

    drag: tuple = (1.05, 1.05, 1.05)
    added_mass: float = 0.68
    slamming: float = 5.0
    exit: float = 0.0
    slam_depth_fraction: float = 0.1
    wire_drag_normal: float = 1.2
    wire_drag_tangential: float = 0.01
    wind_drag: float = 1.05
    wire_added_mass: float = 1.0
    hook_added_mass: float = 0.5


SLICES_PER_WAVE = 12  # slices of a long part a shortest wave length: 1 % in its buoyancy
_CURRENT_SPACING = 0.25  # m, grid of the tabulated current profile
_WIND_SPACING = 0.25  # m, grid of the tabulated wind profile and gust amplitudes
_WIND_TOP = 100.0  # m, held constant above
_DEEP_TABLE = 500.0  # m, depth of the current table in deep water
_JETS_ARGUMENT = 3  # the jet sources' place among the lift kernel's arguments after t


def current_table(env: Environment) -> np.ndarray:
    """The environment's current profile tabulated every _CURRENT_SPACING m of depth from
    the seabed (or _DEEP_TABLE m) to 0: rows (z, u_x, u_y), m and m/s, as the kernels
    interpolate it (seamujoco.hydro._lift_kernel)."""
    depth = env.water_depth
    bottom = -depth if math.isfinite(depth) else -_DEEP_TABLE
    zc = np.linspace(bottom, 0.0, max(2, round(-bottom / _CURRENT_SPACING) + 1))
    cur = env.current_velocity(np.column_stack([np.zeros_like(zc), np.zeros_like(zc), zc]))
    return np.ascontiguousarray(np.column_stack([zc, cur[:, 0], cur[:, 1]]))


class LiftLoads:
    """The payload's and the wire's loads on a compiled model holding the lift (fixed base or
    on the vessel). ``apply(t, payout_speed)`` between mj_step1 and mj_step2 writes
    xfrc_applied and the winch's share of the wire segments' dampers into qfrc_applied, and
    adds the payload's added mass into the mass matrix (the caller re-factorises it), all in
    one compiled call
    (seamujoco.hydro._lift_kernel.lift_loads_kernel).

    From the Environment, realised once: the wave components (the same arrays the wave field
    sums), the current profile tabulated every 0.25 m of depth and the wind's mean profile and
    gust amplitudes every 0.25 m of height, interpolated linearly (the profiles are smooth; the
    kinks of a tabulated current are resolved to the grid).

    Its parts: parameters (the LiftParameters it was built with), coefficients
    (PayloadCoefficients), handles (the model's ids and addresses, LiftHandles) and
    kernel_record (its kernel's LIFT_PARAMETERS record, in SI units).
    """

    name = "lifting equipment"
    level = SpecLevel.WAVES

    def __init__(self, model, data, env: Environment, params: lift.LiftParameters,
                 coefficients: PayloadCoefficients | None = None) -> None:
        self.model, self.data, self.env, self.parameters = model, data, env, params
        c = self.coefficients = coefficients or PayloadCoefficients()
        self.declaration = env.declare(self.name, self.level, (
            "payload buoyancy against the local surface", "payload drag and wave inertia",
            "slamming and water exit", "wire buoyancy and drag", "wind drag"))
        self.handles = lift.resolve(model, params)
        const = env.constants
        wv = env.waves
        self.waves = np.ascontiguousarray(np.vstack(
            [wv.amplitude, wv.omega, wv.kx, wv.ky, wv.wavenumber, wv.phase]))
        self.build_up = BuildUp(self.waves[0], env.build_up)
        depth = env.water_depth
        self.current = current_table(env)
        self.jets = np.zeros((0, SOURCE_WIDTH))  # level 4: none until see_jets
        zw = np.linspace(0.0, _WIND_TOP, round(_WIND_TOP / _WIND_SPACING) + 1)
        wind = env.wind
        self.wind_mean = np.asarray(wind.mean_speed(zw), float)
        if wind.gust_frequency.size:
            spectrum = wind.gust_spectral_density(wind.gust_frequency[None, :],
                                                  np.maximum(zw, 1e-3)[:, None])
            self.gust_amp = np.ascontiguousarray(np.sqrt(2.0 * spectrum * wind.gust_bandwidth))
            self.gust_amp[0] = 0.0
            self.gust = np.vstack([2.0 * math.pi * wind.gust_frequency, wind.gust_phase])
        else:
            self.gust_amp = np.zeros((zw.size, 0))
            self.gust = np.zeros((2, 0))
        if params.payload_parts is None:  # the paper's box
            parts = [box_part(params.payload_size, c.drag, c.added_mass, c.slamming)]
        else:
            parts = list(params.payload_parts)
        # a long part in slices of a twelfth of the shortest wave: each wet where it is (the
        # paper's box whole, as the paper wets it)
        shortest = (2 * math.pi / wv.wavenumber.max() if wv.wavenumber.size
                    and params.payload_parts is not None else math.inf)
        self.parts = stepped_parts(parts, params.payload_cog, const.rho_water,
                                   c.slam_depth_fraction, params.payload_added_mass,
                                   at_centre_of_mass=params.payload_parts is None,
                                   slice_length=shortest / SLICES_PER_WAVE,
                                   plate_slamming=c.slamming)
        # the tugger lines' winches on the vessel (the body the crane stands on)
        vessel = int(model.body_rootid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY,
                                                         "crane_slew")])
        self.tuggers = _tugger_kernel.no_tuggers(self.parts.stepping) if not params.tuggers \
            else _tugger_kernel.Tuggers(
                vessel, np.array([t[0] for t in params.tuggers], float),
                np.array([t[1] for t in params.tuggers], float),
                np.array([t[2] for t in params.tuggers], float),
                np.array([t[3] for t in params.tuggers], float),
                np.array([t[4] for t in params.tuggers], float),
                np.full(len(params.tuggers), np.nan), np.zeros(len(params.tuggers)),
                np.zeros(len(params.tuggers)), self.parts.stepping)
        self.kernel_record = named_record(_lift_kernel.LIFT_PARAMETERS, dict(
            rho=const.rho_water, rho_air=const.rho_air, g=const.g, depth=depth,
            wheeler=float(env.stretching == "wheeler"),
            payload_volume=float(self.parts.solid @ self.parts.share), ce=c.exit,
            wind_cd=c.wind_drag, wire_d=params.wire_diameter, wire_cn=c.wire_drag_normal,
            wire_ct=c.wire_drag_tangential, segment=params.wire_length / params.segments,
            wind_cos=math.cos(wind.direction), wind_sin=math.sin(wind.direction),
            payout_speed=0.0, current_z0=self.current[0, 0],
            current_dz=self.current[1, 0] - self.current[0, 0], wind_dz=zw[1] - zw[0], payout_rate=0.0,
            hook_volume=params.hook_displacement, hook_drag_area=params.hook_drag,
            wire_area=params.wire_metallic_area, dt=model.opt.timestep,
            wire_ca=c.wire_added_mass, hook_ca=c.hook_added_mass))
        self.outputs = np.zeros(1, _lift_kernel.LIFT_OUTPUTS)
        self.out = self.outputs.view(np.float64)  # the same numbers, by OUTPUT_INDEX
        block = AddedMassInjector(model, self.handles.payload, np.zeros((6, 6)))
        self.rootid = np.asarray(model.body_rootid, dtype=np.int64)
        # the unstretched wire length (m) and the last step's payout speed (m/s: its rate
        # follows), as arrays that the compiled step updates in place
        self.length_state, self.payout_state = np.zeros(1), np.zeros(1)
        self.axial = np.zeros((3, self.handles.axial_segments))  # the segments' k, B, c'
        self._axial_arguments = (model.opt.timestep, *params.axial_arguments(), self.axial)
        h, d = self.handles, data
        # the kernel's arrays after t: views into MjData and our own, the same every step
        self.kernel_arguments = (
            self.kernel_record, self.waves, self.current, self.jets, self.wind_mean, self.gust_amp, self.gust,
            h.payload, self.parts, self.tuggers, h.hook, h.wire_ids, d.xpos, d.xmat, d.xipos, d.cvel,
            d.subtree_com, self.rootid, d.xfrc_applied, d.M, block.index, block.rows, block.cols,
            d.qpos, d.qfrc_applied, self.axial, h.slide_qpos, h.slide_dofs, h.top_links,
            model.body_mass, h.material_lag, h.top_weight, self.outputs,
            _lift_kernel.lift_workspace(h.wire_ids.shape[0], len(self.parts.kind),
                                        self.waves.shape[1], self.gust.shape[1]))
        self._limit_arguments = (self.axial, h.slide_inverse_weight, model.opt.timestep,
                                 h.slide_joints, model.jnt_solref, model.jnt_solimp)
        # winch_kernel's arguments after the length (the plant's step pays out with them)
        self.winch_arguments = (lift.wire_length_arguments(model, data, h, params),
                                self._axial_arguments, self._limit_arguments)
        self.length = lift.wire_length(model, self.handles, params)
        self._follow_length()
        self.stage = _step_kernel.Lift(self.kernel_record, self.payout_state, self.kernel_arguments)
        self.compensator = None  # a passive one's _winch_kernel.Compensator
        if params.compensator is not None:
            joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "compensator_stroke")
            g = -model.opt.gravity[2]
            c = params.compensator
            # charged for the static load in air at mid-stroke, its own moving mass included
            self.compensator = _winch_kernel.Compensator(
                data.qpos, data.qfrc_applied, int(model.jnt_qposadr[joint]),
                int(model.jnt_dofadr[joint]), (params.hanging_mass + c.mass) * g, c.area,
                c.volume, c.index, c.stroke / 2 - 1e-3, np.zeros(1))

    length = property(lambda self: float(self.length_state[0]),
                      lambda self, value: self.length_state.__setitem__(0, value))
    last_payout = property(lambda self: float(self.payout_state[0]),
                           lambda self, value: self.payout_state.__setitem__(0, value))

    @property
    def end_stop_steps(self) -> int:
        """The steps begun with a passive compensator on an end stop."""
        return 0 if self.compensator is None else int(self.compensator.end_stop_steps[0])

    def settle(self, iterations: int = 3) -> None:
        """Re-hang the lift on the loads at the start (a payload starting in the water: its
        buoyancy, the hook's and the wet wire's taken off the static stretches,
        seamujoco.model.lift.place_payload), a few times as the submergence follows the
        placement, so that a run does not start with a bounce; every body keeps its velocity
        (place_payload solves the statics at rest: the vessel on its steady-state motion lost
        its velocity to it, and started from rest where it should have been moving)."""
        m, d = self.model, self.data
        velocity = d.qvel.copy()
        for _ in range(iterations):
            mujoco.mj_forward(m, d)
            self.apply(d.time, step=False)
            lift.place_payload(m, d, self.parameters, d.xfrc_applied[:, 2].copy())
        d.qvel[:] = velocity
        d.xfrc_applied[:] = 0.0
        mujoco.mj_forward(m, d)

    def see_jets(self, sources: np.ndarray) -> None:
        """From now on the jets ``sources`` (J, SOURCE_WIDTH; seamujoco.environment
        ._jets_kernel) on the flow at every point of the payload, the wire and the hook: the
        array itself, which its publisher updates in place."""
        self.jets = sources
        self.declaration = self.env.declare(self.name, SpecLevel.PROPULSOR_INTERACTION, (
            *self.declaration.loads, "propulsor jets on the payload, the wire and the hook"))
        args = self.kernel_arguments
        self.kernel_arguments = (*args[:_JETS_ARGUMENT], sources, *args[_JETS_ARGUMENT + 1:])
        self.stage = _step_kernel.Lift(self.kernel_record, self.payout_state, self.kernel_arguments)

    def set_flow(self, current, wind) -> None:
        """From now on a uniform current and wind (world x, y components, m/s) in place of
        the environment's profiles: for a model that receives the flow at one point over
        ports (a level 1-2 co-simulation model, seamujoco.cosim)."""
        self.current[:, 1] = current[0]
        self.current[:, 2] = current[1]
        speed = math.hypot(wind[0], wind[1])
        self.wind_mean[:] = speed
        self.gust_amp[:] = 0.0
        if speed > 0.0:
            self.kernel_record["wind_cos"] = wind[0] / speed
            self.kernel_record["wind_sin"] = wind[1] / speed

    def _follow_length(self) -> None:
        p, length = self.parameters, self.length
        self.kernel_record["segment"] = length / p.segments
        wire.axial_coefficients(length, *self._axial_arguments)
        wire.set_segment_limits(*self._limit_arguments)

    def set_length(self, length: float) -> None:
        """The wire's unstretched length between two steps, with the links, stiffness and
        dampers following it, in one compiled call (seamujoco.model._winch_kernel
        .winch_kernel, which the step's winch stage calls too)."""
        self.length = length
        self.kernel_record["segment"] = length / self.parameters.segments
        _winch_kernel.winch_kernel(float(length), *self.winch_arguments)

    def apply(self, t: float, payout_speed: float = 0.0, step: bool = True) -> None:
        """The loads of the step about to be taken with ``payout_speed`` (once per step: the
        change of the payout speed since the last call is the winch's acceleration).
        step=False: the loads at an instant that is not a step's (the lift placed at the
        start, a state looked at): no part's wetting since the last call counts as its rate
        (the momentum form's slamming), whatever moved it."""
        self.parts.stepping[0] = 1.0 if step else 0.0
        self.build_up.follow(t)
        _step_kernel.lift_stage_kernel(t, self.model.opt.timestep, payout_speed, self.stage,
                                       self.compensator)
        self.parts.stepping[0] = 1.0

    @property
    def last(self) -> dict[str, float]:
        """The diagnostics of the last step (names with units, see _lift_kernel.OUTPUTS)."""
        return dict(zip(_lift_kernel.OUTPUTS, self.out.tolist(), strict=True))

    def channels(self) -> dict[str, float]:
        """The lift's outputs after a step, names with units: tip tension, sling tensions,
        payload position / velocity / orientation (quaternion), depth of its centre below the
        surface, submerged fraction, buoyancy, wave, drag, added-mass, slamming and exit forces
        (the loads of the step just taken), a passive compensator's stroke (m below
        mid-stroke), crane tip position."""
        m, d, h, o = self.model, self.data, self.handles, self.outputs[0]
        q = m.jnt_qposadr[m.body_jntadr[h.payload]]
        out = {"wire_tension_N": lift.wire_tension(d, h)}
        for i, adr in enumerate(h.sling_sensors):
            out[f"sling_{i + 1}_tension_N"] = float(d.sensordata[adr])
        for axis, v in zip("xyz", d.qpos[q:q + 3], strict=True):
            out[f"payload_{axis}_m"] = float(v)
        for axis, v in zip("xyz", d.qvel[h.payload_dof:h.payload_dof + 3], strict=True):
            out[f"payload_v{axis}_m_s"] = float(v)
        for k, v in zip(("qw", "qx", "qy", "qz"), d.qpos[q + 3:q + 7], strict=True):
            out[f"payload_{k}"] = float(v)
        out["payload_depth_m"] = float(o["depth_m"])
        out["submerged_fraction"] = float(o["submerged_fraction"])
        out["buoyancy_N"] = float(o["buoyancy_N"])
        for name in ("wave", "drag"):
            for axis in "xyz":
                out[f"{name}_force_{axis}_N"] = float(o[f"{name}_{axis}_N"])
        added = -self.parts.added[:3] @ d.qacc[h.payload_dof:h.payload_dof + 6]
        for axis, v in zip("xyz", added, strict=True):
            out[f"added_mass_force_{axis}_N"] = float(v)
        out["slamming_force_N"] = float(o["slamming_N"])
        out["exit_force_N"] = float(o["exit_N"])
        if self.compensator is not None:
            out["compensator_stroke_m"] = float(d.qpos[self.compensator.stroke_qpos])
        mujoco.mj_kinematics(m, d)  # the tip where it is now, not at the step's start
        for axis, v in zip("xyz", d.site_xpos[h.tip_site], strict=True):
            out[f"crane_tip_{axis}_m"] = float(v)
        return out


class LiftSimulation(SteppedModel):
    """The lift on a fixed crane base. Parameters: env (the shared Environment), params
    (LiftParameters), coefficients, dt, base (3,) world position of the crane base."""

    def __init__(self, env: Environment, params: lift.LiftParameters | None = None,
                 coefficients: PayloadCoefficients | None = None, dt: float = 0.005,
                 base=(0.0, 0.0, 2.0)) -> None:
        self.env = env
        self.parameters = params or lift.LiftParameters()
        spec = mujoco.MjSpec()
        spec.compiler.degree = False
        set_options(spec.option, dt, env.constants.g)
        lift.add_lift(spec, spec.worldbody.add_body(name="base", pos=list(base)), self.parameters)
        lift.add_seabed(spec, env.water_depth)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        lift.place_payload(self.model, self.data, self.parameters)
        self.lift = LiftLoads(self.model, self.data, env, self.parameters, coefficients)
        self.lift.settle()
        self.handles = self.lift.handles
        self.blocks = RootBlocks(self.model, self.data,  # the payload's, for its added mass
                                 [int(self.model.body_jntadr[self.handles.payload])])
        self._prepare_stepping()

    @property
    def last(self) -> dict:
        return self.lift.last

    def wire_tension(self) -> float:
        return lift.wire_tension(self.data, self.handles)

    def sling_tensions(self) -> np.ndarray:
        return self.data.sensordata[list(self.handles.sling_sensors)].copy()
