"""Thrust allocation: from the commanded generalised force tau = [X, Y, N] (body FRD: surge
forward, sway to starboard, yaw moment clockwise seen from above) to the thrusters' forces.

Extended thrust formulation (Fossen 2011, §12.3): each azimuth thruster contributes two free
force components (f_x, f_y), a tunnel thruster one (f_y); with the thruster at (l_x, l_y)
in body FRD, tau = B f with columns [1, 0, -l_y] for an f_x and [0, 1, l_x] for an f_y.

1. Unconstrained weighted least squares, f = W^-1 B^T (B W^-1 B^T)^-1 tau (W: the thrusters'
   cost weights, 1/F_max^2 so that the load spreads by capacity): exact when feasible.
2. If that breaks a limit (an azimuth's |f| <= F_max, a tunnel's |f_y| <= F_max, or a rate
   limit |f - f_prev| <= rate dt), a quadratic programme (SLSQP):
       min (B f - tau)^T Q (B f - tau) + eps f^T W f   subject to the limits,
   with Q = diag(1, 1, q_N / L^2) weighting the yaw moment highest (heading priority): when
   the thrusters cannot deliver all of tau, heading is kept first and position yields.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import optimize

from seamujoco._compiled import cached_njit


@cached_njit(refcounts=False)
def within_limits_kernel(f, f_prev, dt, first, second, azimuth, max_squared, margin_scale,
                         rates):
    """Whether the forces f (n_f,) keep every thruster within its magnitude (its margin,
    ThrustAllocator._magnitude_margins, >= -1e-9) and every component within its rate of
    change from f_prev over dt (to 1e-9 N)."""
    for i in range(first.shape[0]):
        margin = max_squared[i] - f[first[i]] ** 2 - (f[second[i]] ** 2 if azimuth[i] else 0.0)
        if not margin / margin_scale >= -1e-9:
            return False
    for j in range(f.shape[0]):
        if not abs(f[j] - f_prev[j]) <= rates[j] * dt + 1e-9:
            return False
    return True


@dataclass(frozen=True)
class Thruster:
    """One thruster in body FRD coordinates: x forward, y to starboard (m); kind "azimuth" or
    "tunnel"; max_thrust (N); rate (N/s) of change of each force component."""

    name: str
    kind: str
    x: float
    y: float
    max_thrust: float
    rate: float


class ThrustAllocator:
    def __init__(self, thrusters: list[Thruster], reference_length: float,
                 heading_priority: float = 1.0e4) -> None:
        self.thrusters = thrusters
        cols, weights, owner = [], [], []
        for i, t in enumerate(thrusters):
            if t.kind == "azimuth":
                cols += [[1.0, 0.0, -t.y], [0.0, 1.0, t.x]]
                weights += [1.0 / t.max_thrust**2] * 2
                owner += [i, i]
            elif t.kind == "tunnel":
                cols.append([0.0, 1.0, t.x])
                weights.append(1.0 / t.max_thrust**2)
                owner.append(i)
            else:
                raise ValueError(f"thruster {t.name}: kind must be 'azimuth' or 'tunnel'")
        self.b = np.array(cols).T  # (3, n_f)
        self.w_inv = np.diag(1.0 / np.array(weights))
        self.owner = np.array(owner)
        self.q = np.diag([1.0, 1.0, heading_priority / reference_length**2])
        self.pseudo_inverse = self.w_inv @ self.b.T @ np.linalg.inv(self.b @ self.w_inv @ self.b.T)
        self.n = self.b.shape[1]
        self.f = np.zeros(self.n)
        # the limits as arrays: each thruster's first component, whether a second follows
        widths = [2 if t.kind == "azimuth" else 1 for t in thrusters]
        self._first = np.cumsum([0, *widths[:-1]])
        self._azimuth = np.array(widths) == 2
        self._second = np.where(self._azimuth, self._first + 1, self._first)
        self._max_squared = np.array([t.max_thrust**2 for t in thrusters])
        self._margin_scale = max(t.max_thrust for t in thrusters) ** 2
        self._rates = np.array([thrusters[i].rate for i in self.owner])
        # within_limits_kernel's arguments after (f, f_prev, dt)
        self.limits = (self._first, self._second, self._azimuth, self._max_squared,
                       self._margin_scale, self._rates)

    def _within_limits(self, f, f_prev, dt) -> bool:
        return within_limits_kernel(f, f_prev, dt, *self.limits)

    def _rate_steps(self, dt):
        return self._rates * dt

    def _magnitude_margins(self, f):
        """Per thruster (F_max^2 - |f|^2) / max F_max^2: >= 0 within its limit."""
        second = np.where(self._azimuth, f[self._second] ** 2, 0.0)
        return (self._max_squared - f[self._first] ** 2 - second) / self._margin_scale

    def allocate(self, tau: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, bool]:
        """Forces (n_f,) for tau (3,), the tau they deliver, and whether a limit was active."""
        f_prev = self.f
        f = self.pseudo_inverse @ np.asarray(tau, float)
        saturated = not self._within_limits(f, f_prev, dt)
        if saturated:
            steps = self._rate_steps(dt)
            scale = np.array([self.thrusters[i].max_thrust for i in self.owner])
            w = np.linalg.inv(self.w_inv)

            norm = scale.max() ** 2
            bq = self.b.T @ self.q

            def cost(x):
                fx = x * scale
                r = self.b @ fx - tau
                value = (r @ self.q @ r + 1e-6 * fx @ w @ fx) / norm
                grad = (2.0 * bq @ r + 2e-6 * w @ fx) * scale / norm
                return value, grad

            bounds = [(max(-1.0, (fp - s) / c), min(1.0, (fp + s) / c))
                      for fp, s, c in zip(f_prev, steps, scale, strict=True)]
            lo, hi = np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])
            x0 = np.clip(f_prev / scale, lo, hi)
            res = optimize.minimize(
                cost, x0, jac=True, method="SLSQP", bounds=bounds,
                constraints=[{"type": "ineq", "fun": lambda x: self._magnitude_margins(x * scale),
                              "jac": lambda x: self._margin_jacobian(x * scale) * scale}],
                options={"maxiter": 100, "ftol": 1e-10})
            f = res.x * scale
        self.f[:] = f  # in place: the compiled DP step (seamujoco.control.dp) holds it
        return f.copy(), self.b @ f, saturated

    def _margin_jacobian(self, f):
        jac = np.zeros((len(self.thrusters), self.n))
        at = 0
        for i, t in enumerate(self.thrusters):
            width = 2 if t.kind == "azimuth" else 1
            jac[i, at:at + width] = -2.0 * f[at:at + width]
            at += width
        return jac / self._margin_scale

    def thruster_commands(self, f: np.ndarray) -> list[tuple[float, float]]:
        """(thrust N, angle rad from forward towards starboard) per thruster."""
        out = []
        at = 0
        for t in self.thrusters:
            if t.kind == "azimuth":
                out.append((float(np.hypot(f[at], f[at + 1])), float(np.arctan2(f[at + 1], f[at]))))
                at += 2
            else:
                out.append((float(f[at]), np.pi / 2))
                at += 1
        return out
