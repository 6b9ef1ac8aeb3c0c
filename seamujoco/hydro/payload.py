"""Loads on a box-shaped payload crossing the splash zone, from the one shared Environment.

Plain functions over numpy arrays (SI, world frame z up); the lifting model of issue 4 calls
them each step with the payload's pose and velocity.

Submergence. The water surface over a payload of ~1 m is locally a plane: the instantaneous
elevation zeta0 at the payload's centre and its slopes (d zeta/dx, d zeta/dy) there. The shear
z' = z - (zeta0 + s_x (x - x_c) + s_y (y - y_c)) maps that plane to z' = 0 and preserves volume
(its determinant is 1), so the submerged volume and its centroid follow exactly from clipping
the box's faces below z' = 0 and the divergence theorem (seamujoco.hydro.hydrostatics), then
shearing the centroid back.

Loads (DNV-RP-N103 (2017) §3; paper eqs. 1 and 6), with the submerged fraction f = V_sub / V:

    buoyancy   F_b = rho g V_sub (upwards, at the centre of buoyancy)
    drag       F_d,i = 1/2 rho C_d,i A_i f |v_r,i| v_r,i   per body axis i, v_r = u_fluid - v_body,
               u_fluid = current (depth profile) + wave particle velocity at the centre of buoyancy
    inertia    F_w = rho V_sub (1 + C_a) du_w/dt   (Froude-Krylov + diffraction, eq. 6 with C_a)
               F_a = -rho C_a V_sub dv_body/dt      (added mass: joins the mass matrix, not a force)
    slamming   F_s = 1/2 rho C_s A_s v_s^2  upwards while the bottom enters the water moving down
               relative to it (v_s the relative vertical velocity), A_s the bottom area; the
               bottom is "entering" while its lowest point is less than ``slam_depth`` below
               the surface.

Default coefficients for a 1 m cube: C_d = 1.05 (DNV-RP-C205 Table E-1 for a cube),
C_a = 0.68 (DNV-RP-H103 / N103 Table A-2, square prism b/a = 1, reference volume a^3),
C_s = 5.0 (order of the DNV smooth-body value; settable: flat bottoms slam harder).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from seamujoco.hydro.hydrostatics import clip_below, displaced_volume

_UNIT_BOX_VERTICES = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5)
                               for z in (-0.5, 0.5)])
# outward-oriented triangles of the unit box (vertex index = 4 x + 2 y + z over {0, 1})
_UNIT_BOX_FACES = np.array([
    [0, 1, 3], [0, 3, 2],  # x = -1/2
    [4, 6, 7], [4, 7, 5],  # x = +1/2
    [0, 4, 5], [0, 5, 1],  # y = -1/2
    [2, 3, 7], [2, 7, 6],  # y = +1/2
    [0, 2, 6], [0, 6, 4],  # z = -1/2
    [1, 5, 7], [1, 7, 3],  # z = +1/2
])


@dataclass(frozen=True)
class Submergence:
    """volume (m^3) below the surface, centroid (3,) world, fraction of the box's volume,
    depth (m) of the box's lowest corner below the surface (negative: clear of the water)."""

    volume: float
    centroid: np.ndarray
    fraction: float
    lowest_depth: float


def box_corners(centre: np.ndarray, rotation: np.ndarray, size: np.ndarray) -> np.ndarray:
    """The 8 corners (8, 3) in world coordinates of a box of edge lengths size (3,)."""
    return np.asarray(centre, float) + (_UNIT_BOX_VERTICES * np.asarray(size, float)) @ rotation.T


def box_submergence(centre: np.ndarray, rotation: np.ndarray, size: np.ndarray, zeta0: float,
                    slope: tuple[float, float] = (0.0, 0.0)) -> Submergence:
    """Submerged part of a box below the plane surface z = zeta0 + s_x (x - x_c) + s_y (y - y_c)
    (see the module notes). centre (3,) m; rotation (3, 3) body to world; size (3,) m."""
    corners = box_corners(centre, rotation, size)
    sx, sy = slope
    plane = zeta0 + sx * (corners[:, 0] - centre[0]) + sy * (corners[:, 1] - centre[1])
    sheared = corners.copy()
    sheared[:, 2] -= plane
    lowest = float(-sheared[:, 2].min())
    total = float(np.prod(size))
    if sheared[:, 2].min() >= 0.0:
        return Submergence(0.0, np.asarray(centre, float).copy(), 0.0, lowest)
    if sheared[:, 2].max() <= 0.0:
        return Submergence(total, np.asarray(centre, float).copy(), 1.0, lowest)
    volume, centroid = displaced_volume(clip_below(sheared, _UNIT_BOX_FACES))
    centroid[2] += zeta0 + sx * (centroid[0] - centre[0]) + sy * (centroid[1] - centre[1])
    return Submergence(volume, centroid, min(volume / total, 1.0), lowest)


def drag_force(rho: float, coefficients: np.ndarray, areas: np.ndarray, fraction: float,
               relative_velocity: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """Quadratic drag (3,) world, per body axis: 1/2 rho C_d,i A_i f |v_r,i| v_r,i.

    coefficients, areas (3,): C_d and projected area (m^2) across each body axis;
    relative_velocity (3,) world (fluid minus body), m/s."""
    vb = rotation.T @ np.asarray(relative_velocity, float)
    fb = 0.5 * rho * np.asarray(coefficients) * np.asarray(areas) * fraction * np.abs(vb) * vb
    return rotation @ fb


def wave_inertia_force(rho: float, added_mass_coefficient: float, submerged_volume: float,
                       fluid_acceleration: np.ndarray) -> np.ndarray:
    """Froude-Krylov + diffraction force (3,): rho V_sub (1 + C_a) du/dt (paper eq. 6 with
    the diffraction term of Morison's equation)."""
    return rho * submerged_volume * (1.0 + added_mass_coefficient) * np.asarray(fluid_acceleration)


def slamming_force(rho: float, slamming_coefficient: float, bottom_area: float,
                   relative_vertical_velocity: float, lowest_depth: float,
                   slam_depth: float) -> float:
    """Vertical slamming force (N, upwards positive) on water entry: 1/2 rho C_s A_s v_s^2 while
    the lowest point is between 0 and ``slam_depth`` below the surface and the body moves down
    relative to the water (relative_vertical_velocity = w_fluid - w_body > 0)."""
    if 0.0 < lowest_depth <= slam_depth and relative_vertical_velocity > 0.0:
        return 0.5 * rho * slamming_coefficient * bottom_area * relative_vertical_velocity**2
    return 0.0
