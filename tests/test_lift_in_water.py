"""The lift on a fixed crane base with the payload and wire loads from the Environment
(issue 4, in progress): static tension submerged, buoyancy while lowered through calm water,
drag in a steady current."""

import math

import mujoco
import numpy as np
import pytest

from seamujoco import Environment
from seamujoco.model import lift
from seamujoco.sim.lift_sim import LiftSimulation

RHO, G = 1025.0, 9.81
P = lift.LiftParameters()
HANG = P.crane_base[2] + P.crane_height - (P.wire_length + math.sqrt(P.sling_length**2 - 0.5)
                                           + 0.5)


def base_for(centre_z):
    """Crane base height that puts the payload's centre at ``centre_z`` (boom horizontal)."""
    return (0.0, 0.0, centre_z - HANG)


def wire_buoyancy(sim):
    """rho g A of the wire's links whose centres are below the water."""
    d, h = sim.data, sim.h
    seg = lift.wire_length(sim.model, h, P) / P.segments
    wet = sum(1 for b in h.wire_bodies if d.xipos[b][2] < 0.0)
    return RHO * G * math.pi * P.wire_diameter**2 / 4 * seg * wet


@pytest.mark.parametrize("centre_z", [-5.0, 0.0, 0.3, -0.2])
def test_static_tension_is_weight_minus_buoyancy(centre_z):
    sim = LiftSimulation(Environment.realise({}), P, base=base_for(centre_z))
    sim.run(20.0)
    weight = (P.payload_mass + P.hook_mass + P.wire_mass_per_length * P.wire_length) * G
    expected = weight - RHO * G * sim.last["submerged_volume_m3"] - wire_buoyancy(sim)
    assert sim.wire_tension() == pytest.approx(expected, rel=0.005)
    # and the submerged volume is that of the immersed height
    depth_of_bottom = -(sim.data.xpos[sim.h.payload][2] - 0.5)
    assert sim.last["submerged_volume_m3"] == pytest.approx(np.clip(depth_of_bottom, 0, 1),
                                                            abs=1e-9)


def test_buoyancy_follows_the_submerged_depth_while_lowering():
    sim = LiftSimulation(Environment.realise({}), P, base=base_for(1.0))
    sim.run(5.0)
    sim.payout_speed = 0.05
    rec = []
    sim.run(40.0, lambda s: rec.append((s.data.xpos[s.h.payload][2], s.last["buoyancy_N"])))
    z, buoyancy = np.array(rec).T
    immersed = np.clip(0.5 - z, 0.0, 1.0)
    assert immersed.max() == 1.0 and immersed.min() == 0.0  # it went through the surface
    np.testing.assert_allclose(buoyancy, RHO * G * immersed, atol=1e-6 * RHO * G)


def test_drag_in_a_steady_current_on_the_submerged_payload():
    """Steady current on the submerged payload: drag = 1/2 rho C_d A U^2 (2 %) once it hangs
    still in the stream (its own velocity is small; the relative velocity is used)."""
    sim = LiftSimulation(Environment.realise({"current": {"speed_m_s": 0.5}}), P,
                         base=base_for(-5.0))
    sim.run(60.0)
    v = np.zeros(6)
    mujoco.mj_objectVelocity(sim.model, sim.data, mujoco.mjtObj.mjOBJ_BODY, sim.h.payload, v, 0)
    relative = 0.5 - v[3]
    assert sim.last["drag_N"][0] == pytest.approx(0.5 * RHO * 1.05 * 1.0 * relative**2, rel=0.02)
    # the wire leans downstream: the payload sits downstream of the crane tip
    assert sim.data.xpos[sim.h.payload][0] > sim.data.site_xpos[sim.h.tip_site][0]


def test_outputs_per_step_carry_units_and_agree_with_the_model():
    sim = LiftSimulation(Environment.realise({"sea": {"hs_m": 1.0, "tp_s": 7.0},
                                              "current": {"speed_m_s": 0.5}}), P,
                         base=base_for(0.0))
    sim.run(5.0)
    out = sim.loads.channels()
    for key in ("wire_tension_N", "sling_1_tension_N", "sling_4_tension_N", "payload_z_m",
                "payload_v_x_m_s", "payload_qw", "payload_depth_m", "submerged_fraction",
                "buoyancy_N", "wave_force_z_N", "drag_force_x_N", "added_mass_force_z_N",
                "slamming_force_N", "crane_tip_z_m"):
        assert key in out and math.isfinite(out[key])
    assert out["wire_tension_N"] == sim.wire_tension()
    assert out["buoyancy_N"] == pytest.approx(RHO * G * out["submerged_fraction"], rel=1e-9)
    assert 0.0 < out["submerged_fraction"] < 1.0  # in the splash zone
    tip = sim.data.site_xpos[sim.h.tip_site]
    assert out["crane_tip_z_m"] == pytest.approx(tip[2])


def test_wind_drag_on_the_payload_in_air():
    """1/2 rho_air C_d A U^2 on the hanging payload in a steady 15 m/s wind (2 %), and the
    wind pushes the hanging load downwind."""
    wind = {"speed_m_s": 15.0, "profile": "uniform", "direction_deg": 90.0}
    sim = LiftSimulation(Environment.realise({"wind": wind}), P, base=base_for(10.0))
    sim.run(30.0)
    v = np.zeros(6)
    mujoco.mj_objectVelocity(sim.model, sim.data, mujoco.mjtObj.mjOBJ_BODY, sim.h.payload, v, 0)
    relative = 15.0 - v[4]
    assert sim.last["drag_N"][1] == pytest.approx(0.5 * 1.225 * 1.05 * 1.0 * relative**2,
                                                  rel=0.02)
    assert sim.data.xpos[sim.h.payload][1] > sim.data.site_xpos[sim.h.tip_site][1]
