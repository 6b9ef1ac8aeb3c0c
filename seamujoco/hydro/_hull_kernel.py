"""Compiled per-step hull load kernel: the equations of seamujoco.hydro.hull_loads in one pass
(excitation, waterplane stiffness, buoyancy, radiation memory, roll damping, wind, current).

Its parameters: one HULL_PARAMETERS record, ``params``."""

from __future__ import annotations

import math

import numpy as np

from seamujoco._compiled import cached_njit, wrap_pi
from seamujoco.environment._airy_kernels import _sincos, cosine_sum, dot

PARAMETER_FIELDS = (
    # (name, shape, meaning): the fields of HULL_PARAMETERS, the kernel's parameter record
    ("buoyancy", (), "rho g V at the calm waterline, N"),
    ("centre_of_buoyancy", (3,), "the centre of buoyancy, body axes about O, m"),
    ("b44", (), "linear roll damping, N m s"),
    ("b44q", (), "quadratic roll damping, N m s^2"),
    ("length", (), "the hull's length (the lever of the flow's yaw moment), m"),
    ("wind_mean", (), "the mean wind speed at the hull's wind height, m/s"),
    ("wind_direction", (), "the wind's direction (travelling towards), rad"),
    ("rho_air", (), "air density, kg/m^3"),
    ("wind_frontal", (), "the hull's frontal wind area, m^2"),
    ("wind_lateral", (), "the hull's lateral wind area, m^2"),
    ("wind_cx", (), "wind force coefficient, surge"),
    ("wind_cy", (), "wind force coefficient, sway"),
    ("wind_cn", (), "wind yaw moment coefficient"),
    ("current_x", (), "the current at the hull's depth, world x, m/s"),
    ("current_y", (), "the current at the hull's depth, world y, m/s"),
    ("rho_water", (), "water density, kg/m^3"),
    ("current_frontal", (), "the hull's frontal current area, m^2"),
    ("current_lateral", (), "the hull's lateral current area, m^2"),
    ("current_cx", (), "current force coefficient, surge"),
    ("current_cy", (), "current force coefficient, sway"),
    ("current_cn", (), "current yaw moment coefficient"),
    ("drift_mode", (), "wave drift: DRIFT_MODES' number"),
)
HULL_PARAMETERS = np.dtype([(name, np.float64, shape) for name, shape, _ in PARAMETER_FIELDS])
"""hull_loads_kernel's parameters as one record: the kernel reads ``p.buoyancy``."""
DRIFT_MODES = {"none": 0.0, "mean": 1.0, "slow": 2.0}
WORKSPACE = 78  # vessel_step_kernel's own working space: J, A J (6, 6) and nu (6,)


@cached_njit(refcounts=False)
def _coefficients(alpha, cx, cy, cn, table):
    if table.shape[0] == 0:
        return cx * math.cos(alpha), cy * math.sin(alpha), cn * math.sin(2.0 * alpha)
    a0 = table[0, 0]
    a = (alpha - a0) % (2.0 * math.pi) + a0
    n = table.shape[0]
    for i in range(n):
        lo = table[i, 0]
        hi = table[i + 1, 0] if i + 1 < n else table[0, 0] + 2.0 * math.pi
        if a <= hi or i == n - 1:
            j = (i + 1) % n
            f = (a - lo) / (hi - lo)
            return ((1 - f) * table[i, 1] + f * table[j, 1], (1 - f) * table[i, 2] + f * table[j, 2],
                    (1 - f) * table[i, 3] + f * table[j, 3])
    return 0.0, 0.0, 0.0


@cached_njit(refcounts=False)
def _flow(rho, u, v, frontal, lateral, length, cx, cy, cn, table):
    q = 0.5 * rho * (u * u + v * v)
    if q == 0.0:
        return 0.0, 0.0, 0.0
    kx, ky, kn = _coefficients(math.atan2(v, u), cx, cy, cn, table)
    return q * frontal * kx, q * lateral * ky, q * lateral * length * kn


@cached_njit(refcounts=False, fastmath={"contract"})
def hull_loads_kernel(t, pos, slow, rot, nu, params, kwp, waves, xre, xim, drift, gust, wind_table,
                      current_table, rad_c, rad_ad, rad_band, rad_bd, state, new_state, tau,
                      scratch):
    """tau (6,) in seakeeping axes about O; advances the radiation state (state -> new_state).

    pos (3,) world position of O; slow (3,) the slowly varying x, y, heading of O (the
    seakeeping frame: the wave phases are taken there and its axes are those of tau and nu);
    rot (3, 3) body to world; nu (6,) velocity of O in seakeeping axes; waves (5, K) rows
    amplitude, omega, kx, ky, phase; xre, xim (K, 6) excitation and drift (K, 3) mean drift
    coefficients (surge, sway, yaw) at each component's relative heading; gust (3, M) rows
    amplitude at the wind height, 2 pi f, phase; rad_band (n, 2) the columns
    [first, last + 1) of each row's non-zeros in rad_ad (block diagonal: a row of the
    68-state barge holds 2 of 68). params: a HULL_PARAMETERS record; scratch (>= M,)
    working space.
    """
    p = params[0]
    c, s = math.cos(slow[2]), math.sin(slow[2])
    # roll and pitch of the body relative to the seakeeping frame, R_rel = Rz(psi_s)^T R
    # (its third row is R's)
    roll = math.atan2(rot[2, 1], rot[2, 2])
    pitch = -math.asin(max(-1.0, min(1.0, rot[2, 0])))
    for j in range(6):  # the loads are summed in place
        tau[j] = 0.0
    mode = p.drift_mode
    # wave drift (seamujoco.hydro.hull_loads): the mean sum a_i^2 D_i, or with the slow
    # drift Re(P conj(Q)), P = sum a_i D_i e^{i theta_i}, Q = sum a_j e^{i theta_j}
    second0 = second1 = second2 = 0.0  # the drift load: surge, sway, yaw
    pc0 = pc1 = pc2 = ps0 = ps1 = ps2 = 0.0
    qc = 0.0
    qs = 0.0
    # first-order excitation: Im(sum a X e^{i(w t - k.x - eps)})
    for i in range(waves.shape[1]):
        sn, cs = _sincos(waves[1, i] * t - waves[2, i] * slow[0] - waves[3, i] * slow[1]
                         - waves[4, i])
        a = waves[0, i]
        for j in range(6):
            tau[j] += a * (xre[i, j] * sn + xim[i, j] * cs)
        if mode == 1.0:
            second0 += a * a * drift[i, 0]
            second1 += a * a * drift[i, 1]
            second2 += a * a * drift[i, 2]
        elif mode == 2.0:
            qc += a * cs
            qs += a * sn
            pc0 += a * drift[i, 0] * cs
            pc1 += a * drift[i, 1] * cs
            pc2 += a * drift[i, 2] * cs
            ps0 += a * drift[i, 0] * sn
            ps1 += a * drift[i, 1] * sn
            ps2 += a * drift[i, 2] * sn
    if mode == 2.0:
        second0 = pc0 * qc + ps0 * qs
        second1 = pc1 * qc + ps1 * qs
        second2 = pc2 * qc + ps2 * qs
    tau[0] += second0
    tau[1] += second1
    tau[5] += second2
    # waterplane stiffness about the calm waterline
    z = pos[2]
    for r, j in ((0, 2), (1, 3), (2, 4)):
        tau[j] -= kwp[r, 0] * z + kwp[r, 1] * roll + kwp[r, 2] * pitch
    # wind and current relative to the hull, in seakeeping axes
    speed = p.wind_mean + cosine_sum(t, gust[0], gust[1], gust[2], scratch)
    wx, wy = speed * math.cos(p.wind_direction), speed * math.sin(p.wind_direction)
    fx, fy, mz = _flow(p.rho_air, c * wx + s * wy - nu[0], -s * wx + c * wy - nu[1],
                       p.wind_frontal, p.wind_lateral, p.length, p.wind_cx, p.wind_cy,
                       p.wind_cn, wind_table)
    tau[0] += fx
    tau[1] += fy
    tau[5] += mz
    ux, uy = p.current_x, p.current_y
    fx, fy, mz = _flow(p.rho_water, c * ux + s * uy - nu[0], -s * ux + c * uy - nu[1],
                       p.current_frontal, p.current_lateral, p.length, p.current_cx,
                       p.current_cy, p.current_cn, current_table)
    tau[0] += fx
    tau[1] += fy
    tau[5] += mz
    # buoyancy rho g V upwards at the body-fixed centre of buoyancy (lever R_rel r_B)
    cob, buoyancy = p.centre_of_buoyancy, p.buoyancy
    rx = rot[0, 0] * cob[0] + rot[0, 1] * cob[1] + rot[0, 2] * cob[2]  # R r_B in world axes
    ry = rot[1, 0] * cob[0] + rot[1, 1] * cob[1] + rot[1, 2] * cob[2]
    lx, ly = c * rx + s * ry, -s * rx + c * ry
    tau[2] += buoyancy
    tau[3] += ly * buoyancy
    tau[4] -= lx * buoyancy
    # radiation memory, then the state update with this step's velocity
    n = state.shape[0]
    for j in range(6):
        tau[j] -= dot(rad_c[j], state, n)
    for k in range(n):
        acc = 0.0
        for m in range(rad_band[k, 0], rad_band[k, 1]):
            acc += rad_ad[k, m] * state[m]
        for j in range(6):
            acc += rad_bd[k, j] * nu[j]
        new_state[k] = acc
    # roll damping
    tau[3] -= p.b44 * nu[3] + p.b44q * abs(nu[3]) * nu[3]


@cached_njit(refcounts=False)
def seakeeping_jacobian(c, s, rot, j):
    """J = diag(S^T, S^T R) into j (6, 6): free-joint velocity (v world, omega body) to the
    velocity in seakeeping axes S = Rz(psi_s), c = cos psi_s, s = sin psi_s."""
    j[:, :] = 0.0
    j[0, 0], j[0, 1], j[1, 0], j[1, 1], j[2, 2] = c, s, -s, c, 1.0
    for k in range(3):
        j[3, 3 + k] = c * rot[0, k] + s * rot[1, k]
        j[4, 3 + k] = -s * rot[0, k] + c * rot[1, k]
        j[5, 3 + k] = rot[2, k]


@cached_njit(refcounts=False)
def add_added_mass(mass_matrix, m_index, m_rows, m_cols, added, j, aj):
    """M[index] += (J^T A J)[rows, cols]: the lower triangle of the free joint's block;
    aj (6, 6) working space (A J)."""
    for r in range(6):
        for q in range(6):
            acc = 0.0
            for k in range(6):
                acc += added[r, k] * j[k, q]
            aj[r, q] = acc
    for n in range(m_index.shape[0]):
        r, q = m_rows[n], m_cols[n]
        acc = 0.0
        for k in range(6):
            acc += j[k, r] * aj[k, q]
        mass_matrix[m_index[n]] += acc


@cached_njit(refcounts=False, fastmath={"contract"})
def vessel_step_kernel(t, gain, xpos, xmat, qvel, mass_matrix, m_index, m_rows, m_cols, added,
                       slow_stage, slow, params, kwp, waves, xre, xim, drift, gust, wind_table,
                       current_table, rad_c, rad_ad, rad_band, rad_bd, state, new_state, tau,
                       scratch, external, body_external, qfrc):
    """One vessel step between mj_step1 and mj_step2, on MuJoCo's arrays (no MuJoCo calls):

    1. advance the seakeeping frame through its two low-pass stages, gain = dt / T:
       slow_stage += gain (x, y, heading of O - slow_stage), slow += gain (slow_stage - slow);
    2. add J^T A_inf J to the free joint's block of the mass matrix (m_index: positions of
       its lower triangle (m_rows, m_cols) in MuJoCo's sparse M), J = diag(S^T, S^T R);
    3. hull loads in seakeeping axes (hull_loads_kernel) with nu = J q';
    4. qfrc = (S F + F_ext + R F_b, R^T (S M + M_ext) + M_b) for the free joint (force world,
       moment body), external (6,) in world axes, body_external (6,) in the vessel's axes
       (thrusters: rotated with this step's attitude).
    The caller re-factorises M (mj_factorM). xmat (9,), qvel and qfrc (6,) are the free joint's.
    scratch: working space, WORKSPACE more than hull_loads_kernel's.
    """
    rot = xmat.reshape(3, 3)
    heading = math.atan2(rot[1, 0], rot[0, 0])
    slow_stage[0] += gain * (xpos[0] - slow_stage[0])
    slow_stage[1] += gain * (xpos[1] - slow_stage[1])
    slow_stage[2] += gain * wrap_pi(heading - slow_stage[2])
    slow[0] += gain * (slow_stage[0] - slow[0])
    slow[1] += gain * (slow_stage[1] - slow[1])
    slow[2] += gain * wrap_pi(slow_stage[2] - slow[2])
    c, s = math.cos(slow[2]), math.sin(slow[2])
    j = scratch[:36].reshape(6, 6)
    seakeeping_jacobian(c, s, rot, j)
    add_added_mass(mass_matrix, m_index, m_rows, m_cols, added, j, scratch[36:72].reshape(6, 6))
    nu = scratch[72:WORKSPACE]
    for r in range(6):
        acc = 0.0
        for k in range(6):
            acc += j[r, k] * qvel[k]
        nu[r] = acc
    hull_loads_kernel(t, xpos, slow, rot, nu, params, kwp, waves, xre, xim, drift, gust, wind_table,
                      current_table, rad_c, rad_ad, rad_band, rad_bd, state, new_state, tau,
                      scratch[WORKSPACE:])
    for k in range(state.shape[0]):
        state[k] = new_state[k]
    fx = c * tau[0] - s * tau[1] + external[0]
    fy = s * tau[0] + c * tau[1] + external[1]
    fz = tau[2] + external[2]
    mx = c * tau[3] - s * tau[4] + external[3]
    my = s * tau[3] + c * tau[4] + external[4]
    mz = tau[5] + external[5]
    for k in range(3):
        qfrc[k] = (fx, fy, fz)[k] + (rot[k, 0] * body_external[0] + rot[k, 1] * body_external[1]
                                     + rot[k, 2] * body_external[2])
        qfrc[3 + k] = rot[0, k] * mx + rot[1, k] * my + rot[2, k] * mz + body_external[3 + k]
