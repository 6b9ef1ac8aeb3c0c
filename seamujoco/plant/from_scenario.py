"""A scenario's physics, mapped in one place: the vessel's data, the lifting system's
parameters, the payload's coefficients and the DP, and the plant built from them. ``run``,
``render``, ``cosim`` and ``study`` all take them from here, so that a key read differently
in two places cannot happen.

The vessel takes its constants and depth from the shared environment it will sit in: the
values every other model sees."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from seamujoco.control.dp_loop import DPSimulation
from seamujoco.environment import Environment
from seamujoco.errors import InputError
from seamujoco.hydro.vessel import VesselData, vessel_data
from seamujoco.model import lift
from seamujoco.plant.lift_loads import PayloadCoefficients
from seamujoco.plant.plant import Plant
from seamujoco.scenario import Scenario


def vessel_for(sc: Scenario, env: Environment) -> VesselData:
    """The vessel's hull, mass, hydrostatics and hydrodynamic database in ``env``."""
    return vessel_data(sc.vessel, rho=env.constants.rho_water, g=env.constants.g,
                       water_depth=env.water_depth)


def require_steppable_payload(sc: Scenario) -> None:
    """What the step cannot carry yet is refused in one line, never run as something else:
    other than four pad-eyes for [slings]' four slings, a BEM added mass for the paper's
    box."""
    p = sc.payload
    if p.parts is None and p.added_mass_method != "parts":
        raise InputError(f"payload.added_mass_method = {p.added_mass_method!r}: solves a "
                         "payload of parts ([[payload.parts]]); the paper's box takes "
                         "payload.added_mass (C_a on rho V)")
    eyes = sling_pad_eyes(sc)
    if sc.rigging is None and eyes is not None and len(eyes) != lift.SLINGS:
        raise InputError(f"payload.pad_eyes: {len(eyes)} given for the slings; [slings] hangs the "
                         f"payload on {lift.SLINGS}, one to each pad-eye ([[rigging.slings]] "
                         "names the pad-eyes of any other number)")


def sling_pad_eyes(sc: Scenario) -> dict | None:
    """The pad-eyes [slings]' four slings hook onto: those no tugger line takes (None: the
    top corners)."""
    tugged = {t.pad_eye for t in sc.tuggers}
    eyes = {name: v for name, v in (sc.payload.pad_eyes or {}).items() if name not in tugged}
    return eyes or None


def _payload_parts(sc: Scenario) -> dict:
    """The LiftParameters of a payload of parts: the parts, their inertia about the centre
    of gravity (where the radii of gyration are not given), the 6 x 6 added mass by BEM
    ("capytaine") and the pad-eyes; nothing for the paper's box."""
    p, c = sc.payload, sc.constants
    if p.parts is None:
        eyes = sling_pad_eyes(sc)
        return {"pad_eyes": None if eyes is None else tuple(tuple(v) for v in eyes.values())}
    from seamujoco.hydro import parts as payload_parts

    pieces = payload_parts.parts_of(p, Path("."))
    props = payload_parts.mass_properties(p, pieces, c.rho_water, c.g)
    i = props.inertia
    whole = (payload_parts.cached_added_mass_by_bem(pieces, props, c.rho_water)
             if p.added_mass_method == "capytaine" else None)
    return {"payload_parts": tuple(pieces), "payload_added_mass": whole,
            "payload_inertia": None if p.radii_of_gyration_m is not None else (
                i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]),
            "pad_eyes": None if sling_pad_eyes(sc) is None else tuple(
                tuple(v) for v in sling_pad_eyes(sc).values())}


def lift_parameters(sc: Scenario) -> lift.LiftParameters:
    """The lifting system of a scenario (SI, radians)."""
    require_steppable_payload(sc)
    c, w, s, p = sc.cable, sc.crane, sc.slings, sc.payload
    params = lift.LiftParameters(
        crane_base=tuple(sc.vessel.named_points[w.base_point]), crane_height=w.height_m,
        boom_length=w.boom_length_m, pedestal_mass=w.pedestal_mass_kg, boom_mass=w.boom_mass_kg,
        jib_length=w.jib_length_m or 0.0, jib_mass=w.jib_mass_kg, knuckle=w.knuckle_rad,
        wire_length=c.length_m, segments=c.segments,
        axial_segments=c.axial_segments, shortest_length=sc.shortest_wire_length(),
        wire_diameter=c.diameter_m, wire_fill_factor=c.fill_factor,
        wire_mass_per_length=c.mass_per_length_kg_m, wire_ea=c.ea_N,
        wire_damping_ratio=c.damping_ratio, wire_joint_damping=c.joint_damping_N_m_s_rad,
        hook_mass=c.hook_mass_kg, hook_volume=c.hook_volume_m3,
        hook_drag_area=c.hook_drag_area_m2, sling_length=s.length_m, sling_ea=s.ea_N,
        payload_size=tuple(p.size_m), payload_mass=p.mass_kg, compensator=_compensator(sc),
        payload_cog=tuple(p.centre_of_gravity_m), slew=w.slew_rad, luff=w.luff_rad,
        payload_radii=None if p.radii_of_gyration_m is None else tuple(p.radii_of_gyration_m),
        tuggers=tuple((tuple(sc.vessel.named_points[t.vessel_point]), tuple(p.pad_eyes[t.pad_eye]),
                       t.tension_N, t.max_speed_m_s, t.ea_N) for t in sc.tuggers),
        tugger_names=tuple(t.name for t in sc.tuggers),
        rigging=None if sc.rigging is None else tuple(
            (tuple(p.pad_eyes[r.pad_eye]), r.length_m, r.ea_N) for r in sc.rigging.slings),
        spreader=None if sc.rigging is None or sc.rigging.spreader is None else (
            sc.rigging.spreader.length_m, sc.rigging.spreader.mass_kg,
            sc.rigging.spreader.upper_sling_length_m, sc.rigging.spreader.upper_sling_ea_N),
        **_payload_parts(sc))
    if p.start == "deck":
        params = replace(params, deck_origin=_deck_origin(sc, params))
    return params


DECK_REACH = 0.1  # m: the crane tip over the deck start's hook point, at most this far off
DECK_SLACK = lift.DECK_SLACK


def _deck_origin(sc: Scenario, params: lift.LiftParameters) -> tuple:
    """Where the payload's origin rests for start = "deck" (vessel frame, the payload level
    with it): its footprint's middle on the deck point, its lowest point on the deck point's
    height. The slings just taut (DECK_SLACK short of it) put the hook over it; the crane's
    tip must stand over the hook (DECK_REACH) and cable.length_m reach down to it (1 cm):
    else one line that says by how much."""
    import math

    import numpy as np

    low, high = params.payload_bounds
    deck = np.array(sc.vessel.named_points[sc.payload.deck_point], float)
    origin = deck - np.array([(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, low[2]])
    hook = origin + params.taut_hook_point - np.array([0.0, 0.0, DECK_SLACK])
    w = sc.crane
    reach, height = sc.crane_tip()
    base = sc.vessel.named_points[w.base_point]
    tip = np.array([base[0] + reach * math.cos(w.slew_rad), base[1] + reach * math.sin(w.slew_rad),
                    height])
    off = float(np.hypot(*(tip[:2] - hook[:2])))
    if off > DECK_REACH:
        raise InputError(f"payload.deck_point: the crane's tip is {off:.2f} m from over the hook "
                         f"at ({hook[0]:.2f}, {hook[1]:.2f}) m; slew or luff the crane over it "
                         "(crane.slew_deg, crane.luff_deg, crane.knuckle_deg) or move the deck "
                         "point")
    length = tip[2] - hook[2]
    if abs(length - sc.cable.length_m) > 0.01:
        raise InputError(f"cable.length_m: {sc.cable.length_m:g} m; with the payload on "
                         f"{sc.payload.deck_point!r} and the rigging just taut it is "
                         f"{length:.3f} m")
    return tuple(origin)


def _compensator(sc: Scenario) -> lift.PassiveCompensator | None:
    w = sc.winch
    if w.compensation != "passive":
        return None
    return lift.PassiveCompensator(
        stroke=w.compensator_stroke_m, area=w.compensator_piston_area_m2,
        volume=w.compensator_gas_volume_m3, index=w.compensator_polytropic_index,
        damping=w.compensator_damping_N_s_m, mass=w.compensator_mass_kg)


def payload_coefficients(sc: Scenario) -> PayloadCoefficients:
    """The payload's and the wire's hydrodynamic coefficients."""
    p, c = sc.payload, sc.cable
    return PayloadCoefficients(drag=tuple(p.drag), added_mass=p.added_mass, slamming=p.slamming,
                               exit=p.exit, slam_depth_fraction=p.slam_depth_fraction,
                               wire_drag_normal=c.drag_normal,
                               wire_drag_tangential=c.drag_tangential, wind_drag=p.wind_drag,
                               wire_added_mass=c.added_mass,
                               hook_added_mass=c.hook_added_mass)


def build_plant(sc: Scenario, env: Environment, dt: float | None = None,
                vessel: VesselData | None = None, **options) -> Plant:
    """The vessel with its lift for ``sc`` in ``env``, at the time step ``dt`` (default the
    scenario's); ``vessel``: its data where already made; ``options``: Plant's."""
    return Plant(vessel or vessel_for(sc, env), env,
                 sc.solver.timestep_s if dt is None else dt, sc.solver.integrator,
                 lift_params=lift_parameters(sc),
                 lift_coefficients=payload_coefficients(sc), **options)


def dp_for(sc: Scenario, sim: Plant) -> DPSimulation:
    """The DP of ``sc`` on ``sim``'s vessel, its wave filter tuned to the sea's peak period."""
    peak_period = sc.sea.tp_s or sc.sea.wave_period_s or 10.0
    return DPSimulation(sim, sc.dp, peak_period=peak_period, seed=sc.seed)
