"""Wave filter: the passive nonlinear observer of Fossen & Strand (1999), "Passive nonlinear
observer design for ships using Lyapunov methods: full-scale experiments with a supply vessel",
Automatica 35(1); paper eq. 8 (written there with K3 -> Lambda / gamma).

In NED (eta = [N, E, psi]) with body velocities nu = [u, v, r] and the measurement y = eta + eta_w:

    xi'     = A_w xi + K1 y~                          wave-frequency motion (2 states per dof)
    eta^'   = R(y_psi) nu^ + K2 y~
    b^'     = -T^-1 b^ + K3 y~                        slowly varying bias (environment), NED
    M nu^'  = -D nu^ + R^T(y_psi) b^ + tau + R^T(y_psi) K4 y~
    y^      = eta^ + C_w xi,   y~ = y - y^

with, per dof, A_w = [[0, 1], [-w0^2, -2 lambda w0]], C_w = [0, 1]: a linear wave model at the
peak frequency w0 = 2 pi / Tp. Gains as Fossen & Strand tune them (and the MSS toolbox's
ExPassiveObs): notch zeta_n = 1, lambda = 0.1, cut-off w_c = 1.2 w0 (> w0),

    K1 = [diag(-2 (zeta_n - lambda) w_c / w0); diag(2 w0 (zeta_n - lambda))],  K2 = diag(w_c),

and K3, K4 satisfying the passivity condition 1/T_i << K3_i / K4_i < w_c,i (here
K3 = 0.1 K4, K4 = k4 M with k4 = (w_c / 20)^2, the bandwidth of the velocity correction well
below the wave band). The bias time constant is T = 10^4 s rather than the often quoted 1000 s:
in steady state the leak -T^-1 b leaves a measurement residual y~ = b / (T K3), which the wave
states and the velocity estimate turn into a position error (9 cm here for 0.5 m/s current and
5 m/s wind with T = 1000 s; 1 cm with 10^4 s). Integrated with RK4 over each control period, y and tau
held constant.
"""

from __future__ import annotations

import math

import numpy as np

from seamujoco.conventions import rotation_ned, wrap_angle


class PassiveObserver:
    """Parameters: M, D (3, 3) the vessel's low-frequency mass (with added mass) and linear
    damping in body FRD; peak_period (s) of the sea; eta0 (3,) initial estimate."""

    def __init__(self, mass, damping, peak_period: float, eta0, zeta_notch: float = 1.0,
                 lam: float = 0.1, cutoff_ratio: float = 1.2, bias_time: float = 1.0e4) -> None:
        w0 = 2.0 * math.pi / peak_period
        wc = cutoff_ratio * w0
        eye = np.eye(3)
        self.mass = np.asarray(mass, float)
        self.mass_inv = np.linalg.inv(self.mass)
        self.damping = np.asarray(damping, float)
        self.a_w = np.block([[np.zeros((3, 3)), eye], [-(w0**2) * eye, -2 * lam * w0 * eye]])
        self.c_w = np.hstack([np.zeros((3, 3)), eye])
        self.k1 = np.vstack([-2 * (zeta_notch - lam) * wc / w0 * eye,
                             2 * w0 * (zeta_notch - lam) * eye])
        self.k2 = wc * eye
        self.k4 = (wc / 20.0) ** 2 * np.diag(np.diag(self.mass))
        self.k3 = 0.1 * self.k4
        self.t_inv = eye / bias_time
        self.xi = np.zeros(6)
        self.eta = np.array(eta0, float)
        self.bias = np.zeros(3)
        self.nu = np.zeros(3)

    def _derivatives(self, state, y, tau):
        xi, eta, bias, nu = state[:6], state[6:9], state[9:12], state[12:15]
        y_err = y - (eta + self.c_w @ xi)
        y_err[2] = wrap_angle(y_err[2])
        rot = rotation_ned(y[2])
        d_xi = self.a_w @ xi + self.k1 @ y_err
        d_eta = rot @ nu + self.k2 @ y_err
        d_bias = -self.t_inv @ bias + self.k3 @ y_err
        d_nu = self.mass_inv @ (-self.damping @ nu + rot.T @ bias + tau + rot.T @ (self.k4 @ y_err))
        return np.concatenate([d_xi, d_eta, d_bias, d_nu])

    def update(self, y: np.ndarray, tau: np.ndarray, dt: float, substeps: int = 1):
        """Advance by dt with the measurement y (3,) and the thrust tau (3,) acting over it;
        returns (eta^, nu^, b^)."""
        y = np.asarray(y, float).copy()
        # keep the heading estimate on the measurement's branch
        self.eta[2] = y[2] - wrap_angle(y[2] - self.eta[2])
        state = np.concatenate([self.xi, self.eta, self.bias, self.nu])
        h = dt / substeps
        for _ in range(substeps):
            k1 = self._derivatives(state, y, tau)
            k2 = self._derivatives(state + 0.5 * h * k1, y, tau)
            k3 = self._derivatives(state + 0.5 * h * k2, y, tau)
            k4 = self._derivatives(state + h * k3, y, tau)
            state = state + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        self.xi, self.eta, self.bias, self.nu = state[:6], state[6:9], state[9:12], state[12:15]
        self.eta[2] = wrap_angle(self.eta[2])
        return self.eta.copy(), self.nu.copy(), self.bias.copy()

    @property
    def wave_motion(self) -> np.ndarray:
        """The estimated wave-frequency motion C_w xi (3,)."""
        return self.c_w @ self.xi
