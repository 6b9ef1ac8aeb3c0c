"""A hull from the user's mesh file (``vessel.hull = "mesh"``): read, checked and floated.

The file holds a closed hull up to its deck in the vessel's axes (x forward, y to port, z up),
in metres, any origin. STL, OBJ, PLY and OFF are read by trimesh; GDF (WAMIT), Nemoh's .dat,
HST and PNL by Capytaine's loaders, a half mesh with its symmetry flag joined with its mirror
image. Placed in the vessel frame of seamujoco.conventions: x from the middle of the mesh's
length (midship), y as in the file (the centreline at y = 0), z from the calm waterline at the
draft where the hull displaces its mass on an even keel:

    rho V(T) = m,   V(T) the volume of the mesh below z = z_keel + T   (solved by Brent's method)

Vertices within 1 um of that waterline are put on it, so that a mesh drawn with a waterline
keeps its panels whole there.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import trimesh
from scipy import optimize

from seamujoco.errors import InputError
from seamujoco.hydro.hydrostatics import clip_below, displaced_volume

TRIMESH_FORMATS = (".stl", ".obj", ".ply", ".off")
CAPYTAINE_FORMATS = (".gdf", ".dat", ".hst", ".pnl", ".mar", ".nem")
MAX_FILE_BYTES = 200 * 2**20


def read_hull_mesh(path: Path, field: str = "vessel.mesh_file") -> trimesh.Trimesh:
    """The closed, outward-oriented triangle mesh in a hull file (its own coordinates)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in TRIMESH_FORMATS + CAPYTAINE_FORMATS:
        raise InputError(f"{field} = {str(path)!r}: not a mesh format read here (one of "
                         f"{', '.join(TRIMESH_FORMATS + CAPYTAINE_FORMATS)})")
    if not path.is_file():
        raise InputError(f"{field} = {str(path)!r}: file not found")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise InputError(f"{field} = {str(path)!r}: larger than {MAX_FILE_BYTES >> 20} MiB")
    try:
        if suffix in TRIMESH_FORMATS:
            mesh = trimesh.load(path, force="mesh", process=True)
        else:
            import capytaine as cpt

            mesh = cpt.load_mesh(path).merged().export_to_trimesh()
            mesh = trimesh.Trimesh(mesh.vertices, mesh.faces, process=True)
    except Exception as exc:  # the loaders raise many kinds on a file that is not theirs
        raise InputError(f"{field} = {str(path)!r}: not a readable mesh "
                         f"({type(exc).__name__}: {exc})") from None
    if len(mesh.faces) == 0:
        raise InputError(f"{field} = {str(path)!r}: holds no faces")
    if not mesh.is_watertight:
        raise InputError(f"{field} = {str(path)!r}: the mesh is not closed (a hull up to its "
                         "deck is needed: a wetted surface alone has no deck, freeboard or "
                         "restoring above the waterline)")
    if not mesh.is_winding_consistent:
        raise InputError(f"{field} = {str(path)!r}: its faces are not consistently oriented")
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def _volume_below(vertices: np.ndarray, faces: np.ndarray, level: float) -> float:
    tri = clip_below(vertices, faces, level) - np.array([0.0, 0.0, level])
    return displaced_volume(tri)[0] if len(tri) else 0.0


def floated_hull(mesh: trimesh.Trimesh, mass: float, rho: float,
                 field: str = "vessel.mass_kg") -> tuple[trimesh.Trimesh, float]:
    """The mesh placed in the vessel frame at the draft (m) where it displaces ``mass`` (kg)
    on an even keel: (placed mesh, draft)."""
    vertices = np.asarray(mesh.vertices, float)
    faces = np.asarray(mesh.faces, int)
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    depth = float(high[2] - low[2])
    target = mass / rho
    if target >= mesh.volume * (1 - 1e-9):
        raise InputError(f"{field} = {mass:g}: the mesh hull displaces at most "
                         f"{rho * mesh.volume:.4g} kg; it sinks")
    draft = optimize.brentq(lambda t: _volume_below(vertices, faces, low[2] + t) - target,
                            1e-9 * depth, depth, xtol=1e-12 * depth, rtol=1e-14)
    placed = vertices - np.array([0.5 * (low[0] + high[0]), 0.0, low[2] + draft])
    placed[np.abs(placed[:, 2]) < 1e-6, 2] = 0.0
    return trimesh.Trimesh(placed, faces, process=False), float(draft)


def mesh_fingerprint(mesh: trimesh.Trimesh) -> str:
    """SHA-256 of the placed mesh's vertices (to 1e-6 m) and faces: what a database built for
    a mesh hull records, so that a run with another mesh refuses it."""
    digest = hashlib.sha256()
    digest.update((np.round(np.asarray(mesh.vertices, float), 6) + 0.0).astype("<f8").tobytes())
    digest.update(np.asarray(mesh.faces, "<i8").tobytes())
    return digest.hexdigest()
