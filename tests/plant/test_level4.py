"""Level 4 in the step (issue 33): the thrusters publish their jets and deliver their losses
(seamujoco.plant.thrusters.JetPublisher), the payload in a thruster's wash against hand
Morison with the jet's velocity, and the DP holding station with more thrust when the jets
are on."""

import math
from pathlib import Path

import numpy as np
import pytest
from helpers.fixed_base import P, base_for

from seamujoco import Environment
from seamujoco.control.allocation import ThrustAllocator, Thruster
from seamujoco.environment import jets
from seamujoco.plant.lift_loads import LiftSimulation, current_table
from seamujoco.plant.thrusters import (
    AXIAL_INFLOW,
    DELIVERED,
    INFLOW_FACTOR,
    SUBMERGENCE_FACTOR,
    JetPublisher,
    ThrusterPlant,
)

RHO = 1025.0
DIAMETER = 2.0
CALM = Environment.realise({})  # no waves, no current, no wind


def _publisher(xs, heights, ys=None, env=CALM):
    """Azimuth thrusters at xs (m, forward), ys (m, to port; default on the centreline) and
    heights (m, vessel frame) on a vessel at rest at the origin, each pushing the vessel
    forward with 100 kN."""
    ys = [0.0] * len(xs) if ys is None else ys
    layout = [Thruster(f"t{i}", "azimuth", x, -y, 200e3, 1e6)
              for i, (x, y) in enumerate(zip(xs, ys, strict=True))]
    plant = ThrusterPlant(ThrustAllocator(layout, 50.0), [1.0] * len(xs), heights)
    plant.force[0::2] = 100e3  # the surge components
    qpos, qvel = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), np.zeros(6)
    return plant, JetPublisher(plant, [DIAMETER] * len(xs), env, qpos, qvel, current_table(env))


def _disc_mean_inflow(jet_origin, disc_x: float, thrust: float) -> float:
    """The fore jet's axial speed averaged over the aft disc (facing -x at disc_x, its centre
    on the jet's axis), by a fine polar trapezoid of jets.jet_velocity."""
    r = np.linspace(0.0, DIAMETER / 2, 801)
    theta = np.linspace(0.0, 2.0 * np.pi, 721)[:-1]
    radius, angle = np.meshgrid(r, theta)
    points = np.column_stack([np.full(radius.size, disc_x), (radius * np.cos(angle)).ravel(),
                              jet_origin[2] + (radius * np.sin(angle)).ravel()])
    u = -jets.jet_velocity(points, jet_origin, (-1.0, 0.0, 0.0), thrust, DIAMETER,
                           RHO)[:, 0].reshape(radius.shape)
    return float(np.trapezoid(u.mean(axis=0) * 2.0 * np.pi * r, r) / (np.pi * DIAMETER**2 / 4))


@pytest.mark.parametrize("spacing", [2.0, 5.0, 10.0])
def test_a_thruster_in_anothers_jet_loses_what_momentum_theory_gives(spacing):
    """Two thrusters in line, the aft one spacing x D behind the other in its jet: the aft one's
    axial inflow is the fore one's jet velocity averaged over its disc (against a fine polar
    integral of jets.jet_velocity: 0.2 %, the 7-point rule's error being 0.05 %) and it keeps
    the thrust momentum theory gives at the same power (jets.delivered_thrust, 0.1 %); the fore
    one keeps all. The kept fractions are those of the kernels' own tandem test (0.655,
    0.728, 0.808), printed beside the ABS tandem curve, which is not asserted (a different
    model: empirical, with the hull and swirl)."""
    plant, publisher = _publisher([0.0, -spacing * DIAMETER], [-5.0, -5.0])
    publisher.update(0.0)  # the jets are thrown
    publisher.update(0.0)  # the aft thruster meets the fore one's jet
    state = publisher.state
    inflow = _disc_mean_inflow((0.0, 0.0, -5.0), -spacing * DIAMETER, 100e3)
    assert state[1, AXIAL_INFLOW] == pytest.approx(inflow, rel=2e-3)
    _, kept, _ = jets.delivered_thrust(100e3, DIAMETER, RHO, inflow, 1.0)
    assert state[1, INFLOW_FACTOR] == pytest.approx(kept, rel=1e-3)
    assert state[0, INFLOW_FACTOR] == 1.0 and state[0, DELIVERED] == pytest.approx(100e3)
    assert 0.0 < kept < 1.0
    # the loads the step applies carry the losses: the aft thruster's surge component
    assert plant.load[2, 0] == pytest.approx(state[1, INFLOW_FACTOR], rel=1e-12)
    assert plant.load[0, 0] == 1.0
    print(f"x/D {spacing:g}: momentum theory keeps {kept:.3f}, "
          f"ABS {float(jets.abs_tandem_fraction(spacing)):.3f}")


@pytest.mark.parametrize(("height", "fraction"), [(-5.0, 1.0), (0.0, 0.5), (1.0, 0.0),
                                                  (-0.5, None)])
def test_a_disc_at_the_surface_delivers_its_submerged_fraction(height, fraction):
    """A disc deep down delivers all, its centre on the calm surface half, a radius above it
    none; in between the circular segment below the surface (the hand area of a segment)."""
    _, publisher = _publisher([0.0, 0.0], [height, -5.0], ys=[0.0, 20.0])  # one deep, aside
    publisher.update(0.0)
    if fraction is None:  # centre half a radius... here 0.5 m = R / 2 below the surface
        r, h = DIAMETER / 2, 0.5
        fraction = (math.pi * r * r - (r * r * math.acos(h / r) - h * math.sqrt(r * r - h * h))) \
            / (math.pi * r * r)
    assert publisher.state[0, SUBMERGENCE_FACTOR] == pytest.approx(fraction, abs=1e-12)
    assert publisher.state[0, DELIVERED] == pytest.approx(100e3 * fraction, rel=1e-12, abs=1e-6)
    # a jet with nothing delivered is no jet
    assert (publisher.sources[0, 7] == 0.0) == (fraction == 0.0)


def test_a_payload_hanging_in_a_thrusters_wash_feels_morisons_drag_of_the_jet():
    """The payload hangs 5 m down, a thruster's disc 20 m upstream at its depth throws its jet
    along +x at it: the payload's drag is 1/2 rho C_D A |u| u with the jet's velocity u at its
    centre (exactly, the payload at rest at the start; 2 % once it hangs still in the wash,
    its small velocity taken off as in the current test); the hook, higher up and off the jet's
    axis, feels its share too."""
    sim = LiftSimulation(CALM, P, base=base_for(-5.0))
    centre = sim.data.xipos[sim.handles.payload].copy()
    origin = centre - (20.0, 0.0, 0.0)
    sources = jets.jet_source(origin, (1.0, 0.0, 0.0), 100e3, DIAMETER, RHO)[None, :]
    sim.lift.see_jets(sources)
    sim.lift.apply(sim.data.time, step=False)
    u = jets.jet_velocity([centre], origin, (1.0, 0.0, 0.0), 100e3, DIAMETER, RHO)[0, 0]
    assert u > 1.0
    assert sim.last["drag_x_N"] == pytest.approx(0.5 * RHO * 1.05 * 1.0 * u * u, rel=1e-9)
    hook = sim.data.xpos[sim.handles.hook]
    uh = jets.jet_velocity([hook], origin, (1.0, 0.0, 0.0), 100e3, DIAMETER, RHO)[0, 0]
    assert sim.data.xfrc_applied[sim.handles.hook][0] == pytest.approx(
        0.5 * RHO * P.hook_drag * uh * uh, rel=1e-9)
    sim.run(60.0)
    centre = sim.data.xipos[sim.handles.payload]
    assert centre[0] > sim.data.site_xpos[sim.handles.tip_site][0]  # it leans downstream
    u = jets.jet_velocity([centre], origin, (1.0, 0.0, 0.0), 100e3, DIAMETER, RHO)[0, 0]
    relative = u - sim.data.cvel[sim.handles.payload][3]
    assert sim.last["drag_x_N"] == pytest.approx(0.5 * RHO * 1.05 * 1.0 * relative**2, rel=0.02)


def test_jets_that_do_not_reach_the_lift_change_nothing_to_the_bit():
    """The lift in waves and current with a jet aimed away from it (the payload upstream of
    the disc) and one at zero thrust steps exactly as the lift with no jets at all: level 4
    adds nothing where the jets are not (the paper's cases keep their figures)."""
    env = Environment.realise({"sea": {"spectrum": "jonswap", "hs_m": 1.0, "tp_s": 7.0,
                                       "components": 20}, "current": {"speed_m_s": 0.5}})
    runs = []
    for with_jets in (False, True):
        sim = LiftSimulation(env, P, base=base_for(-2.0))
        if with_jets:
            centre = sim.data.xipos[sim.handles.payload]
            sim.lift.see_jets(np.array([
                jets.jet_source(centre + np.array([5.0, 0.0, 0.0]), (1.0, 0.0, 0.0), 100e3, DIAMETER, RHO),
                jets.jet_source(centre - np.array([5.0, 0.0, 0.0]), (1.0, 0.0, 0.0), 0.0, DIAMETER, RHO)]))
        sim.run(2.0)
        runs.append(sim.data.qpos.copy())
    assert np.array_equal(runs[0], runs[1])


@pytest.fixture(scope="module")
def station_keeping():
    """The barge on DP in a 1 m/s current and 5 m/s wind for 300 s, jets off and on."""
    from seamujoco.control.dp_loop import DPSimulation
    from seamujoco.hydro.vessel import vessel_data
    from seamujoco.plant.plant import Plant
    from seamujoco.scenario import Scenario

    barge = vessel_data(Scenario().vessel)
    env = Environment.realise({"current": {"speed_m_s": 1.0, "direction_deg": 30.0},
                               "wind": {"speed_m_s": 5.0, "direction_deg": 60.0}})
    out = {}
    for on in (False, True):
        dp = DPSimulation(Plant(barge, env, 0.01), Scenario(dp={"jets": on}).dp)
        dp.run(300.0)
        out[on] = dp
    return env, out


def test_with_jets_the_dp_holds_station_with_more_thrust(station_keeping):
    """With the jets on the barge stays on station (within 5 cm, as without), the thrust it
    delivers balances the same steady load (the same tau to 0.5 %), and its thrusters are
    commanded more for it: each delivers its open-water thrust times its inflow factor, and
    the sum commanded grows by what the losses take."""
    _, runs = station_keeping
    off, on = runs[False].history(), runs[True].history()
    for h in (off, on):
        assert np.hypot(h["eta_measured"][:, 0], h["eta_measured"][:, 1]).max() < 0.05
    np.testing.assert_allclose(on["tau_actual"].mean(axis=0), off["tau_actual"].mean(axis=0),
                               rtol=5e-3)
    assert (np.abs(on["thrust_N"]).sum(axis=1).mean()
            > 1.1 * np.abs(off["thrust_N"]).sum(axis=1).mean())
    assert np.all(on["inflow_factor"] < 1.0) and np.all(on["submergence_factor"] == 1.0)
    np.testing.assert_allclose(np.abs(on["thrust_delivered_N"]),
                               on["thrust_open_water_N"] * on["inflow_factor"], rtol=1e-9)


def test_a_thrusters_inflow_is_the_current_along_its_jet(station_keeping):
    """In a current with no waves, on station (the vessel still), each thruster's axial inflow
    is the current at its disc along its jet's axis (the other jets pass it by: 2 %)."""
    env, runs = station_keeping
    publisher = runs[True].jets
    sources = publisher.sources
    current = env.current_velocity(sources[:, :3])
    along = np.einsum("ij,ij->i", current, sources[:, 3:6])
    np.testing.assert_allclose(publisher.state[:, AXIAL_INFLOW], along, rtol=0.02)


def test_a_run_with_jets_writes_the_losses_the_levels_and_the_jets_plot(tmp_path):
    """The quick lift with jets (scenarios/quick_jets.toml) for 4 s: dp.csv has each
    thruster's commanded and delivered thrust and both factors; the summary's mean and worst
    loss are those of dp.csv's factors from the statistics' start; the vessel and the lift
    declare level 4 (the run's level); plots/jets.png is written."""
    from seamujoco import load_scenario, run

    sc = load_scenario(Path(__file__).resolve().parents[2] / "scenarios" / "quick_jets.toml")
    sc = sc.model_copy(update={"duration_s": 4.0})
    result = run(sc, tmp_path / "run", progress=False)
    assert result.status == "completed"
    dp, stats = result.tables["dp"], result.summary["statistics"]
    names = [t.name for t in sc.vessel.thrusters]
    keep = dp["time_s"] >= stats["statistics_from_s"] - 1e-9
    loss = np.concatenate([1.0 - dp[f"{n}_inflow_kept_fraction"][keep]
                           * dp[f"{n}_disc_submerged_fraction"][keep] for n in names])
    assert stats["thrust_loss"]["mean"] == pytest.approx(loss.mean(), rel=1e-12)
    assert stats["thrust_loss"]["worst"] == pytest.approx(loss.max(), rel=1e-12)
    assert 0.0 < loss.mean() < loss.max() < 1.0
    for n in names:
        assert {f"{n}_thrust_commanded_N", f"{n}_thrust_delivered_N"} <= set(dp)
    levels = {m["name"]: m["level"] for m in result.summary["models"]}
    assert set(levels.values()) == {4}
    assert result.summary["cosimulation_level"]["level_name"] == "PROPULSOR_INTERACTION"
    assert (tmp_path / "run" / "plots" / "jets.png").stat().st_size > 10_000


def test_the_position_offset_is_the_largest_distance_from_the_set_point_held():
    """summary's max_position_offset_m: the vessel's recorded north and east against the set
    point the DP held at each record (a step of the set point at 5 s), from the statistics'
    start: a hand case on a circle of 3 m about the first set point, then 1 m about the
    second."""
    from seamujoco.runs.outputs import position_offset

    t = np.linspace(0.0, 10.0, 1001)
    angle = 2.0 * np.pi * t / 2.5
    radius = np.where(t < 5.0, 3.0, 1.0)
    centre_n, centre_e = np.where(t < 5.0, 1.0, 4.0), np.where(t < 5.0, 2.0, -1.0)
    vessel = {"time_s": t, "north_m": centre_n + radius * np.cos(angle),
              "east_m": centre_e + radius * np.sin(angle)}
    td = np.arange(0.0, 10.0, 0.1)
    dp = {"time_s": td, "north_set_m": np.where(td < 5.0 - 1e-9, 1.0, 4.0),
          "east_set_m": np.where(td < 5.0 - 1e-9, 2.0, -1.0)}
    assert position_offset(vessel, dp, 0.0) == pytest.approx(3.0, rel=1e-12)
    assert position_offset(vessel, dp, 5.0) == pytest.approx(1.0, rel=1e-12)
    assert position_offset({}, dp, 0.0) is None
