"""An open-bottom cylinder's interior water (issue 30; seamujoco.hydro._parts_kernel notes):
the time its level takes to meet the outside's through the roof's vent against orifice
theory, the air pocket's lift against Archimedes, and the ready suction anchor's run."""

import math

import numpy as np
import pytest

from seamujoco import Environment
from seamujoco.hydro.parts import Part
from seamujoco.model import lift
from seamujoco.plant.lift_loads import LiftSimulation

RHO, G, RHO_AIR = 1025.0, 9.81, 1.225
R, LENGTH, WALL, VENT, CD = 2.5, 8.0, 0.05, 0.5, 0.6
INNER = math.pi * (R - WALL) ** 2


def _anchor(tip_depth):
    """The anchor held upright with its skirt's tip ``tip_depth`` below the calm surface."""
    part = Part("anchor", "cylinder", np.array([0.0, 0.0, LENGTH / 2]), np.eye(3),
                np.array([2 * R, 2 * R, LENGTH]), ends="open_bottom", vent_area=VENT,
                wall_thickness=WALL, vent_discharge=CD)
    params = lift.LiftParameters(payload_parts=(part,), payload_mass=60000.0,
                                 payload_radii=(2.0, 2.0, 2.0), sling_length=6.0,
                                 payload_cog=(0.0, 0.0, 3.0))
    sim = LiftSimulation(Environment.realise({}), params, base=(0.0, 0.0, 40.0))
    m, d, h = sim.model, sim.data, sim.handles
    q = m.jnt_qposadr[m.body_jntadr[h.payload]]
    d.qpos[q:q + 3] = (0.0, 0.0, -tip_depth)
    d.qpos[q + 3:q + 7] = (1.0, 0.0, 0.0, 0.0)
    d.qvel[:] = 0.0
    return sim


@pytest.mark.parametrize("start", [1.0, 6.0])
def test_the_interior_level_meets_the_outside_in_the_orifice_time(start):
    """Held with its tip 4 m down and its roof 4 m up, the interior level started 3 m under
    the outside's (lowered faster than the air could leave) or 2 m over it (lifted faster than
    it could enter): the air at the outside water's pressure at the level, p = rho g D, flows
    through the vent at Q = C_d A_v sqrt(2 p / rho_air), so dD/dt = -k sqrt(D) with
    k = (C_d A_v / A_i) sqrt(2 rho g / rho_air) and D reaches 0 at T = 2 sqrt(D_0) / k
    (1.70 s and 1.39 s). The step's explicit Euler meets it within 4 steps (0.02 s): it lands on
    the level once a step would pass it, within (k dt)^2 = 1e-4 m, 2 dt short of the analytic
    end, and lags by its own bias (found: 0.014 and 0.013 s early). The pocket's lift at
    the start is rho g A_i D_0 (Archimedes: the water it keeps out), to 1e-9, besides the
    half-wet steel's."""
    import mujoco

    sim = _anchor(4.0)
    m, d = sim.model, sim.data
    parts = sim.lift.parts
    mujoco.mj_forward(m, d)
    sim.lift.apply(0.0, step=False)
    assert parts.level[0] == pytest.approx(4.0, abs=1e-9)  # first wet: level with the outside
    parts.level[0] = start
    sim.lift.apply(0.0, step=False)
    steel = math.pi * (R**2 - (R - WALL) ** 2) * LENGTH + INNER * WALL  # roof inside the wall
    gap = 4.0 - start
    assert sim.last["buoyancy_N"] == pytest.approx(RHO * G * (0.5 * steel + INNER * gap),
                                                   rel=1e-9)
    k = CD * VENT / INNER * math.sqrt(2 * RHO * G / RHO_AIR)
    expected = 2.0 * math.sqrt(abs(gap)) / k
    dt = m.opt.timestep
    t = 0.0
    while abs(parts.level[0] - 4.0) > 1e-9 and t < 10 * expected:
        mujoco.mj_forward(m, d)
        sim.lift.apply(t)
        t += dt
    assert t == pytest.approx(expected, abs=4 * dt)
    sim.lift.apply(t)  # level with the outside: the air at rest
    assert sim.last["interior_flow_m3_s"] == pytest.approx(0.0, abs=1e-9)
    assert sim.last["interior_level_m"] == pytest.approx(4.0, abs=1e-9)


def test_the_air_pocket_of_a_submerged_anchor_lifts_by_its_volume():
    """Roof 2 m under water, 1 m of air left under it: the pocket keeps rho g A_i (1 m) of
    water out (to 1e-9 with the whole steel's buoyancy), and pushes its air out of the vent
    against the water over it at C_d A_v sqrt(2 rho g (1 m) / rho_air)."""
    import mujoco

    sim = _anchor(LENGTH + 2.0)
    m, d = sim.model, sim.data
    parts = sim.lift.parts
    mujoco.mj_forward(m, d)
    sim.lift.apply(0.0, step=False)
    parts.level[0] = LENGTH - WALL - 1.0
    sim.lift.apply(0.0, step=False)
    steel = math.pi * (R**2 - (R - WALL) ** 2) * LENGTH + INNER * WALL  # roof inside the wall
    assert sim.last["buoyancy_N"] == pytest.approx(RHO * G * (steel + INNER * 1.0), rel=1e-9)
    assert sim.last["interior_flow_m3_s"] == pytest.approx(
        CD * VENT * math.sqrt(2 * RHO * G * 1.0 / RHO_AIR), rel=1e-9)


def test_the_ready_suction_anchor_fills_as_it_goes_down(tmp_path):
    """scenarios/suction_anchor.toml in calm water, its first 80 s: payload.csv has the
    interior columns; while the roof is above the water the interior level stays within 2 cm
    of the outside's (a 0.5 m^2 hatch passes the air of the 0.2 m/s descent, Q = 3.8 m^3/s,
    at 1 cm of head, Q^2 rho_air / (2 (C_d A_v)^2 rho g)), and once the roof is under it is
    full to the roof's underside. (In the scenario's waves it lags the surface's motion
    relative to the anchor by up to 0.3 m: the head that passes that flow.)"""
    import subprocess
    import sys
    from pathlib import Path

    from seamujoco.io.files import read_csv

    root = Path(__file__).resolve().parents[2]
    case = tmp_path / "anchor.toml"
    case.write_text(f'include = "{root / "scenarios" / "suction_anchor.toml"}"\n'
                    "duration_s = 80.0\n[sea]\nspectrum = \"none\"\n[output]\nplots = false\n")
    result = subprocess.run([sys.executable, "-m", "seamujoco", "run", str(case), "--out",
                             str(tmp_path / "out")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    payload = read_csv(tmp_path / "out" / "payload.csv")
    level, depth = payload["interior_level_m"], payload["payload_depth_m"]
    roof_dry = (depth > 0.5) & (depth < LENGTH - 0.5)
    assert roof_dry.sum() > 50
    assert np.abs(level[roof_dry] - depth[roof_dry]).max() < 0.02
    assert level[depth > LENGTH + 0.5] == pytest.approx(LENGTH - WALL, abs=1e-9)
