"""Airy kinematics against linear wave theory: dispersion, boundary conditions, continuity,
Euler's equation, depth decay and Wheeler stretching."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit
from numpy.testing import assert_allclose

from seamujoco import Environment
from seamujoco.environment import _airy_kernels
from seamujoco.environment.waves import WaveComponents, WaveField, wavenumber

G, RHO = 9.81, 1025.0


def field(depth, stretching="vertical", seed=3, n=12, hs=3.0, tp=9.0):
    env = Environment.realise({
        "sea": {"hs_m": hs, "tp_s": tp, "components": n, "spreading": "cos2",
                "water_depth_m": depth, "stretching": stretching, "direction_deg": 20.0},
        "seed": seed})
    return env


def regular(a, omega, direction, phase, depth, stretching="vertical"):
    k = wavenumber(np.array([omega]), depth, G)
    comps = WaveComponents([a], [omega], [direction], [phase], [0.1], k)
    return WaveField(comps, depth, RHO, G, stretching), float(k[0])


# ---- dispersion ---------------------------------------------------------------------------
@given(omega=st.floats(0.05, 6.0), depth=st.floats(0.5, 5000.0))
@settings(max_examples=200, deadline=None)
def test_wavenumber_satisfies_the_dispersion_relation(omega, depth):
    k = float(wavenumber(omega, depth, G))
    assert G * k * math.tanh(k * depth) == pytest.approx(omega**2, rel=1e-12)


def test_wavenumber_limits():
    w = np.array([0.2, 0.8, 2.0])
    assert_allclose(wavenumber(w, math.inf, G), w**2 / G, rtol=0)
    assert_allclose(wavenumber(w, 1e4, G), w**2 / G, rtol=1e-12)  # deep
    h = 0.5
    w_shallow = np.array([0.01, 0.02])
    assert_allclose(wavenumber(w_shallow, h, G), w_shallow / math.sqrt(G * h), rtol=1e-4)


# ---- the kernel's sin, cos and exp ----------------------------------------------------------
@njit(fastmath={"contract"})  # the kernels' own flags, in a loop that vectorises as theirs do
def _sincos_exp_of(x, sines, cosines, exps):
    for i in range(x.shape[0]):
        sines[i], cosines[i] = _airy_kernels._sincos(x[i])
        exps[i] = _airy_kernels._exp_nonpositive(-abs(x[i]))


def _kernel_functions(x):
    x = np.ascontiguousarray(x, dtype=float)
    sines, cosines, exps = np.empty_like(x), np.empty_like(x), np.empty_like(x)
    _sincos_exp_of(x, sines, cosines, exps)
    return sines, cosines, exps


def test_kernel_sincos_and_exp_are_accurate():
    rng = np.random.default_rng(7)
    quarter = np.arange(-40000, 40000) * (math.pi / 4)  # the rounding's ties and the quadrants
    x = np.concatenate([rng.uniform(-2e5, 2e5, 200_000), rng.uniform(-10, 10, 100_000),
                        quarter, np.nextafter(quarter, np.inf), np.nextafter(quarter, -np.inf),
                        [0.0, -0.0, 1e-300, 5e-324, 700.0, 699.9]])
    sines, cosines, exps = _kernel_functions(x)
    # within two units in the last place of a value in [0.5, 1) (2.2e-16) for |x| up to 2e5:
    # the three-part reduction keeps r exact that far
    assert np.max(np.abs(sines - np.sin(x))) <= 2.3e-16
    assert np.max(np.abs(cosines - np.cos(x))) <= 2.3e-16
    near = np.abs(x) <= 700.0
    exact = np.exp(-np.abs(x[near]))
    assert np.all(np.abs(exps[near] - exact) <= 2 * np.spacing(exact))  # two units in the last place


@njit(fastmath={"contract"})
def _exp_pairs_of(x, up, down):
    for i in range(x.shape[0]):
        up[i], down[i] = _airy_kernels._exp_pair(x[i])


def test_kernel_exp_pair_is_accurate():
    """(e^x, e^-x) from one range reduction, for the finite-depth terms P and Q: within three
    units in the last place (adding the series' even and odd parts rounds once more than
    _exp_nonpositive's one Horner chain)."""
    x = np.concatenate([-np.random.default_rng(8).uniform(0.0, 345.0, 200_000),
                        -np.arange(500) * (math.log(2.0) / 2), [0.0, -345.0]])
    up, down = np.empty_like(x), np.empty_like(x)
    _exp_pairs_of(x, up, down)
    assert np.all(np.abs(up - np.exp(x)) <= 3 * np.spacing(np.exp(x)))
    assert np.all(np.abs(down - np.exp(-x)) <= 3 * np.spacing(np.exp(-x)))


def test_kernel_exp_clamps_what_it_is_not_for():
    _, _, exps = _kernel_functions([800.0, 1e308, np.inf, np.nan])
    assert np.all(exps == math.exp(-700.0))  # e^-700 below its range and for NaN: never a NaN
    assert _kernel_functions([0.0])[2][0] == 1.0


# ---- regular waves: closed forms ------------------------------------------------------------
@pytest.mark.parametrize("depth", [math.inf, 30.0, 8.0])
def test_regular_wave_amplitudes_and_depth_decay(depth):
    a, w = 1.2, 0.9
    wf, k = regular(a, w, 0.0, 0.0, depth)
    z = np.array([0.0, -2.0, -5.0, -7.9])
    if math.isinf(depth):
        horiz, vert, pres = np.exp(k * z), np.exp(k * z), np.exp(k * z)
    else:
        horiz = np.cosh(k * (z + depth)) / np.sinh(k * depth)
        vert = np.sinh(k * (z + depth)) / np.sinh(k * depth)
        pres = np.cosh(k * (z + depth)) / np.cosh(k * depth)
    # at x = 0: q = omega t; t = T/4 -> sin q = 1 (crest), t = 0 -> cos q = 1
    pts = np.column_stack([np.zeros_like(z), np.zeros_like(z), z])
    crest = wf.kinematics(pts, (math.pi / 2) / w)
    assert_allclose(crest.velocity[:, 0], a * w * horiz, rtol=1e-12)
    assert_allclose(crest.acceleration[:, 2], -a * w**2 * vert, rtol=1e-12, atol=1e-15)
    assert_allclose(crest.dynamic_pressure, RHO * G * a * pres, rtol=1e-12)
    node = wf.kinematics(pts, 0.0)
    assert_allclose(node.velocity[:, 2], a * w * vert, rtol=1e-12, atol=1e-15)


def test_direction_of_travel_is_anticlockwise_from_x():
    a, w = 1.0, 1.0
    wf, k = regular(a, w, math.radians(90.0), 0.0, math.inf)
    # travelling towards +y: a crest at y = 0, t = T/4 moves to y = c dt
    t0 = (math.pi / 2) / w
    dt = 0.05
    c = w / k
    assert wf.elevation(0.0, c * dt, t0 + dt) == pytest.approx(a, rel=1e-12)
    u = wf.kinematics(np.array([[0.0, 0.0, -1.0]]), t0).velocity[0]
    assert u[1] > 0 and abs(u[0]) < 1e-12


def test_elevation_is_equation_2_and_broadcasts():
    env = field(math.inf)
    w = env.waves
    x, y = np.meshgrid(np.linspace(-50, 50, 7), np.linspace(-20, 30, 5))
    t = 12.3
    direct = (w.amplitude * np.sin(w.omega * t - w.kx * x[..., None] - w.ky * y[..., None]
                                   - w.phase)).sum(-1)
    assert_allclose(env.elevation(x, y, t), direct, rtol=1e-12, atol=1e-14)
    assert env.elevation(x, y, t).shape == (5, 7)


# ---- irregular waves: boundary conditions and field equations --------------------------------
DEPTHS = [math.inf, 40.0, 12.0]


def submerged_points(env, n=40, seed=0, zmin=-10.0):
    rng = np.random.default_rng(seed)
    pts = np.column_stack([rng.uniform(-60, 60, n), rng.uniform(-60, 60, n),
                           rng.uniform(zmin, -2.5, n)])
    return pts


@pytest.mark.parametrize("depth", DEPTHS)
def test_kinematic_surface_condition(depth):
    """d zeta / dt = u_z at z = 0 (linearised kinematic condition)."""
    env = field(depth, "vertical")
    rng = np.random.default_rng(1)
    xy = rng.uniform(-80, 80, (60, 2))
    t, h = 7.0, 1e-4
    dzeta = (env.elevation(xy[:, 0], xy[:, 1], t + h) - env.elevation(xy[:, 0], xy[:, 1], t - h)) / (2 * h)
    zeta = env.elevation(xy[:, 0], xy[:, 1], t)
    wet = zeta > 0.0  # z = 0 lies in the water there
    pts = np.column_stack([xy, np.zeros(len(xy))])
    uz = env.kinematics(pts, t).velocity[:, 2]
    assert wet.sum() > 10
    assert_allclose(uz[wet], dzeta[wet], rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize("depth", DEPTHS)
def test_dynamic_surface_condition(depth):
    """p_dyn = rho g zeta at z = 0 (linearised dynamic condition, p = -rho d phi / dt)."""
    env = field(depth, "vertical")
    rng = np.random.default_rng(2)
    pts = np.column_stack([rng.uniform(-80, 80, (60, 2)), np.zeros(60)])
    t = 3.0
    zeta = env.elevation(pts[:, 0], pts[:, 1], t)
    wet = zeta > 0.0
    p = env.kinematics(pts, t).dynamic_pressure
    assert_allclose(p[wet], RHO * G * zeta[wet], rtol=1e-12)


@pytest.mark.parametrize("depth", DEPTHS)
def test_velocity_field_is_divergence_free(depth):
    env = field(depth, "vertical")
    pts = submerged_points(env)
    t, h = 5.0, 1e-3
    div = np.zeros(len(pts))
    scale = np.abs(env.kinematics(pts, t).velocity).max()
    for d in range(3):
        e = np.zeros(3)
        e[d] = h
        up = env.kinematics(pts + e, t).velocity[:, d]
        dn = env.kinematics(pts - e, t).velocity[:, d]
        div += (up - dn) / (2 * h)
    assert np.abs(div).max() < 1e-6 * scale


@pytest.mark.parametrize("depth", DEPTHS)
def test_flow_is_irrotational(depth):
    env = field(depth, "vertical")
    pts = submerged_points(env, seed=4)
    t, h = 2.0, 1e-3

    def grad(component, axis):
        e = np.zeros(3)
        e[axis] = h
        return (env.kinematics(pts + e, t).velocity[:, component]
                - env.kinematics(pts - e, t).velocity[:, component]) / (2 * h)

    scale = np.abs(grad(0, 0)).max()
    for i, j in ((0, 1), (0, 2), (1, 2)):
        assert np.abs(grad(i, j) - grad(j, i)).max() < 1e-6 * scale


@pytest.mark.parametrize("depth", DEPTHS)
def test_acceleration_is_the_time_derivative_of_velocity(depth):
    env = field(depth, "vertical")
    pts = submerged_points(env, seed=5)
    t, h = 11.0, 1e-4
    du = (env.kinematics(pts, t + h).velocity - env.kinematics(pts, t - h).velocity) / (2 * h)
    acc = env.kinematics(pts, t).acceleration
    assert_allclose(acc, du, rtol=1e-6, atol=1e-8 * np.abs(acc).max())


@pytest.mark.parametrize("depth", DEPTHS)
def test_linearised_euler_equation(depth):
    """du/dt = -grad(p_dyn)/rho, which holds exactly when p_dyn = -rho d phi/dt, u = grad phi."""
    env = field(depth, "vertical")
    pts = submerged_points(env, seed=6)
    t, h = 4.0, 1e-3
    acc = env.kinematics(pts, t).acceleration
    for d in range(3):
        e = np.zeros(3)
        e[d] = h
        dp = (env.kinematics(pts + e, t).dynamic_pressure
              - env.kinematics(pts - e, t).dynamic_pressure) / (2 * h)
        assert_allclose(acc[:, d], -dp / RHO, rtol=1e-5, atol=1e-7 * np.abs(acc).max())


def test_seabed_condition_and_nothing_below_it():
    depth = 12.0
    env = field(depth, "vertical")
    pts = np.column_stack([np.linspace(-40, 40, 20), np.zeros(20), np.full(20, -depth)])
    assert np.abs(env.kinematics(pts, 1.0).velocity[:, 2]).max() < 1e-12
    below = pts - [0.0, 0.0, 0.5]
    kin = env.kinematics(below, 1.0)
    assert np.all(kin.velocity == 0) and np.all(kin.dynamic_pressure == 0)


def test_large_kh_is_finite_and_equals_deep_water():
    # kh ~ 800 for the shortest component: the plain cosh/sinh forms would overflow
    deep, finite = field(math.inf, tp=4.0), field(2000.0, tp=4.0)
    pts = submerged_points(deep, seed=7)
    a, b = deep.kinematics(pts, 3.0), finite.kinematics(pts, 3.0)
    for got, want in zip(b, a, strict=True):
        assert np.all(np.isfinite(got))
        assert_allclose(got, want, rtol=1e-12, atol=1e-15)


# ---- Wheeler stretching -------------------------------------------------------------------
@pytest.mark.parametrize("depth", DEPTHS)
def test_wheeler_maps_the_instantaneous_surface_to_mean_water_level(depth):
    wheeler = field(depth, "wheeler")
    linear = field(depth, "vertical")
    rng = np.random.default_rng(8)
    xy = rng.uniform(-60, 60, (50, 2))
    t = 9.0
    zeta = wheeler.elevation(xy[:, 0], xy[:, 1], t)
    on_surface = np.column_stack([xy, zeta])
    at_mwl = np.column_stack([xy, np.zeros(len(xy))])
    a = wheeler.kinematics(on_surface, t)
    b = linear.kinematics(at_mwl, t)
    troughs = zeta < 0  # the linear field at z = 0 exists only where z = 0 is wet
    for got, want in zip(a, b, strict=True):
        assert_allclose(got[~troughs], want[~troughs], rtol=1e-9, atol=1e-12)


def test_wheeler_leaves_the_seabed_in_place():
    depth = 15.0
    wheeler, linear = field(depth, "wheeler"), field(depth, "vertical")
    pts = np.column_stack([np.linspace(-40, 40, 9), np.zeros(9), np.full(9, -depth)])
    for got, want in zip(wheeler.kinematics(pts, 2.0), linear.kinematics(pts, 2.0), strict=True):
        assert_allclose(got, want, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("depth", [15.0, 80.0])
def test_wheeler_stretches_the_column_between_the_surface_and_the_seabed(depth):
    """Between the instantaneous surface and the seabed, Wheeler evaluates linear theory at
    z' = h (z - zeta) / (h + zeta) (Wheeler 1970; DNV-RP-C205 §3.2.3): at points a quarter,
    a half and three quarters down the wet column the stretched kinematics are the vertical
    (unstretched) field's at z'."""
    wheeler, linear = field(depth, "wheeler"), field(depth, "vertical")
    xy = np.random.default_rng(4).uniform(-60, 60, (40, 2))
    t = 6.0
    zeta = wheeler.elevation(xy[:, 0], xy[:, 1], t)
    for share in (0.25, 0.5, 0.75):
        z = zeta - share * (depth + zeta)
        stretched = depth * (z - zeta) / (depth + zeta)
        a = wheeler.kinematics(np.column_stack([xy, z]), t)
        b = linear.kinematics(np.column_stack([xy, stretched]), t)
        assert_allclose(stretched, -share * depth, rtol=1e-12)
        for got, want in zip(a, b, strict=True):
            assert_allclose(got, want, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("stretching", ["wheeler", "vertical"])
def test_no_kinematics_above_the_instantaneous_surface(stretching):
    env = field(30.0, stretching)
    xy = np.random.default_rng(9).uniform(-50, 50, (30, 2))
    zeta = env.elevation(xy[:, 0], xy[:, 1], 1.5)
    above = np.column_stack([xy, zeta + 0.01])
    kin = env.kinematics(above, 1.5)
    assert np.all(kin.velocity == 0) and np.all(kin.acceleration == 0)
    assert np.all(kin.dynamic_pressure == 0)


def test_wave_state_returns_elevation_and_kinematics_together():
    env = field(50.0, "wheeler")
    pts = submerged_points(env, seed=10)
    zeta, vel, acc, pres = env.wave_state(pts, 6.0)
    assert_allclose(zeta, env.elevation(pts[:, 0], pts[:, 1], 6.0), rtol=1e-13, atol=1e-15)
    kin = env.kinematics(pts, 6.0)
    assert_allclose(vel, kin.velocity)
    assert_allclose(acc, kin.acceleration)
    assert_allclose(pres, kin.dynamic_pressure)


def test_points_must_have_shape_n_by_3():
    env = field(math.inf)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        env.kinematics(np.zeros((4, 2)), 0.0)
