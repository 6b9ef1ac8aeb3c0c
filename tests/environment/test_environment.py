"""The shared Environment: immutability, fingerprint, exchange with external models."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from seamujoco import Environment
from seamujoco.environment import SpecLevel

SPEC = {
    "seed": 21,
    "constants": {"g": 9.81, "rho_water": 1025.0},
    "sea": {"hs_m": 2.5, "tp_s": 10.0, "direction_deg": 15.0, "water_depth_m": 150.0},
    "current": {"profile": "exponential", "speed_m_s": 0.5, "decay_per_m": 0.03},
    "wind": {"speed_m_s": 5.0, "direction_deg": 40.0, "gust_spectrum": "npd"},
}


def test_fingerprint_is_the_same_in_another_process():
    here = Environment.realise(SPEC).fingerprint()
    code = ("import json, sys; from seamujoco import Environment; "
            "print(Environment.realise(json.loads(sys.argv[1])).fingerprint())")
    out = subprocess.run([sys.executable, "-c", code, json.dumps(SPEC)], capture_output=True,
                         text=True, check=True)
    assert out.stdout.strip() == here
    assert len(here) == 64 and int(here, 16) >= 0


CHANGES = [
    ("seed", 22),
    ("constants.g", 9.80665), ("constants.rho_water", 1026.0), ("constants.rho_air", 1.2),
    ("constants.nu_water", 1.2e-6),
    ("sea.hs_m", 2.6), ("sea.tp_s", 10.5), ("sea.gamma", 2.0), ("sea.direction_deg", 16.0),
    ("sea.spreading", "cos2s"), ("sea.components", 25), ("sea.water_depth_m", 151.0),
    ("sea.stretching", "vertical"), ("sea.discretisation", "equal_energy"),
    ("sea.build_up_s", 60.0),
    ("current.speed_m_s", 0.6), ("current.decay_per_m", 0.04), ("current.direction_deg", 1.0),
    ("wind.speed_m_s", 5.5), ("wind.direction_deg", 41.0), ("wind.gust_spectrum", "kaimal"),
]


def with_change(key, value):
    spec = json.loads(json.dumps(SPEC))
    if "." in key:
        table, field = key.split(".")
        spec[table][field] = value
        if field == "spreading" and value == "cos2s":
            spec[table]["spreading_exponent"] = 8.0
    else:
        spec[key] = value
    return spec


def test_every_input_changes_the_fingerprint():
    base = Environment.realise(SPEC).fingerprint()
    seen = {base}
    for key, value in CHANGES:
        fp = Environment.realise(with_change(key, value)).fingerprint()
        assert fp not in seen, key
        seen.add(fp)


def test_fingerprint_covers_each_component_value():
    env = Environment.realise(SPEC)
    d = env.to_dict()
    for name in ("amplitude_m", "omega_rad_s", "direction_rad", "phase_rad"):
        tampered = json.loads(json.dumps(d))
        tampered["waves"][name][5] = math.nextafter(tampered["waves"][name][5], math.inf)
        with pytest.raises(ValueError, match="does not match its fingerprint"):
            Environment.from_dict(tampered)


def test_an_environment_handed_on_must_carry_its_fingerprint_and_finite_waves():
    """The fingerprint is not optional (a file without it could be any sea), and a wave
    table with NaN in it is no sea at all, whatever fingerprint it carries."""
    d = Environment.realise(SPEC).to_dict()
    bare = json.loads(json.dumps(d))
    bare.pop("fingerprint")
    with pytest.raises(ValueError, match="without its fingerprint"):
        Environment.from_dict(bare)
    broken = json.loads(json.dumps(d))
    broken["waves"]["amplitude_m"][2] = math.nan
    with pytest.raises(ValueError, match="amplitude_m: not all finite"):
        Environment.from_dict(broken)


def test_json_round_trip_is_exact_and_verified():
    env = Environment.realise(SPEC)
    back = Environment.from_json(env.to_json())
    assert back.fingerprint() == env.fingerprint()
    for name in ("amplitude", "omega", "direction", "phase", "wavenumber"):
        np.testing.assert_array_equal(getattr(back.waves, name), getattr(env.waves, name))
    pts = np.array([[3.0, -4.0, -2.0], [10.0, 2.0, 5.0]])
    for a, b in zip(back.kinematics(pts, 12.0), env.kinematics(pts, 12.0), strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(back.wind_velocity(pts, 7.0), env.wind_velocity(pts, 7.0))
    np.testing.assert_array_equal(back.current_velocity(pts), env.current_velocity(pts))
    bad = json.loads(env.to_json())
    bad["waves"]["phase_rad"][0] += 0.1
    with pytest.raises(ValueError, match="fingerprint"):
        Environment.from_dict(bad)


def test_deep_water_round_trips():
    env = Environment.realise({"sea": {"hs_m": 1.0, "tp_s": 6.0}})
    assert math.isinf(env.water_depth)
    back = Environment.from_json(env.to_json())
    assert math.isinf(back.water_depth) and back.fingerprint() == env.fingerprint()


def test_environment_is_immutable():
    env = Environment.realise(SPEC)
    with pytest.raises(AttributeError):
        env.waves = None
    with pytest.raises(ValueError):
        env.waves.amplitude[0] = 1.0
    with pytest.raises(ValueError):
        env.wind.gust_phase[0] = 1.0


def test_models_declare_level_and_fingerprint():
    env = Environment.realise(SPEC)
    decl = env.declare("payload", SpecLevel.WAVES)
    assert decl.level == 3 and decl.fingerprint == env.fingerprint()
    assert env.declare("dp", 0).level is SpecLevel.CONSTANTS


def test_the_build_up_ramp_scales_the_sea_every_model_sees():
    """sea.build_up_s = T: the elevation and the kinematics below the surface are the full
    sea's times r(t) = (1 - cos(pi t / T)) / 2 (exactly: 0 at the start, 1/2 half way, the
    full sea from T on); the hull load model's first-order loads follow the same factor; the
    ramp travels with the realisation (JSON, the FMU ports' fingerprint) and changes it."""
    from seamujoco.cosim.ports import environment_port_fingerprint
    from seamujoco.hydro.hull_loads import HullLoads
    from seamujoco.hydro.vessel import vessel_data
    from seamujoco.scenario import Scenario

    ramp = 60.0
    spec = {**SPEC, "sea": {**SPEC["sea"], "stretching": "vertical"}}
    full = Environment.realise(spec)
    ramped = Environment.realise({**spec, "sea": {**spec["sea"], "build_up_s": ramp}})
    x, y = np.linspace(-20.0, 20.0, 9), np.linspace(5.0, -5.0, 9)
    pts = np.column_stack([x, y, np.full(9, -3.0)])
    calm = Environment.realise({**spec, "sea": {**spec["sea"], "hs_m": 1e-9}})
    vessel = vessel_data(Scenario(vessel={"wave_drift": "none"}).vessel)
    hull = {name: HullLoads(vessel, e, 0.01) for name, e in
            (("full", full), ("ramped", ramped), ("calm", calm))}
    for t, r in ((0.0, 0.0), (ramp / 4, 0.5 * (1 - math.sqrt(0.5))), (ramp / 2, 0.5),
                 (ramp, 1.0), (2 * ramp, 1.0)):
        assert ramped.build_up_factor(t) == pytest.approx(r, abs=1e-15)
        np.testing.assert_allclose(ramped.elevation(x, y, t), r * full.elevation(x, y, t),
                                   rtol=1e-12, atol=1e-15)
        for a, b in zip(ramped.kinematics(pts, t), full.kinematics(pts, t), strict=True):
            np.testing.assert_allclose(a, r * b, rtol=1e-12, atol=1e-12)
        loads = {name: h.generalised_force(t, np.zeros(3), np.eye(3), np.zeros(6)).copy()
                 for name, h in hull.items()}
        np.testing.assert_allclose(loads["ramped"] - loads["calm"],
                                   r * (loads["full"] - loads["calm"]), rtol=1e-9,
                                   atol=1e-9 * np.abs(loads["full"]).max())
    back = Environment.from_json(ramped.to_json())
    assert back.build_up == ramp and back.fingerprint() == ramped.fingerprint()
    assert ramped.fingerprint() != full.fingerprint()
    assert environment_port_fingerprint(ramped) != environment_port_fingerprint(full)


def test_calm_sea_has_no_components_and_zero_kinematics():
    env = Environment.realise({"sea": {"spectrum": "none"}})
    assert len(env.waves) == 0
    kin = env.kinematics(np.array([[0.0, 0.0, -3.0]]), 5.0)
    assert np.all(kin.velocity == 0) and np.all(kin.dynamic_pressure == 0)
    assert env.elevation(1.0, 2.0, 3.0) == 0.0


def test_description_records_the_input_in_degrees():
    env = Environment.realise(SPEC)
    assert env.description["input"]["sea"]["direction_deg"] == pytest.approx(15.0)
    assert env.description["seed"] == 21
