"""The compiled forms of the propulsor jets (seamujoco.environment.jets gives the laws and
their sources): the velocity the jets add at points, a disc's thrust at a given power in an
inflow, the submerged part of a disc. The step's kernels call them; jets.py's functions are
these, over numpy arrays.

A jet source is a row of SOURCE_FIELDS (world axes, SI): the disc's centre (m), the unit
vector the water is thrown along, the disc's diameter D (m) and the efflux velocity u_0 (m/s)
of its fully contracted slipstream (d_0 = D / sqrt 2); u_0 = 0: no jet.
"""

from __future__ import annotations

import math

from seamujoco._compiled import cached_njit

SOURCE_FIELDS = ("x", "y", "z", "axis_x", "axis_y", "axis_z", "diameter", "efflux")
SOURCE_WIDTH = len(SOURCE_FIELDS)

SPREADING = 0.094
"""The half-width spreading rate b_1/2 / x of a round turbulent jet (physics.md: 0.085-0.10)."""
LN2 = math.log(2.0)
DECAY = math.sqrt(0.5 * LN2) / SPREADING
"""B = sqrt(c / 2), c = ln 2 / s^2: the centreline law u_c = B u_0 d_0 / x that conserves the
Gaussian jet's momentum flux rho u_c^2 pi x^2 / (2 c) = rho u_0^2 pi d_0^2 / 4."""
SQRT_HALF = math.sqrt(0.5)


@cached_njit(refcounts=False, inline="always")
def jets_at(sources, x, y, z, skip):
    """The velocity (u, v, w) m/s that the jets ``sources`` (J, SOURCE_WIDTH) add at the point
    (x, y, z) m, the jet of row ``skip`` left out (-1: none): for each, with x' the distance
    downstream of its disc plus the virtual origin B d_0, r the distance from its axis,

        u = B u_0 d_0 / x' exp(-ln 2 (r / (s x'))^2)    along its axis, downstream only."""
    u = v = w = 0.0
    for j in range(sources.shape[0]):
        u0 = sources[j, 7]
        if j == skip or not u0 > 0.0:
            continue
        ax, ay, az = sources[j, 3], sources[j, 4], sources[j, 5]
        rx, ry, rz = x - sources[j, 0], y - sources[j, 1], z - sources[j, 2]
        along = rx * ax + ry * ay + rz * az
        if along < 0.0:
            continue
        d0 = sources[j, 6] * SQRT_HALF
        xv = along + DECAY * d0
        half = SPREADING * xv
        r2 = max(rx * rx + ry * ry + rz * rz - along * along, 0.0)
        speed = DECAY * u0 * d0 / xv * math.exp(-LN2 * r2 / (half * half))
        u += speed * ax
        v += speed * ay
        w += speed * az
    return u, v, w


# Radon's 7-point rule for the mean over a disc, exact for polynomials of degree 5: the
# centre with weight 1/4, six points at sqrt(2/3) R, 60 degrees apart, 1/8 each
DISC_RING = math.sqrt(2.0 / 3.0)
DISC_CENTRE_WEIGHT, DISC_RING_WEIGHT = 0.25, 0.125


@cached_njit(refcounts=False, inline="always")
def jets_over_disc(sources, x, y, z, ax, ay, az, radius, skip):
    """The jets' velocity (u, v, w) m/s averaged over a disc of ``radius`` m centred at
    (x, y, z) m facing the unit axis (ax, ay, az), the jet of row ``skip`` left out: Radon's
    7-point rule (exact to degree 5; on the Gaussian jet of a disc 2 D upstream, the
    narrowest a disc meets in line, it errs by 0.05 % against a fine polar integral)."""
    # two unit vectors in the disc's plane
    if abs(az) < 0.9:
        e1x, e1y, e1z = ay, -ax, 0.0  # axis x z-hat
    else:
        e1x, e1y, e1z = 0.0, az, -ay  # axis x x-hat
    norm = math.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
    e1x, e1y, e1z = e1x / norm, e1y / norm, e1z / norm
    e2x, e2y, e2z = ay * e1z - az * e1y, az * e1x - ax * e1z, ax * e1y - ay * e1x
    u, v, w = jets_at(sources, x, y, z, skip)
    u, v, w = DISC_CENTRE_WEIGHT * u, DISC_CENTRE_WEIGHT * v, DISC_CENTRE_WEIGHT * w
    r = DISC_RING * radius
    for k in range(6):
        c, s = math.cos(k * math.pi / 3.0), math.sin(k * math.pi / 3.0)
        px = x + r * (c * e1x + s * e2x)
        py = y + r * (c * e1y + s * e2y)
        pz = z + r * (c * e1z + s * e2z)
        du, dv, dw = jets_at(sources, px, py, pz, skip)
        u += DISC_RING_WEIGHT * du
        v += DISC_RING_WEIGHT * dv
        w += DISC_RING_WEIGHT * dw
    return u, v, w


@cached_njit(refcounts=False)
def add_jets_kernel(sources, points, n, velocity):
    """Adds the jets' velocity at the first n of points (N, 3) m to velocity (3, N) m/s (the
    rows of the wave kinematics), in place."""
    for i in range(n):
        u, v, w = jets_at(sources, points[i, 0], points[i, 1], points[i, 2], -1)
        velocity[0, i] += u
        velocity[1, i] += v
        velocity[2, i] += w


@cached_njit(refcounts=False)
def efflux_velocity(thrust, area, rho):
    """u_0 = 2 v_i = sqrt(2 T / (rho A)) (m/s): the fully contracted slipstream's velocity of
    a disc of area A (m^2) giving the thrust T >= 0 (N) at bollard."""
    return math.sqrt(2.0 * max(thrust, 0.0) / (rho * area))


@cached_njit(refcounts=False)
def thrust_at_power(power, area, rho, inflow):
    """(T N, v_i m/s): the thrust and induced velocity of a disc of area A (m^2) at the ideal
    power P (W) in an axial inflow V_a >= 0 (m/s): P = T (V_a + v_i), T = 2 rho A (V_a + v_i)
    v_i, so P = 2 rho A v_i (V_a + v_i)^2, solved by Newton's method from the bollard root
    P = 2 rho A v_i^3 (the left side grows monotonically in v_i >= 0)."""
    if not power > 0.0:
        return 0.0, 0.0
    k = 2.0 * rho * area
    vi = (power / k) ** (1.0 / 3.0)
    for _ in range(60):
        f = k * vi * (inflow + vi) ** 2 - power
        step = f / (k * (inflow + vi) * (inflow + 3.0 * vi))
        vi = max(vi - step, 0.5 * vi)
        if abs(step) <= 1e-14 * max(vi, 1e-12):
            break
    return k * (inflow + vi) * vi, vi


@cached_njit(refcounts=False)
def inflow_factor(thrust, area, rho, inflow):
    """The thrust kept, T(V_a) / T_0, by a disc giving T_0 = ``thrust`` N at bollard when it
    meets the axial inflow V_a m/s at the same power P = T_0 v_i0 (v_i0 = sqrt(T_0 / (2 rho
    A))); an inflow against the jet (V_a < 0) is taken as none."""
    if not thrust > 0.0:
        return 1.0
    vi = math.sqrt(thrust / (2.0 * rho * area))
    kept, _ = thrust_at_power(thrust * vi, area, rho, max(inflow, 0.0))
    return kept / thrust


@cached_njit(refcounts=False)
def submerged_fraction(depth, radius):
    """The fraction (0..1) of a vertical disc of radius R (m) below the surface, its centre
    ``depth`` m below it (negative: above): the circular segment below the chord at
    h = -depth from the centre, f = (acos(h / R) R^2 - h sqrt(R^2 - h^2)) / (pi R^2)."""
    h = min(max(-depth, -radius), radius)
    segment = math.acos(h / radius) * radius * radius - h * math.sqrt(radius * radius - h * h)
    return segment / (math.pi * radius * radius)
