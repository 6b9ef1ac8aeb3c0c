"""Dynamic positioning: reference model -> wave filter -> PID -> thrust allocation, sampled at
the control period. NED at the boundary (eta = [N, E, psi], nu = [u, v, r], tau = [X, Y, N]
in body FRD); no reference to the plant's internals.

PID of paper eq. 7 on the filtered signals:
    tau = R(psi^)^T [K_p e + K_d e' + K_i int e dt],   e = eta_d - eta^,  e' = eta_d' - R(psi^) nu^
Gains by pole placement on the low-frequency model M nu' + D nu = tau (Fossen 2011, §12.2):
    K_p = w_n^2 M,  K_d = 2 zeta w_n M - D,  K_i = (w_n / 10) K_p
so that each dof's closed loop is s^3 + 2 zeta w_n s^2 + w_n^2 s + w_n^3 / 10 = 0 (the
integral ratio settable). Anti-windup: the integral stops while the allocation saturates and
is bounded by the thrusters' capacity. Optional bias feed-forward tau_ff = -R^T b^.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from seamujoco._compiled import cached_njit, wrap_pi
from seamujoco.control.allocation import ThrustAllocator
from seamujoco.control.observer import PassiveObserver
from seamujoco.control.reference import ReferenceModel
from seamujoco.conventions import rotation_ned, wrap_angle

MODES = ("filtered", "measured", "off")


def pole_placement(mass: np.ndarray, damping: np.ndarray, natural_period, damping_ratio: float,
                   integral_ratio: float = 0.1):
    """(K_p, K_d, K_i) diagonal (3, 3) for the natural periods (s) of the three dofs."""
    wn = 2.0 * math.pi / np.asarray(natural_period, float) * np.ones(3)
    m = np.diag(mass)
    d = np.diag(damping)
    kp = np.diag(wn**2 * m)
    kd = np.diag(np.maximum(2.0 * damping_ratio * wn * m - d, 0.0))
    ki = np.diag(integral_ratio * wn * wn**2 * m)
    return kp, kd, ki


@cached_njit(refcounts=False)
def pid_kernel(eta_d, vel_d, eta_hat, nu_hat, gains, integral, bias, feedforward, error, tau):
    """The PID of the module notes: error e = eta_d - eta^ (heading wrapped to [-pi, pi)),
    tau = R(psi^)^T (K_p e + K_d (eta_d' - R(psi^) nu^) + K_i int e), less R^T b^ with the
    bias feed-forward; gains (3, 3, 3): K_p, K_d, K_i. e and tau (3,) written."""
    c, s = math.cos(eta_hat[2]), math.sin(eta_hat[2])
    for i in range(3):
        error[i] = eta_d[i] - eta_hat[i]
    error[2] = wrap_pi(error[2])
    # e' = eta_d' - R nu^,  R = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    e_dot0 = vel_d[0] - (c * nu_hat[0] - s * nu_hat[1])
    e_dot1 = vel_d[1] - (s * nu_hat[0] + c * nu_hat[1])
    e_dot2 = vel_d[2] - nu_hat[2]
    ned = tau  # the command in NED first, then rotated in place
    for i in range(3):
        acc = 0.0
        for j in range(3):
            acc += gains[0, i, j] * error[j]
        acc += gains[1, i, 0] * e_dot0 + gains[1, i, 1] * e_dot1 + gains[1, i, 2] * e_dot2
        for j in range(3):
            acc += gains[2, i, j] * integral[j]
        if feedforward:
            acc -= bias[i]
        ned[i] = acc
    x, y = ned[0], ned[1]
    tau[0] = c * x + s * y  # R^T
    tau[1] = -s * x + c * y


@dataclass
class DPRecord:
    """What the DP system did at one control step (NED / body FRD, SI)."""

    time: float
    set_point: np.ndarray
    eta_d: np.ndarray
    eta_hat: np.ndarray
    nu_hat: np.ndarray
    bias: np.ndarray
    tau_command: np.ndarray
    tau_delivered: np.ndarray
    forces: np.ndarray
    saturated: bool
    integral: np.ndarray


@dataclass
class DPController:
    """mass, damping (3, 3): the vessel's low-frequency model (body FRD) the DP is tuned on;
    eta0: initial pose (NED); allocator: None to apply tau directly (the paper's set-up)."""

    mass: np.ndarray
    damping: np.ndarray
    eta0: np.ndarray
    control_period: float = 0.1
    mode: str = "filtered"
    natural_period: tuple = (100.0, 100.0, 80.0)
    damping_ratio: float = 0.8
    integral_ratio: float = 0.1
    peak_period: float = 10.0
    reference_period: tuple = (60.0, 60.0, 40.0)
    max_velocity: tuple = (0.3, 0.3, math.radians(1.0))
    max_acceleration: tuple = (0.02, 0.02, math.radians(0.1))
    bias_feedforward: bool = False
    use_reference_model: bool = True
    allocator: ThrustAllocator | None = None
    set_point: np.ndarray | None = None
    records: list = field(default_factory=list)

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"DP mode must be one of {MODES}")
        self.eta0 = np.asarray(self.eta0, float)
        self.set_point = self.eta0.copy() if self.set_point is None else np.asarray(self.set_point, float)
        self.kp, self.kd, self.ki = pole_placement(self.mass, self.damping, self.natural_period,
                                                   self.damping_ratio, self.integral_ratio)
        self._gains = np.stack([self.kp, self.kd, self.ki])
        self.reference = ReferenceModel(self.eta0, self.reference_period, 1.0, self.max_velocity,
                                        self.max_acceleration)
        self.observer = PassiveObserver(self.mass, self.damping, self.peak_period, self.eta0,
                                        2.0 * math.pi / min(self.natural_period))
        self.integral = np.zeros(3)
        self.tau = np.zeros(3)
        self._last_y = None
        capacity = (np.array([sum(t.max_thrust for t in self.allocator.thrusters)] * 2
                             + [sum(t.max_thrust * math.hypot(t.x, t.y)
                                    for t in self.allocator.thrusters)])
                    if self.allocator is not None else np.full(3, np.inf))
        self.integral_limit = np.divide(capacity, np.diag(self.ki), out=np.full(3, np.inf),
                                        where=np.diag(self.ki) > 0)

    def warm_start(self, bias: np.ndarray) -> np.ndarray:
        """Start in the steady state against a known environmental load ``bias`` (NED: N, N,
        N m on the vessel): the observer's bias estimate holds it, the integral (or the bias
        feed-forward) supplies tau = -R^T b, as far as the thrusters can deliver it, and that
        thrust is already on. Returns the thrust forces (or tau when applied directly)."""
        bias = np.asarray(bias, float)
        if self.mode == "off":
            return np.zeros(3 if self.allocator is None else self.allocator.n)
        self.observer.bias = bias.copy()
        rot = rotation_ned(self.eta0[2])
        tau = -rot.T @ bias
        if self.allocator is None:
            forces = delivered = tau
        else:  # no rate limit from zero: the thrust has been on for a while
            forces, delivered, _ = self.allocator.allocate(tau, 1.0e9)
        if not self.bias_feedforward:  # with e = 0: R^T K_i integral = tau
            self.integral = np.clip(np.linalg.solve(self.ki, rot @ delivered),
                                    -self.integral_limit, self.integral_limit)
        self.tau = delivered
        return forces

    def update(self, t: float, y: np.ndarray) -> np.ndarray:
        """One control step with the measured pose y (NED); returns the thrust forces (or tau
        when applied directly) and records the step."""
        dt = self.control_period
        y = np.asarray(y, float)
        if self.mode == "off":
            self.tau = np.zeros(3)
            self._record(t, y, np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), False,
                         np.zeros(0 if self.allocator is None else self.allocator.n))
            return self.records[-1].forces if self.allocator is not None else self.tau
        if self.use_reference_model:
            eta_d, vel_d, _ = self.reference.update(self.set_point, dt)
        else:  # the raw set-point (to see the regulator's own closed loop)
            eta_d, vel_d = self.set_point.copy(), np.zeros(3)
        eta_obs, nu_obs, bias = self.observer.update(y, self.tau, dt)
        if self.mode == "filtered":
            eta_hat, nu_hat = eta_obs, nu_obs
        else:  # no wave filter: the measurement and its finite difference
            eta_hat = y
            prev = y if self._last_y is None else self._last_y
            d = y - prev
            d[2] = wrap_angle(d[2])
            nu_hat = rotation_ned(y[2]).T @ (d / dt)
        self._last_y = y
        e, tau = np.empty(3), np.empty(3)
        pid_kernel(eta_d, vel_d, eta_hat, nu_hat, self._gains, self.integral, bias,
                   self.bias_feedforward, e, tau)
        if self.allocator is None:
            forces, delivered, saturated = tau, tau, False
        else:
            forces, delivered, saturated = self.allocator.allocate(tau, dt)
        if not saturated:
            self.integral = np.clip(self.integral + e * dt, -self.integral_limit,
                                    self.integral_limit)
        self.tau = delivered
        self._record(t, eta_d, eta_hat, nu_hat, bias, tau, saturated, forces, delivered)
        return forces

    def _record(self, t, eta_d, eta_hat, nu_hat, bias, tau, saturated, forces, delivered=None):
        self.records.append(DPRecord(t, self.set_point.copy(), np.asarray(eta_d).copy(),
                                     np.asarray(eta_hat).copy(), np.asarray(nu_hat).copy(),
                                     np.asarray(bias).copy(), np.asarray(tau).copy(),
                                     np.asarray(tau if delivered is None else delivered).copy(),
                                     np.asarray(forces).copy(), bool(saturated),
                                     self.integral.copy()))
