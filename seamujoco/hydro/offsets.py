"""A hull lofted from an offset table: the classic lines plan as numbers.

The table (TOML) gives half-breadths y(x, z) >= 0 at stations x (m, from the aft end forward)
and waterlines z (m, from the base line up to the deck):

    stations_m = [0.0, 5.0, ...]           # increasing; the first and last are the ends
    waterlines_m = [0.0, 0.5, ...]         # increasing; the last is the deck
    half_breadths_m = [[...], ...]         # one row per station, one value per waterline
    design_draft_m = 6.0                   # optional: a row of nodes on this waterline

Each station's port half-section runs from the centreline at the base line out along the
bottom (y = 0 to its first half-breadth), up through the waterlines' half-breadths and in
along the deck to the centreline; a half-breadth of 0 puts the section on the centreline
there (a rising bottom aft, a stem forward). Between table rows the half-breadths are
interpolated linearly onto a grid of about ``panel_size``; the port half is mirrored to
starboard face for face (Capytaine then solves on the half, seamujoco.hydro.bem), and an end
with breadth (a transom) is closed by fans from its centroid. The result is a closed,
outward-oriented triangle mesh in the table's axes (x from the aft end, z from the base line),
which ``vessel.hull = "mesh"`` floats at the draft its mass gives.
"""

from __future__ import annotations

import itertools
import math
import tomllib
from pathlib import Path

import numpy as np
import trimesh

from seamujoco.errors import InputError


def read_offsets(path: Path) -> dict:
    """The offset table of a TOML file, checked: (stations (S,), waterlines (W,), half-breadths
    (S, W), design draft or None)."""
    try:
        data = tomllib.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"offsets {str(path)!r}: not a readable TOML file ({exc})") from None
    try:
        x = np.array(data["stations_m"], float)
        z = np.array(data["waterlines_m"], float)
        y = np.array(data["half_breadths_m"], float)
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"offsets {str(path)!r}: needs stations_m, waterlines_m and "
                         f"half_breadths_m as arrays of numbers ({exc})") from None
    for key, v in (("stations_m", x), ("waterlines_m", z)):
        if v.ndim != 1 or len(v) < 2 or not np.all(np.diff(v) > 0):
            raise InputError(f"offsets.{key}: at least two values, increasing")
    if y.shape != (len(x), len(z)) or not np.all(np.isfinite(y)) or np.any(y < 0):
        raise InputError(f"offsets.half_breadths_m: {len(x)} rows of {len(z)} values >= 0 "
                         "(a row per station, a value per waterline)")
    if np.any(y[:, -1] <= 0) and np.all(y[:, -1] <= 0):
        raise InputError("offsets.half_breadths_m: the deck (the last waterline) has no breadth")
    draft = data.get("design_draft_m")
    if draft is not None and not (isinstance(draft, (int, float)) and z[0] < draft < z[-1]):
        raise InputError("offsets.design_draft_m: must lie between the first and last "
                         "waterlines")
    return {"stations": x, "waterlines": z, "half_breadths": y,
            "design_draft": None if draft is None else float(draft)}


def _grid(values: np.ndarray, step: float, extra: float | None = None) -> np.ndarray:
    """The table's values with nodes added between them at most ``step`` apart (and at
    ``extra``)."""
    points = [values[0]]
    for a, b in itertools.pairwise(values):
        n = max(math.ceil((b - a) / step), 1)
        points += list(a + (b - a) * np.arange(1, n + 1) / n)
    grid = np.array(points)
    if extra is not None and not np.any(np.isclose(grid, extra, rtol=0, atol=1e-9)):
        grid = np.sort(np.append(grid, extra))
    return grid


def lofted_hull(table: dict, panel_size: float = 2.0) -> trimesh.Trimesh:
    """The closed hull mesh of an offset table (read_offsets), panels of about
    ``panel_size`` (m)."""
    x0, z0, y0 = table["stations"], table["waterlines"], table["half_breadths"]
    xs = _grid(x0, panel_size)
    zs = _grid(z0, panel_size, table["design_draft"])
    # half-breadths on the grid: linear along z within each station, then along x
    along_z = np.array([np.interp(zs, z0, row) for row in y0])
    half = np.array([np.interp(xs, x0, column) for column in along_z.T]).T  # (X, Z)
    n_bottom = max(math.ceil(float(half[:, 0].max()) / panel_size), 1)
    n_deck = max(math.ceil(float(half[:, -1].max()) / panel_size), 1)
    rings = []
    for i, x in enumerate(xs):
        bottom = [(half[i, 0] * k / n_bottom, zs[0]) for k in range(n_bottom)]
        side = [(half[i, j], zs[j]) for j in range(len(zs))]
        deck = [(half[i, -1] * (1 - k / n_deck), zs[-1]) for k in range(1, n_deck + 1)]
        rings.append(np.array([(x, y, z) for y, z in bottom + side + deck]))
    n = len(rings[0])
    vertices = np.concatenate(rings)
    faces = []
    for i in range(len(xs) - 1):
        for j in range(n - 1):
            a, b, c, d = i * n + j, i * n + j + 1, (i + 1) * n + j + 1, (i + 1) * n + j
            faces += [(a, b, c), (a, c, d)]  # the port side, outward (+y)
    extra = []
    for end, sign in ((0, -1), (len(xs) - 1, 1)):
        # the end's port half: each run of its section off the centreline, closed along the
        # centreline and fanned from its centroid (the runs start and end on the centreline:
        # the ring does)
        wide = np.flatnonzero(rings[end][:, 1] > 0.0)
        for run in np.split(wide, np.flatnonzero(np.diff(wide) > 1) + 1) if len(wide) else []:
            loop = [end * n + j for j in range(run[0] - 1, run[-1] + 2)]
            centre = len(vertices) + len(extra)
            extra.append(np.mean(vertices[loop], axis=0))
            for a, b in zip(loop, loop[1:] + loop[:1], strict=True):
                faces.append((centre, b, a) if sign < 0 else (centre, a, b))
    port = np.concatenate([vertices, np.array(extra).reshape(-1, 3)])
    port_faces = np.array(faces)
    # a face on the centre plane (between two sections on the centreline) is its own mirror
    # image: it is inside the hull, not on it
    port_faces = port_faces[np.any(port[port_faces][:, :, 1] > 0.0, axis=1)]
    starboard = port * [1.0, -1.0, 1.0]
    both = np.concatenate([port, starboard])
    all_faces = np.concatenate([port_faces, port_faces[:, ::-1] + len(port)])
    mesh = trimesh.Trimesh(both, all_faces, process=True, merge_tex=True, merge_norm=True)
    mesh.merge_vertices(digits_vertex=9)
    mesh.update_faces(mesh.nondegenerate_faces(height=1e-9))
    mesh.remove_unreferenced_vertices()
    if mesh.volume < 0:
        mesh.invert()
    if not (mesh.is_watertight and mesh.is_winding_consistent):
        raise InputError("offsets: the lofted hull is not closed (check that every section's "
                         "half-breadths give a hull with breadth at the deck)")
    return mesh
