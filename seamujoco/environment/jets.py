"""Propulsor jets for the paper's level 4 (issue 33): a thruster's slipstream from
actuator-disc momentum theory, carried on as a round turbulent jet, and the two losses a
thruster sees from the shared environment (the inflow at its disc, the part of its disc out of
the water). Plain functions over numpy arrays, SI units; no MuJoCo.

Sources (shared/reference/physics.md, "Propulsor jets"):

- actuator disc, any propeller text: with an axial inflow V_a,
  T = 2 rho A (V_a + v_i) v_i and P = T (V_a + v_i); the fully contracted wake moves at
  V_a + 2 v_i through half the disc's area (mass flux rho A (V_a + v_i) = rho (A/2)(V_a + 2 v_i)
  exactly at V_a = 0, the bollard case the jet below starts from);
- round turbulent jet, self-similar: u = u_c exp(-c (r / x)^2), c = ln 2 / s^2 with the
  half-width spreading s = b_1/2 / x of 0.085-0.10 (Bird et al. 2007, Rajaratnam 1974); the
  momentum flux integral of rho u^2 dA is conserved along the jet, which fixes
  u_c = B u_0 d_0 / x with B = sqrt(c / 2) (about 6.3 at s = 0.094; the quoted range is
  5.8-7).

What the jet leaves out, stated plainly: the potential core (here the centreline decays from
the disc, from a virtual origin B d_0 upstream of it, so that it starts at the efflux velocity
and carries the thrust's momentum at every section), swirl, the jet's deflection by a
cross-current, and the Coanda effect of a jet along a hull. The submerged-disc fraction is a
geometric lower bound on the ventilation loss (no public loss curve was found), said as such.
"""

from __future__ import annotations

import math

import numpy as np

from seamujoco.environment import _jets_kernel
from seamujoco.environment._jets_kernel import SOURCE_WIDTH, SPREADING


def disc_area(diameter: float) -> float:
    """A disc's area, pi D^2 / 4 (m^2), of a diameter D (m)."""
    return 0.25 * math.pi * diameter * diameter


def induced_velocity(thrust, area, rho: float, inflow=0.0):
    """The disc's induced velocity v_i (m/s) for a thrust T (N) on a disc of area A (m^2) in
    water of density rho (kg/m^3) with the axial inflow V_a (m/s, along the thrust's jet
    direction, >= 0): the positive root of T = 2 rho A (V_a + v_i) v_i,
    v_i = (-V_a + sqrt(V_a^2 + 2 T / (rho A))) / 2. Arrays broadcast."""
    va = np.asarray(inflow, dtype=float)
    return 0.5 * (-va + np.sqrt(va * va + 2.0 * np.asarray(thrust, float) / (rho * area)))


def thrust_at_power(power: float, area: float, rho: float, inflow: float = 0.0) -> tuple[float, float]:
    """(T, v_i): the thrust (N) and induced velocity (m/s) a disc of area A (m^2) gives for the
    ideal power P (W) in an axial inflow V_a >= 0 (m/s): P = T (V_a + v_i) with
    T = 2 rho A (V_a + v_i) v_i, so P = 2 rho A v_i (V_a + v_i)^2, solved for v_i by Newton's
    method from the bollard value (the left side grows monotonically in v_i >= 0)."""
    return _jets_kernel.thrust_at_power(float(power), float(area), float(rho), float(inflow))


def efflux(thrust: float, diameter: float, rho: float) -> tuple[float, float]:
    """(u_0, d_0): the fully contracted slipstream of a disc of diameter D (m) giving the
    thrust T (N) at bollard: u_0 = 2 v_i = sqrt(2 T / (rho A)) (m/s) through half the disc's
    area, d_0 = D / sqrt(2) (m); its momentum flux rho u_0^2 pi d_0^2 / 4 is T."""
    return (_jets_kernel.efflux_velocity(float(thrust), disc_area(diameter), float(rho)),
            diameter / math.sqrt(2.0))


def decay_constant(spreading: float = SPREADING) -> float:
    """B = sqrt(c / 2), c = ln 2 / s^2: the centreline law u_c = B u_0 d_0 / x that conserves
    the Gaussian jet's momentum flux rho u_c^2 pi x^2 / (2 c) = rho u_0^2 pi d_0^2 / 4."""
    return math.sqrt(0.5 * math.log(2.0) / spreading**2)


def jet_source(origin, axis, thrust: float, diameter: float, rho: float) -> np.ndarray:
    """The jet source row (seamujoco.environment._jets_kernel.SOURCE_FIELDS) of a thruster
    whose disc is at ``origin`` (3,) m, throwing the water along ``axis`` (3,) (normalised
    here), giving ``thrust`` N with a disc of ``diameter`` m: its efflux velocity from
    ``efflux``."""
    a = np.asarray(axis, dtype=float)
    u0, _ = efflux(thrust, diameter, rho)
    return np.concatenate([np.asarray(origin, float), a / np.linalg.norm(a), [diameter, u0]])


def jet_velocity(points, origin, axis, thrust: float, diameter: float, rho: float) -> np.ndarray:
    """The jet's velocity (N, 3) m/s at points (N, 3) m, world axes, of a thruster whose disc
    is at ``origin`` (3,) m, its jet along the unit vector ``axis`` (3,) (the direction the
    water is thrown, opposite to the thrust on the vessel), giving ``thrust`` N with a disc
    of ``diameter`` m in water of density rho:

        x' = x + x_0 (x the distance downstream of the disc, x_0 = B d_0 its virtual origin),
        u_c = B u_0 d_0 / x',  b_1/2 = s x',  u = u_c exp(-ln 2 (r / b_1/2)^2)

    along ``axis``; zero upstream of the disc (x < 0). (u_0, d_0): ``efflux``; B:
    ``decay_constant``. The momentum flux through every section downstream is the thrust."""
    return jets_velocity(points, [origin], [axis], [thrust], [diameter], rho)


def jets_velocity(points, origins, axes, thrusts, diameters, rho: float) -> np.ndarray:
    """The velocity (N, 3) m/s the jets of J thrusters add at points (N, 3) m: the sum of each
    jet's field (``jet_velocity``), as the paper proposes for wave particle velocities.
    origins, axes (J, 3); thrusts (J,) N; diameters (J,) m. A jet adds nothing upstream of its
    own disc, and nothing at zero thrust."""
    sources = np.array([jet_source(o, a, t, d, rho) for o, a, t, d in zip(
        np.reshape(origins, (-1, 3)), np.reshape(axes, (-1, 3)), np.ravel(thrusts),
        np.ravel(diameters), strict=True)]).reshape(-1, SOURCE_WIDTH)
    return sources_velocity(sources, points)


def sources_velocity(sources, points) -> np.ndarray:
    """The velocity (N, 3) m/s the jets of a source table (J, SOURCE_WIDTH;
    seamujoco.environment._jets_kernel) add at points (N, 3) m."""
    pts = np.ascontiguousarray(np.asarray(points, dtype=float).reshape(-1, 3))
    velocity = np.zeros((3, len(pts)))
    _jets_kernel.add_jets_kernel(np.asarray(sources, float), pts, len(pts), velocity)
    return velocity.T.copy()


def delivered_thrust(commanded: float, diameter: float, rho: float, inflow: float,
                     submerged: float) -> tuple[float, float, float]:
    """(delivered N, inflow factor, submergence factor) of a thruster commanded ``commanded``
    N (its open-water bollard thrust) that meets the axial inflow ``inflow`` m/s at its
    disc (along its jet; another's jet, or the current) with the fraction ``submerged`` of its
    disc in the water: at the power the command takes at bollard, momentum theory gives the
    thrust in that inflow (thrust_at_power; an inflow against the jet is taken as none, the
    disc then working as at bollard), and the disc's dry part gives nothing (the geometric
    lower bound on the ventilation loss). delivered = commanded x inflow factor x
    submergence factor."""
    if commanded <= 0.0:
        return 0.0, 1.0, float(submerged)
    factor = _jets_kernel.inflow_factor(float(commanded), disc_area(diameter), float(rho),
                                        float(inflow))
    return commanded * factor * float(submerged), factor, float(submerged)


def submerged_disc_fraction(depth: float, radius: float) -> float:
    """The fraction (0..1) of a disc's area below the surface, the disc vertical, its centre
    ``depth`` m below the local surface (negative: above it), radius R m: the circular
    segment below a chord at height -depth from the centre,
    f = (acos(h / R) R^2 - h sqrt(R^2 - h^2)) / (pi R^2), h = -depth clipped to [-R, R]."""
    return _jets_kernel.submerged_fraction(float(depth), float(radius))


def abs_tandem_fraction(spacing_diameters):
    """The thrust a downstream thruster keeps in line behind another at x / D spacings, the
    ABS comparison t = 1 - 0.75^((x/D)^(2/3)) (physics.md: as pyMarineCybernetics implements
    it): an empirical curve to report beside the momentum-theory result, not a model here."""
    x = np.asarray(spacing_diameters, dtype=float)
    return 1.0 - 0.75 ** (x ** (2.0 / 3.0))
