"""The payload as parts (scenario ``[[payload.parts]]``): their geometry in the payload's axes,
the volume the flooded structure displaces, the mass properties, and the added mass in
unbounded fluid (no MuJoCo import). Without parts the payload is the paper's box: one box part
with the payload's own coefficients.

What a part displaces once submerged and flooded: a closed part (box, closed cylinder, mesh)
its whole volume; an open cylinder its steel, the wall pi (r^2 - (r - t)^2) L and, open at the
bottom, the roof pi r^2 t; a plate its solid, x y t (1 - perforation).

Mass properties: the centre of gravity is the payload's; the inertia, where the radii of
gyration are not given, that of the parts as uniform solids of the payload's mass, each part's
share in proportion to what it displaces (a box or closed cylinder solid, an open cylinder a
thick-walled tube with its roof, a plate a thin box, a mesh uniform), moved to the centre of
gravity by the parallel-axis rule.

Added mass, "parts": each part's own in translation at its centre, summed as rigid bodies
(the couplings with rotation follow from the offsets to the centre of gravity). Values and
sources: a box C_a rho V with C_a = 0.68 (DNV-RP-N103 Table A-2, the cube) unless the part
sets ``added_mass``; a cylinder across its axis rho pi r^2 L (Lamb, Hydrodynamics §92, C_A = 1
per unit length) and along it 8/3 rho r^3, the disc broadside (Lamb §108: its end faces, exact
as L -> 0); a plate broadside 8/3 rho a^3 of the disc of the same area (Lamb §108; the square
plate's tabulated value is 5 % less); a mesh its own in unbounded fluid by Capytaine
(seamujoco.hydro.part_mesh). A perforated plate needs the user's ``added_mass`` (C_a on the
solid plate's value): no public formula is used here. ``added_mass`` on any part is C_a on
rho V of what it displaces, in every translation (a plate's: on the solid plate's broadside
value, the only one it has).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from seamujoco.errors import InputError, check_memory
from seamujoco.hydro.part_mesh import load_part_mesh, unbounded_added_mass
from seamujoco.hydro.rao import skew

CUBE_ADDED_MASS = 0.68  # C_a on rho V, DNV-RP-N103 Table A-2 (square prism b/a = 1)


@dataclass(frozen=True)
class Part:
    """One part in the payload's axes: shape, centre (3,) m, rotation (3, 3) from the part's
    axes, size (3,) m (a cylinder's (d, d, L), a mesh's bounding box), ends, vent area m^2,
    wall thickness m, perforation, a mesh's vertices and faces in its own axes, and the
    user's drag (3,), added mass and slamming coefficients (None: computed)."""

    field: str
    shape: str
    centre: np.ndarray
    rotation: np.ndarray
    size: np.ndarray
    ends: str = "closed"
    vent_area: float = 0.0
    wall_thickness: float = 0.0
    perforation: float = 0.0
    vertices: np.ndarray | None = None
    faces: np.ndarray | None = None
    drag: tuple | None = None
    added_mass: float | None = None
    slamming: float | None = None
    vent_discharge: float = 0.6

    @property
    def closed(self) -> bool:
        return self.shape in ("box", "mesh") or (self.shape == "cylinder"
                                                 and self.ends == "closed")


def part_rotation(axis: str | None, rotation_rad) -> np.ndarray:
    """The rotation (3, 3) from a part's axes to the payload's: its z along ``axis``, or
    R = Rz Ry Rx of the angles (rad)."""
    if rotation_rad is None:
        return {None: np.eye(3), "z": np.eye(3),
                "x": np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),
                "y": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])}[axis]
    rx, ry, rz = rotation_rad
    cx, sx, cy, sy, cz, sz = (math.cos(rx), math.sin(rx), math.cos(ry), math.sin(ry),
                              math.cos(rz), math.sin(rz))
    turn_x = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
    turn_y = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    turn_z = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    return turn_z @ turn_y @ turn_x


def parts_of(payload, folder: Path) -> list[Part]:
    """The parts of a PayloadSettings (a mesh's file relative to ``folder``, the scenario's)."""
    if payload.parts is None:
        return [Part("payload", "box", np.zeros(3), np.eye(3), np.array(payload.size_m, float),
                     drag=tuple(payload.drag), added_mass=payload.added_mass,
                     slamming=payload.slamming)]
    parts = []
    for i, s in enumerate(payload.parts):
        field = f"payload.parts.{i}"
        vertices = faces = None
        if s.shape == "cylinder":
            size = np.array([s.diameter_m, s.diameter_m, s.length_m])
        elif s.shape == "mesh":
            path = Path(s.file) if Path(s.file).is_absolute() else folder / s.file
            vertices, faces = load_part_mesh(path, f"{field}.file")
            size = vertices.max(axis=0) - vertices.min(axis=0)
        else:
            size = np.array(s.size_m, float)
        if s.shape == "plate" and s.perforation > 0.0 and s.added_mass is None:
            raise InputError(f"{field}.added_mass: required for a perforated plate (C_a on the "
                             "solid plate's added mass, from model tests or the maker's data: "
                             "no public formula is used here)")
        parts.append(Part(field, s.shape, np.array(s.position_m, float),
                          part_rotation(s.axis, s.rotation_rad), size, s.ends, s.vent_area_m2,
                          s.wall_thickness_m, s.perforation, vertices, faces,
                          None if s.drag is None else tuple(s.drag), s.added_mass, s.slamming,
                          s.vent_discharge_coefficient))
    return parts


def _mesh_solid(part: Part) -> tuple[float, np.ndarray, np.ndarray]:
    """A mesh's volume, centroid and inertia (3, 3) per unit density, its own axes."""
    import trimesh

    mesh = trimesh.Trimesh(part.vertices, part.faces, process=False)
    volume = float(mesh.volume)
    return volume, np.asarray(mesh.center_mass, float), np.asarray(mesh.moment_inertia) / volume


def displaced(part: Part) -> tuple[float, np.ndarray, np.ndarray]:
    """What the part displaces flooded: volume (m^3), its centroid (3,) and its inertia per
    unit mass (3, 3, m^2) about that centroid, both in the payload's axes (module notes)."""
    a, b, c = part.size
    if part.shape == "mesh":
        volume, centroid, inertia = _mesh_solid(part)
    elif part.shape in ("box", "plate"):
        volume = a * b * c * (1.0 - part.perforation)
        centroid = np.zeros(3)
        inertia = np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) / 12.0
    elif part.ends == "closed":
        r, length = a / 2, c
        volume, centroid = math.pi * r * r * length, np.zeros(3)
        across = (3 * r * r + length * length) / 12.0
        inertia = np.diag([across, across, r * r / 2])
    else:  # the tube over the whole length, and the roof inside its top (open bottom)
        r, length, t = a / 2, c, part.wall_thickness
        inner = r - t
        tube = math.pi * (r * r - inner * inner) * length
        roof = math.pi * inner * inner * t if part.ends == "open_bottom" else 0.0
        volume = tube + roof
        roof_z = length / 2 - t / 2
        z = roof * roof_z / volume
        centroid = np.array([0.0, 0.0, z])
        rings = r * r + inner * inner
        tube_i = np.diag([(3 * rings + length * length) / 12.0] * 2 + [rings / 2]) * tube
        roof_i = np.diag([(3 * inner * inner + t * t) / 12.0] * 2 + [inner * inner / 2]) * roof
        offsets = np.diag([1.0, 1.0, 0.0])
        inertia = (tube_i + tube * z * z * offsets
                   + roof_i + roof * (roof_z - z) ** 2 * offsets) / volume
    rot = part.rotation
    return volume, part.centre + rot @ centroid, rot @ inertia @ rot.T


@dataclass(frozen=True)
class MassProperties:
    """The payload's mass (kg), displaced volume (m^3), weight in water (N, positive: it
    sinks), centres of gravity and buoyancy (3,) m, inertia about the centre of gravity (3, 3)
    kg m^2 and radii of gyration (3,) m, all in the payload's axes; per part its displaced
    volume (m^3) and centroid."""

    mass: float
    volume: float
    weight_in_water: float
    centre_of_gravity: np.ndarray
    centre_of_buoyancy: np.ndarray
    inertia: np.ndarray
    radii_of_gyration: np.ndarray
    part_volumes: np.ndarray
    part_centroids: np.ndarray


def mass_properties(payload, parts: list[Part], rho: float, g: float) -> MassProperties:
    """The payload's mass properties (module notes)."""
    solids = [displaced(p) for p in parts]
    volumes = np.array([v for v, _, _ in solids])
    centroids = np.array([c for _, c, _ in solids])
    volume = float(volumes.sum())
    mass = float(payload.mass_kg)
    cog = np.array(payload.centre_of_gravity_m, float)
    if payload.radii_of_gyration_m is not None:
        radii = np.array(payload.radii_of_gyration_m, float)
        inertia = np.diag(mass * radii**2)
    else:
        inertia = np.zeros((3, 3))
        for (v, c, per_mass) in solids:
            share = mass * v / volume
            d = c - cog
            inertia += share * (per_mass + (d @ d) * np.eye(3) - np.outer(d, d))
        radii = np.sqrt(np.diag(inertia) / mass)
    buoyancy = centroids.T @ volumes / volume
    return MassProperties(mass, volume, (mass - rho * volume) * g, cog, buoyancy, inertia,
                          radii, volumes, centroids)


def payload_warnings(props: MassProperties, rho: float) -> list[str]:
    """One-line warnings about a payload that runs: one that floats (lighter than the water
    it displaces: buoyancy modules may be, but no depth condition of the schedule fires)."""
    if props.weight_in_water > 0.0:
        return []
    return [f"the payload floats: {props.mass / 1e3:.4g} t displaces {rho * props.volume / 1e3:.4g} "
            "t of water (buoyancy modules may; no depth condition of the schedule will fire)"]


def _translation_added_mass(part: Part, rho: float, volume: float) -> tuple[np.ndarray, str]:
    """A part's added mass in translation (3, 3) kg in the payload's axes and its source."""
    a, b, c = part.size
    if part.added_mass is not None and part.shape == "plate":
        radius = math.sqrt(a * b / math.pi)
        local = np.diag([0.0, 0.0, part.added_mass * 8.0 / 3.0 * rho * radius**3])
        source = "the scenario's added_mass on the solid plate's (Lamb §108, broadside)"
    elif part.added_mass is not None:
        local = np.eye(3) * part.added_mass * rho * volume
        source = "the scenario's added_mass (C_a on rho V)"
    elif part.shape == "box":
        local = np.eye(3) * CUBE_ADDED_MASS * rho * volume
        source = "DNV-RP-N103 Table A-2, cube: C_a = 0.68 on rho V"
    elif part.shape == "cylinder":
        r, length = a / 2, c
        across = rho * math.pi * r * r * length
        local = np.diag([across, across, 8.0 / 3.0 * rho * r**3])
        source = "Lamb §92 across (rho pi r^2 L), §108 along (the disc, 8/3 rho r^3)"
    elif part.shape == "plate":
        radius = math.sqrt(a * b / math.pi)
        local = np.diag([0.0, 0.0, 8.0 / 3.0 * rho * radius**3])
        source = "Lamb §108, broadside: the disc of the same area"
    else:
        whole = unbounded_added_mass(part.vertices, part.faces, rho, (0.0, 0.0, 0.0))
        local = whole[:3, :3]
        source = "Capytaine, the mesh alone in unbounded fluid"
    rot = part.rotation
    return rot @ local @ rot.T, source


def added_mass_by_parts(parts: list[Part], props: MassProperties, rho: float
                        ) -> tuple[np.ndarray, list[str]]:
    """The 6 x 6 added mass about the centre of gravity, payload axes (surge, sway, heave,
    roll, pitch, yaw), each part's in translation at its centroid moved there as a rigid body
    (A = T^T A_t T, T = [I, -[d]x] with d from the centre of gravity); and each part's source."""
    total = np.zeros((6, 6))
    sources = []
    for part, volume, centroid in zip(parts, props.part_volumes, props.part_centroids,
                                      strict=True):
        translation, source = _translation_added_mass(part, rho, volume)
        d = centroid - props.centre_of_gravity
        transfer = np.hstack([np.eye(3), -skew(d)])  # the part's velocity from the payload's
        total += transfer.T @ translation @ transfer
        sources.append(source)
    return total, sources


PART_PANELS = 1000  # at most about this many panels a part in the BEM of the whole


def part_mesh(part: Part, panel: float):
    """The part as a closed trimesh in the payload's axes, panels of about ``panel`` m (at
    most about PART_PANELS): for the added mass of the whole by BEM and for drawing."""
    import trimesh

    if part.shape == "mesh":
        mesh = trimesh.Trimesh(part.vertices, part.faces, process=True)
    elif part.shape in ("box", "plate"):
        mesh = trimesh.creation.box(extents=part.size)
        while mesh.edges_unique_length.max() > panel and 4 * len(mesh.faces) <= PART_PANELS:
            mesh = mesh.subdivide()
    else:
        r, length = part.size[0] / 2, part.size[2]
        sections = min(64, max(16, math.ceil(2 * math.pi * r / panel)))
        mesh = trimesh.creation.cylinder(radius=r, height=length, sections=sections)
        while (mesh.edges_unique_length.max() > max(panel, 2 * math.pi * r / sections * 1.01)
               and 4 * len(mesh.faces) <= PART_PANELS):
            mesh = mesh.subdivide()
    transform = np.eye(4)
    transform[:3, :3], transform[:3, 3] = part.rotation, part.centre
    mesh.apply_transform(transform)
    return mesh


def added_mass_by_bem(parts: list[Part], props: MassProperties, rho: float,
                      panel: float | None = None) -> np.ndarray:
    """The 6 x 6 added mass of the assembled parts in unbounded fluid about the centre of
    gravity (Capytaine): parts that shield each other are solved together. Closed parts
    only, not overlapping; open cylinders and plates need "parts"."""
    import trimesh

    for part in parts:
        if not part.closed:
            raise InputError(f"{part.field}.shape = {part.shape!r}: added_mass_method = "
                             "\"capytaine\" solves closed parts only (boxes, closed cylinders, "
                             "meshes); use added_mass_method = \"parts\"")
    scale = max(float(np.max(p.size)) for p in parts)
    panel = panel or scale / 8.0
    whole = trimesh.util.concatenate([part_mesh(p, panel) for p in parts])
    # the dense influence matrices of the BEM: two of panels^2 complex numbers
    check_memory(2 * 16 * len(whole.faces) ** 2, f"payload.parts: {len(whole.faces)} panels "
                 "for the added mass by BEM", 'use fewer parts or added_mass_method = "parts"')
    return unbounded_added_mass(np.asarray(whole.vertices), np.asarray(whole.faces), rho,
                                props.centre_of_gravity)


def box_part(size, drag, added_mass: float, slamming: float) -> Part:
    """The paper's box as one part: centred at the payload's origin, its own coefficients."""
    return Part("payload", "box", np.zeros(3), np.eye(3), np.array(size, float),
                drag=tuple(drag), added_mass=added_mass, slamming=slamming)


# C_d along a part's axes where the part gives none: a box the cube's 1.05 (DNV-RP-C205
# Table E-1); a cylinder across 1.2 (a smooth circular cylinder below the drag crisis, Re <
# 2e5: Roshko 1961 and the texts it reviews) and along it a disc broadside, 1.17 (Hoerner,
# Fluid-Dynamic Drag, 1965, ch. 3); a plate broadside 1.17 (the same) and edgewise the box's,
# a perforated one on its solid area
PART_DRAG = {"box": (1.05, 1.05, 1.05), "cylinder": (1.2, 1.2, 1.17),
             "plate": (1.05, 1.05, 1.17), "mesh": (1.05, 1.05, 1.05)}


def _transfer(offset: np.ndarray) -> np.ndarray:
    """G (6, 6): the velocity (v, omega) at a point ``offset`` from a reference point from
    the velocity at the reference, v_p = v - [offset]x omega."""
    g = np.eye(6)
    g[:3, 3:] = -skew(offset)
    return g


MAX_SLICES = 32  # of a long part


def slices_of(part: Part, slice_length: float) -> list[Part]:
    """A long box or closed cylinder lying within 45 degrees of the payload's horizontal, cut
    across its longest axis into equal slices of at most ``slice_length`` (up to MAX_SLICES),
    each wet against the surface where it is; anything else whole."""
    if part.shape not in ("box", "cylinder") or not math.isfinite(slice_length):
        return [part]
    axis = 2 if part.shape == "cylinder" else int(np.argmax(part.size))
    length = part.size[axis]
    count = min(MAX_SLICES, math.ceil(length / slice_length - 1e-9))
    if count <= 1 or abs(part.rotation[2, axis]) >= math.sqrt(0.5):
        return [part]
    size = part.size.copy()
    size[axis] = length / count
    offsets = (np.arange(count) + 0.5) / count * length - length / 2
    return [Part(part.field, part.shape, part.centre + part.rotation[:, axis] * offset,
                 part.rotation, size.copy(), part.ends, part.vent_area, part.wall_thickness,
                 part.perforation, None, None, part.drag, part.added_mass, part.slamming,
                 part.vent_discharge)
            for offset in offsets]


def stepped_parts(parts: list[Part], centre_of_gravity, rho: float, slam_depth_fraction: float,
                  whole_added_mass: np.ndarray | None = None, at_centre_of_mass: bool = False,
                  slice_length: float = math.inf, plate_slamming: float = 5.0):
    """The parts as the step's arrays (seamujoco.hydro._parts_kernel.PayloadParts), in the
    payload's axes from its body origin, a long part in slices (slices_of). Each part's added
    mass: its own in translation at its centroid ("parts", _translation_added_mass), a slice
    its share of its part's by length at its own centroid (strip theory); or, given
    ``whole_added_mass`` (6, 6, about the centre of gravity: the BEM of the assembled parts),
    that matrix shared among the parts entry by entry in proportion to their own (by displaced
    volume where their own sum to nothing), each share then referred to the part's (slice's)
    centroid: the parts wet together give the whole exactly. Drag and slamming act at the
    wet centroid, or with ``at_centre_of_mass`` at the centre of mass (the paper's box). A
    part's slamming: its own coefficient where it gives one, a plate ``plate_slamming`` (its
    added mass arrives within its thickness, a dA/dh of C_s = 2 dA/dh / (rho A) ~ 80 for a
    6 m x 50 mm mudmat, far beyond what a step resolves or tests show), else the momentum
    form; its area its projection on the payload's horizontal plane (a plate's open area
    left out), its depth ``slam_depth_fraction`` of its height."""
    from seamujoco.hydro import _parts_kernel as pk

    cog = np.asarray(centre_of_gravity, float)
    pieces = []  # (slice, its part's translation / count, its share about the cog / count)
    wholes = [displaced(p) for p in parts]
    translations = [_translation_added_mass(p, rho, v)[0] for p, (v, _, _) in zip(
        parts, wholes, strict=True)]
    own = [_transfer(c - cog).T @ np.pad(t, ((0, 3), (0, 3))) @ _transfer(c - cog)
           for t, (_, c, _) in zip(translations, wholes, strict=True)]
    if whole_added_mass is None:
        shares = own
    else:
        total = sum(own)
        tiny = np.abs(total) <= 1e-9 * np.abs(total).max()
        volumes = np.array([v for v, _, _ in wholes])
        shares = [np.where(tiny, whole_added_mass * v / volumes.sum(), whole_added_mass * o
                           / np.where(tiny, 1.0, total)) for o, v in zip(own, volumes, strict=True)]
    for part, translation, share in zip(parts, translations, shares, strict=True):
        cut = slices_of(part, slice_length)
        pieces += [(piece, translation / len(cut), share / len(cut)) for piece in cut]
    count = len(pieces)
    mesh_vertices, mesh_faces, vertex_start, face_start = [], [], [0], [0]
    names = ("kind", "solid", "share", "centroid", "drag", "area", "translation", "coupling",
             "mass6", "slamming", "slam_depth", "slam_area", "isotropic", "diagonal", "interior")
    arrays = {name: [] for name in names}
    for part, translation, share in pieces:
        volume, centroid, _ = displaced(part)
        interior = (0.0, 0.0, 0.0, 0.0, 0.0)  # no interior water (pk.PayloadParts)
        a, b, c = part.size
        zr = np.abs(part.rotation[2])  # the payload's z in the part's axes
        if part.shape == "mesh":
            kind, solid = pk.MESH, volume
            own_centroid = part.rotation.T @ (centroid - part.centre)
            mesh_vertices.append(part.vertices)
            mesh_faces.append(part.faces)
            area = np.array([b * c, a * c, a * b])  # its bounding box's, scaled by f
            plan = zr @ area
        elif part.shape == "cylinder":
            kind, solid, own_centroid = pk.CYLINDER, math.pi * a * a / 4 * c, np.zeros(3)
            if part.ends != "closed":  # the envelope is wet; its steel displaces
                own_centroid = part.rotation.T @ (centroid - part.centre)
                inner = math.pi * (a / 2 - part.wall_thickness) ** 2
                if part.ends == "open_bottom":  # to the roof's underside, through its vent
                    interior = (inner, c - part.wall_thickness, part.vent_area,
                                part.vent_discharge, 1.0)
                else:  # open at both ends: the top end is the vent
                    interior = (inner, c, inner, 1.0, 0.0)
            area = np.array([a * c, a * c, math.pi * a * a / 4])
            plan = zr[2] * area[2] + math.sqrt(max(1.0 - zr[2] ** 2, 0.0)) * a * c
        else:
            kind, solid, own_centroid = pk.BOX, a * b * c, np.zeros(3)
            area = np.array([b * c, a * c, a * b])
            plan = zr @ area
        arrays["interior"].append(interior)
        vertex_start.append(vertex_start[-1] + (0 if part.vertices is None
                                                 else len(part.vertices)))
        face_start.append(face_start[-1] + (0 if part.faces is None else len(part.faces)))
        if whole_added_mass is None:  # its own, exactly: no rounding of a round trip
            coupling = np.zeros((3, 3))
            mass6 = _transfer(centroid).T @ np.pad(translation, ((0, 3), (0, 3))) @ _transfer(
                centroid)
        else:  # the share referred to the piece's centroid: force and moment about it
            at_centroid = _transfer(cog - centroid).T @ share @ _transfer(cog - centroid)
            translation, coupling = at_centroid[:3, :3], at_centroid[3:, :3]
            mass6 = _transfer(cog).T @ share @ _transfer(cog)
        # C_a of a part whose added mass is C_a rho V alike in every direction (the box's),
        # and whether at the body origin that is all of its share: the step then takes the
        # exact scalar forms, rho V_wet (1 + C_a) a_w and s I into M (s I = R s I R^T)
        isotropic = -1.0
        if whole_added_mass is None and part.added_mass is not None and part.shape != "plate":
            isotropic = part.added_mass
        elif whole_added_mass is None and part.shape == "box":
            isotropic = CUBE_ADDED_MASS
        arrays["kind"].append(kind)
        arrays["solid"].append(solid)
        arrays["share"].append(volume / solid)
        arrays["centroid"].append(own_centroid)
        # a perforated plate's drag where it gives none: on its solid area, (1 - perforation)
        # of the solid plate's (no public formula is used here; model tests give better)
        arrays["drag"].append(part.drag or tuple(np.array(PART_DRAG[part.shape])
                                                 * (1.0 - part.perforation)))
        arrays["area"].append(area)
        arrays["translation"].append(translation)
        arrays["coupling"].append(coupling)
        arrays["mass6"].append(mass6)
        if part.slamming is not None:
            slamming = part.slamming
        elif part.shape == "plate":  # its added mass arrives within its thickness: a dA/dh
            slamming = plate_slamming  # the step cannot resolve (module notes)
        else:
            slamming = math.nan  # the momentum form
        arrays["slamming"].append(slamming)
        arrays["slam_depth"].append(slam_depth_fraction * c)
        arrays["slam_area"].append(plan * (1.0 - part.perforation))
        arrays["isotropic"].append(isotropic)
        arrays["diagonal"].append(1.0 if isotropic >= 0.0 and not centroid.any() else 0.0)
    largest = max([len(v) for v in mesh_vertices] + [1])
    rows = {name: np.array(value, float) for name, value in arrays.items() if name != "kind"}
    return pk.PayloadParts(
        kind=np.array(arrays["kind"], np.int64),
        centre=np.array([p.centre for p, _, _ in pieces], float),
        rotation=np.array([p.rotation for p, _, _ in pieces], float),
        size=np.array([p.size for p, _, _ in pieces], float), **rows,
        at_centre_of_mass=np.full(count, 1.0 if at_centre_of_mass else 0.0),
        vertices=np.ascontiguousarray(np.vstack(mesh_vertices) if mesh_vertices
                                      else np.zeros((0, 3))),
        faces=np.ascontiguousarray(np.vstack(mesh_faces).astype(np.int64) if mesh_faces
                                   else np.zeros((0, 3), np.int64)),
        vertex_start=np.array(vertex_start, np.int64), face_start=np.array(face_start, np.int64),
        fraction=np.zeros(count), last_fraction=np.zeros(count), wet_volume=np.zeros(count),
        wet_centroid=np.zeros((count, 3)), lowest=np.zeros(count), plane=np.zeros((count, 3)),
        world_rotation=np.zeros((count, 3, 3)), added=np.zeros((6, 6)),
        level=np.full(count, -1.0), flow=np.zeros(count), interior_added=np.zeros((6, 6)),
        stepping=np.ones(1),
        sheared=np.zeros((largest, 3)), small=np.zeros((6, 6, 3)), vectors=np.zeros((8, 3)))


def added_mass_cache_folder() -> Path:
    """Where the BEM added mass of payloads is kept: $SEAMUJOCO_CACHE/added_mass, by default
    ~/.cache/seamujoco/added_mass."""
    import os

    root = os.environ.get("SEAMUJOCO_CACHE") or Path.home() / ".cache" / "seamujoco"
    return Path(root) / "added_mass"


def cached_added_mass_by_bem(parts: list[Part], props: MassProperties, rho: float) -> np.ndarray:
    """added_mass_by_bem, kept by geometry: the parts' shapes, poses, sizes, meshes, the
    centre of gravity, rho and the Capytaine version name the file (a run of the same payload
    does not solve it again). A cache that cannot be read or written is passed by."""
    import hashlib
    import os
    from importlib.metadata import version

    digest = hashlib.sha256(f"{rho!r} {version('capytaine')} {PART_PANELS}".encode())
    digest.update(np.asarray(props.centre_of_gravity, float).tobytes())
    for part in parts:
        digest.update(f"{part.shape} {part.ends}".encode())
        for array in (part.centre, part.rotation, part.size, part.vertices, part.faces):
            if array is not None:
                digest.update(np.ascontiguousarray(array, float).tobytes())
    path = added_mass_cache_folder() / f"{digest.hexdigest()[:32]}.npy"
    try:
        cached = np.load(path)
        if cached.shape == (6, 6) and np.isfinite(cached).all():
            return cached
    except (OSError, ValueError):
        pass
    added = added_mass_by_bem(parts, props, rho)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_suffix(f".{os.getpid()}.tmp.npy")
        np.save(partial, added)
        partial.replace(path)
    except OSError:
        pass
    return added
