"""Payload load kernels against theory: submerged volume and centre of buoyancy of a tilted
box under a sloping surface, drag in a steady current, the wave inertia force against the
Froude-Krylov pressure integral, slamming."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from seamujoco import Environment
from seamujoco.hydro import payload

RHO, G = 1025.0, 9.81
CUBE = np.array([1.0, 1.0, 1.0])


def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@pytest.mark.parametrize("depth", [-0.6, -0.5, -0.2, 0.0, 0.3, 0.5, 0.8])
def test_level_box_lowered_through_calm_water(depth):
    """Buoyancy against immersion: V_sub = a^2 x (immersed height), B at its middle."""
    size = np.array([1.0, 2.0, 1.5])
    centre = np.array([0.3, -0.2, -depth])  # centre at depth below the surface
    sub = payload.box_submergence(centre, np.eye(3), size, 0.0)
    immersed = np.clip(size[2] / 2 + depth, 0.0, size[2])
    assert sub.volume == pytest.approx(size[0] * size[1] * immersed, abs=1e-12)
    assert sub.fraction == pytest.approx(immersed / size[2], abs=1e-12)
    if 0 < immersed < size[2]:
        assert_allclose(sub.centroid, [0.3, -0.2, -immersed / 2], atol=1e-12)
    assert sub.lowest_depth == pytest.approx(size[2] / 2 + depth, abs=1e-12)


def test_diamond_box_half_submerged():
    """A cube turned 45 degrees about x, centre on the surface: the submerged part is a
    triangular prism of half the volume, its centroid a/(3 sqrt 2) below the surface."""
    sub = payload.box_submergence(np.zeros(3), rot_x(math.pi / 4), CUBE, 0.0)
    assert sub.volume == pytest.approx(0.5, rel=1e-12)
    assert_allclose(sub.centroid, [0.0, 0.0, -1 / (3 * math.sqrt(2))], atol=1e-12)
    assert sub.lowest_depth == pytest.approx(1 / math.sqrt(2), rel=1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_tilted_box_under_sloping_surface_matches_grid_integration(seed):
    rng = np.random.default_rng(seed)
    size = rng.uniform(0.5, 2.0, 3)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    centre = np.array([1.0, -2.0, rng.uniform(-0.4, 0.4)])
    zeta0, slope = rng.uniform(-0.3, 0.3), tuple(rng.uniform(-0.2, 0.2, 2))
    sub = payload.box_submergence(centre, rot, size, zeta0, slope)
    # midpoint rule on a 80^3 grid in the box's own axes
    n = 80
    u = (np.arange(n) + 0.5) / n - 0.5
    grid = np.stack(np.meshgrid(u, u, u, indexing="ij"), -1).reshape(-1, 3) * size
    pts = centre + grid @ rot.T
    surface = zeta0 + slope[0] * (pts[:, 0] - centre[0]) + slope[1] * (pts[:, 1] - centre[1])
    below = pts[:, 2] < surface
    cell = np.prod(size) / n**3
    assert sub.volume == pytest.approx(below.sum() * cell, rel=0.01, abs=1e-3)
    if below.sum() > 100:
        assert_allclose(sub.centroid, pts[below].mean(axis=0), atol=0.01 * size.max())


@pytest.mark.parametrize("heading", [0.0, math.pi / 2])
def test_drag_in_steady_current_on_a_fixed_submerged_box(heading):
    size = np.array([1.0, 2.0, 1.5])
    env = Environment.realise({"current": {"speed_m_s": 0.8, "direction_deg": 0.0}})
    rot = rot_z(heading)
    centre = np.array([0.0, 0.0, -5.0])
    sub = payload.box_submergence(centre, rot, size, 0.0)
    u = env.current_velocity(sub.centroid[None])[0]
    areas = np.array([size[1] * size[2], size[0] * size[2], size[0] * size[1]])
    f = payload.drag_force(RHO, np.full(3, 1.05), areas, sub.fraction, u, rot, np.empty(3))
    across = areas[0] if heading == 0.0 else areas[1]
    assert f[0] == pytest.approx(0.5 * RHO * 1.05 * across * 0.8**2, rel=1e-9)
    assert abs(f[1]) < 1e-9 and abs(f[2]) < 1e-9


@pytest.mark.parametrize("period,depth", [(7.0, 2.0), (10.0, 5.0), (5.0, 1.0)])
def test_wave_inertia_force_matches_the_froude_krylov_pressure_integral(period, depth):
    """Paper eq. 6 takes the particle acceleration at the centre: for a 1 m cube under waves
    of 39-156 m the Froude-Krylov force from integrating the pressure over its faces agrees
    within 2 %; the total adds the diffraction part C_a."""
    a = 0.5
    env = Environment.realise({"sea": {"spectrum": "regular", "wave_height_m": 2 * a,
                                       "wave_period_s": period, "direction_deg": 30.0,
                                       "stretching": "vertical"}})
    centre = np.array([0.0, 0.0, -depth])
    n = 24
    u = (np.arange(n) + 0.5) / n - 0.5
    faces = []
    for axis in range(3):
        for side in (-0.5, 0.5):
            grid = np.zeros((n * n, 3))
            others = [i for i in range(3) if i != axis]
            g1, g2 = np.meshgrid(u, u, indexing="ij")
            grid[:, others[0]], grid[:, others[1]] = g1.ravel(), g2.ravel()
            grid[:, axis] = side
            normal = np.zeros(3)
            normal[axis] = np.sign(side)
            faces.append((centre + grid, normal))
    w = 2 * math.pi / period
    ts = np.linspace(0, period, 16, endpoint=False)
    fk, eq6 = [], []
    for t in ts:
        f = np.zeros(3)
        for pts, normal in faces:
            p = env.kinematics(pts, t).dynamic_pressure
            f -= p.sum() * (1.0 / n**2) * normal
        fk.append(f)
        acc = env.kinematics(centre[None], t).acceleration[0]
        eq6.append(payload.wave_inertia_force(RHO, 0.0, 1.0, np.asarray(acc, float), np.empty(3)))
    fk, eq6 = np.array(fk), np.array(eq6)
    amp = np.abs(eq6).max()
    assert np.abs(fk - eq6).max() < 0.02 * amp
    assert amp == pytest.approx(RHO * a * w**2 * math.exp(-w**2 / G * depth), rel=1e-3)
    with_diffraction = payload.wave_inertia_force(RHO, 0.68, 1.0, np.array([1.0, 0.0, 0.0]),
                                                   np.empty(3))
    assert with_diffraction[0] == pytest.approx(RHO * 1.68)


def test_slamming_on_entry_and_suction_on_exit_only_in_the_splash_band():
    """1/2 rho C_s A v^2 up entering, -1/2 rho C_e A v^2 leaving, nothing outside the band."""
    def forces(w, lowest):
        return payload.splash_forces(RHO, 5.0, 0.5, 1.0, w, lowest, 0.1)

    assert forces(2.0, 0.05) == pytest.approx((0.5 * RHO * 5.0 * 4.0, 0.0))
    assert forces(-2.0, 0.05) == pytest.approx((0.0, -0.5 * RHO * 0.5 * 4.0))
    assert forces(2.0, -0.05) == (0.0, 0.0)
    assert forces(-2.0, 0.3) == (0.0, 0.0)


@pytest.mark.parametrize("tilt_deg,centre_z,slope", [(0.0, 0.4, 0.0), (0.0, -0.2, 0.0),
                                                     (20.0, 0.1, 0.1), (45.0, 0.0, 0.0),
                                                     (30.0, -0.3, -0.15)])
def test_drag_areas_are_the_wet_part_projected(tilt_deg, centre_z, slope):
    """The projected area of the submerged part across each body axis (issue 15: not the
    submerged fraction times the face): against the area of the projection of a fine grid of
    the box's wet points (1 %); upright with its bottom 0.1 m wet, the whole bottom face in
    heave and a tenth of each side."""
    size = np.array([1.0, 1.5, 0.8])
    c, s = math.cos(math.radians(tilt_deg)), math.sin(math.radians(tilt_deg))
    rot = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]) @ rot_z(0.3)
    centre = np.array([0.2, -0.1, centre_z])
    areas = payload.wetted_projected_areas(centre, rot, size, 0.0, slope, 0.5 * slope,
                                           np.empty(3), payload.geometry_work())
    n = 80
    grid = (np.stack(np.meshgrid(*[(np.arange(n) + 0.5) / n - 0.5] * 3, indexing="ij"), -1)
            .reshape(-1, 3) * size)
    world = centre + grid @ rot.T
    surface = slope * (world[:, 0] - centre[0]) + 0.5 * slope * (world[:, 1] - centre[1])
    wet = grid[world[:, 2] < surface]
    for axis in range(3):
        u, v = (axis + 1) % 3, (axis + 2) % 3
        cells = np.unique(np.floor((wet[:, [u, v]] / size[[u, v]] + 0.5) * n), axis=0)
        expected = len(cells) * size[u] * size[v] / n**2
        assert areas[axis] == pytest.approx(expected, rel=0.01, abs=2 * size[u] * size[v] / n)
    upright = payload.wetted_projected_areas(np.array([0.0, 0.0, 0.3]), np.eye(3), size, 0.0,
                                             0.0, 0.0, np.empty(3), payload.geometry_work())
    assert_allclose(upright, [1.5 * 0.1, 1.0 * 0.1, 1.0 * 1.5], rtol=1e-12)
