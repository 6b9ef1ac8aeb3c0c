"""The user's hull from a mesh file (vessel.hull = "mesh") and from an offset table, against
the analytic box and the built-in box hull: hydrostatics to 1e-6, Capytaine's coefficients
within 1 %."""

import math
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from seamujoco.errors import InputError
from seamujoco.hydro import bem
from seamujoco.hydro.hull import box_draft
from seamujoco.hydro.offsets import lofted_hull, read_offsets
from seamujoco.hydro.vessel import vessel_data
from seamujoco.scenario.schema import VesselSettings

RHO, G = 1025.0, 9.81
# a small box (fast BEM): 20 x 6 x 3 m, draft 1.5 m
L, B, D, M = 20.0, 6.0, 3.0, 20.0 * 6.0 * 1.5 * 1025.0
POINTS = {"crane_base": [3.0, -2.8, 1.55]}


def _box_settings(**extra) -> VesselSettings:
    return VesselSettings.model_validate({"hull": "box", "length_m": L, "beam_m": B,
                                          "depth_m": D, "mass_kg": M, "named_points": POINTS,
                                          **extra})


def _mesh_settings(path, **extra) -> VesselSettings:
    return VesselSettings.model_validate({"hull": "mesh", "mesh_file": str(path), "mass_kg": M,
                                          "named_points": POINTS, **extra})


def _write_gdf(path, mesh, half: bool) -> None:
    """A WAMIT GDF file of a triangle mesh (each triangle a panel with its last vertex twice);
    ``half``: the port half only, with ISY = 1 (mirrored about y = 0)."""
    faces = mesh.faces[mesh.triangles_center[:, 1] > 0] if half else mesh.faces
    lines = ["seamujoco test box", f"1.0 {G}", f"0 {1 if half else 0}", str(len(faces))]
    for face in faces:
        for v in (*face, face[-1]):
            lines.append(" ".join(f"{c:.12f}" for c in mesh.vertices[v]))
    path.write_text("\n".join(lines) + "\n")


@pytest.fixture(scope="module")
def box():
    return vessel_data(_box_settings(), RHO, G, load_database=False)


@pytest.mark.parametrize("fmt", ["obj", "stl", "gdf", "gdf_half"])
def test_a_mesh_of_the_box_has_the_box_hydrostatics(tmp_path, box, fmt):
    """The box's own mesh, written with its keel at z = 0 and shifted 7 m aft, read back as a
    mesh hull: placed midship, floated at the box's draft M / (rho L B), the same hydrostatics
    (STL's single precision: 1e-6 of the box's size)."""
    mesh = box.mesh.copy()
    mesh.apply_translation([-7.0, 0.0, box.geometry.draft])
    path = tmp_path / f"hull.{fmt.split('_')[0]}"
    if fmt.startswith("gdf"):
        _write_gdf(path, mesh, half=fmt == "gdf_half")
    else:
        mesh.export(path)
    data = vessel_data(_mesh_settings(path), RHO, G, load_database=False)
    g = data.geometry
    assert g.draft == pytest.approx(box_draft(M, L, B, RHO), rel=1e-6)
    assert (g.length, g.beam, g.depth) == pytest.approx((L, B, D), rel=1e-6)
    assert_allclose(data.mesh.bounds, box.mesh.bounds, atol=1e-6 * L)
    a, b = data.hydrostatics, box.hydrostatics
    assert a.volume == pytest.approx(b.volume, rel=1e-6)
    assert a.volume == pytest.approx(L * B * g.draft, rel=1e-6)
    assert_allclose(a.centre_of_buoyancy, b.centre_of_buoyancy, atol=1e-6 * L)
    assert_allclose(a.stiffness, b.stiffness, atol=1e-6 * np.abs(b.stiffness).max())
    assert a.stiffness[2, 2] == pytest.approx(RHO * G * L * B, rel=1e-6)


def test_a_mesh_of_the_box_has_the_box_coefficients(tmp_path, box):
    """Capytaine on the mesh hull and on the built-in box: added mass, damping and
    excitation within 1 % of the largest entry at two frequencies (the same panels, each
    solved on the mirror half)."""
    path = tmp_path / "box.obj"
    box.mesh.export(path)
    data = vessel_data(_mesh_settings(path), RHO, G, load_database=False)
    omegas, headings = np.array([0.6, 1.4]), np.radians([0.0, 45.0])
    results = []
    for v in (box, data):
        body = bem.capytaine_body(v.mesh.vertices, v.mesh.faces, v.centre_of_gravity)
        assert type(body.mesh).__name__ == "ReflectionSymmetricMesh"
        results.append(bem.solve(body, omegas, headings, math.inf, RHO, G))
    ref, got = results
    for name in ("added_mass", "radiation_damping", "diffraction_force",
                 "Froude_Krylov_force"):
        a, b = np.asarray(ref[name]), np.asarray(got[name])
        scale = np.nanmax(np.abs(a))
        assert np.nanmax(np.abs(a - b)) <= 0.01 * scale, name


def _box_offsets(tmp_path, design=True):
    path = tmp_path / "box.offsets.toml"
    path.write_text(
        f"stations_m = [0.0, {L / 2}, {L}]\nwaterlines_m = [0.0, {D}]\n"
        f"half_breadths_m = [[{B / 2}, {B / 2}], [{B / 2}, {B / 2}], [{B / 2}, {B / 2}]]\n"
        + ("design_draft_m = 1.5\n" if design else ""))
    return path


def test_a_box_offset_table_lofts_the_box(tmp_path):
    """Constant half-breadths loft a closed box of L B D with a row of nodes on the design
    waterline; floated it is the analytic box: V = L B T, C33 = rho g L B, C44 = rho g V GM_T
    with GM_T = B^2 / (12 T) - T / 2 - z_G."""
    mesh = lofted_hull(read_offsets(_box_offsets(tmp_path)), 1.0)
    assert mesh.is_watertight and mesh.volume == pytest.approx(L * B * D, rel=1e-12)
    assert np.any(np.isclose(mesh.vertices[:, 2], 1.5))
    path = tmp_path / "box.obj"
    mesh.export(path)
    data = vessel_data(_mesh_settings(path, centre_of_gravity_m=[0.0, 0.0, 0.2]), RHO, G,
                       load_database=False)
    t = box_draft(M, L, B, RHO)
    hs = data.hydrostatics
    assert hs.volume == pytest.approx(L * B * t, rel=1e-9)
    assert hs.stiffness[2, 2] == pytest.approx(RHO * G * L * B, rel=1e-9)
    assert hs.gm_t == pytest.approx(B**2 / (12 * t) - t / 2 - 0.2, rel=1e-9)
    # its mirror half is what Capytaine solves
    body = bem.capytaine_body(data.mesh.vertices, data.mesh.faces, data.centre_of_gravity)
    assert type(body.mesh).__name__ == "ReflectionSymmetricMesh"


def test_the_ready_vessel_lofts_closed_and_symmetric():
    """The construction vessel's offset table: a closed hull whose starboard half mirrors
    its port half face for face (Capytaine solves on the half), 100 m x 22 m x 9 m."""
    mesh = lofted_hull(read_offsets("assets/vessels/construction_vessel.offsets.toml"), 2.0)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    assert_allclose(mesh.bounds, [[0.0, -11.0, 0.0], [100.0, 11.0, 9.0]], atol=1e-9)
    assert bem._mirror_symmetric(_capytaine(mesh), 1)


def _capytaine(mesh):
    import capytaine as cpt

    return cpt.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces))


def test_defaults_follow_the_hull(box):
    """A hull other than the paper's barge moves the default thrusters with its length and
    beam and scales their thrust with its displacement^(2/3); the paper's keeps them."""
    paper = vessel_data(VesselSettings(), RHO, G, load_database=False).settings
    big = vessel_data(VesselSettings.model_validate(
        {"hull": "box", "length_m": 72.5, "beam_m": 19.2, "depth_m": 5.4,
         "mass_kg": 574_000.0 * 8, "named_points": {"crane_base": [11.0, -9.0, 2.3]}}),
        RHO, G, load_database=False).settings
    for a, b in zip(paper.thrusters, big.thrusters, strict=True):
        assert (b.x_m, b.y_m) == pytest.approx((2 * a.x_m, 2 * a.y_m))
        assert b.max_thrust_N == pytest.approx(4 * a.max_thrust_N)
    assert paper.thrusters == VesselSettings().thrusters


@pytest.mark.parametrize("case, match", [
    ("open", "not closed"), ("missing", "file not found"), ("suffix", "not a mesh format"),
    ("sinks", "sinks"), ("garbage", "not a readable mesh|holds no faces")])
def test_bad_mesh_files_are_refused(tmp_path, box, case, match):
    path = tmp_path / "hull.obj"
    mesh = box.mesh.copy()
    if case == "open":
        mesh.update_faces(np.arange(len(mesh.faces)) != 0)
    if case not in ("missing", "garbage"):
        mesh.export(path)
    if case == "garbage":
        path = tmp_path / "hull.stl"
        path.write_bytes(b"\x00\x01 not a mesh" * 3)
    if case == "suffix":
        path = path.rename(tmp_path / "hull.xyz")
    mass = 1.0e9 if case == "sinks" else M
    with pytest.raises(InputError, match=match):
        vessel_data(_mesh_settings(path, mass_kg=mass), RHO, G, load_database=False)


def test_mesh_hull_settings_are_checked():
    with pytest.raises(ValueError, match="mesh_file"):
        VesselSettings.model_validate({"hull": "mesh"})
    with pytest.raises(ValueError, match="length_m: a mesh hull's dimensions"):
        VesselSettings.model_validate({"hull": "mesh", "mesh_file": "x.obj", "length_m": 50.0})
    with pytest.raises(ValueError, match="mesh_file"):
        VesselSettings.model_validate({"hull": "box", "mesh_file": "x.obj"})


def test_a_database_of_another_mesh_is_refused(tmp_path, box):
    """A database records the mesh's fingerprint: one built for another mesh of the same size
    is refused."""
    from seamujoco.hydro.vessel import check_database

    path = tmp_path / "box.obj"
    box.mesh.export(path)
    data = vessel_data(_mesh_settings(path), RHO, G, load_database=False)
    attrs = data.geometry_attrs()
    assert len(attrs["mesh_sha256"]) == 64

    class Database:
        rho, water_depth, drift = RHO, math.inf, None
        omega = np.array([0.1, 4.0])
        g = G

    db = Database()
    db.attrs = {**attrs, "mesh_sha256": "0" * 64}
    with pytest.raises(InputError, match="mesh_sha256"):
        check_database(db, data, RHO, math.inf, path)
    db.attrs = attrs
    check_database(db, data, RHO, math.inf, path)


def test_hull_loft_and_build_write_beside_their_inputs(tmp_path):
    """`seamujoco hull loft` writes the mesh beside its table; `hull build` a scenario's
    database beside the scenario (not in the working folder), saying its estimate first."""
    table = _box_offsets(tmp_path)
    run = subprocess.run([sys.executable, "-m", "seamujoco", "hull", "loft", str(table),
                          "--panel-size", "1.5"], capture_output=True, text=True, cwd="/")
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "box.offsets.obj").is_file()
    scenario = tmp_path / "vessel.toml"
    scenario.write_text(f'[vessel]\nhull = "mesh"\nmesh_file = "box.offsets.obj"\n'
                        f"mass_kg = {M}\nnamed_points = {{ crane_base = [3.0, -2.8, 1.55] }}\n")
    run = subprocess.run([sys.executable, "-m", "seamujoco", "hull", "build", str(scenario),
                          "--frequencies", "0.5", "0.5", "1", "--heading-step-deg", "90"],
                         capture_output=True, text=True, cwd="/")
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "vessel.hydro.nc").is_file()
    first = run.stdout.splitlines()[0]
    assert "solved on the mirror half" in first and "(as on a 2-core machine)" in first
