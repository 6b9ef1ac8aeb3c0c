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

and K3, K4 satisfying the passivity condition 1/T_i << K3_i / K4_i < w_c,i. They set the
observer's low-frequency error dynamics: per dof, with e the errors of eta^, nu^ and b^
(M = m, D = d), m s^3 + (m K2 + d) s^2 + (d K2 + K4) s + K3 = 0; with K2 = w_c far above
the rest, one root is near -w_c and the others solve s^2 + (K4 / (m w_c)) s + K3 / (m w_c),
a mode of frequency w_o and damping zeta_o for

    K3 = m w_c w_o^2,   K4 = 2 zeta_o w_o w_c m,   K3 / K4 = w_o / (2 zeta_o)  (< w_c).

w_o must lie above the DP's closed-loop bandwidth: the controller acts on nu^, and what the
model leaves out (a heading-dependent wave drift moment, an added mass off by some per cent)
the estimate only corrects at w_o. An earlier tuning, K4 = (w_c / 20)^2 M and K3 = 0.1 K4,
put w_o at 0.016 rad/s (a 380 s mode) under the DP's 0.08: its heading then gave way to a
drift moment turning it by 11 % of the DP's own yaw stiffness, in a slow oscillation that
grew to a full turn. Here w_o is twice the DP's fastest natural frequency (``bandwidth``),
at most w0 / 4, and zeta_o = 0.7. The bias time constant is T = 10^4 s: in steady state the
leak -T^-1 b leaves a measurement residual y~ = b / (T K3), which the wave states and the
velocity estimate turn into a position error (9 cm for 0.5 m/s current and 5 m/s wind with
T = 1000 s and the earlier K3, about 100 times smaller than this one). Integrated with RK4
over each control period, y and tau held constant.
"""

from __future__ import annotations

import math

import numpy as np

from seamujoco._compiled import cached_njit, wrap_pi


@cached_njit()
def _observer_derivatives(state, y, tau, a_w, k1, k2, k3, k4, t_inv, mass_inv, damping, out):
    """The observer's equations (module notes) at state = [xi (6), eta^ (3), b^ (3),
    nu^ (3)] into out (15,); C_w xi = xi[3:6], y~ heading wrapped to [-pi, pi)."""
    y_err = np.empty(3)
    for i in range(3):
        y_err[i] = y[i] - (state[6 + i] + state[3 + i])
    y_err[2] = wrap_pi(y_err[2])
    c, s = math.cos(y[2]), math.sin(y[2])
    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += a_w[i, j] * state[j]
        for j in range(3):
            acc += k1[i, j] * y_err[j]
        out[i] = acc
    nu = state[12:15]
    out[6] = c * nu[0] - s * nu[1]  # R(y_psi) nu^
    out[7] = s * nu[0] + c * nu[1]
    out[8] = nu[2]
    k4y = np.empty(3)
    for i in range(3):
        acc_eta, acc_bias, acc_k4 = 0.0, 0.0, 0.0
        for j in range(3):
            acc_eta += k2[i, j] * y_err[j]
            acc_bias += -t_inv[i, j] * state[9 + j] + k3[i, j] * y_err[j]
            acc_k4 += k4[i, j] * y_err[j]
        out[6 + i] += acc_eta
        out[9 + i] = acc_bias
        k4y[i] = acc_k4
    # R^T b^ + R^T K4 y~, then M^-1 (-D nu^ + that + tau)
    b = state[9:12]
    rhs = np.empty(3)
    rhs[0] = c * (b[0] + k4y[0]) + s * (b[1] + k4y[1])
    rhs[1] = -s * (b[0] + k4y[0]) + c * (b[1] + k4y[1])
    rhs[2] = b[2] + k4y[2]
    for i in range(3):
        acc = tau[i] + rhs[i]
        for j in range(3):
            acc -= damping[i, j] * nu[j]
        rhs[i] = acc
    for i in range(3):
        acc = 0.0
        for j in range(3):
            acc += mass_inv[i, j] * rhs[j]
        out[12 + i] = acc


@cached_njit()
def observer_rk4_kernel(state, y, tau, h, substeps, a_w, k1, k2, k3, k4, t_inv, mass_inv,
                        damping):
    """``substeps`` classical RK4 steps of h s of the observer (y and tau held), state (15,)
    advanced in place."""
    n = state.shape[0]
    k = np.empty((4, n))
    trial = np.empty(n)
    for _ in range(substeps):
        _observer_derivatives(state, y, tau, a_w, k1, k2, k3, k4, t_inv, mass_inv, damping,
                              k[0])
        for stage, weight in ((1, 0.5), (2, 0.5), (3, 1.0)):
            for i in range(n):
                trial[i] = state[i] + weight * h * k[stage - 1, i]
            _observer_derivatives(trial, y, tau, a_w, k1, k2, k3, k4, t_inv, mass_inv,
                                  damping, k[stage])
        for i in range(n):
            state[i] += h / 6.0 * (k[0, i] + 2.0 * k[1, i] + 2.0 * k[2, i] + k[3, i])


@cached_njit()
def observer_update_kernel(state, y, tau, dt, substeps, a_w, k1, k2, k3, k4, t_inv, mass_inv,
                           damping):
    """The observer advanced by dt (PassiveObserver.update): the heading estimate first put
    on the measurement's branch, ``substeps`` RK4 steps, the heading wrapped to [-pi, pi)."""
    state[8] = y[2] - wrap_pi(y[2] - state[8])
    observer_rk4_kernel(state, y, tau, dt / substeps, substeps, a_w, k1, k2, k3, k4, t_inv,
                        mass_inv, damping)
    state[8] = wrap_pi(state[8])


def _state_part(start: int, stop: int, doc: str) -> property:
    """A view of PassiveObserver.state[start:stop], assigned in place."""

    def assign(self, value) -> None:
        self.state[start:stop] = value

    return property(lambda self: self.state[start:stop], assign, doc=doc)


class PassiveObserver:
    """Parameters: M, D (3, 3) the vessel's low-frequency mass (with added mass) and linear
    damping in body FRD; peak_period (s) of the sea; eta0 (3,) initial estimate;
    bandwidth (rad/s): the DP's fastest closed-loop natural frequency (the low-frequency
    error mode is put at twice it, module notes)."""

    def __init__(self, mass, damping, peak_period: float, eta0, bandwidth: float,
                 zeta_notch: float = 1.0, lam: float = 0.1, cutoff_ratio: float = 1.2,
                 bias_time: float = 1.0e4, error_damping: float = 0.7) -> None:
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
        wo = min(2.0 * bandwidth, w0 / 4.0)
        m = np.diag(np.diag(self.mass))
        self.k4 = 2.0 * error_damping * wo * wc * m
        self.k3 = wo**2 * wc * m
        self.t_inv = eye / bias_time
        # [xi (6), eta^ (3), b^ (3), nu^ (3)], advanced in place (observer_update_kernel)
        self.state = np.zeros(15)
        self.state[6:9] = eta0
        # the kernels' arguments after (state, y, tau, dt, substeps)
        self.matrices = (self.a_w, self.k1, self.k2, self.k3, self.k4, self.t_inv,
                         self.mass_inv, self.damping)

    xi = _state_part(0, 6, "wave-frequency states (6,)")
    eta = _state_part(6, 9, "eta^ (3,), NED")
    bias = _state_part(9, 12, "b^ (3,), NED")
    nu = _state_part(12, 15, "nu^ (3,), body FRD")

    def update(self, y: np.ndarray, tau: np.ndarray, dt: float, substeps: int = 1):
        """Advance by dt with the measurement y (3,) and the thrust tau (3,) acting over it;
        returns (eta^, nu^, b^)."""
        observer_update_kernel(self.state, np.asarray(y, float), np.asarray(tau, float), dt,
                               substeps, *self.matrices)
        return self.eta.copy(), self.nu.copy(), self.bias.copy()

    @property
    def wave_motion(self) -> np.ndarray:
        """The estimated wave-frequency motion C_w xi (3,)."""
        return self.c_w @ self.xi
