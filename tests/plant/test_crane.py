"""The crane (issue 31): a knuckle-boom crane's tip by its geometry, its servos following the
schedule, and the vessel feeling the crane's masses as it slews (heel against statics)."""

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy import optimize

from seamujoco import Environment, load_scenario
from seamujoco.io.files import read_csv
from seamujoco.plant.from_scenario import build_plant, vessel_for
from seamujoco.runs.runner import run

ROOT = Path(__file__).resolve().parents[2]
CALM = '[sea]\nspectrum = "none"\n[current]\nspeed_m_s = 0.0\n[wind]\nspeed_m_s = 0.0\n'


def _scenario(tmp_path, text: str):
    case = tmp_path / "crane.toml"
    case.write_text(f'include = "{ROOT / "scenarios" / "quick.toml"}"\n' + CALM + text)
    return load_scenario(case)


KNUCKLE = ("[crane]\nheight_m = 6.0\nboom_length_m = 6.0\njib_length_m = 4.0\n"
           "jib_mass_kg = 1500.0\nluff_deg = 40.0\nknuckle_deg = -55.0\nslew_deg = -90.0\n")


def test_a_knuckle_boom_tip_stands_where_its_geometry_puts_it(tmp_path):
    """The tip site of the built model at the start against the rods' geometry from the
    crane base: reach l_b cos(luff) + l_j cos(luff + knuckle), height h + l_b sin(luff)
    + l_j sin(luff + knuckle), slewed about the base's z (1 mm: the servos' deflection under
    their load, 1e5 N m / 1e10 N m/rad, and the barge's heel under the start's lift); the
    crane's parts weigh what the settings say."""
    sc = _scenario(tmp_path, KNUCKLE)
    env = Environment.realise(sc)
    sim = build_plant(sc, env, vessel=vessel_for(sc, env))
    m, d = sim.model, sim.data
    base = np.array(sc.vessel.named_points["crane_base"])
    luff, knuckle, slew = math.radians(40), math.radians(-55), math.radians(-90)
    reach = 6.0 * math.cos(luff) + 4.0 * math.cos(luff + knuckle)
    height = 6.0 + 6.0 * math.sin(luff) + 4.0 * math.sin(luff + knuckle)
    expected = base + np.array([reach * math.cos(slew), reach * math.sin(slew), height])
    rot = d.xmat[sim.handles.body].reshape(3, 3)
    tip = (d.site_xpos[sim.lift.handles.tip_site] - d.xpos[sim.handles.body]) @ rot
    assert np.allclose(tip, expected, atol=1e-3)
    assert sc.crane_tip() == pytest.approx((reach, base[2] + height), abs=1e-12)
    masses = {name: float(m.body_mass[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)])
              for name in ("crane_slew", "crane_boom", "crane_jib")}
    assert masses == pytest.approx({"crane_slew": 8000.0, "crane_boom": 3000.0,
                                    "crane_jib": 1500.0})


def test_the_vessel_heels_as_the_crane_slews_its_masses_across(tmp_path):
    """Calm water, DP off: a knuckle crane with a 4 t boom and a 2 t jib on the barge slews
    from starboard (-90 deg) to port (+90 deg) while its knuckle folds from -55 to -20 deg
    (the schedule). The hull's masses were balanced at the start (the whole at the vessel's
    centre of gravity), so the crane's travel moves the centre of gravity across by dy_G =
    sum m_i (y_i' - y_i) / M (the rods' centres, and the tip's for the hook and payload
    hanging from it), and the wall-sided box heels to the angle where the heeling and
    righting moments balance (the wall-sided formula, e.g. Tupper, Introduction to Naval
    Architecture, ch. 4: exact for a box until its deck edge immerses, 12.8 deg):

        M g dy_G cos(phi) = -M g sin(phi) (GM_T' + BM tan(phi)^2 / 2),

    GM_T' the vessel's GM_T less the centre of gravity's rise: the jib's as the knuckle
    raises it, and m_h (z_tip - z_h) / M for the hanging load, which acts at the tip (z_h
    its height at the start, where the hull's masses were balanced), BM = I_T / V: within
    1 % of the heel after the roll has settled (3.4 deg: the hull's linear restoring, the
    paper's, is within 0.2 % of the wall-sided formula there; the hook and wire are taken at
    the payload's height). The knuckle ends at its commanded angle (0.01 deg)."""
    text = KNUCKLE.replace("jib_mass_kg = 1500.0", "jib_mass_kg = 2000.0\nboom_mass_kg = "
                           "4000.0\nslew_rate_deg_s = 6.0\nknuckle_rate_deg_s = 2.0")
    text += ('[dp]\nmode = "off"\n[[schedule]]\nat_s = 1.0\naction = "slew"\nangle_deg = 90.0\n'
             '[[schedule]]\nat_s = 1.0\naction = "knuckle"\nangle_deg = -20.0\n')
    sc = _scenario(tmp_path, text)
    sc = sc.model_copy(update={"duration_s": 120.0})
    out = tmp_path / "run"
    run(sc, out, progress=False, plots=False)
    crane = read_csv(out / "crane.csv")
    vessel = read_csv(out / "vessel.csv")
    assert crane["knuckle_deg"][-1] == pytest.approx(-20.0, abs=0.01)
    assert crane["slew_deg"][-1] == pytest.approx(90.0, abs=0.01)

    env = Environment.realise(sc)
    data = vessel_for(sc, env)
    g = sc.constants.g
    luff = math.radians(40)
    hanging = 200.0 + 5000.0 + sc.cable.mass_per_length_kg_m * sc.cable.length_m

    def first_moment(knuckle, slew):
        """sum m y of boom, jib and the hanging load from the slewing axis (vessel frame)."""
        side = math.sin(slew)
        boom = 4000.0 * 3.0 * math.cos(luff)
        jib_reach = 6.0 * math.cos(luff) + 2.0 * math.cos(luff + knuckle)
        tip = 6.0 * math.cos(luff) + 4.0 * math.cos(luff + knuckle)
        return side * (boom + 2000.0 * jib_reach + hanging * tip)

    moment = g * (first_moment(math.radians(-20), math.radians(90))
                  - first_moment(math.radians(-55), math.radians(-90)))
    hs = data.hydrostatics
    mass = data.mass
    tip_z = (sc.vessel.named_points["crane_base"][2] + 6.0 + 6.0 * math.sin(luff)
             + 4.0 * math.sin(luff - math.radians(20)))
    start_z = float(read_csv(out / "payload.csv")["payload_z_m"][0])
    jib_rise = 2.0 * (math.sin(luff - math.radians(20)) - math.sin(luff - math.radians(55)))
    # the jib raised, the hanging load acting at the tip: the centre of gravity's rise
    # (the hook and the wire taken at the payload's height)
    gm = hs.gm_t - (2000.0 * jib_rise + hanging * (tip_z - start_z)) / mass
    bm = hs.waterplane_moments["Ix"] / hs.volume
    shift = moment / (mass * g)
    heel = optimize.brentq(lambda phi: shift * math.cos(phi) + math.sin(phi) * (
        gm + 0.5 * bm * math.tan(phi) ** 2), -0.3, 0.3)
    settled = np.mean(np.radians(vessel["roll_deg"][-200:]))
    assert settled == pytest.approx(heel, rel=0.01)
    assert abs(heel) > math.radians(2)  # a heel the crane's masses make, not noise
