"""The rigging of issue 31 (its first part): 1 to 16 slings of their own lengths and EA to the
payload's pad-eyes, the payload hung as statics says, checked against statics worked out here
(a body hung from one point: its centre of gravity under the hook)."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import fsolve

from seamujoco import Environment
from seamujoco.io.files import read_csv
from seamujoco.model import lift
from seamujoco.plant.lift_loads import LiftSimulation

G = 9.81
ROOT = Path(__file__).resolve().parents[2]


def _hung(rigging, mass=5000.0):
    params = lift.LiftParameters(rigging=tuple(rigging), payload_mass=mass)
    env = Environment.realise({})
    return LiftSimulation(env, params, base=(0.0, 0.0, 60.0))


def test_two_unequal_slings_tilt_the_payload_as_a_body_hung_from_one_point():
    """Slings of 2.0 m and 2.3 m to pad-eyes 1 m apart, 0.5 m over the centre of gravity:
    hung from one point the centre of gravity lies under it, which with the slings straight
    and unstretched fixes the tilt (two equations in the tilt and the hook's height, solved
    here). The lift's start against it within 0.1 deg (the slings' stretch, 0.15 %, moves it
    by about 0.01 deg); the slings' tensions carry the weight."""
    eyes = np.array([[0.5, 0.0, 0.5], [-0.5, 0.0, 0.5]])
    lengths = np.array([2.0, 2.3])
    sim = _hung([(tuple(e), float(n), 2.0e7) for e, n in zip(eyes, lengths, strict=True)])

    def geometry(x):
        tilt, height = x
        turn = np.array([[math.cos(tilt), 0.0, math.sin(tilt)], [0.0, 1.0, 0.0],
                         [-math.sin(tilt), 0.0, math.cos(tilt)]])
        return np.linalg.norm(eyes @ turn.T - [0.0, 0.0, height], axis=1) - lengths

    tilt, _ = fsolve(geometry, [0.1, 2.0], xtol=1e-13)
    d, h = sim.data, sim.handles
    rot = d.xmat[h.payload].reshape(3, 3)
    got = math.atan2(rot[0, 2], rot[0, 0])  # the payload's turn about y
    assert math.degrees(abs(got - tilt)) < 0.1
    assert math.degrees(abs(tilt)) > 5.0  # a tilt worth testing
    tensions = d.sensordata[list(h.sling_sensors)]
    assert np.all(tensions > 0.0)


def test_eight_slings_share_the_weight_as_statics_says():
    """Eight equal slings (2 m, EA 2e7 N) to pad-eyes on a 1 m circle: each carries
    M g / (8 cos a), cos a = sqrt(L^2 - r^2) / L, to 1e-5 (the start's placement corrects the
    stretches to MuJoCo's forces to 1e-6)."""
    angles = np.arange(8) * math.pi / 4
    rigging = [((math.cos(a), math.sin(a), 0.5), 2.0, 2.0e7) for a in angles]
    sim = _hung(rigging)
    d, h = sim.data, sim.handles
    tensions = d.sensordata[list(h.sling_sensors)]
    stretched = 2.0 + tensions / (2.0e7 / 2.0)
    cos_a = np.sqrt(stretched**2 - 1.0) / stretched
    assert tensions == pytest.approx(5000.0 * G / (8 * cos_a), rel=1e-5)


def test_a_scenario_with_eight_slings_writes_eight_tension_columns(tmp_path):
    """[[rigging.slings]] in a scenario: eight slings to eight pad-eyes run, payload.csv has
    sling_1..sling_8_tension_N, and a sling naming a pad-eye that is not there is refused in
    one line."""
    eyes = ", ".join(f"e{i} = [{math.cos(i * math.pi / 4):.6f}, {math.sin(i * math.pi / 4):.6f}, 0.5]"
                     for i in range(8))
    slings = "".join(f'[[rigging.slings]]\npad_eye = "e{i}"\nlength_m = 2.0\n' for i in range(8))
    case = tmp_path / "eight.toml"
    case.write_text(f'include = "{ROOT / "scenarios" / "quick.toml"}"\nduration_s = 3.0\n'
                    f"[output]\nplots = false\n[payload]\npad_eyes = {{ {eyes} }}\n" + slings)
    result = subprocess.run([sys.executable, "-m", "seamujoco", "run", str(case), "--out",
                             str(tmp_path / "out")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    payload = read_csv(tmp_path / "out" / "payload.csv")
    assert [f"sling_{i}_tension_N" for i in range(1, 9)] == list(payload)[1:9]
    assert np.all(payload["sling_8_tension_N"] > 0.0)
    bad = tmp_path / "bad.toml"
    bad.write_text(case.read_text().replace('pad_eye = "e7"', 'pad_eye = "x"'))
    result = subprocess.run([sys.executable, "-m", "seamujoco", "run", str(bad), "--out",
                             str(tmp_path / "bad")], capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "rigging.slings.7.pad_eye" in result.stderr


def _spread_tensions(weight, length, reach, ea):
    """A sling of unstretched ``length`` reaching ``reach`` across, carrying ``weight``
    vertically: its tension T = weight l / h with l = length (1 + T / EA) stretched and
    h = sqrt(l^2 - reach^2) its drop (a fixed point, to 1e-15)."""
    tension = weight
    for _ in range(100):
        span = length * (1.0 + tension / ea)
        tension = weight * span / math.sqrt(span**2 - reach**2)
    return tension


def test_a_spreader_bar_hangs_as_its_statics_says():
    """A 5 t cube (pad-eyes at its top corners, 1 m apart) under a 3 m, 800 kg spreader bar
    on two 2.5 m upper slings, a 2 m sling from each of its ends to the two pad-eyes on that
    side. Symmetric: each lower sling carries a quarter of the payload's weight vertically,
    each upper sling half of the payload's and the bar's: T = W l / h at the stretched
    length l and drop h of its reach (1.118 m below, 1.5 m above) worked out here. The start
    against it to 1e-6 (the placement's tolerance; the upper slings to 2e-5: the bar is
    placed level on their mean force, and MuJoCo's solver, which finds all the ropes' forces
    together, leaves its two ends 0.6 N apart), the bar level under the hook and the wire
    carrying all; after 5 s in still water (the slings' bounce damped) to 1e-3."""
    mass, bar = 5000.0, 800.0
    eyes = [(x, y, 0.5) for x, y in ((0.5, 0.5), (0.5, -0.5), (-0.5, 0.5), (-0.5, -0.5))]
    params = lift.LiftParameters(rigging=tuple((e, 2.0, 2.0e7) for e in eyes),
                                 payload_mass=mass, spreader=(3.0, bar, 2.5, 2.0e7))
    sim = LiftSimulation(Environment.realise({}), params, base=(0.0, 0.0, 60.0))
    lower = _spread_tensions(mass * G / 4, 2.0, math.hypot(1.0, 0.5), 2.0e7)
    upper = _spread_tensions((mass + bar) * G / 2, 2.5, 1.5, 2.0e7)
    d, h = sim.data, sim.handles

    def check(rtol, upper_rtol):
        assert np.allclose(d.sensordata[list(h.sling_sensors)], lower, rtol=rtol, atol=0.0)
        assert np.allclose(d.sensordata[list(h.spreader_sensors)], upper, rtol=upper_rtol,
                           atol=0.0)

    check(1e-6, 2e-5)
    spreader = sim.model.body("spreader").id
    hook = d.xpos[h.hook]
    assert np.allclose(d.xpos[spreader][:2], hook[:2], atol=1e-9)
    assert np.allclose(d.xquat[spreader], [1, 0, 0, 0], atol=1e-9)
    weight = (mass + bar + params.hook_mass + params.wire_mass_per_length * params.wire_length)
    assert sim.wire_tension() == pytest.approx(weight * G, rel=1e-6)
    sim.advance(int(5.0 / sim.model.opt.timestep))
    check(1e-3, 1e-3)
