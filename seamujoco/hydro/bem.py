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
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
FORMAT = "seamujoco.hydrodb/1"


def default_frequencies() -> np.ndarray:
    """0.05 to 4.0 rad/s every 0.05 rad/s (wave periods 1.6 s to 126 s)."""
    return np.round(np.arange(0.05, 4.0 + 1e-9, 0.05), 10)


def default_headings() -> np.ndarray:
    """0 to 345 degrees every 15 degrees, in rad."""
    return np.radians(np.arange(0.0, 360.0, 15.0))


def capytaine_body(vertices: np.ndarray, faces: np.ndarray, centre_of_gravity, name: str = "hull",
                   lid: bool = True):
    """The immersed part of a closed hull mesh as a Capytaine body with rigid-body dofs about
    the origin, with a lid on the inner waterplane at z = 0 that removes the irregular
    frequencies (a lid below the surface only moves them up, and a barge of this size has its
    first one near 2.5 rad/s)."""
    import capytaine as cpt

    mesh = cpt.Mesh(vertices=np.asarray(vertices, float), faces=np.asarray(faces, int))
    lid_mesh = mesh.immersed_part().generate_lid(z=0.0) if lid else None
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid_mesh,
                            dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=tuple(float(c) for c in centre_of_gravity), name=name)
    return body.immersed_part()


def solve(body, omegas, headings, water_depth: float = math.inf, rho: float = 1025.0,
          g: float = 9.81, progress: bool = False):
    """Radiation at ``omegas`` and infinity, diffraction at ``omegas`` x ``headings``; returns
    Capytaine's dataset (xarray)."""
    import capytaine as cpt
    import xarray as xr

    if not progress:
        cpt.set_logging("ERROR")
    omegas = np.asarray(omegas, float)
    test_matrix = xr.Dataset(coords={
        "omega": np.concatenate([omegas, [np.inf]]),
        "wave_direction": np.asarray(headings, float),
        "radiating_dof": list(DOFS),
        "water_depth": [water_depth],
        "rho": [rho],
        "g": [g],
    })
    # the lid panels lie on the free surface: Capytaine needs the low-frequency form of the
    # Green function's singularities there
    solver = cpt.BEMSolver(green_function=cpt.Delhommeau(gf_singularities="low_freq"))
    return solver.fill_dataset(test_matrix, body, progress_bar=progress)


def save(dataset, path: str | Path, attrs: dict) -> None:
    """Write Capytaine's dataset as NetCDF, complex values split, with seamujoco attributes."""
    from capytaine.io.xarray import separate_complex_values

    ds = separate_complex_values(dataset)
    for name in list(ds.coords):
        if ds.coords[name].dtype.kind in "UO":
            ds.coords[name] = ds.coords[name].astype("S")
    ds.attrs = {k: v for k, v in ds.attrs.items() if isinstance(v, (str, int, float))}
    ds.attrs.update({"seamujoco_format": FORMAT, **{k: _attr(v) for k, v in attrs.items()}})
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="scipy")


def _attr(v):
    if isinstance(v, (list, tuple, np.ndarray)):
        return np.asarray(v, dtype=float)
    return v


@dataclass(frozen=True, eq=False)
class HydroDatabase:
    """Frequency-domain coefficients of the hull (see the module conventions).

    omega (n_w,) rad/s; heading (n_b,) rad; added_mass, damping (n_w, 6, 6);
    added_mass_inf (6, 6); excitation, froude_krylov (n_w, n_b, 6) complex, seamujoco's
    convention; hydrostatic_stiffness (6, 6) from Capytaine (total, gravity included);
    rho, g, water_depth; attrs: the vessel data it was computed for.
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

    @classmethod
    def from_dataset(cls, ds, attrs: dict | None = None) -> HydroDatabase:
        """From Capytaine's dataset (complex values merged or split)."""
        from capytaine.io.xarray import merge_complex_values

        for name in list(ds.coords):
            if ds.coords[name].dtype.kind == "S":  # NetCDF3 stores strings as bytes
                ds.coords[name] = ds.coords[name].astype(str)
        ds = merge_complex_values(ds)
        ds = ds.sel(radiating_dof=list(DOFS), influenced_dof=list(DOFS))
        finite = np.isfinite(ds.omega.values)
        a = ds.added_mass.transpose("omega", "influenced_dof", "radiating_dof").values
        b = ds.radiation_damping.transpose("omega", "influenced_dof", "radiating_dof").values
        exc = ds.excitation_force.transpose("omega", "wave_direction", "influenced_dof").values
        fk = ds.Froude_Krylov_force.transpose("omega", "wave_direction", "influenced_dof").values
        depth = float(np.asarray(ds.water_depth).ravel()[0])
        return cls(
            omega=ds.omega.values[finite], heading=np.asarray(ds.wave_direction.values, float),
            added_mass=a[finite], damping=b[finite], added_mass_inf=a[~finite][0],
            excitation=np.conj(exc[finite]), froude_krylov=np.conj(fk[finite]),
            hydrostatic_stiffness=ds.hydrostatic_stiffness.values,
            rho=float(np.asarray(ds.rho).ravel()[0]), g=float(np.asarray(ds.g).ravel()[0]),
            water_depth=depth, attrs=dict(attrs if attrs is not None else ds.attrs),
        )

    @classmethod
    def load(cls, path: str | Path) -> HydroDatabase:
        import xarray as xr

        with xr.open_dataset(path, engine="scipy") as ds:
            ds.load()
            if ds.attrs.get("seamujoco_format") != FORMAT:
                raise ValueError(f"{path}: not a seamujoco hydrodynamic database")
            return cls.from_dataset(ds, dict(ds.attrs))

    def excitation_coefficients(self, omega: np.ndarray, heading: np.ndarray) -> np.ndarray:
        """Complex X (K, 6) for components of frequency omega (K,) rad/s arriving at relative
        heading (K,) rad: linear in omega and in heading (periodic); zero above the highest
        frequency of the database, the lowest frequency's value below it."""
        w = np.asarray(omega, float)
        b = np.mod(np.asarray(heading, float), 2.0 * math.pi)
        hb = self.heading
        order = np.argsort(hb)
        hb = hb[order]
        table = self.excitation[:, order, :]
        hb_ext = np.concatenate([hb, [hb[0] + 2.0 * math.pi]])
        table = np.concatenate([table, table[:, :1, :]], axis=1)
        j = np.clip(np.searchsorted(hb_ext, b, side="right") - 1, 0, len(hb_ext) - 2)
        fb = (b - hb_ext[j]) / (hb_ext[j + 1] - hb_ext[j])
        wc = np.clip(w, self.omega[0], self.omega[-1])
        i = np.clip(np.searchsorted(self.omega, wc, side="right") - 1, 0, len(self.omega) - 2)
        fw = (wc - self.omega[i]) / (self.omega[i + 1] - self.omega[i])
        x = ((1 - fw)[:, None] * ((1 - fb)[:, None] * table[i, j] + fb[:, None] * table[i, j + 1])
             + fw[:, None] * ((1 - fb)[:, None] * table[i + 1, j] + fb[:, None] * table[i + 1, j + 1]))
        x[w > self.omega[-1]] = 0.0
        return x
