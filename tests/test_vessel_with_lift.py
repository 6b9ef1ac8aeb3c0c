"""The lifting system on the vessel (issue 4): the crane's reactions act on the
hull. In calm water, the submerged payload's buoyancy lifts and heels the barge as its
hydrostatic stiffness predicts."""

import math

import numpy as np
import pytest

from seamujoco import Environment
from seamujoco.hydro.vessel import vessel_data
from seamujoco.model import lift
from seamujoco.scenario import Scenario
from seamujoco.sim.vessel_sim import VesselSimulation

RHO, G = 1025.0, 9.81


def test_submerged_payload_relieves_the_hull_as_the_hydrostatics_predict():
    vessel = vessel_data(Scenario().vessel)
    params = lift.LiftParameters()
    sim = VesselSimulation(vessel, Environment.realise({}), 0.005, lift_params=params)
    sim.run(30.0)
    # the payload hangs 8 m deep: its buoyancy, the hook's and the wet wire's unload the tip
    relief = (params.payload_mass + params.hook_mass
              + params.wire_mass_per_length * params.wire_length) * G - lift.wire_tension(
        sim.data, sim.lift.h)
    wet_wire = -sim.data.xpos[sim.lift.h.hook][2]
    displaced = (1.0 + params.hook_displacement
                 + math.pi * params.wire_diameter**2 / 4 * wet_wire)
    assert relief == pytest.approx(RHO * G * displaced, rel=0.01)
    # an upward force at the tip (x 10.5 m, y -4.5 m): heave, roll and pitch from C
    tip = np.array(params.crane_base[:2]) + np.array([params.boom_length, 0.0])
    load = np.array([relief, tip[1] * relief, -tip[0] * relief])
    c = vessel.hydrostatics.stiffness[np.ix_([2, 3, 4], [2, 3, 4])]
    expected = np.linalg.solve(c, load)
    x, y, z, roll, pitch, yaw = sim.motions()
    np.testing.assert_allclose([z, roll, pitch], expected, rtol=0.05,
                               atol=0.02 * np.abs(expected).max())
    assert abs(x) < 0.01 and abs(y) < 0.01 and abs(math.degrees(yaw)) < 0.01


def test_payload_set_down_on_the_deck_rests_on_it():
    """Lowered over the deck (crane slewed inboard) and the wire paid out slack: the deck
    carries the payload's weight through MuJoCo's contacts (1 %), the slings go slack."""
    import mujoco

    vessel = vessel_data(Scenario().vessel)
    params = lift.LiftParameters(wire_length=4.5)
    sim = VesselSimulation(vessel, Environment.realise({}), 0.005, lift_params=params)
    sim.payout_speed = 0.2
    sim.run(7.0)
    sim.payout_speed = 0.0
    sim.run(8.0)
    m, d = sim.model, sim.data
    hull = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "hull")
    box = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "payload_box")
    normal = 0.0
    f = np.zeros(6)
    for i in range(d.ncon):
        if {d.contact[i].geom1, d.contact[i].geom2} == {hull, box}:
            mujoco.mj_contactForce(m, d, i, f)
            normal += f[0]
    assert normal == pytest.approx(params.payload_mass * G, rel=0.01)
    assert d.sensordata[list(sim.lift.h.sling_sensors)].max() == 0.0
