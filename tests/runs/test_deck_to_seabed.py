"""The whole operation (issue 31): scenarios/deck_to_seabed.toml run as it ships, its numbers
against statics: the anchor's weight on the deck and on the seabed, the wire's tension while
it hangs, the tuggers' set tension; and its render draws the tugger lines."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from seamujoco import load_scenario
from seamujoco.io.files import read_csv
from seamujoco.render import TUGGER, RenderOptions, render
from seamujoco.runs.runner import run

ROOT = Path(__file__).resolve().parents[2]
G = 9.81


@pytest.fixture(scope="module")
def operation(tmp_path_factory):
    out = tmp_path_factory.mktemp("deck_to_seabed") / "run"
    sc = load_scenario(ROOT / "scenarios" / "deck_to_seabed.toml")
    result = run(sc, out, progress=False, plots=False)
    return sc, result, out


def test_the_anchor_goes_from_deck_to_seabed(operation):
    """On the deck (the vessel on its steady motion) the deck carries the anchor as it moves
    with it, m (g + dv_z/dt) before the hoist (1 %, the anchor's heave rate differenced from
    its records), and at t = 0 no sling pulls (the start pays out what the vessel's heel
    takes up); it lifts off once hoisting starts; hanging over the side the
    wire carries payload, hook and wire (2 %: the tuggers' pull and the swing); on the
    seabed it carries the anchor's weight in water, (m - rho V_steel) g (1 %), the slings
    slack; no warning (the tuggers held their tension, the crane within its load), no
    contact with the hull."""
    sc, result, out = operation
    assert result.status == "completed"
    summary = json.loads((out / "summary.json").read_text())
    stats = summary["statistics"]
    assert summary["warnings"] == []
    payload = read_csv(out / "payload.csv")
    crane = read_csv(out / "crane.csv")
    t = payload["time_s"]
    mass = sc.payload.mass_kg
    slings = np.array([payload[f"sling_{i}_tension_N"] for i in range(1, 5)])
    on_deck = (t > 0.5) & (t < 4.5)
    heave_rate = np.gradient(payload["payload_vz_m_s"], t)
    assert np.allclose(payload["contact_force_N"][on_deck],
                       mass * (G + heave_rate[on_deck]), rtol=1e-2)
    assert np.all(slings[:, 0] == 0.0)
    assert 5.0 < stats["lift_off_s"] < 7.0
    assert stats["max_hull_contact_force_N"] == 0.0
    hanging = (mass + sc.cable.hook_mass_kg
               + sc.cable.mass_per_length_kg_m * crane["wire_length_m"]) * G
    over_side = (t > 60.0) & (t < 140.0)
    assert np.mean(crane["wire_tension_N"][over_side]) == pytest.approx(
        np.mean(hanging[over_side]), rel=0.02)
    # the tuggers at their set tension while attached, none after the release
    for tugger in sc.tuggers:
        tension = payload[f"tugger_{tugger.name}_tension_N"]
        assert np.all(tension[(t > 10.0) & (t < 149.0)] == pytest.approx(tugger.tension_N))
        assert np.all(tension[t > 151.0] == 0.0)
    # on the seabed: the anchor's weight in water on it (its steel's volume displaced)
    landed = t > t[-1] - 10.0
    steel = payload["buoyancy_N"][landed].mean() / (sc.constants.rho_water * G)
    part = sc.payload.parts[0]
    wall = part.wall_thickness_m
    outer = part.diameter_m / 2
    shell = math.pi * (outer**2 - (outer - wall) ** 2) * (part.length_m - wall) \
        + math.pi * outer**2 * wall  # the skirt's wall and the roof
    assert steel == pytest.approx(shell, rel=1e-3)
    assert np.mean(payload["contact_force_N"][landed]) == pytest.approx(
        (mass - sc.constants.rho_water * steel) * G, rel=0.01)
    assert np.all(slings[:, landed] == 0.0)
    assert np.all(payload["payload_z_m"][landed] > -sc.sea.water_depth_m - 0.01)


def test_its_render_draws_the_tugger_lines(operation, tmp_path):
    """A still while the tuggers pull has their green; one after their release has none."""
    _, _, out = operation

    def green_pixels(t):
        still = tmp_path / f"at_{t:g}.png"
        render(out, still, RenderOptions(start=t, width=640, height=368))
        import imageio.v3 as iio

        image = iio.imread(still)[..., :3].astype(int)
        colour = (np.array(TUGGER[:3]) * 255).astype(int)
        return int(np.sum(np.all(np.abs(image - colour) < 60, axis=-1)))

    assert green_pixels(100.0) > 50
    assert green_pixels(200.0) == 0
