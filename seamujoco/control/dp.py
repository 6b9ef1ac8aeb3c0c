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
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from seamujoco._compiled import cached_njit, wrap_pi
from seamujoco.control.allocation import ThrustAllocator, within_limits_kernel
from seamujoco.control.observer import PassiveObserver, observer_update_kernel
from seamujoco.control.reference import SUBSTEPS, ReferenceModel, reference_kernel
from seamujoco.conventions import rotation_ned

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


# a control step's row (DPController.rows): its columns' start and the DPRecord field of each
TIME, SET_POINT, ETA_D, ETA_HAT, NU_HAT, BIAS, TAU_COMMAND, TAU_DELIVERED, INTEGRAL = (
    0, 1, 4, 7, 10, 13, 16, 19, 22)
SATURATED, FORCES = 25, 26  # then the forces (n_f,) to the row's end


@cached_njit()
def dp_step_kernel(t, dt, y, set_point, use_reference, filtered, has_last, last_y, reference,
                   observer, gains, integral, integral_limit, feedforward, tau, allocate,
                   pseudo_inverse, b, f_prev, limits, row):
    """One control step of DPController.update (not mode "off") into row (FORCES + n_f):
    the reference filter, the observer (driven by the thrust delivered at the last step,
    tau (3,), then set to this step's), the PID and the allocation by the pseudo-inverse,
    the integral advanced within its limits. reference: ReferenceModel.arrays; observer:
    (PassiveObserver.state, *PassiveObserver.matrices); limits: ThrustAllocator.limits;
    allocate False: tau applied directly (n_f = 3). Returns True where the pseudo-inverse's
    forces break a thruster's limit: the row then holds the step up to the PID's command,
    and the caller allocates, records and leaves the integral and tau as they are."""
    row[TIME] = t
    for i in range(3):
        row[SET_POINT + i] = set_point[i]
    eta_d = row[ETA_D:ETA_D + 3]
    if use_reference:
        w, zeta, a_max, v_max, eta_ref, vel_ref, acc_ref = reference
        reference_kernel(set_point, dt / SUBSTEPS, SUBSTEPS, w, zeta,
                         a_max, v_max, eta_ref, vel_ref, acc_ref)
        eta_d[:] = eta_ref
        vel_d = vel_ref
    else:  # the raw set-point (to see the regulator's own closed loop)
        eta_d[:] = set_point
        vel_d = np.zeros(3)
    state, a_w, k1, k2, k3, k4, t_inv, mass_inv, damping = observer
    observer_update_kernel(state, y, tau, dt, 1, a_w, k1, k2, k3, k4, t_inv, mass_inv,
                           damping)
    eta_hat, nu_hat = row[ETA_HAT:ETA_HAT + 3], row[NU_HAT:NU_HAT + 3]
    if filtered:
        eta_hat[:] = state[6:9]
        nu_hat[:] = state[12:15]
    else:  # no wave filter: the measurement and its finite difference, in body axes
        eta_hat[:] = y
        v0, v1, v2 = 0.0, 0.0, 0.0  # (y - y_last) / dt, NED
        if has_last:
            v0, v1 = (y[0] - last_y[0]) / dt, (y[1] - last_y[1]) / dt
            v2 = wrap_pi(y[2] - last_y[2]) / dt
        c, s = math.cos(y[2]), math.sin(y[2])
        nu_hat[0] = c * v0 + s * v1  # R(psi)^T
        nu_hat[1] = -s * v0 + c * v1
        nu_hat[2] = v2
    bias = row[BIAS:BIAS + 3]
    bias[:] = state[9:12]
    error = np.empty(3)
    command = row[TAU_COMMAND:TAU_COMMAND + 3]
    pid_kernel(eta_d, vel_d, eta_hat, nu_hat, gains, integral, bias, feedforward, error,
               command)
    forces = row[FORCES:]
    delivered = row[TAU_DELIVERED:TAU_DELIVERED + 3]
    if allocate:
        for i in range(forces.shape[0]):
            forces[i] = (pseudo_inverse[i, 0] * command[0] + pseudo_inverse[i, 1] * command[1]
                         + pseudo_inverse[i, 2] * command[2])
        first, second, azimuth, max_squared, margin_scale, rates = limits
        if not within_limits_kernel(forces, f_prev, dt, first, second, azimuth, max_squared,
                                    margin_scale, rates):
            return True
        f_prev[:] = forces
        for i in range(3):
            total = 0.0
            for j in range(forces.shape[0]):
                total += b[i, j] * forces[j]
            delivered[i] = total
    else:
        forces[:] = command
        delivered[:] = command
    for i in range(3):
        integral[i] = min(max(integral[i] + error[i] * dt, -integral_limit[i]),
                          integral_limit[i])
        tau[i] = delivered[i]
        row[INTEGRAL + i] = integral[i]
    row[SATURATED] = 0.0
    return False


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
    rows: list = field(default_factory=list)  # per control step, its row (dp_step_kernel)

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
        # dp_step_kernel's allocation arguments: allocate?, pseudo-inverse, B, f, limits
        alloc = self.allocator
        self._allocation = ((True, alloc.pseudo_inverse, alloc.b, alloc.f, alloc.limits)
                            if alloc is not None else
                            (False, np.eye(3), np.eye(3), np.zeros(3),
                             (np.zeros(1, np.int64), np.zeros(1, np.int64), np.zeros(1, bool),
                              np.zeros(1), 1.0, np.zeros(1))))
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
        when applied directly) and records the step (one compiled call, dp_step_kernel,
        but where the thrusters saturate)."""
        dt = self.control_period
        y = np.asarray(y, float)
        alloc = self.allocator
        row = np.empty(FORCES + (3 if alloc is None else alloc.n))
        if self.mode == "off":
            self.tau = np.zeros(3)
            row[:] = 0.0
            row[TIME] = t
            row[SET_POINT:SET_POINT + 3] = self.set_point
            row[ETA_D:ETA_D + 3] = y
            row[INTEGRAL:INTEGRAL + 3] = self.integral
            self.rows.append(row)
            return row[FORCES:].copy() if alloc is not None else self.tau
        has_last = self._last_y is not None
        saturated = dp_step_kernel(
            t, dt, y, self.set_point, self.use_reference_model, self.mode == "filtered",
            has_last, self._last_y if has_last else y, self.reference.arrays,
            (self.observer.state, *self.observer.matrices), self._gains, self.integral,
            self.integral_limit, self.bias_feedforward, self.tau, *self._allocation, row)
        self._last_y = y
        if saturated:  # the constrained allocation; the integral winds up no further
            forces, delivered, _ = alloc.allocate(row[TAU_COMMAND:TAU_COMMAND + 3], dt)
            row[FORCES:] = forces
            row[TAU_DELIVERED:TAU_DELIVERED + 3] = delivered
            row[INTEGRAL:INTEGRAL + 3] = self.integral
            row[SATURATED] = 1.0
            self.tau[:] = delivered
        self.rows.append(row)
        return row[FORCES:].copy()

    @property
    def records(self) -> _Records:
        """Per control step, what the DP did (DPRecord), read from its rows."""
        return _Records(self.rows)


class _Records(Sequence):
    """DPController.rows seen as DPRecords."""

    def __init__(self, rows: list[np.ndarray]) -> None:
        self.rows = rows

    def __len__(self) -> int:
        return len(self.rows)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        r = self.rows[index]
        part = lambda start: r[start:start + 3].copy()  # noqa: E731
        return DPRecord(float(r[TIME]), part(SET_POINT), part(ETA_D), part(ETA_HAT),
                        part(NU_HAT), part(BIAS), part(TAU_COMMAND), part(TAU_DELIVERED),
                        r[FORCES:].copy(), bool(r[SATURATED]), part(INTEGRAL))
