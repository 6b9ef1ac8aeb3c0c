"""Hydrostatics of a closed hull mesh floating at z = 0.

The mesh is clipped at the calm waterline; with the divergence theorem every integral over
the displaced volume or the waterplane W becomes an integral over the wetted surface S alone
(n the outward normal; on W z = 0 and n = +z):

    V        =  int_S z n_z dS              x_B V = int_S x z n_z dS,  y_B V = int_S y z n_z dS
    z_B V    =  int_S z^2/2 n_z dS
    A_wp     = -int_S n_z dS                int_W f(x, y) dA = -int_S f n_z dS for f = x, y, x^2, y^2, xy

The integrands are polynomials of degree <= 2 on flat triangles, integrated exactly.

Restoring matrix about the reference point O (origin), rigid-body dofs ordered surge, sway,
heave, roll, pitch, yaw (Faltinsen 1990, §2.5; WAMIT/Capytaine convention):

    C33 = rho g A_wp        C34 = rho g int y dA      C35 = -rho g int x dA
    C44 = rho g (int y^2 dA + V z_B) - m g z_G        C45 = -rho g int xy dA
    C55 = rho g (int x^2 dA + V z_B) - m g z_G        C46 = -rho g V x_B + m g x_G
    C56 = -rho g V y_B + m g y_G                      (symmetric in 3-5; C46, C56 are not)

The buoyancy part (without the m g terms) is what the hull model applies; the m g terms come
from gravity acting on the body in MuJoCo.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import trimesh


def clip_below(vertices: np.ndarray, faces: np.ndarray, level: float = 0.0) -> np.ndarray:
    """Triangles (T, 3, 3) of the part of a triangle mesh at or below z = level."""
    tri = vertices[faces]
    out = []
    for t in tri:
        d = t[:, 2] - level
        below = d <= 0
        nb = int(below.sum())
        if nb == 3:
            out.append(t)
        elif nb == 0:
            continue
        else:
            # rotate so that the odd vertex comes first
            odd = int(np.flatnonzero(below if nb == 1 else ~below)[0])
            a, b, c = t[odd], t[(odd + 1) % 3], t[(odd + 2) % 3]
            da, db, dc = d[odd], d[(odd + 1) % 3], d[(odd + 2) % 3]
            ab = a + (b - a) * (da / (da - db))
            ac = a + (c - a) * (da / (da - dc))
            if nb == 1:  # a is below
                out.append(np.array([a, ab, ac]))
            else:  # b and c below
                out.append(np.array([ab, b, c]))
                out.append(np.array([ab, c, ac]))
    return np.array(out).reshape(-1, 3, 3)


def _moments(tri: np.ndarray) -> dict[str, np.ndarray]:
    """Exact integrals over each triangle: area-weighted normal and polynomial moments."""
    p1, p2, p3 = tri[:, 0], tri[:, 1], tri[:, 2]
    cross = np.cross(p2 - p1, p3 - p1)
    area_n = 0.5 * cross  # n dS integrated: area times unit normal
    area = np.linalg.norm(area_n, axis=1)

    def mean1(i):
        return (p1[:, i] + p2[:, i] + p3[:, i]) / 3.0

    def mean2(i, j):
        # (1/A) int x_i x_j dA over a triangle
        s = (p1[:, i] * p1[:, j] + p2[:, i] * p2[:, j] + p3[:, i] * p3[:, j])
        m = (p1[:, i] + p2[:, i] + p3[:, i]) * (p1[:, j] + p2[:, j] + p3[:, j])
        return (s + m) / 12.0

    return {"nz_dS": area_n[:, 2], "area": area, "mean1": mean1, "mean2": mean2}


def displaced_volume(tri: np.ndarray) -> tuple[float, np.ndarray]:
    """Volume (m^3) and centroid (3,) enclosed by the triangles (T, 3, 3) of a surface that is
    closed by the plane z = 0 (the plane itself left out: it adds nothing to these integrals)."""
    mo = _moments(tri)
    nz, m1, m2 = mo["nz_dS"], mo["mean1"], mo["mean2"]
    volume = float(np.sum(m1(2) * nz))
    centroid = np.array([np.sum(m2(0, 2) * nz), np.sum(m2(1, 2) * nz),
                         np.sum(0.5 * m2(2, 2) * nz)]) / volume
    return volume, centroid


@dataclass(frozen=True)
class Hydrostatics:
    """Hydrostatic properties of a hull at its calm waterline, about the reference point.

    volume (m^3), centre_of_buoyancy (3,) m, waterplane_area (m^2), centre_of_flotation (2,) m,
    waterplane_moments: dict with Ix = int y^2 dA, Iy = int x^2 dA, Ixy = int xy dA, Sx = int x dA,
    Sy = int y dA (m^4, m^3) about the reference point; wetted_area (m^2);
    gm_t, gm_l (m) for the given centre of gravity; stiffness (6, 6) total restoring matrix and
    buoyancy_stiffness (6, 6) without the gravity terms, in N/m, N, N m.
    """

    volume: float
    centre_of_buoyancy: np.ndarray
    waterplane_area: float
    centre_of_flotation: np.ndarray
    waterplane_moments: dict
    wetted_area: float
    gm_t: float
    gm_l: float
    stiffness: np.ndarray = field(repr=False)
    buoyancy_stiffness: np.ndarray = field(repr=False)


def hydrostatics(mesh: trimesh.Trimesh, mass: float, centre_of_gravity: np.ndarray,
                 rho: float = 1025.0, g: float = 9.81) -> Hydrostatics:
    """Hydrostatics of ``mesh`` (closed, outward normals, body frame) floating at z = 0.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    mass : float, kg (for the gravity terms of the restoring matrix)
    centre_of_gravity : (3,) m, in the body frame
    rho, g : water density (kg/m^3), gravity (m/s^2)
    """
    tri = clip_below(np.asarray(mesh.vertices), np.asarray(mesh.faces))
    mo = _moments(tri)
    nz, area, m1, m2 = mo["nz_dS"], mo["area"], mo["mean1"], mo["mean2"]
    volume, (xb, yb, zb) = displaced_volume(tri)
    awp = -float(np.sum(nz))
    sx = -float(np.sum(m1(0) * nz))
    sy = -float(np.sum(m1(1) * nz))
    iy = -float(np.sum(m2(0, 0) * nz))  # int x^2 dA
    ix = -float(np.sum(m2(1, 1) * nz))  # int y^2 dA
    ixy = -float(np.sum(m2(0, 1) * nz))
    xf, yf = sx / awp, sy / awp
    xg, yg, zg = (float(v) for v in centre_of_gravity)

    cb = np.zeros((6, 6))
    cb[2, 2] = rho * g * awp
    cb[2, 3] = cb[3, 2] = rho * g * sy
    cb[2, 4] = cb[4, 2] = -rho * g * sx
    cb[3, 3] = rho * g * (ix + volume * zb)
    cb[4, 4] = rho * g * (iy + volume * zb)
    cb[3, 4] = cb[4, 3] = -rho * g * ixy
    cb[3, 5] = -rho * g * volume * xb
    cb[4, 5] = -rho * g * volume * yb
    c = cb.copy()
    c[3, 3] -= mass * g * zg
    c[4, 4] -= mass * g * zg
    c[3, 5] += mass * g * xg
    c[4, 5] += mass * g * yg

    # metacentric heights about the centre of flotation
    it_f = ix - awp * yf**2
    il_f = iy - awp * xf**2
    gm_t = it_f / volume + zb - zg
    gm_l = il_f / volume + zb - zg
    return Hydrostatics(
        volume=volume, centre_of_buoyancy=np.array([xb, yb, zb]), waterplane_area=awp,
        centre_of_flotation=np.array([xf, yf]),
        waterplane_moments={"Ix": ix, "Iy": iy, "Ixy": ixy, "Sx": sx, "Sy": sy},
        wetted_area=float(area.sum()), gm_t=gm_t, gm_l=gm_l, stiffness=c, buoyancy_stiffness=cb,
    )


def natural_period(mass_plus_added: float, stiffness: float) -> float:
    """2 pi sqrt((M + A) / C), s."""
    return 2.0 * math.pi * math.sqrt(mass_plus_added / stiffness)
