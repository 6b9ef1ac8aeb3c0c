"""Propulsor jets (issue 33, its kernels): the round jet against the conservation of its
momentum flux and the round-jet laws, actuator-disc momentum theory against hand solutions,
the submerged fraction of a disc against its geometry, and two thrusters in line beside the
ABS tandem curve."""

import math

import numpy as np
import pytest

from seamujoco.environment import jets

RHO = 1025.0
THRUST, DIAMETER = 300e3, 2.8  # a tunnel thruster's order: 300 kN, 2.8 m


def _axial(x: float, r: np.ndarray, thrust: float = THRUST) -> np.ndarray:
    """The jet's axial speed at distance x downstream on the radii r (the jet along +x)."""
    points = np.column_stack([np.full(r.size, x), r, np.zeros(r.size)])
    return jets.jet_velocity(points, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), thrust, DIAMETER,
                             RHO)[:, 0]


@pytest.mark.parametrize("diameters", [2.0, 5.0, 10.0, 20.0])
def test_the_jets_momentum_flux_is_the_thrust_at_every_section(diameters):
    """rho * integral of u^2 2 pi r dr over a cross-section (a fine trapezoid out to where the
    jet has died) equals the thrust within 1 % at 2, 5, 10 and 20 diameters."""
    x = diameters * DIAMETER
    r = np.linspace(0.0, 0.6 * (x + 10.0 * DIAMETER), 20001)
    u = _axial(x, r)
    assert u[-1] < 1e-6 * u[0]
    flux = RHO * np.trapezoid(u * u * 2.0 * math.pi * r, r)
    assert flux == pytest.approx(THRUST, rel=0.01)


def test_the_centreline_decay_and_half_width_follow_the_round_jet_laws():
    """The centreline starts at the efflux velocity sqrt(2 T / (rho A)) and decays as
    u_c = B u_0 d_0 / x' (x' from the virtual origin), B in the quoted 5.8-7; the half-width
    (where u = u_c / 2, found on a radial grid) is s x' with s = 0.094 (quoted 0.085-0.10)."""
    u0, d0 = jets.efflux(THRUST, DIAMETER, RHO)
    assert u0 == pytest.approx(math.sqrt(2.0 * THRUST / (RHO * math.pi * DIAMETER**2 / 4)),
                               rel=1e-12)
    b = jets.decay_constant()
    assert 5.8 < b < 7.0
    assert _axial(0.0, np.zeros(1))[0] == pytest.approx(u0, rel=1e-12)
    for diameters in (5.0, 20.0, 60.0):
        x = diameters * DIAMETER
        xv = x + b * d0
        r = np.linspace(0.0, 0.3 * xv, 300001)
        u = _axial(x, r)
        assert u[0] == pytest.approx(b * u0 * d0 / xv, rel=1e-12)
        half = r[np.argmin(np.abs(u - 0.5 * u[0]))]
        assert half == pytest.approx(jets.SPREADING * xv, rel=1e-4)
    # far downstream the virtual origin no longer matters: u_c x / (u0 d0) -> B
    x = 2000.0 * DIAMETER
    assert _axial(x, np.zeros(1))[0] * x / (u0 * d0) == pytest.approx(b, rel=0.01)
    # nothing upstream of the disc
    assert _axial(-1.0, np.zeros(1))[0] == 0.0


def test_momentum_theory_at_fixed_power_against_hand_solutions():
    """Bollard: P = sqrt(T^3 / (2 rho A)) gives T = (2 rho A P^2)^(1/3). In an inflow, a hand
    case: A = 3 m^2, V_a = 1 m/s, v_i = 2 m/s gives T = 2 rho A (V_a + v_i) v_i = 36 900 N and
    P = T (V_a + v_i) = 110 700 W; at that power the solver returns both."""
    area = 3.0
    power = 1.2e6
    thrust, vi = jets.thrust_at_power(power, area, RHO)
    assert thrust == pytest.approx((2.0 * RHO * area * power**2) ** (1.0 / 3.0), rel=1e-12)
    assert vi == pytest.approx(jets.induced_velocity(thrust, area, RHO), rel=1e-12)
    hand_t, hand_p = 2.0 * RHO * area * 3.0 * 2.0, 2.0 * RHO * area * 3.0 * 2.0 * 3.0
    assert (hand_t, hand_p) == (36900.0 * RHO / 1025.0, 110700.0 * RHO / 1025.0)
    thrust, vi = jets.thrust_at_power(hand_p, area, RHO, inflow=1.0)
    assert thrust == pytest.approx(hand_t, rel=1e-12) and vi == pytest.approx(2.0, rel=1e-12)
    assert jets.induced_velocity(hand_t, area, RHO, inflow=1.0) == pytest.approx(2.0, rel=1e-12)
    assert jets.thrust_at_power(0.0, area, RHO) == (0.0, 0.0)


def test_a_disc_half_out_of_the_water_keeps_half_its_area_and_out_none():
    """The submerged fraction: centre on the surface 1/2, a radius above it 0, a radius below
    1; in between against a numerical integral of the chord lengths below the surface."""
    radius = 1.4
    assert jets.submerged_disc_fraction(0.0, radius) == pytest.approx(0.5, abs=1e-15)
    assert jets.submerged_disc_fraction(-radius, radius) == 0.0
    assert jets.submerged_disc_fraction(-5.0, radius) == 0.0
    assert jets.submerged_disc_fraction(radius, radius) == pytest.approx(1.0, abs=1e-15)
    z = np.linspace(-radius, radius, 400001)  # height on the disc above its centre
    chord = 2.0 * np.sqrt(np.maximum(radius * radius - z * z, 0.0))
    for depth in (-0.9, -0.3, 0.4, 1.1):
        below = z < depth  # the surface is depth above the centre
        numeric = np.trapezoid(chord * below, z) / (math.pi * radius * radius)
        assert jets.submerged_disc_fraction(depth, radius) == pytest.approx(numeric, abs=1e-5)


def test_two_thrusters_in_line_beside_the_abs_tandem_curve():
    """A thruster at x / D = 2, 5, 10 behind another, both at the same power: the axial
    inflow at the downstream disc (the upstream jet's speed averaged over its area) lowers
    its thrust at that power by momentum theory. The fraction kept, reported beside the ABS
    curve t = 1 - 0.75^((x/D)^(2/3)) and not tuned to it: 0.655, 0.728, 0.808 against ABS's
    0.367, 0.569, 0.737. The band this model gives: above the empirical curve (it keeps
    more: no swirl, no jet-induced flow around the second unit's housing, a slipstream that
    mixes out from a virtual origin), by 0.29 at 2 D, 0.16 at 5 D and 0.07 at 10 D, the gap
    closing with the spacing."""
    area = math.pi * DIAMETER**2 / 4
    free, vi = jets.thrust_at_power(1.0e6, area, RHO)
    power = free * vi
    r = np.linspace(0.0, DIAMETER / 2, 4001)
    kept = []
    for spacing in (2.0, 5.0, 10.0):
        u = _axial(spacing * DIAMETER, r, thrust=free)
        inflow = np.trapezoid(u * 2.0 * math.pi * r, r) / area
        thrust, _ = jets.thrust_at_power(power, area, RHO, inflow=inflow)
        kept.append(thrust / free)
    abs_kept = jets.abs_tandem_fraction([2.0, 5.0, 10.0])
    # ABS's curve by hand at 2 D: 1 - 0.75^(2^(2/3)) = 1 - 0.75^1.5874 = 0.3666
    assert abs_kept[0] == pytest.approx(1.0 - 0.75**1.587401, abs=1e-6)
    gap = np.array(kept) - abs_kept
    assert np.all(gap > 0.0) and np.all(np.diff(gap) < 0.0)
    assert gap[0] < 0.3 and gap[-1] < 0.1


def test_jets_superpose_and_a_second_thruster_in_the_first_ones_jet_loses_thrust():
    """Two jets' fields add (the sum at a point equals each jet's alone, summed); a jet adds
    nothing upstream of its disc or at zero thrust. A thruster at 5 D in another's jet keeps,
    at the power of its command, the thrust momentum theory gives in the averaged inflow
    (the tandem test's number), its disc's dry part delivering nothing: half out of the
    water, half of that."""
    area = math.pi * DIAMETER**2 / 4
    origins = np.array([(0.0, 0.0, -5.0), (10.0, 3.0, -5.0)])
    axes = np.array([(1.0, 0.0, 0.0), (0.0, -1.0, 0.0)])
    points = np.array([(20.0, 0.5, -5.0), (10.5, -15.0, -4.0), (-3.0, 0.0, -5.0)])
    both = jets.jets_velocity(points, origins, axes, [THRUST, 2.0 * THRUST],
                              [DIAMETER, DIAMETER], RHO)
    alone = [jets.jet_velocity(points, o, a, t, DIAMETER, RHO)
             for o, a, t in zip(origins, axes, (THRUST, 2.0 * THRUST), strict=True)]
    np.testing.assert_allclose(both, alone[0] + alone[1], rtol=0, atol=1e-15)
    assert np.all(alone[0][2] == 0.0) and np.linalg.norm(alone[0][0]) > 0.0
    assert np.all(jets.jets_velocity(points, origins, axes, [0.0, 0.0], [DIAMETER] * 2,
                                     RHO) == 0.0)
    r = np.linspace(0.0, DIAMETER / 2, 4001)
    u = _axial(5.0 * DIAMETER, r)
    inflow = np.trapezoid(u * 2.0 * math.pi * r, r) / area
    delivered, inflow_factor, wet = jets.delivered_thrust(THRUST, DIAMETER, RHO, inflow, 1.0)
    vi = float(jets.induced_velocity(THRUST, area, RHO))
    expected, _ = jets.thrust_at_power(THRUST * vi, area, RHO, inflow)
    assert delivered == pytest.approx(expected, rel=1e-12) and wet == 1.0
    assert inflow_factor == pytest.approx(expected / THRUST, rel=1e-12) and inflow_factor < 1.0
    half, _, wet = jets.delivered_thrust(THRUST, DIAMETER, RHO, inflow,
                                         jets.submerged_disc_fraction(0.0, DIAMETER / 2))
    assert wet == pytest.approx(0.5) and half == pytest.approx(0.5 * expected, rel=1e-12)
    assert jets.delivered_thrust(THRUST, DIAMETER, RHO, 0.0, 1.0)[0] == pytest.approx(
        THRUST, rel=1e-12)  # no inflow: the command
