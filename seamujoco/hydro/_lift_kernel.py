"""Compiled per-step loads of the lifting system: the payload's parts (seamujoco.hydro
._parts_kernel, each wet against the surface at that part) and the wire's Morison loads, all
bodies in one pass, their wave kinematics in one call (no MuJoCo import; the arrays
are MuJoCo's, passed in by seamujoco.plant.lift_loads).

Environment inputs, realised once from the shared Environment:
  waves (6, K): rows amplitude, omega, kx, ky, k, phase, as the wave field's own kernel
  takes them; the elevation, its slopes and the particle kinematics are summed here
  from the same components, so the payload sees the sea every other model sees.
  current (Z, 3): rows (z, u_x, u_y) on a uniform grid in z from the seabed (or 500 m) to 0,
  sampled from Environment.current_velocity and interpolated linearly.
  jets (J, SOURCE_WIDTH): the propulsors' jet sources (seamujoco.environment._jets_kernel,
  level 4), their velocity added to the waves' at every point (none: J = 0); their publisher
  (seamujoco.plant.thrusters.JetPublisher) updates them in place.
  wind_mean (Z,), gust_amp (Z, M) on a uniform grid in height from 0 to WIND_TOP, sampled from
  the wind field: u(z, t) = U(z) + sum_m a_m(z) cos(2 pi f_m t + phi_m), along the wind
  direction; gust (2, M) rows 2 pi f_m, phi_m.
"""

from __future__ import annotations

import math

import numpy as np

from seamujoco._compiled import cached_njit
from seamujoco.environment._airy_kernels import (
    cosine_series,
    dot,
    kinematics_kernel,
    kinematics_scratch,
)
from seamujoco.environment._jets_kernel import add_jets_kernel
from seamujoco.hydro._parts_kernel import (
    CYLINDER,
    MESH,
    interior_kernel,
    surface_plane,
    wet_parts,
)
from seamujoco.hydro.payload import (
    drag_force,
    geometry_work,
    splash_forces,
    wetted_projected_areas,
)
from seamujoco.model._tugger_kernel import tugger_kernel

PARAMETER_FIELDS = (
    # (name, shape, meaning): the fields of LIFT_PARAMETERS, the kernel's parameter record
    ("rho", (), "water density, kg/m^3"),
    ("rho_air", (), "air density, kg/m^3"),
    ("g", (), "gravitational acceleration, m/s^2"),
    ("depth", (), "water depth, m (inf: deep water)"),
    ("wheeler", (), "1: Wheeler stretching of the kinematics above z = 0, 0: none"),
    ("payload_volume", (), "what the payload displaces submerged, m^3"),
    ("ce", (), "the water-exit coefficient of the parts with a slamming coefficient"),
    ("wind_cd", (), "the payload's parts' drag coefficient in air"),
    ("wire_d", (), "the wire's diameter, m"),
    ("wire_cn", (), "the wire's normal drag coefficient"),
    ("wire_ct", (), "the wire's tangential drag coefficient"),
    ("segment", (), "a wire link's length, m (the winch changes it)"),
    ("wind_cos", (), "cosine of the wind's direction"),
    ("wind_sin", (), "sine of the wind's direction"),
    ("payout_speed", (), "the winch's payout speed this step, m/s"),
    ("current_z0", (), "the current table's lowest z, m"),
    ("current_dz", (), "the current table's spacing in z, m"),
    ("wind_dz", (), "the wind table's spacing in height, m"),
    ("payout_rate", (), "the payout speed's rate of change, m/s^2"),
    ("hook_volume", (), "the hook's displaced volume, m^3"),
    ("hook_drag_area", (), "the hook's drag coefficient times its area, m^2"),
    ("wire_area", (), "the wire's metallic cross-section, m^2"),
    ("dt", (), "the physics time step, s"),
    ("wire_ca", (), "the wire's added-mass coefficient (normal to it)"),
    ("hook_ca", (), "the hook's added-mass coefficient"),
)
LIFT_PARAMETERS = np.dtype([(name, np.float64, shape) for name, shape, _ in PARAMETER_FIELDS])
"""lift_loads_kernel's parameters as one record: the kernel reads ``p.payout_speed``."""

OUTPUT_FIELDS = (
    # (name, meaning): the fields of LIFT_OUTPUTS, the diagnostics written each step
    ("submerged_volume_m3", "the payload's submerged volume"),
    ("submerged_fraction", "that volume over the payload's"),
    ("depth_m", "the payload origin's depth under the surface there"),
    ("lowest_depth_m", "the depth of the payload's lowest point under its part's surface plane"),
    ("buoyancy_N", "the payload's buoyancy"),
    ("drag_x_N", "drag on the payload, world x"),
    ("drag_y_N", "drag on the payload, world y"),
    ("drag_z_N", "drag on the payload, world z"),
    ("wave_x_N", "wave inertia force on the payload, world x"),
    ("wave_y_N", "wave inertia force on the payload, world y"),
    ("wave_z_N", "wave inertia force on the payload, world z"),
    ("slamming_N", "the payload's slamming force, up"),
    ("exit_N", "the payload's water-exit force, down"),
    ("added_mass_kg", "the payload's added mass in heave (world z)"),
    ("surface_z_m", "the surface's elevation at the payload's origin"),
    ("interior_level_m", "an open cylinder's interior level above its open end"),
    ("interior_flow_m3_s", "the air out of the open cylinders' vents"),
)
LIFT_OUTPUTS = np.dtype([(name, np.float64) for name, _ in OUTPUT_FIELDS])
"""lift_loads_kernel's diagnostics as one record (all float64: a float view of it lines up
with OUTPUT_INDEX, for the compiled recorder)."""
OUTPUTS = LIFT_OUTPUTS.names
OUTPUT_INDEX = {name: i for i, name in enumerate(OUTPUTS)}


@cached_njit(inline="always")
def _point_velocity(cvel, subtree_com, rootid, body, x, y, z):
    """World velocity of point (x, y, z) fixed to ``body``: v_c + omega x (p - c), MuJoCo's
    cvel being (omega, v) at the subtree centre of mass of the body's root."""
    r = rootid[body]
    dx, dy, dz = x - subtree_com[r, 0], y - subtree_com[r, 1], z - subtree_com[r, 2]
    w = cvel[body]
    return (w[3] + w[1] * dz - w[2] * dy, w[4] + w[2] * dx - w[0] * dz,
            w[5] + w[0] * dy - w[1] * dx)


@cached_njit(inline="always")
def _current(table, z0, dz, z):
    n = table.shape[0]
    s = (z - z0) / dz
    if not s > 0.0:  # also NaN (a diverging run): never index with it
        return table[0, 1], table[0, 2]
    if s >= n - 1:
        return table[n - 1, 1], table[n - 1, 2]
    i = int(s)
    f = s - i
    return ((1 - f) * table[i, 1] + f * table[i + 1, 1], (1 - f) * table[i, 2] + f * table[i + 1, 2])


@cached_njit(inline="always")
def _wind_speed(mean, amp, series, dz, z):
    """The wind speed at height z (m): the mean and gust series of the two grid rows about
    z, interpolated linearly."""
    if not z > 0.0:  # also NaN
        return 0.0
    n = mean.shape[0]
    s = z / dz
    if not s < n - 1.000001:
        s = n - 1.000001
    i = int(s)
    f = s - i
    m = series.shape[0]
    return ((1 - f) * (mean[i] + dot(amp[i], series, m))
            + f * (mean[i + 1] + dot(amp[i + 1], series, m)))


def lift_workspace(wire_links: int, parts: int, components: int, gust_terms: int) -> tuple:
    """The working arrays of lift_loads_kernel (its last argument), made once: the wire
    links, the payload's parts' wet centroids and the hook as points (P, 3); the sea's
    elevation, velocity, acceleration and pressure there (8, P: kinematics_kernel's out) and
    its working space; the gust series (M,); the links' and the hook's velocities at the last
    step (N + 1, 3) with a flag (1,) that they are set, for their accelerations; the box
    geometry's working array (seamujoco.hydro.payload.geometry_work)."""
    points = wire_links + parts + 1
    return (np.empty((points, 3)), np.empty((8, points)), kinematics_scratch(components, points),
            np.empty(gust_terms), np.zeros((wire_links + 1, 3)), np.zeros(1), geometry_work())


@cached_njit(inline="always")
def _rotate(rot, local, out):
    """out (3, 3) = R A R^T: a tensor in the payload's axes to world axes."""
    for r in range(3):
        for c in range(3):
            acc = 0.0
            for m in range(3):
                acc += rot[r, m] * (local[m, 0] * rot[c, 0] + local[m, 1] * rot[c, 1]
                                    + local[m, 2] * rot[c, 2])
            out[r, c] = acc


@cached_njit(refcounts=False)
def _interior_inertia(rot, origin, mass, enclosed, axis, point, out):
    """The interior water's inertia into out (6, 6), payload axes about the body origin:
    W = m (I - (1 - enclosed) e e^T) at ``point`` (world), as a rigid body's translation,
    G^T diag(W, 0) G with G = [I, -[r]x] (r the point from the origin, payload axes)."""
    if mass <= 0.0:
        return
    e = (axis[0] * rot[0, 0] + axis[1] * rot[1, 0] + axis[2] * rot[2, 0],
         axis[0] * rot[0, 1] + axis[1] * rot[1, 1] + axis[2] * rot[2, 1],
         axis[0] * rot[0, 2] + axis[1] * rot[1, 2] + axis[2] * rot[2, 2])
    d = (point[0] - origin[0], point[1] - origin[1], point[2] - origin[2])
    r = (d[0] * rot[0, 0] + d[1] * rot[1, 0] + d[2] * rot[2, 0],
         d[0] * rot[0, 1] + d[1] * rot[1, 1] + d[2] * rot[2, 1],
         d[0] * rot[0, 2] + d[1] * rot[1, 2] + d[2] * rot[2, 2])
    keep = 1.0 - enclosed
    for a in range(3):
        for b in range(3):
            ws = sw = sws = 0.0
            for k in range(3):
                ws += _inertia(mass, keep, e, a, k) * _skew(r, k, b)
                sw += _skew(r, a, k) * _inertia(mass, keep, e, k, b)
                for m in range(3):
                    sws += _skew(r, a, k) * _inertia(mass, keep, e, k, m) * _skew(r, m, b)
            out[a, b] += _inertia(mass, keep, e, a, b)
            out[a, 3 + b] -= ws
            out[3 + a, b] += sw
            out[3 + a, 3 + b] -= sws


@cached_njit(inline="always")
def _inertia(mass, keep, e, a, b):
    """m (delta_ab - keep e_a e_b)."""
    return mass * ((1.0 if a == b else 0.0) - keep * e[a] * e[b])


@cached_njit(inline="always")
def _skew(r, a, b):
    """[r]x at (a, b): [r]x v = r x v."""
    if a == b:
        return 0.0
    third = 3 - a - b
    return r[third] if (b - a) % 3 == 2 else -r[third]


@cached_njit(refcounts=False)
def _add_payload_added_mass(rho, rot, parts, mass_matrix, m_index, m_rows, m_cols):
    """M += J^T A J, A = sum_i f_i A6_i (module notes of seamujoco.hydro._parts_kernel),
    J = diag(R^T, I); the result (6, 6) also into parts.added. Returns its heave (world z)
    entry, kg."""
    left, right = parts.small[3], parts.small[4]  # A's columns 0-2 and 3-5 (6, 3)
    joint = parts.added
    left[:] = 0.0
    right[:] = 0.0
    diagonal = 0.0  # C_a rho V_wet of the isotropic parts at the origin (R s I R^T = s I)
    for i in range(parts.kind.shape[0]):
        f = parts.fraction[i]
        if f <= 0.0:
            continue
        if parts.diagonal[i] > 0.0:
            diagonal += rho * parts.isotropic[i] * parts.wet_volume[i]
            continue
        m = parts.mass6[i]
        for r in range(6):
            for c in range(3):
                left[r, c] += f * m[r, c]
                right[r, c] += f * m[r, 3 + c]
    for r in range(6):  # the interior water's, this step
        for c in range(3):
            left[r, c] += parts.interior_added[r, c]
            right[r, c] += parts.interior_added[r, 3 + c]
    # joint axes: tt = R A_tt R^T, tr = R A_tr, rt = A_rt R^T, rr = A_rr
    for r in range(3):
        for c in range(3):
            tt = tr = rt = 0.0
            for k in range(3):
                tr += rot[r, k] * right[k, c]
                rt += left[3 + r, k] * rot[c, k]
                for q in range(3):
                    tt += rot[r, k] * left[k, q] * rot[c, q]
            joint[r, c], joint[r, 3 + c], joint[3 + r, c] = tt, tr, rt
            joint[3 + r, 3 + c] = right[3 + r, c]
        joint[r, r] += diagonal
    for n in range(m_index.shape[0]):
        mass_matrix[m_index[n]] += joint[m_rows[n], m_cols[n]]
    return joint[2, 2]


@cached_njit(refcounts=False, fastmath={"contract"})
def lift_loads_kernel(t, params, waves, current, jets, wind_mean, gust_amp, gust, payload, parts,
                      tuggers, hook, wire, xpos, xmat, xipos, cvel, subtree_com, rootid, xfrc,
                      mass_matrix, m_index, m_rows, m_cols, qpos, qfrc_applied, axial,
                      slide_qpos, slide_dof, top_links, body_mass, material_lag, top_weight,
                      outputs, work):
    """Payload and wire loads into xfrc (nbody, 6), the payload's added mass into
    mass_matrix (MuJoCo's M: m_index the positions of its free joint's lower triangle
    (m_rows, m_cols), seamujoco.plant.added_mass.AddedMassInjector), the winch's share of the
    wire segments' stretch rate (``wire_payout_kernel``); diagnostics into outputs (a
    LIFT_OUTPUTS record). params: a LIFT_PARAMETERS record (named_record); parts: the
    payload's PayloadParts (seamujoco.hydro._parts_kernel, whose notes give its loads);
    tuggers: its tugger lines (seamujoco.model._tugger_kernel.Tuggers).

    The winch pays out into every segment alike, so that the links are not material points
    while it runs: the material at a link moves faster along the wire than the link, by
    (1 - f) u (u the payout speed, f the fraction of the segments above the link:
    material_lag = 1 - f). A change of u is then felt by the link as the inertial force
    -m (1 - f) du/dt along the wire, down (p.payout_rate = du/dt): without it a stop of the
    winch would stop all the wire at once instead of sending the stop down it as a wave.

    payload, hook: body ids; wire (N,) body ids of the links; the other arrays are MjData's /
    MjModel's
    (xpos, xipos (nbody, 3), xmat (nbody, 9), cvel (nbody, 6), subtree_com (nbody, 3),
    rootid = body_rootid, qpos (nq,)); work: lift_workspace's arrays.
    """
    p, out = params[0], outputs[0]  # LIFT_PARAMETERS, LIFT_OUTPUTS
    rho, rho_air, g = p.rho, p.rho_air, p.g
    n_wire = wire.shape[0]

    # ---- each part wet against the surface plane at that part ----------------------------
    points, sea, kinematics_work, series, last_velocity, started, geometry = work
    # the bodies' accelerations over the last step, for the wire's and the hook's added mass
    # and the parts' slamming (0 at the first call)
    rate = 1.0 / p.dt if started[0] > 0.0 else 0.0
    started[0] = 1.0
    zeta, vel, accw = sea[0], sea[1:4], sea[4:7]
    rot = xmat[payload].reshape(3, 3)
    n_parts = parts.kind.shape[0]
    volume = wet_parts(t, waves, xpos[payload], rot, parts, geometry)

    # ---- wave kinematics at the wire links, the parts' wet centroids and the hook --------
    for i in range(n_wire):
        b = wire[i]
        points[i, 0], points[i, 1], points[i, 2] = xipos[b, 0], xipos[b, 1], xipos[b, 2]
    for i in range(n_parts):
        for r in range(3):
            points[n_wire + i, r] = parts.wet_centroid[i, r]
    at_hook = n_wire + n_parts
    points[at_hook, 0], points[at_hook, 1], points[at_hook, 2] = (xpos[hook, 0], xpos[hook, 1],
                                                                  xpos[hook, 2])
    kinematics_kernel(points, t, waves, p.depth, p.wheeler > 0.5, rho * g, sea, kinematics_work)
    if jets.shape[0] > 0:  # level 4: the propulsors' jets on the waves' particle velocity
        add_jets_kernel(jets, points, at_hook + 1, vel)
    cosine_series(t, gust[0], gust[1], series)
    wcos, wsin = p.wind_cos, p.wind_sin
    z0, dzc, dzw = p.current_z0, p.current_dz, p.wind_dz

    # ---- payload -------------------------------------------------------------------------
    totals = parts.small[0]  # rows: drag, wave, moment about the centre of mass
    totals[:] = 0.0
    buoy = slam = exit_force = 0.0
    buoy_air = flow_total = 0.0
    interior_seen = False
    out.interior_level_m = 0.0
    parts.interior_added[:] = 0.0
    com = xipos[payload]
    relative, wet, force, moment = (parts.vectors[2], parts.vectors[3], parts.vectors[4],
                                    parts.vectors[5])
    world_added = parts.small[1, :3]
    wave, drag, air_drag = parts.vectors[6], parts.vectors[7], parts.small[2, 0]
    for i in range(n_parts):
        b = parts.wet_centroid[i]
        rw = parts.world_rotation[i]
        bx, by, bz = b[0], b[1], b[2]
        vx, vy, vz = _point_velocity(cvel, subtree_com, rootid, payload, bx, by, bz)
        k = n_wire + i
        wave[:] = 0.0
        lift_i = slam_i = exit_i = 0.0
        momentum = False
        v_wet = parts.wet_volume[i]
        if v_wet > 0.0:
            ucx, ucy = _current(current, z0, dzc, bz)
            relative[0] = ucx + vel[0, k] - vx
            relative[1] = ucy + vel[1, k] - vy
            relative[2] = vel[2, k] - vz
            lift_i = rho * g * v_wet
            f = parts.fraction[i]
            # the part's added mass in world axes, W = R A R^T, wet: f W
            _rotate(rot, parts.translation[i], world_added)
            ca = parts.isotropic[i]
            if ca >= 0.0:  # C_a rho V in every direction: rho V_wet (1 + C_a) a_w
                factor = rho * v_wet * (1.0 + ca)
                for r in range(3):
                    wave[r] = factor * accw[r, k]
            else:
                for r in range(3):
                    wave[r] = rho * v_wet * accw[r, k] + f * (
                        world_added[r, 0] * accw[0, k] + world_added[r, 1] * accw[1, k]
                        + world_added[r, 2] * accw[2, k])
            if math.isfinite(parts.slamming[i]):
                slam_i, exit_i = splash_forces(rho, parts.slamming[i], p.ce, parts.slam_area[i],
                                               relative[2], parts.lowest[i], parts.slam_depth[i])
            else:
                grow = (f - parts.last_fraction[i]) * rate * parts.stepping[0]
                if grow > 0.0:  # the momentum form: (df/dt) W v_r while the part wets
                    momentum = True
                    for r in range(3):
                        force[r] = grow * (world_added[r, 0] * relative[0]
                                           + world_added[r, 1] * relative[1]
                                           + world_added[r, 2] * relative[2])
                    slam_i = force[2]
            kind = parts.kind[i]
            plane = parts.plane[i]
            if kind == MESH:
                for r in range(3):
                    wet[r] = f * parts.area[i, r]
            else:
                centre = parts.vectors[1]
                for r in range(3):
                    centre[r] = xpos[payload, r] + (rot[r, 0] * parts.centre[i, 0]
                                                    + rot[r, 1] * parts.centre[i, 1]
                                                    + rot[r, 2] * parts.centre[i, 2])
                wetted_projected_areas(centre, rw, parts.size[i], plane[0], plane[1], plane[2],
                                       wet, geometry)
                if kind == CYLINDER:  # the bounding box's end face: the disc is pi/4 of it
                    wet[2] *= 0.25 * math.pi
            drag_force(rho, parts.drag[i], wet, 1.0, relative, rw, drag)
        else:
            speed = _wind_speed(wind_mean, gust_amp, series, dzw, bz)
            relative[0], relative[1], relative[2] = speed * wcos - vx, speed * wsin - vy, -vz
            air_drag[:] = p.wind_cd
            drag_force(rho_air, air_drag, parts.area[i], 1.0, relative, rw, drag)
        # buoyancy and wave inertia act at the wet centroid: their moment about the centre
        # of mass; drag and slamming there too, or at the centre of mass (module notes)
        ax, ay, az = bx - com[0], by - com[1], bz - com[2]
        mx, my, mz = wave[0], wave[1], wave[2] + lift_i
        if parts.at_centre_of_mass[i] == 0.0:
            mx, my, mz = mx + drag[0], my + drag[1], mz + drag[2] + slam_i + exit_i
            if momentum:
                mx, my = mx + force[0], my + force[1]
        moment[0] = ay * mz - az * my
        moment[1] = az * mx - ax * mz
        moment[2] = ax * my - ay * mx
        if v_wet > 0.0:
            # the rest of the part's share of the added mass: its moment about b, R C R^T a_w
            _rotate(rot, parts.coupling[i], world_added)
            for r in range(3):
                moment[r] += parts.fraction[i] * (
                    world_added[r, 0] * accw[0, k] + world_added[r, 1] * accw[1, k]
                    + world_added[r, 2] * accw[2, k])
        if momentum:
            totals[3, 0] += force[0]
            totals[3, 1] += force[1]
        if parts.interior[i, 0] > 0.0:
            interior = parts.small[5]
            air, water, enclosed = interior_kernel(i, parts, xpos[payload], rot, rho, rho_air, g,
                                                   p.dt, interior)
            roof, column, axis = interior[0], interior[1], interior[2]
            # the water inside moves with the walls across the axis (along it too, enclosed):
            # its Froude-Krylov force m (a_w - (1 - enclosed) (a_w . e) e) at its centroid,
            # its mass the same in M; the air's lift on the roof along the axis
            along = (1.0 - enclosed) * (accw[0, k] * axis[0] + accw[1, k] * axis[1]
                                        + accw[2, k] * axis[2])
            for r in range(3):
                force[r] = water * (accw[r, k] - along * axis[r])
                totals[4, r] += force[r] + air * axis[r]
            for r in range(3):
                s1, s2 = (r + 1) % 3, (r + 2) % 3
                totals[2, r] += ((column[s1] - com[s1]) * force[s2]
                                 - (column[s2] - com[s2]) * force[s1]
                                 + air * ((roof[s1] - com[s1]) * axis[s2]
                                          - (roof[s2] - com[s2]) * axis[s1]))
            buoy_air += air * axis[2]
            _interior_inertia(rot, xpos[payload], water, enclosed, axis, column,
                              parts.interior_added)
            if not interior_seen:
                interior_seen = True
                out.interior_level_m = max(parts.level[i], 0.0)
            flow_total += parts.flow[i]
        for r in range(3):
            totals[0, r] += drag[r]
            totals[1, r] += wave[r]
            totals[2, r] += moment[r]
        buoy += lift_i
        slam += slam_i
        exit_force += exit_i
        parts.last_fraction[i] = parts.fraction[i]
    xfrc[payload, 0] = totals[0, 0] + totals[1, 0] + totals[3, 0] + totals[4, 0]
    xfrc[payload, 1] = totals[0, 1] + totals[1, 1] + totals[3, 1] + totals[4, 1]
    xfrc[payload, 2] = (totals[0, 2] + totals[1, 2] + buoy + slam + exit_force
                        + totals[4, 2])
    buoy += buoy_air  # the air pocket's lift is buoyancy
    tugger_kernel(tuggers, payload, xpos, xmat, xipos, xfrc, p.dt)
    out.interior_flow_m3_s = flow_total
    xfrc[payload, 3] = totals[2, 0]
    xfrc[payload, 4] = totals[2, 1]
    xfrc[payload, 5] = totals[2, 2]
    added = _add_payload_added_mass(rho, rot, parts, mass_matrix, m_index, m_rows, m_cols)

    # ---- wire links: buoyancy, Morison drag (normal on d, tangential on pi d) and inertia on
    # the wet length, wind on the dry; per unit length f_n = 1/2 rho C_n d |u_n| u_n, f_t =
    # 1/2 rho C_t pi d |u_t| u_t in water and in air alike (the rope's own coefficients), and
    # normal to the link the Morison inertia (a circular cylinder's C_A = 1, Lamb §92)
    # f_i = rho (A + C_A A_d) a_w,n - rho C_A A_d a_n, A_d = pi d^2 / 4, the link's own
    # acceleration a taken over the last step (explicit: stable while the added mass is below
    # the link's, rho C_A A_d / mu = 0.13 for solid steel). A link's wet fraction f: of its
    # length below the local surface (the elevation at its centre), buoyancy rho g A l f at
    # the wet part's centroid, A the rope's metallic area (fill factor x pi d^2 / 4).
    d_w, cn_w, ct_w, seg = p.wire_d, p.wire_cn, p.wire_ct, p.segment
    area_w = p.wire_area
    added_w = rho * p.wire_ca * math.pi * d_w * d_w / 4.0
    for i in range(n_wire):
        b = wire[i]
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        bvx, bvy, bvz = _point_velocity(cvel, subtree_com, rootid, b, x, y, z)
        ex, ey, ez = xmat[b, 2], xmat[b, 5], xmat[b, 8]  # the link's axis in world (up it)
        bax = (bvx - last_velocity[i, 0]) * rate
        bay = (bvy - last_velocity[i, 1]) * rate
        baz = (bvz - last_velocity[i, 2]) * rate
        last_velocity[i, 0], last_velocity[i, 1], last_velocity[i, 2] = bvx, bvy, bvz
        top_z, bottom_z = xpos[b, 2], xpos[b, 2] - seg * ez
        low, high = min(top_z, bottom_z), max(top_z, bottom_z)
        if high - low > 1e-9 * seg:
            wet = min(max((zeta[i] - low) / (high - low), 0.0), 1.0)
        else:
            wet = 1.0 if z < zeta[i] else 0.0
        fx = fy = fz = 0.0
        for medium in range(2):
            share = wet if medium == 0 else 1.0 - wet
            if share <= 0.0:
                continue
            if medium == 0:
                ucx, ucy = _current(current, z0, dzc, min(z, zeta[i]))
                ux, uy, uz = vel[0, i] + ucx, vel[1, i] + ucy, vel[2, i]
                density, cn, ct = rho, cn_w, ct_w
            else:
                speed = _wind_speed(wind_mean, gust_amp, series, dzw, max(z, zeta[i]))
                ux, uy, uz = speed * wcos, speed * wsin, 0.0
                density, cn, ct = rho_air, cn_w, ct_w
            rx, ry, rz = ux - bvx, uy - bvy, uz - bvz
            ut = rx * ex + ry * ey + rz * ez
            nx, ny, nz = rx - ut * ex, ry - ut * ey, rz - ut * ez
            un = math.sqrt(nx * nx + ny * ny + nz * nz)
            qn = 0.5 * density * share * seg * cn * d_w * un
            qt = 0.5 * density * share * seg * ct * math.pi * d_w * abs(ut) * ut
            fx += qn * nx + qt * ex
            fy += qn * ny + qt * ey
            fz += qn * nz + qt * ez
        if wet > 0.0:
            # inertia normal to the link: fluid acceleration less the link's, each projected
            wx, wy, wz = accw[0, i], accw[1, i], accw[2, i]
            wa = wx * ex + wy * ey + wz * ez
            ba = bax * ex + bay * ey + baz * ez
            fk = rho * area_w + added_w
            ml = wet * seg
            fx += ml * (fk * (wx - wa * ex) - added_w * (bax - ba * ex))
            fy += ml * (fk * (wy - wa * ey) - added_w * (bay - ba * ey))
            fz += ml * (fk * (wz - wa * ez) - added_w * (baz - ba * ez))
        lift_z = rho * g * area_w * seg * wet
        # the material's lag behind the winch (see above), up the link's axis when du/dt > 0
        lag = body_mass[b] * material_lag[i] * p.payout_rate
        xfrc[b, 0] = fx + lag * ex
        xfrc[b, 1] = fy + lag * ey
        xfrc[b, 2] = fz + lift_z + lag * ez
        # buoyancy at the wet part's centroid, from the lower end up: its moment about the
        # link's centre of mass (the lower end is the bottom for a hanging link)
        along = -0.5 * seg + 0.5 * seg * wet if bottom_z <= top_z else 0.5 * seg - 0.5 * seg * wet
        # offset of the wet centroid from the link's centre along the axis
        ax, ay = along * ex, along * ey
        xfrc[b, 3] = ay * lift_z
        xfrc[b, 4] = -ax * lift_z
        xfrc[b, 5] = 0.0

    # ---- the hook: buoyancy rho g V_h below the surface, drag 1/2 rho C_D A |u| u, inertia
    # rho V_h (1 + C_A) a_w - rho C_A V_h a (a bluff body of its volume: a sphere's C_A = 0.5
    # by default; its acceleration over the last step, as the links') -------------------
    hx, hy, hz = points[at_hook, 0], points[at_hook, 1], points[at_hook, 2]
    hvx, hvy, hvz = _point_velocity(cvel, subtree_com, rootid, hook, hx, hy, hz)
    hax = (hvx - last_velocity[n_wire, 0]) * rate
    hay = (hvy - last_velocity[n_wire, 1]) * rate
    haz = (hvz - last_velocity[n_wire, 2]) * rate
    last_velocity[n_wire, 0], last_velocity[n_wire, 1], last_velocity[n_wire, 2] = hvx, hvy, hvz
    inertia_x = inertia_y = inertia_z = 0.0
    if hz < zeta[at_hook]:
        ucx, ucy = _current(current, z0, dzc, hz)
        ux, uy, uz = vel[0, at_hook] + ucx, vel[1, at_hook] + ucy, vel[2, at_hook]
        density, hook_lift = rho, rho * g * p.hook_volume
        fk, added_h = rho * p.hook_volume * (1.0 + p.hook_ca), rho * p.hook_volume * p.hook_ca
        inertia_x = fk * accw[0, at_hook] - added_h * hax
        inertia_y = fk * accw[1, at_hook] - added_h * hay
        inertia_z = fk * accw[2, at_hook] - added_h * haz
    else:
        speed = _wind_speed(wind_mean, gust_amp, series, dzw, hz)
        ux, uy, uz = speed * wcos, speed * wsin, 0.0
        density, hook_lift = rho_air, 0.0
    rx, ry, rz = ux - hvx, uy - hvy, uz - hvz
    q = 0.5 * density * p.hook_drag_area * math.sqrt(rx * rx + ry * ry + rz * rz)
    xfrc[hook, 0] = q * rx + inertia_x
    xfrc[hook, 1] = q * ry + inertia_y
    xfrc[hook, 2] = q * rz + hook_lift + inertia_z
    xfrc[hook, 3] = 0.0
    xfrc[hook, 4] = 0.0
    xfrc[hook, 5] = 0.0

    # ---- the winch in the segments' dampers; the top links' weight less their loads ------
    wire_payout_kernel(axial, p.payout_speed, g, slide_qpos, slide_dof, top_links, body_mass, xfrc,
                       qpos, qfrc_applied, top_weight)

    # the surface at the payload's origin and the deepest point of all its parts
    zeta0 = surface_plane(t, waves, xpos[payload, 0], xpos[payload, 1])[0]
    lowest = -math.inf
    for i in range(n_parts):
        lowest = max(lowest, parts.lowest[i])
    out.submerged_volume_m3 = volume
    out.submerged_fraction = min(volume / p.payload_volume, 1.0)
    out.depth_m, out.lowest_depth_m, out.buoyancy_N = zeta0 - xpos[payload, 2], lowest, buoy
    out.drag_x_N, out.drag_y_N, out.drag_z_N = totals[0, 0], totals[0, 1], totals[0, 2]
    out.wave_x_N, out.wave_y_N, out.wave_z_N = totals[1, 0], totals[1, 1], totals[1, 2]
    out.slamming_N, out.exit_N, out.added_mass_kg, out.surface_z_m = slam, exit_force, added, zeta0


@cached_njit(refcounts=False)
def wire_payout_kernel(axial, payout_speed, g, slide_qpos, slide_dof, top_links, body_mass,
                       xfrc, qpos, qfrc_applied, top_weight):
    """After mj_step1: what the wire's segments need besides their limits (seamujoco.model
    .lift). A segment's damper acts on its stretch rate s' - u, u = payout / n the rate the
    winch adds to its unstretched length, while the limit's damper sees s': the difference
    +c' u into qfrc_applied[dof] while the segment is stretched (s > 0). top_weight[0]: the
    weight of the links above the first slide less their vertical loads (xfrc z), for the
    tension at the tip.

    axial (3, n): rows k (N/m), B and c' (N s/m); slide_qpos, slide_dof (n,) the slides' qpos
    addresses and dofs; top_links the links above the first slide.
    """
    n = slide_dof.shape[0]
    u = payout_speed / n
    for j in range(n):
        qfrc_applied[slide_dof[j]] = axial[2, j] * u if qpos[slide_qpos[j]] > 0.0 else 0.0
    top = 0.0
    for i in range(top_links.shape[0]):
        b = top_links[i]
        top += body_mass[b] * g - xfrc[b, 2]
    top_weight[0] = top
