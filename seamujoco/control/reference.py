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

from seamujoco._compiled import cached_njit, wrap_pi

SUBSTEPS = 2  # explicit steps of the filter per control step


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
        # reference_kernel's arguments after (eta_set, h, substeps), eta, vel, acc in place
        self.arrays = (self.w, self.zeta, self.a_max, self.v_max, self.eta, self.vel, self.acc)

    def update(self, eta_set: np.ndarray, dt: float, substeps: int = SUBSTEPS) -> tuple:
        """Advance by dt (s) towards eta_set; returns (eta_d, eta_d', eta_d'') (3,) each."""
        reference_kernel(np.asarray(eta_set, float), dt / substeps, substeps, *self.arrays)
        return self.eta.copy(), self.vel.copy(), self.acc.copy()


@cached_njit(refcounts=False)
def reference_kernel(eta_set, h, substeps, w, zeta, a_max, v_max, eta, vel, acc):
    """``substeps`` explicit steps of h s of the filter (module notes), the acceleration and
    velocity clipped to their limits, the heading error and heading wrapped to [-pi, pi);
    eta, vel, acc (3,) advanced in place."""
    for _ in range(substeps):
        for i in range(3):
            error = eta_set[i] - eta[i]
            if i == 2:
                error = wrap_pi(error)
            z = zeta[i]
            jerk = (w[i] ** 3 * error - (2 * z + 1) * w[i] ** 2 * vel[i]
                    - (2 * z + 1) * w[i] * acc[i])
            acc[i] = min(max(acc[i] + h * jerk, -a_max[i]), a_max[i])
            vel[i] = min(max(vel[i] + h * acc[i], -v_max[i]), v_max[i])
            eta[i] = eta[i] + h * vel[i]
    eta[2] = wrap_pi(eta[2])
