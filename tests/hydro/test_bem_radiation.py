"""The hydrodynamic database and the radiation model: Capytaine's set-up against published
and analytic cases, the phase convention against seamujoco's own pressure field, the Haskind
relation, and the state-space fit of the retardation function."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.special import jn, yn

from seamujoco.environment.waves import WaveComponents, WaveField, wavenumber
from seamujoco.hydro import bem
from seamujoco.hydro.hydrostatics import clip_below
from seamujoco.hydro.radiation import RadiationModel, energetic_band, retardation_transfer
from seamujoco.hydro.vessel import vessel_data
from seamujoco.scenario import Scenario

RHO, G = 1025.0, 9.81


@pytest.fixture(scope="module")
def barge():
    return vessel_data(Scenario().vessel)


# ---- the Capytaine set-up against published cases ------------------------------------------
def test_floating_hemisphere_heave_added_mass_at_infinite_frequency():
    """With phi = 0 on the free surface the heaving hemisphere is half of a sphere translating
    in unbounded fluid: A33 = (1/2)(1/2) rho (4/3) pi a^3, i.e. 0.5 x the displaced mass."""
    import trimesh

    a = 1.0
    sphere = trimesh.creation.icosphere(subdivisions=3, radius=a)
    body = bem.capytaine_body(sphere.vertices, sphere.faces, (0, 0, 0), lid=False)
    ds = bem.solve(body, [0.5], [0.0], rho=RHO, g=G)
    a33 = float(ds.added_mass.sel(omega=np.inf, radiating_dof="Heave",
                                   influenced_dof="Heave"))
    assert a33 / (RHO * 2 / 3 * math.pi * a**3) == pytest.approx(0.5, rel=0.03)


def test_vertical_cylinder_surge_excitation_is_maccamy_fuchs():
    """MacCamy & Fuchs (1954): the surge force on a bottom-mounted vertical cylinder of radius
    R in depth h, per unit wave amplitude, |F| = 4 rho g tanh(kh) / k^2 / sqrt(J1'(kR)^2 +
    Y1'(kR)^2), with 2 J1' = J0 - J2 and 2 Y1' = Y0 - Y2."""
    import capytaine as cpt
    import xarray as xr

    h, radius = 1.0, 0.3
    mesh = cpt.mesh_vertical_cylinder(radius=radius, length=h, center=(0, 0, -h / 2),
                                      resolution=(0, 30, 20)).immersed_part(water_depth=h)
    body = cpt.FloatingBody(mesh=mesh, dofs={"Surge": np.tile([1.0, 0.0, 0.0],
                                                              (mesh.nb_faces, 1))})
    k = 5.0
    omega = math.sqrt(G * k * math.tanh(k * h))
    ds = cpt.BEMSolver().fill_dataset(xr.Dataset(coords={
        "omega": [omega], "wave_direction": [0.0], "water_depth": [h], "rho": [RHO],
        "g": [G]}), body, progress_bar=False)
    numerical = abs(complex(ds.excitation_force.sel(influenced_dof="Surge").values.ravel()[0]))
    kr = k * radius
    dj = jn(0, kr) - jn(2, kr)  # 2 J1'(kR)
    dy = yn(0, kr) - yn(2, kr)  # 2 Y1'(kR)
    analytic = 4 * RHO * G * math.tanh(k * h) / k**2 / math.sqrt((dy / 2) ** 2 + (dj / 2) ** 2)
    assert numerical == pytest.approx(analytic, rel=0.05)


# ---- the stored database ------------------------------------------------------------------
def test_database_belongs_to_the_paper_barge(barge):
    db = barge.database
    assert db.attrs["length_m"] == 36.25 and db.attrs["hull"] == "box"
    assert db.omega[0] <= 0.1 and db.omega[-1] >= 3.5
    assert len(db.heading) >= 12


def test_the_infinite_frequency_heave_added_mass_is_half_the_double_body_s(barge):
    """At infinite frequency the free surface is phi = 0: the floating barge's A33 is half
    that of its double body (the wetted hull and its mirror image above z = 0) in unbounded
    fluid (the hemisphere's case above), another boundary-value problem than the database's
    (a free surface with a lid), on the panels the database was built on: to 5e-4 (measured
    4e-6 on 1 m panels, 1.3e-4 on the database's 0.5 m with its lid of 1892 panels; the
    feasibility probe's 2.6 within 10 % is what this replaces)."""
    import capytaine as cpt

    cpt.set_logging("ERROR")
    db = barge.database
    spec = Scenario().vessel.model_copy(update={"panel_size_m": float(db.attrs["panel_size_m"])})
    hull = vessel_data(spec, RHO, G, load_database=False)
    vertices, faces = bem.immersed_panels(hull.mesh.vertices, hull.mesh.faces)
    mirrored = vertices * [1.0, 1.0, -1.0]
    double = bem.with_symmetries(cpt.Mesh.join_meshes(cpt.Mesh(vertices, faces),
                                                      cpt.Mesh(mirrored, faces[:, ::-1])))
    body = cpt.FloatingBody(mesh=double, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
    problem = cpt.RadiationProblem(body=body, free_surface=np.inf, water_depth=np.inf,
                                   radiating_dof="Heave", omega=1.0, rho=RHO)
    half = cpt.BEMSolver().solve(problem).added_masses["Heave"] / 2.0
    bem._release_capytaine_matrices()
    assert db.added_mass_inf[2, 2] == pytest.approx(half, rel=5e-4)


def test_the_symmetric_barge_has_no_antisymmetric_response_in_head_seas(barge):
    """The barge is its own mirror image about its centre plane: in head and following seas
    its sway, roll and yaw excitation and its sway and yaw drift vanish, and so do the
    couplings of the symmetric and antisymmetric motions in A and C (to 1e-6 of the
    symmetric values, as a symmetric solve gives them: a mesh that is not symmetric left
    1e-3 and a yaw drift of -1660 N m/m^2)."""
    db = barge.database
    for heading in (0.0, math.pi):
        b = int(np.argmin(np.abs(np.angle(np.exp(1j * (db.heading - heading))))))
        x = np.abs(db.excitation[:, b, :])
        assert x[:, 1].max() <= 1e-6 * x[:, [0, 2]].max()          # sway against surge, heave
        assert x[:, [3, 5]].max() <= 1e-6 * x[:, 4].max()           # roll, yaw against pitch
        drift = np.abs(db.drift[:, b, :])
        assert drift[:, 1].max() <= 1e-6 * drift[:, 0].max()
        assert drift[:, 2].max() <= 1e-6 * drift[:, 0].max() * barge.geometry.length
    symmetric, antisymmetric = [0, 2, 4], [1, 3, 5]
    for matrix in (db.added_mass_inf, *db.added_mass, db.hydrostatic_stiffness):
        cross = np.abs(matrix[np.ix_(symmetric, antisymmetric)])
        scale = np.abs(np.diag(matrix)[symmetric]).max()
        assert cross.max() <= 1e-6 * scale


def test_the_database_holds_the_exact_hydrostatic_stiffness(barge):
    """Built with the restoring matrix the motions use (exact integrals over the mesh), not
    Capytaine's panel approximation of it, and it says so."""
    db = barge.database
    assert_allclose(db.hydrostatic_stiffness, barge.hydrostatics.stiffness, rtol=1e-12,
                    atol=1e-12 * barge.hydrostatics.stiffness[3, 3])
    assert "exact" in db.attrs["hydrostatic_stiffness"]


def test_excitation_phase_convention_matches_seamujoco_pressure(barge):
    """X in seamujoco's convention (F = a |X| sin(w t - k.x - eps + arg X)) equals the
    Froude-Krylov force integrated from the environment's own dynamic pressure, on the
    panels the database was built on."""
    db = barge.database
    spec = Scenario().vessel.model_copy(update={"panel_size_m": float(db.attrs["panel_size_m"])})
    mesh = vessel_data(spec, RHO, G, load_database=False).mesh
    tri = clip_below(np.asarray(mesh.vertices), np.asarray(mesh.faces))
    centres = tri.mean(axis=1)
    area_n = 0.5 * np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    amp = 1e-4  # small, so that no panel lies above the instantaneous surface
    for i_w, i_b in ((10, 0), (20, 6), (30, 3), (16, 9)):
        w, beta = db.omega[i_w], db.heading[i_b]
        k = wavenumber(np.array([w]), math.inf, G)
        field = WaveField(WaveComponents([amp], [w], [beta], [0.0], [0.1], k), math.inf, RHO, G,
                          "vertical")
        ts = np.linspace(0, 2 * math.pi / w, 48, endpoint=False)
        forces = []
        for t in ts:
            p = field.kinematics(centres, t).dynamic_pressure
            f = -(p[:, None] * area_n)
            forces.append(np.concatenate([f.sum(0), np.cross(centres, f).sum(0)]))
        forces = np.array(forces) / amp
        # F(t) = Im(X e^{i w t}) = Re X sin(w t) + Im X cos(w t)
        re = 2 * (forces * np.sin(w * ts)[:, None]).mean(0)
        im = 2 * (forces * np.cos(w * ts)[:, None]).mean(0)
        fk = db.froude_krylov[i_w, i_b]
        scale = np.abs(fk).max()
        assert_allclose(re + 1j * im, fk, atol=2e-3 * scale)


def test_haskind_relation_links_damping_and_excitation(barge):
    """Newman (1962), deep water: B_jj(w) = w k / (4 pi rho g^2) int_0^2pi |X_j(beta)|^2 d beta."""
    db = barge.database
    order = np.argsort(db.heading)
    beta = np.concatenate([db.heading[order], [db.heading[order][0] + 2 * math.pi]])
    for dof in (2, 3, 4):
        for i in range(8, 50, 6):
            w = db.omega[i]
            x2 = np.abs(db.excitation[i, order, dof]) ** 2
            integral = np.trapezoid(np.concatenate([x2, x2[:1]]), beta)
            haskind = w * (w**2 / G) / (4 * math.pi * RHO * G**2) * integral
            assert haskind == pytest.approx(db.damping[i, dof, dof], rel=0.05), (dof, w)


def test_database_round_trip(tmp_path, barge):
    import capytaine as cpt

    body = bem.capytaine_body(barge.mesh.vertices, barge.mesh.faces, (0, 0, 0))
    cpt.set_logging("ERROR")
    ds = bem.solve(body, [0.6, 1.2], [0.0, math.pi / 2])
    path = tmp_path / "db.nc"
    bem.save(ds, path, {"length_m": 36.25})
    db = bem.HydroDatabase.load(path)
    assert db.attrs["length_m"] == 36.25
    assert_allclose(db.added_mass[1], ds.added_mass.sel(omega=1.2).transpose(
        "influenced_dof", "radiating_dof").values)
    assert_allclose(db.excitation[0, 1], np.conj(ds.excitation_force.sel(
        omega=0.6, wave_direction=math.pi / 2).values))


# ---- radiation state-space model ----------------------------------------------------------
@pytest.fixture(scope="module")
def radiation(barge):
    return RadiationModel.from_database(barge.database, 0.01)


def test_state_space_reproduces_the_retardation_function(barge, radiation):
    db = barge.database
    k = retardation_transfer(db.omega, db.added_mass, db.damping, db.added_mass_inf)
    fit = radiation.response(db.omega)
    for i in range(6):
        assert (i, i) in radiation.fits
    for (i, j) in radiation.fits:
        kij = 0.5 * (k[:, i, j] + k[:, j, i])
        band = energetic_band(kij)
        err = np.abs(fit[band, i, j] - kij[band]).max() / np.abs(kij).max()
        assert err < 0.05, (i, j, err)
    assert np.all(np.linalg.eigvals(radiation.a).real < 0)  # stable


def test_discrete_model_driven_by_a_sinusoid_gives_k(radiation):
    """Time-domain memory force of the discretised model in steady state = K(j w) V."""
    dt = radiation.dt
    for dof, w in ((2, 1.2), (3, 1.4), (1, 0.8)):
        t = np.arange(0.0, 120.0, dt)
        x = np.zeros(radiation.states)
        out = np.empty(len(t))
        nu = np.zeros(6)
        for n, tn in enumerate(t):
            nu[dof] = math.sin(w * tn)
            out[n] = radiation.c[dof] @ x
            x = radiation.ad @ x + radiation.bd @ nu
        sel = t > 80.0
        # output of u = sin(w t) through K: Im(K e^{i w t}), sampled one step late (ZOH)
        kjw = radiation.response(np.array([w]))[0, dof, dof]
        expect = (kjw * np.exp(1j * w * (t[sel] - dt / 2))).imag
        assert np.abs(out[sel] - expect).max() < 0.01 * abs(kjw)


def test_fit_report_lists_every_entry(radiation):
    lines = radiation.report()
    assert len(lines) == len(radiation.fits)
    assert all("order" in line and "%" in line for line in lines)


def test_wamit_files_import_as_the_same_database(tmp_path, barge):
    """Capytaine's own WAMIT export of a solved problem, read back by seamujoco's importer,
    gives the coefficients of the dataset itself (to the files' 7 significant digits)."""
    import capytaine as cpt
    from capytaine.io.wamit import export_to_wamit

    from seamujoco.hydro.wamit import wamit_dataset

    cpt.set_logging("ERROR")
    body = bem.capytaine_body(barge.mesh.vertices, barge.mesh.faces, (0, 0, 0))
    ds = bem.solve(body, [0.6, 1.1], [0.0, math.pi / 3])
    export_to_wamit(ds, str(tmp_path / "barge"), exports=("1", "3", "3fk"))
    direct = bem.HydroDatabase.from_dataset(ds, {})
    imported = bem.HydroDatabase.from_dataset(wamit_dataset(tmp_path / "barge", 1.0, RHO, G), {})
    assert_allclose(imported.omega, direct.omega, rtol=1e-6)
    assert_allclose(imported.heading, direct.heading, atol=1e-6)
    def symmetric(m):
        # Capytaine 3.0 writes (radiating, influenced) in WAMIT's (I, J) columns, the transpose
        # of WAMIT's definition (force in mode I due to motion in mode J) that seamujoco reads;
        # reciprocity makes A and B symmetric, so compare their symmetric parts
        return 0.5 * (m + np.swapaxes(m, -1, -2))

    for name in ("added_mass", "damping", "added_mass_inf", "excitation", "froude_krylov"):
        got, want = getattr(imported, name), getattr(direct, name)
        if name in ("added_mass", "damping", "added_mass_inf"):
            got, want = symmetric(got), symmetric(want)
        assert_allclose(got, want, rtol=1e-5, atol=1e-5 * np.abs(want).max(), err_msg=name)
