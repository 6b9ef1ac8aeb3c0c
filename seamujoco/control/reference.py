"""Reference model: a smooth desired trajectory eta_d from the operator's set-point eta_set.

Third-order low-pass filter per dof (Fossen 2011, "Handbook of Marine Craft Hydrodynamics and
Motion Control", §12.1.1): a first-order filter in cascade with a mass-spring-damper,

    eta_d''' + (2 zeta + 1) w eta_d'' + (2 zeta + 1) w^2 eta_d' + w^3 eta_d = w^3 eta_set,

with the velocity and acceleration states saturated at the given limits, so that a large
set-point change is followed at the limiting speed. The heading error is wrapped to
[-pi, pi), so the vessel turns the short way.
"""

from __future__ import annotations

import math

import numpy as np

from seamujoco.conventions import wrap_angle


class ReferenceModel:
    """Parameters (arrays of 3, NED: north, east, heading):

    natural_period : s, 2 pi / w per dof
    damping_ratio : zeta
    max_velocity : m/s, m/s, rad/s
    max_acceleration : m/s^2, m/s^2, rad/s^2
    """

    def __init__(self, eta0, natural_period, damping_ratio=1.0, max_velocity=(0.5, 0.5, 0.05),
                 max_acceleration=(0.05, 0.05, 0.005)) -> None:
        self.w = 2.0 * math.pi / np.asarray(natural_period, float) * np.ones(3)
        self.zeta = np.asarray(damping_ratio, float) * np.ones(3)
        self.v_max = np.asarray(max_velocity, float)
        self.a_max = np.asarray(max_acceleration, float)
        self.eta = np.array(eta0, float)
        self.vel = np.zeros(3)
        self.acc = np.zeros(3)

    def update(self, eta_set: np.ndarray, dt: float, substeps: int = 2) -> tuple:
        """Advance by dt (s) towards eta_set; returns (eta_d, eta_d', eta_d'') (3,) each."""
        h = dt / substeps
        w, z = self.w, self.zeta
        for _ in range(substeps):
            error = np.asarray(eta_set, float) - self.eta
            error[2] = wrap_angle(error[2])
            jerk = w**3 * error - (2 * z + 1) * w**2 * self.vel - (2 * z + 1) * w * self.acc
            self.acc = np.clip(self.acc + h * jerk, -self.a_max, self.a_max)
            self.vel = np.clip(self.vel + h * self.acc, -self.v_max, self.v_max)
            self.eta = self.eta + h * self.vel
        self.eta[2] = wrap_angle(self.eta[2])
        return self.eta.copy(), self.vel.copy(), self.acc.copy()
