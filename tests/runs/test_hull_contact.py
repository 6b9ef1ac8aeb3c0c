"""A payload swung against the hull's side (issue 31): MuJoCo's contact between the payload and
the hull, its impulse against the payload's change of momentum."""

from pathlib import Path

import mujoco
import numpy as np
import pytest

from seamujoco import Environment, load_scenario
from seamujoco.plant.from_scenario import build_plant, vessel_for
from seamujoco.runs.outputs import payload_contact_force


def _calm_lift(tmp_path, name: str, changes: str):
    """The quick lift's plant in calm water, no current or wind, with the scenario lines
    ``changes`` (its crane and cable) on top."""
    root = Path(__file__).resolve().parents[2]
    case = tmp_path / f"{name}.toml"
    case.write_text(f'include = "{root / "scenarios" / "quick.toml"}"\n'
                    '[sea]\nspectrum = "none"\n[current]\nspeed_m_s = 0.0\n'
                    '[wind]\nspeed_m_s = 0.0\n' + changes)
    sc = load_scenario(case)
    env = Environment.realise(sc)
    return build_plant(sc, env, vessel=vessel_for(sc, env))


def _swing(sim, axis: int, speed: float, contact) -> tuple[float, float, float, float, set]:
    """The payload started at ``speed`` m/s along world ``axis`` and stepped until a contact
    that began has ended: (the contact's impulse, the slings' pull along the axis over it,
    N s, the payload's velocity along the axis just before it and after, the geoms of other
    bodies in contact meanwhile). contact(): the contact's force on the payload after a
    step, N (payload_contact_force's). The slings' pull is their tensions towards the hook
    at each step's start."""
    m, d, h = sim.model, sim.data, sim.lift.handles
    dof = h.payload_dof
    d.qvel[dof + axis] = speed
    mujoco.mj_forward(m, d)
    dt = m.opt.timestep
    corners = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"corner_{i}") for i in range(4)]
    hook = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "hook_point")

    def slings_pull() -> float:
        total = 0.0
        for sensor, corner in zip(h.sling_sensors, corners, strict=True):
            along = d.site_xpos[hook] - d.site_xpos[corner]
            total += float(d.sensordata[sensor]) * along[axis] / np.linalg.norm(along)
        return total

    impulse, slings, before, after, touched, others = 0.0, 0.0, None, None, False, set()
    for _ in range(int(2.0 / dt)):
        velocity = float(d.qvel[dof + axis])
        pull = slings_pull()
        sim.advance(1)
        force = contact()
        others |= {int(g) for i in range(d.ncon)
                   for g in (d.contact[i].geom1, d.contact[i].geom2)
                   if m.geom_bodyid[g] != h.payload}
        if force > 0.0 and not touched:
            touched, before = True, velocity
        if touched:
            impulse += force * dt
            slings += pull * dt
        if touched and force == 0.0:
            after = float(d.qvel[dof + axis])
            break
    assert touched and after is not None
    return impulse, slings, before, after, others


def test_a_payload_swung_against_the_hull_side_takes_an_impulse_of_m_dv(tmp_path):
    """The quick lift in calm water with the boom over the side so that the 1 m cube hangs
    0.2 m clear of the barge's side, started towards it at 0.8 m/s: the contact's impulse
    (its normal force summed over the steps) against the payload's momentum balance across
    the hull's normal (y), m dv less the slings' pull over the contact (their tensions along
    their directions: the pendulum's restoring force, 4 % of it here), within 1 % (the air's
    drag, 0.4 N, is left out)."""
    sim = _calm_lift(tmp_path, "side", '[crane]\nslew_deg = -90.0\nboom_length_m = 1.0\n')
    m, d, h = sim.model, sim.data, sim.lift.handles
    side = -sim.vessel.geometry.beam / 2
    gap = (d.xpos[h.payload][1] + 0.5) - side  # the cube's inner face to the hull's side
    assert gap == pytest.approx(-0.2, abs=0.05)  # outboard of it (y negative) by 0.2 m
    impulse, slings, before, after, _ = _swing(  # towards the hull (+y)
        sim, 1, 0.8, lambda: payload_contact_force(m, d, h.payload, sim.handles.body)[1])
    momentum = 5000.0 * (before - after) + slings  # m dv = pull - contact, y
    assert abs(slings) > 0.02 * impulse  # the slings' share is there, and counted
    assert impulse == pytest.approx(momentum, rel=0.01)


def test_a_payload_swung_against_the_crane_column_takes_an_impulse_of_m_dv(tmp_path):
    """The crane's rods collide with the payload (not with the hull they stand on): the cube
    hung 0.2 m clear of the column on a 1 m boom, started towards it at 0.8 m/s, takes from
    it the impulse of its momentum balance along x (m dv less the slings' pull over the
    contact) within 1 %; the contacts are with the column's geom alone."""
    sim = _calm_lift(tmp_path, "column", '[crane]\nslew_deg = 0.0\nboom_length_m = 1.0\n'
                     '[cable]\nlength_m = 2.0\n')
    m, d, h = sim.model, sim.data, sim.lift.handles
    column = int(m.body_geomadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "crane_slew")])
    gap = (d.xpos[h.payload][0] - 0.5) - (d.geom_xpos[column][0] + 0.3)
    assert gap == pytest.approx(0.2, abs=0.05)
    impulse, slings, before, after, others = _swing(  # towards the column (-x)
        sim, 0, -0.8, lambda: payload_contact_force(m, d, h.payload, sim.handles.body)[0])
    assert others == {column}
    momentum = 5000.0 * (after - before) - slings  # m dv = contact + pull, along x
    assert impulse == pytest.approx(momentum, rel=0.01)
