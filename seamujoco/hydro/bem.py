"""The hull's hydrodynamic database: Capytaine (linear potential flow BEM) on the wetted mesh.

Stored as NetCDF in Capytaine's own xarray layout (complex values split into real and
imaginary parts by ``capytaine.io.xarray.separate_complex_values``), with the vessel data as
attributes, and read into a :class:`HydroDatabase` of numpy arrays.

Conventions
-----------
* dofs: surge, sway, heave, roll, pitch, yaw about the reference point O of the vessel body
  frame (midship, centreline, calm waterline; x forward, y to port, z up).
* added mass A(omega), damping B(omega): (n_omega, 6, 6), SI (kg, kg m, kg m^2; N s/m ...);
  ``added_mass_inf`` is A at infinite frequency (Capytaine solves omega = inf directly).
* wave heading beta: the direction the waves travel towards, anticlockwise from the vessel's
  x axis (beta = 0: following seas, pi: head seas).
* Capytaine's time dependence is Re(X e^{-i omega t}) for an incident elevation
  Re(e^{i (k.x - omega t)}) = cos(omega t - k.x). seamujoco's waves are
  zeta = a sin(omega t - k.x - eps) (paper eq. 2). The excitation stored here, in
  :attr:`HydroDatabase.excitation`, is converted so that a component gives
      F_j(t) = a |X_j| sin(omega t - k.x_O - eps + arg X_j),   X_seamujoco = conj(X_capytaine)
  (tested against the Froude-Krylov force integrated from seamujoco's own pressure field).
* mean wave drift D(omega, beta): (n_omega, n_beta, 3) for surge, sway, yaw, real, per unit
  wave amplitude squared (N/m^2; N m/m^2): a regular wave of amplitude a pushes the hull with
  a^2 D on average, in the vessel's axes. It comes from the far field (Maruo 1960; Newman
  1967: the momentum flux through a control surface at infinity, written with the Kochin
  functions of the diffracted and radiated waves), as Capytaine computes it
  (``capytaine.post_pro.far_field_mean_drift_force``), on the motions of the freely floating
  hull with the scenario's viscous roll damping (:func:`mean_drift`).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
DRIFT_DOFS = ("Surge", "Sway", "Yaw")
FORMAT = "seamujoco.hydrodb/1"
KOCHIN_VARIABLES = ("kochin_diffraction", "kochin_radiation")
KOCHIN_STEP = math.radians(1.0)
"""Angle step of the Kochin functions the far-field drift integrates. A lobe of the far field
is about 2 pi / (k L) = lambda / L wide: 1 degree puts at least 5 steps across each up to a
hull 10 wavelengths long (the paper's barge at the database's 4 rad/s: 9.4)."""


def kochin_angles(step: float = KOCHIN_STEP) -> np.ndarray:
    """Far-field angles theta from -2 steps to 2 pi + 2 steps, 0 and 2 pi on the grid:
    Capytaine's drift integrates over [0, 2 pi] and needs each wave direction strictly
    inside the range."""
    n = round(2.0 * math.pi / step)
    return np.arange(-2, n + 3) * (2.0 * math.pi / n)


def default_frequencies() -> np.ndarray:
    """0.05 to 4.0 rad/s every 0.05 rad/s (wave periods 1.6 s to 126 s)."""
    return np.round(np.arange(0.05, 4.0 + 1e-9, 0.05), 10)


def default_headings() -> np.ndarray:
    """0 to 345 degrees every 15 degrees, in rad."""
    return np.radians(np.arange(0.0, 360.0, 15.0))


def _mirror_symmetric(mesh, axis: int, tol: float = 1e-9) -> bool:
    """Whether a mesh is its own mirror image (coordinate ``axis`` negated) face by face,
    with no face across or on the plane: then it is the union of the faces on one side and
    their images (what Capytaine's ReflectionSymmetricMesh holds)."""
    from scipy.spatial import cKDTree

    corners = mesh.vertices[mesh.faces][:, :, axis]
    if np.any((corners.max(axis=1) > tol) & (corners.min(axis=1) < -tol)):
        return False  # a face across the plane
    centres = mesh.faces_centers
    if np.any(np.abs(centres[:, axis]) <= tol):
        return False  # a face on the plane
    mirrored = centres.copy()
    mirrored[:, axis] *= -1.0
    return bool(np.all(cKDTree(centres).query(mirrored)[0] <= tol))


def immersed_panels(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The part of a closed triangle mesh at or below z = 0 as panels: vertices (V, 3) and
    faces (F, 4), a triangle with its last vertex repeated. A triangle across the waterline
    becomes the triangle or the quad below it, never two triangles: the split of a clipped
    quad on a diagonal depends on the order of its vertices, which a mirror image reverses
    (Capytaine's own clipping does that), and a symmetric hull would lose its symmetry."""
    tri = np.asarray(vertices, float)[np.asarray(faces, int)]
    panels = []
    for t in tri:
        below = t[:, 2] <= 0.0
        count = int(below.sum())
        if count == 3:
            panels.append([t[0], t[1], t[2], t[2]])
        elif count:
            odd = int(np.flatnonzero(below if count == 1 else ~below)[0])
            a, b, c = t[odd], t[(odd + 1) % 3], t[(odd + 2) % 3]
            ab = a + (b - a) * (a[2] / (a[2] - b[2]))
            ac = a + (c - a) * (a[2] / (a[2] - c[2]))
            panels.append([a, ab, ac, ac] if count == 1 else [ab, b, c, ac])
    corners = np.array(panels).reshape(-1, 3)
    # shared corners as one vertex (the lid follows the waterline's connected edges)
    unique, index = np.unique(np.round(corners, 9), axis=0, return_inverse=True)
    quads = index.reshape(-1, 4)
    area = 0.5 * np.linalg.norm(np.cross(unique[quads[:, 2]] - unique[quads[:, 0]],
                                         unique[quads[:, 3]] - unique[quads[:, 1]]), axis=1)
    return unique, quads[area > 1e-12]


def with_symmetries(mesh):
    """A Capytaine mesh as a ReflectionSymmetricMesh of its half (its quarter) where it is its
    own mirror image about y = 0 (and x = 0); else the mesh as it is."""
    import capytaine as cpt

    centres = mesh.faces_centers
    planes = [(axis, plane) for axis, plane in ((1, "xOz"), (0, "yOz"))
              if _mirror_symmetric(mesh, axis)]
    if planes:
        keep = np.ones(len(centres), bool)
        for axis, _ in planes:
            keep &= centres[:, axis] > 0.0
        mesh = mesh.extract_faces(np.flatnonzero(keep))
        for _, plane in planes:
            mesh = cpt.ReflectionSymmetricMesh(half=mesh, plane=plane)
    return mesh


def capytaine_body(vertices: np.ndarray, faces: np.ndarray, centre_of_gravity, name: str = "hull",
                   lid: bool = True):
    """The immersed part of a closed hull mesh as a Capytaine body with rigid-body dofs about
    the origin, with a lid on the inner waterplane at z = 0 that removes the irregular
    frequencies (a lid below the surface only moves them up, and a barge of this size has its
    first one near 2.5 rad/s).

    Where the wetted mesh is its own mirror image about y = 0 (and about x = 0), Capytaine is
    given the half (the quarter) as a ReflectionSymmetricMesh: its solver then works on blocks
    a half (a quarter) the size, and the antisymmetric responses of a symmetric hull come out
    zero to rounding."""
    import capytaine as cpt

    mesh = with_symmetries(cpt.Mesh(*immersed_panels(vertices, faces)))
    lid_mesh = mesh.generate_lid(z=0.0) if lid else None
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid_mesh,
                            dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=tuple(float(c) for c in centre_of_gravity), name=name)
    return body


def solver_memory(body) -> float:
    """Bytes Capytaine's dense solve of ``body`` holds at once, estimated: two complex
    influence matrices (S and K, 16 bytes an entry) and their LU factor, over the panels of
    hull and lid, a half (a quarter) of it for each mirror plane of the mesh."""
    panels = body.mesh.nb_faces + (body.lid_mesh.nb_faces if body.lid_mesh is not None else 0)
    planes = 0
    mesh = body.mesh
    while hasattr(mesh, "half"):
        planes, mesh = planes + 1, mesh.half
    return 3.0 * 16.0 * panels**2 / 2**planes


SOLVE_SECONDS = (5.3, 2674, 1.2)
"""A frequency's solve with the Kochin functions in deep water, measured on the project's
2-core machine (the construction vessel, 24 headings: 336 s for 50 frequencies and
infinity): (seconds, at that many hull and lid panels on a mirror half, growing with the
panels to this power); twice that for each mirror plane the mesh lacks, and about twice in
finite depth (its Green function; 756 s for the same hull at 100 m, the machine shared)."""


def estimated_seconds(body, n_omegas: int, n_headings: int, finite_depth: bool = False
                      ) -> float:
    """About how long :func:`solve` takes on a 2-core machine (s), from SOLVE_SECONDS: the
    influence matrices dominate, the headings add little (their right-hand sides share the
    factorised matrix)."""
    seconds, reference, power = SOLVE_SECONDS
    panels = body.mesh.nb_faces + (body.lid_mesh.nb_faces if body.lid_mesh is not None else 0)
    planes = 0
    mesh = body.mesh
    while hasattr(mesh, "half"):
        planes, mesh = planes + 1, mesh.half
    per_solve = seconds * (panels / reference) ** power * 2.0 ** (1 - planes)
    per_solve *= 2.0 if finite_depth else 1.0
    return (n_omegas + 1) * per_solve * (1.0 + 0.01 * n_headings)


def _release_capytaine_matrices() -> None:
    """Capytaine 3.0 caches NestedBlockCirculantMatrix.to_BlockCirculantMatrix with
    functools.lru_cache (128 entries, the matrices held by it): on a mesh with two mirror
    planes every frequency's influence matrices stayed in memory (24 GB after 27 frequencies
    of the 0.5 m barge). The cache is emptied after each frequency."""
    from capytaine.tools import block_circulant_matrices

    for kind in vars(block_circulant_matrices).values():
        method = getattr(kind, "to_BlockCirculantMatrix", None)
        if hasattr(method, "cache_clear"):
            method.cache_clear()


def solve(body, omegas, headings, water_depth: float = math.inf, rho: float = 1025.0,
          g: float = 9.81, progress=None, kochin: bool = False):
    """Radiation at ``omegas`` and infinity, diffraction at ``omegas`` x ``headings``; returns
    Capytaine's dataset (xarray), with the Kochin functions at :func:`kochin_angles` where
    ``kochin`` (what :func:`mean_drift` needs). ``progress(done, total)``, where given, is
    called after each frequency (total: the finite ones and infinity)."""
    import capytaine as cpt
    import xarray as xr

    cpt.set_logging("ERROR")
    omegas = np.asarray(omegas, float)
    common = {"radiating_dof": list(DOFS), "water_depth": [water_depth], "rho": [rho], "g": [g]}
    # the lid panels lie on the free surface: Capytaine needs the low-frequency form of the
    # Green function's singularities there
    solver = cpt.BEMSolver(green_function=cpt.Delhommeau(gf_singularities="low_freq"))
    waves = {"wave_direction": np.asarray(headings, float), **common}
    if kochin:
        waves["theta"] = kochin_angles()
    parts = []
    # one frequency at a time, so that a long build can say how far it is
    for i, omega in enumerate(omegas):
        parts.append(solver.fill_dataset(xr.Dataset(coords={"omega": [omega], **waves}), body,
                                         progress_bar=False))
        _release_capytaine_matrices()
        if progress is not None:
            progress(i + 1, len(omegas) + 1)
    # Kochin functions exist only for waves: the infinite frequency (radiation only) apart
    parts.append(solver.fill_dataset(xr.Dataset(coords={"omega": [np.inf], **common}), body,
                                     progress_bar=False))
    if progress is not None:
        progress(len(omegas) + 1, len(omegas) + 1)
    # variables without a frequency (the hydrostatics, the body's data) are kept once
    finite = xr.concat(parts[:-1], dim="omega", data_vars="minimal", coords="minimal",
                       compat="override", combine_attrs="override")
    return xr.merge([finite, parts[-1]], compat="no_conflicts", join="outer",
                    combine_attrs="override")


def mean_drift(dataset, vessel, roll_damping_ratio: float,
               roll_damping_linear: float | None = None) -> np.ndarray:
    """Mean drift coefficients D (n_w, n_b, 3) (module conventions) of the hull of a dataset
    that holds its Kochin functions (:func:`solve` with ``kochin``), at its finite
    frequencies and its wave directions.

    The motions are those of the freely floating hull, xi = H(w) X(w, beta)
    (seamujoco.hydro.rao.transfer_matrix: the vessel's rigid-body mass and restoring, the
    dataset's A and B, and a linear roll damping of ``roll_damping_ratio`` of critical),
    given to Capytaine in its own convention (the conjugate of seamujoco's). Only the
    unidirectional terms (the same direction for both waves of a pair) are kept.
    ``roll_damping_linear`` (N m s), where given, replaces the damping that the ratio makes
    at the natural period found on the dataset's frequencies (a few frequencies find it
    roughly)."""
    import dataclasses

    import xarray as xr
    from capytaine.post_pro.mean_drift_force import far_field_mean_drift_force

    from seamujoco.hydro import rao

    db = HydroDatabase.from_dataset(dataset.drop_vars(list(KOCHIN_VARIABLES)), {})
    floating = dataclasses.replace(vessel, database=db)
    damping = (rao.roll_damping(floating, roll_damping_ratio)[0] if roll_damping_linear is None
               else roll_damping_linear)
    motions = np.einsum("wij,wbj->wbi", rao.transfer_matrix(floating, db.omega, damping),
                        db.excitation)
    finite = dataset.sel(omega=db.omega)
    out = np.empty((len(db.omega), len(db.heading), 3))
    for m, beta in enumerate(finite.wave_direction.values):
        one = finite.sel(wave_direction=[beta])
        motion = xr.DataArray(np.conj(motions[:, m:m + 1, :]), dims=("omega", "wave_direction",
                                                                     "radiating_dof"),
                              coords={"omega": db.omega, "wave_direction": [beta],
                                      "radiating_dof": list(DOFS)})
        drift = far_field_mean_drift_force(motion, one)
        for k, name in enumerate(("drift_force_surge", "drift_force_sway", "drift_force_yaw")):
            out[:, m, k] = drift[name].values[:, 0, 0].real
    return out


def with_mean_drift(dataset, drift: np.ndarray, roll_damping_ratio: float | None = None):
    """The dataset without its Kochin functions (large, and used only for the drift) and with
    the mean drift ``drift`` (n_w, n_b, 3) as ``drift_force`` (omega, wave_direction,
    drift_dof); NaN at infinite frequency. roll_damping_ratio: that of the motions the drift
    was computed with, kept as an attribute (None: not known, as for an import)."""
    out = dataset.drop_vars([*KOCHIN_VARIABLES, "theta"], errors="ignore")
    finite = np.isfinite(out.omega.values)
    table = np.full((len(out.omega), drift.shape[1], 3), np.nan)
    table[finite] = drift
    out["drift_force"] = (("omega", "wave_direction", "drift_dof"), table)
    out = out.assign_coords(drift_dof=list(DRIFT_DOFS))
    if roll_damping_ratio is not None:
        out.attrs["drift_roll_damping_ratio"] = float(roll_damping_ratio)
    return out


def with_exact_hydrostatics(dataset, stiffness: np.ndarray) -> None:
    """Put the exact restoring matrix (6, 6) (total, gravity included; the integrals of
    seamujoco.hydro.hydrostatics over the mesh, which the motions use) in the dataset in place
    of Capytaine's panel approximation (C44 2.216e7 against the exact 2.234e7 for the paper's
    barge at 1 m panels), and say so in its attributes."""
    dataset["hydrostatic_stiffness"] = (("influenced_dof", "radiating_dof"),
                                        np.asarray(stiffness, float))
    dataset.attrs["hydrostatic_stiffness"] = ("exact integrals over the hull mesh "
                                              "(seamujoco.hydro.hydrostatics), gravity included")


def save(dataset, path: str | Path, attrs: dict) -> None:
    """Write Capytaine's dataset as NetCDF, complex values split, with seamujoco attributes."""
    from capytaine.io.xarray import separate_complex_values

    ds = separate_complex_values(dataset)
    for name in list(ds.coords):
        if ds.coords[name].dtype.kind in "UO":
            ds.coords[name] = ds.coords[name].astype("S")
    ds.attrs = {k: v for k, v in ds.attrs.items() if isinstance(v, (str, int, float))}
    ds.attrs.update({"seamujoco_format": FORMAT, **{k: _attr(v) for k, v in attrs.items()}})
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # to a temporary name, then moved into place: a full disk or a kill leaves the database
    # that was there whole
    from seamujoco.io.files import replacing

    with replacing(path, f".tmp{os.getpid()}") as tmp:
        ds.to_netcdf(tmp, engine="scipy")


def _attr(v):
    if isinstance(v, (list, tuple, np.ndarray)):
        return np.asarray(v, dtype=float)
    return v


def _netcdf_variables(path) -> tuple[dict, dict]:
    """A NetCDF-3 file's variables {name: (dims, array)} and attributes, read directly with
    scipy (xarray, on each run, costs a second of imports: its duck-array survey imports dask),
    character arrays (its text) as text along their first dimension."""
    from scipy.io import netcdf_file

    with netcdf_file(path, "r", mmap=False) as f:
        variables = {}
        for name, v in f.variables.items():
            dims, data = tuple(v.dimensions), np.array(v.data)
            if data.dtype.kind == "S" and data.ndim == 2:  # (n, string length) characters
                text = [b"".join(row).decode("ascii").rstrip("\0") for row in data]
                dims, data = dims[:1], np.array(text)
            elif data.dtype.kind == "f":
                data = data.astype(float)  # the file's big-endian to native
            variables[name] = (dims, data)
        attrs = {k: _attribute(v) for k, v in f._attributes.items()}
    return variables, attrs


def _attribute(value):
    """A NetCDF attribute as xarray gives it: text as str, a single number as a scalar."""
    if isinstance(value, bytes):
        return value.decode()
    value = np.asarray(value)
    return value.reshape(())[()] if value.size == 1 else value


def _dataset_variables(ds) -> dict:
    """An xarray dataset's variables {name: (dims, array)}, text coordinates as text."""
    out = {}
    for name, v in ds.variables.items():
        values = v.values
        if values.dtype.kind == "S":
            values = np.char.decode(values, "ascii")
        out[name] = (tuple(v.dims), values)
    return out


def _complex_merged(variables: dict) -> dict:
    """The variables stored as real and imaginary parts (along a "complex" dimension, re and
    im: NetCDF has no complex type) as complex ones."""
    if "complex" not in variables:
        return variables
    parts = [str(part) for part in variables["complex"][1]]
    re, im = parts.index("re"), parts.index("im")
    out = {}
    for name, (dims, values) in variables.items():
        if name == "complex":
            continue
        if "complex" in dims:
            axis = dims.index("complex")
            values = (np.take(values, re, axis=axis) + 1j * np.take(values, im, axis=axis))
            dims = dims[:axis] + dims[axis + 1:]
        out[name] = (dims, values)
    return out


def _arranged(variables: dict, name: str, order: tuple, select: dict) -> np.ndarray:
    """Variable ``name`` with its dimensions in ``order``, each dimension in ``select``
    ({dim: labels}) taken at those labels of its coordinate."""
    dims, values = variables[name]
    for dim, labels in select.items():
        if dim in dims:
            have = [str(label) for label in variables[dim][1]]
            values = np.take(values, [have.index(label) for label in labels],
                             axis=dims.index(dim))
    return np.transpose(values, [dims.index(d) for d in order])


@dataclass(frozen=True, eq=False)
class HydroDatabase:
    """Frequency-domain coefficients of the hull (see the module conventions).

    omega (n_w,) rad/s; heading (n_b,) rad; added_mass, damping (n_w, 6, 6);
    added_mass_inf (6, 6); excitation, froude_krylov (n_w, n_b, 6) complex, seamujoco's
    convention; hydrostatic_stiffness (6, 6), total, gravity included: the exact one in a
    database built by ``seamujoco hull build`` (its attribute ``hydrostatic_stiffness`` says
    so), Capytaine's panel approximation in an older one, WAMIT's in an import;
    rho, g, water_depth; attrs: the vessel data it was computed for; drift (n_w, n_b, 3)
    the mean drift coefficients (surge, sway, yaw per unit amplitude squared), None in a
    database built without them.
    """

    omega: np.ndarray
    heading: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    added_mass_inf: np.ndarray
    excitation: np.ndarray
    froude_krylov: np.ndarray
    hydrostatic_stiffness: np.ndarray
    rho: float
    g: float
    water_depth: float
    attrs: dict = field(default_factory=dict)
    drift: np.ndarray | None = None

    @classmethod
    def from_dataset(cls, ds, attrs: dict | None = None) -> HydroDatabase:
        """From Capytaine's dataset (complex values merged or split)."""
        return cls.from_variables(_dataset_variables(ds),
                                  dict(attrs if attrs is not None else ds.attrs))

    @classmethod
    def from_variables(cls, variables: dict, attrs: dict) -> HydroDatabase:
        """From the variables {name: (dims, array)} of Capytaine's dataset."""
        v = _complex_merged(variables)
        dofs = {"radiating_dof": DOFS, "influenced_dof": DOFS, "drift_dof": DRIFT_DOFS}
        omega = np.asarray(v["omega"][1], float)
        finite = np.isfinite(omega)
        a = _arranged(v, "added_mass", ("omega", "influenced_dof", "radiating_dof"), dofs)
        b = _arranged(v, "radiation_damping", ("omega", "influenced_dof", "radiating_dof"),
                      dofs)
        exc = _arranged(v, "excitation_force", ("omega", "wave_direction", "influenced_dof"),
                        dofs)
        fk = _arranged(v, "Froude_Krylov_force", ("omega", "wave_direction", "influenced_dof"),
                       dofs)
        drift = None
        if "drift_force" in v:
            drift = _arranged(v, "drift_force", ("omega", "wave_direction", "drift_dof"),
                              dofs)[finite]
        scalar = {name: float(np.asarray(v[name][1]).ravel()[0])
                  for name in ("rho", "g", "water_depth")}
        return cls(
            omega=omega[finite], heading=np.asarray(v["wave_direction"][1], float),
            added_mass=a[finite], damping=b[finite], added_mass_inf=a[~finite][0],
            excitation=np.conj(exc[finite]), froude_krylov=np.conj(fk[finite]),
            hydrostatic_stiffness=_arranged(v, "hydrostatic_stiffness",
                                            ("influenced_dof", "radiating_dof"), dofs),
            rho=scalar["rho"], g=scalar["g"], water_depth=scalar["water_depth"], attrs=attrs,
            drift=drift,
        )

    @classmethod
    def load(cls, path: str | Path) -> HydroDatabase:
        variables, attrs = _netcdf_variables(path)
        if attrs.get("seamujoco_format") != FORMAT:
            raise ValueError(f"{path}: not a seamujoco hydrodynamic database")
        return cls.from_variables(variables, attrs)

    def excitation_coefficients(self, omega: np.ndarray, heading: np.ndarray) -> np.ndarray:
        """Complex X (K, 6) for components of frequency omega (K,) rad/s arriving at relative
        heading (K,) rad: linear in omega and in heading (periodic); zero above the highest
        frequency of the database, the lowest frequency's value below it."""
        x = self._interpolate(self.excitation, omega, heading)
        x[np.asarray(omega, float) > self.omega[-1]] = 0.0
        return x

    def drift_coefficients(self, omega: np.ndarray, heading: np.ndarray) -> np.ndarray:
        """Mean drift D (K, 3) (surge, sway, yaw per unit amplitude squared) of components of
        frequency omega (K,) and relative heading (K,), interpolated as the excitation is;
        beyond the database's frequencies the nearest one's value (drift tends to the
        reflection of short waves, not to zero); zeros in a database without drift."""
        if self.drift is None:
            return np.zeros((len(np.atleast_1d(omega)), 3))
        return self._interpolate(self.drift, omega, heading)

    def _interpolate(self, table: np.ndarray, omega: np.ndarray, heading: np.ndarray):
        """table (n_w, n_b, m) at (omega, heading) pairs (K,): bilinear, periodic in heading,
        omega held within the database's range."""
        w = np.asarray(omega, float)
        b = np.mod(np.asarray(heading, float), 2.0 * math.pi)
        hb = self.heading
        order = np.argsort(hb)
        hb = hb[order]
        table = table[:, order, :]
        hb_ext = np.concatenate([hb, [hb[0] + 2.0 * math.pi]])
        table = np.concatenate([table, table[:, :1, :]], axis=1)
        j = np.clip(np.searchsorted(hb_ext, b, side="right") - 1, 0, len(hb_ext) - 2)
        fb = (b - hb_ext[j]) / (hb_ext[j + 1] - hb_ext[j])
        wc = np.clip(w, self.omega[0], self.omega[-1])
        i = np.clip(np.searchsorted(self.omega, wc, side="right") - 1, 0, len(self.omega) - 2)
        fw = (wc - self.omega[i]) / (self.omega[i + 1] - self.omega[i])
        return ((1 - fw)[:, None] * ((1 - fb)[:, None] * table[i, j]
                                     + fb[:, None] * table[i, j + 1])
                + fw[:, None] * ((1 - fb)[:, None] * table[i + 1, j]
                                 + fb[:, None] * table[i + 1, j + 1]))
