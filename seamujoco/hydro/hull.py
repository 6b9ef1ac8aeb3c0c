"""Hull geometry: a closed panel mesh of a box barge or a simple ship-shaped hull.

Body frame of the vessel (seamujoco.conventions): x forward, y to port, z up, origin at the
reference point midship, on the centreline, at the calm waterline of the floating hull. The
keel lies at z = -draft and the deck at z = depth - draft; the draft follows from the mass,
draft = mass / (rho L B) for a box (574 t, 36.25 m x 9.6 m: 1.609 m).

The surface is lofted through stations along x: each section runs from the deck edge on the
starboard side down the side, round the bilge (radius r; 0 for a box), along the bottom and up
the port side; the deck and the two ends close it. The ship-shaped variant has a rounded bilge
and a raked bow: over the forward ``bow_rake_fraction`` of the length the keel rises linearly to
``bow_rake_height`` above the base line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import trimesh


@dataclass(frozen=True)
class HullGeometry:
    """Main dimensions of a hull, m.

    length, beam, depth : moulded length, beam and depth
    draft : draft at which the reference point is placed (z = 0 at that waterline)
    bilge_radius : 0 for a box
    bow_rake_fraction : share of the length over which the keel rises at the bow (0: none)
    bow_rake_height : rise of the keel at the bow above the base line
    """

    length: float
    beam: float
    depth: float
    draft: float
    bilge_radius: float = 0.0
    bow_rake_fraction: float = 0.0
    bow_rake_height: float = 0.0

    def __post_init__(self) -> None:
        if not 0 < self.draft < self.depth:
            raise ValueError(f"draft {self.draft:.3f} m must lie between 0 and the depth "
                             f"{self.depth} m (is the mass right?)")
        if self.bilge_radius < 0 or self.bilge_radius > min(self.beam / 2, self.depth):
            raise ValueError("bilge radius must lie between 0 and min(beam/2, depth)")

    def keel_height(self, x: np.ndarray) -> np.ndarray:
        """Height of the keel above the base line at stations x (m)."""
        x = np.asarray(x, dtype=float)
        if self.bow_rake_fraction <= 0:
            return np.zeros_like(x)
        start = self.length / 2 - self.bow_rake_fraction * self.length
        rise = np.clip((x - start) / (self.length / 2 - start), 0.0, 1.0)
        return rise * self.bow_rake_height


def box_draft(mass: float, length: float, beam: float, rho: float) -> float:
    """Draft (m) of a box of the given mass (kg): mass / (rho L B)."""
    return mass / (rho * length * beam)


def _section(geom: HullGeometry, x: float, n_bottom: int, n_bilge: int, n_side: int):
    """Points (y, z) of the section at x, from the starboard deck edge to the port deck edge."""
    b = geom.beam / 2
    z_base = -geom.draft + float(geom.keel_height(x))
    z_deck = geom.depth - geom.draft
    r = min(geom.bilge_radius, max(z_deck - z_base, 0.0))
    # starboard half from the centreline of the bottom outward and up, then mirrored
    bottom = [(y, z_base) for y in np.linspace(0.0, b - r, n_bottom + 1)]
    if r > 0:
        angles = np.linspace(-math.pi / 2, 0.0, n_bilge + 1)[1:]
        bilge = [(b - r + r * math.cos(a), z_base + r + r * math.sin(a)) for a in angles]
    else:
        bilge = []
    side_start = z_base + r
    # put a side node on the waterline so that the mesh has a clean waterline
    zs = np.linspace(side_start, z_deck, n_side + 1)[1:]
    if side_start < 0.0 < z_deck:
        zs = np.unique(np.concatenate([zs, [0.0]]))
    side = [(b, z) for z in zs]
    half = bottom + bilge + side  # y >= 0: port side
    port = half
    starboard = [(-y, z) for y, z in reversed(half[1:])]
    return np.array(starboard + port)


def hull_mesh(geom: HullGeometry, panel_size: float = 1.0) -> trimesh.Trimesh:
    """Closed, outward-oriented triangle mesh of the hull in the body frame.

    ``panel_size`` (m) sets the spacing of stations and section points.
    """
    n_x = max(math.ceil(geom.length / panel_size), 4)
    stations = np.linspace(-geom.length / 2, geom.length / 2, n_x + 1)
    b = geom.beam / 2
    r = geom.bilge_radius
    n_bottom = max(math.ceil((b - r) / panel_size), 1)
    n_bilge = max(math.ceil(0.5 * math.pi * r / panel_size), 2) if r > 0 else 0
    n_side = max(math.ceil(geom.depth / panel_size), 2)
    sections = [_section(geom, x, n_bottom, n_bilge, n_side) for x in stations]
    counts = {len(s) for s in sections}
    if len(counts) != 1:
        # the waterline node appears only where the side crosses z = 0: resample to one count
        m = max(counts)
        sections = [_resample(s, m) for s in sections]
    m = len(sections[0])
    vertices = np.concatenate([np.column_stack([np.full(m, x), s[:, 0], s[:, 1]])
                               for x, s in zip(stations, sections, strict=True)])
    faces = []
    for i in range(n_x):
        for j in range(m - 1):
            a, bq, c, d = i * m + j, i * m + j + 1, (i + 1) * m + j + 1, (i + 1) * m + j
            faces += [(a, c, bq), (a, d, c)]
        # deck strip between the two deck edges (last and first section points)
        a, bq, c, d = i * m + m - 1, i * m, (i + 1) * m, (i + 1) * m + m - 1
        faces += [(a, c, bq), (a, d, c)]
    # end caps: fan from the centre of each end section
    verts = list(vertices)
    for end, sign in ((0, -1), (n_x, 1)):
        ring = list(range(end * m, end * m + m))
        centre = vertices[ring].mean(axis=0)
        c_idx = len(verts)
        verts.append(centre)
        for j in range(m):
            a, bq = ring[j], ring[(j + 1) % m]
            faces.append((c_idx, a, bq) if sign < 0 else (c_idx, bq, a))
    mesh = trimesh.Trimesh(np.array(verts), np.array(faces), process=True)
    mesh.remove_unreferenced_vertices()
    if mesh.volume < 0:
        mesh.invert()
    if not (mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0):
        raise RuntimeError("hull mesh is not closed and outward-oriented")
    return mesh


def _resample(section: np.ndarray, count: int) -> np.ndarray:
    """A section with ``count`` points, spread along its arc length."""
    seg = np.linalg.norm(np.diff(section, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    target = np.linspace(0.0, s[-1], count)
    return np.column_stack([np.interp(target, s, section[:, 0]), np.interp(target, s, section[:, 1])])
