"""DP components on their own: thrust allocation, the passive observer on a synthetic signal,
the reference model and the pole placement."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import signal

from seamujoco.control.allocation import ThrustAllocator, Thruster
from seamujoco.control.dp import pole_placement
from seamujoco.control.observer import PassiveObserver
from seamujoco.control.reference import ReferenceModel

LAYOUT = [Thruster("az_p", "azimuth", -16.0, -3.0, 150e3, 50e3),
          Thruster("az_s", "azimuth", -16.0, 3.0, 150e3, 50e3),
          Thruster("tun_1", "tunnel", 15.0, 0.0, 80e3, 40e3),
          Thruster("tun_2", "tunnel", 13.0, 0.0, 80e3, 40e3)]


def test_allocation_reproduces_tau_exactly_when_no_thruster_saturates():
    alloc = ThrustAllocator(LAYOUT, 36.25)
    rng = np.random.default_rng(0)
    for _ in range(20):
        tau = rng.uniform(-1, 1, 3) * np.array([40e3, 30e3, 3e5])
        alloc.f[:] = alloc.pseudo_inverse @ tau  # start from it: no rate limit active
        f, delivered, saturated = alloc.allocate(tau, 0.1)
        assert not saturated
        assert_allclose(delivered, tau, rtol=1e-10, atol=1e-6)
        # thruster commands: each azimuth's thrust and angle give back its two components
        commands = alloc.thruster_commands(f)
        for k, (thrust, angle) in enumerate(commands[:2]):
            assert_allclose([thrust * math.cos(angle), thrust * math.sin(angle)],
                            f[2 * k:2 * k + 2], atol=1e-6)
        assert [c[0] for c in commands[2:]] == pytest.approx(list(f[4:]))


def test_allocation_degrades_gracefully_with_heading_priority():
    alloc = ThrustAllocator(LAYOUT, 36.25, heading_priority=1.0e4)
    tau = np.array([0.0, 500e3, 2e6])  # far more sway than the thrusters have
    for _ in range(200):  # past the rate limits
        f, delivered, saturated = alloc.allocate(tau, 0.1)
    assert saturated
    assert delivered[2] == pytest.approx(tau[2], rel=0.02)  # yaw kept
    assert delivered[1] < tau[1]  # sway gives way
    f_az = f[:4].reshape(2, 2)
    assert np.all(np.hypot(f_az[:, 0], f_az[:, 1]) <= 150e3 * (1 + 1e-6))
    assert np.all(np.abs(f[4:]) <= 80e3 * (1 + 1e-6))


def test_allocation_respects_the_rate_limits():
    alloc = ThrustAllocator(LAYOUT, 36.25)
    f, _, saturated = alloc.allocate(np.array([100e3, 0.0, 0.0]), 0.1)
    assert saturated
    assert np.all(np.abs(f) <= np.array([50e3, 50e3, 50e3, 50e3, 40e3, 40e3]) * 0.1 + 1e-6)


def test_observer_recovers_the_low_frequency_motion():
    """Synthetic measurement: slow motion (periods 300-500 s) plus wave-frequency motion in
    the observer's band (Tp 10 s); the estimate keeps the slow part and drops the waves."""
    mass = np.diag([6.5e5, 8e5, 1.2e8])
    damping = np.diag([8e3, 3e4, 1e7])
    obs = PassiveObserver(mass, damping, 10.0, np.zeros(3), 2 * math.pi / 80.0)
    dt = 0.1
    t = np.arange(0.0, 1500.0, dt)
    slow = np.column_stack([2 * np.sin(2 * np.pi * t / 400), np.sin(2 * np.pi * t / 300),
                            math.radians(2) * np.sin(2 * np.pi * t / 500)])
    rng = np.random.default_rng(1)
    w = np.linspace(0.45, 0.9, 12)
    waves = np.stack([(0.15 * np.sin(np.outer(t, w) + rng.uniform(0, 2 * np.pi, 12))).sum(1)
                      for _ in range(3)], axis=1) * np.array([1.0, 1.0, 0.02])
    y = slow + waves
    est = np.array([obs.update(y[k], np.zeros(3), dt)[0] for k in range(len(t))])
    sel = t > 300.0
    for dof in range(3):
        f, p_meas = signal.welch(y[sel, dof], fs=1 / dt, nperseg=2048)
        _, p_est = signal.welch(est[sel, dof], fs=1 / dt, nperseg=2048)
        omega = 2 * np.pi * f
        wave_band = (omega > 0.35) & (omega < 1.3)
        slow_band = omega < 0.1
        assert p_meas[wave_band].sum() / p_est[wave_band].sum() >= 10.0
        assert p_est[slow_band].sum() / p_meas[slow_band].sum() == pytest.approx(1.0, abs=0.15)


def test_reference_model_reaches_the_set_point_within_its_limits():
    ref = ReferenceModel([0.0, 0.0, math.radians(170.0)], (60.0, 60.0, 40.0), 1.0,
                         (0.3, 0.3, math.radians(1.0)), (0.02, 0.02, math.radians(0.1)))
    target = np.array([20.0, -5.0, math.radians(-170.0)])
    vel = []
    for _ in range(6000):
        eta, v, a = ref.update(target, 0.1)
        vel.append(v)
        assert np.all(np.abs(v) <= np.array([0.3, 0.3, math.radians(1.0)]) + 1e-12)
        assert np.all(np.abs(a) <= np.array([0.02, 0.02, math.radians(0.1)]) + 1e-12)
    assert_allclose(eta[:2], target[:2], atol=1e-3)
    # the heading went the short way, through 180 degrees: 20 degrees, not 340
    assert math.cos(eta[2] - target[2]) == pytest.approx(1.0, abs=1e-8)
    heading_rates = np.array(vel)[:, 2]
    assert np.all(heading_rates >= -1e-9)


def test_pole_placement_gives_the_chosen_natural_frequency():
    mass = np.diag([6.5e5, 8e5, 1.2e8])
    damping = np.diag([8e3, 3e4, 1e7])
    kp, kd, ki = pole_placement(mass, damping, (100.0, 100.0, 80.0), 0.8, 0.1)
    for i, period in enumerate((100.0, 100.0, 80.0)):
        wn = 2 * math.pi / period
        m, d = mass[i, i], damping[i, i]
        # closed loop m s^3 + (d + kd) s^2 + kp s + ki = 0  ->  s^3 + 2 zeta wn s^2 + wn^2 s + wn^3/10
        assert_allclose(np.array([d + kd[i, i], kp[i, i], ki[i, i]]) / m,
                        [2 * 0.8 * wn, wn**2, wn**3 / 10], rtol=1e-12)
