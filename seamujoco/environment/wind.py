"""Wind: a mean speed with a height profile, and gusts along the mean direction.

Mean profiles (U_ref the 1-hour mean at the reference height z_ref):

* uniform:  U(z) = U_ref
* power:    U(z) = U_ref (z / z_ref)^alpha
* npd:      U(z) = U0 (1 + C ln(z / 10)), C = 5.73e-2 sqrt(1 + 0.148 U0), U0 at 10 m
            (NPD / ISO 19901-1; DNV-RP-C205 (2010) eq. 2.3.2.12, 1-hour mean)

Gusts u'(z, t) along the mean direction, a Fourier series drawn from the seeded generator:

    u'(z, t) = sum_j sqrt(2 S(f_j; z) df_j) cos(2 pi f_j t + phi_j)

with M frequencies drawn at random inside log-spaced bins over [f_min, f_max] and random
phases. The gust is fully coherent in space (one phase per component everywhere); its
amplitude follows the spectrum at each point's height. Gust spectra, S in m^2/s^2 per Hz:

* npd (Frøya): S(f) = 320 (U0/10)^2 (z/10)^0.45 / (1 + f~^n)^(5/(3n)),
  f~ = 172 f (z/10)^(2/3) (U0/10)^-0.75, n = 0.468 (ISO 19901-1; DNV-RP-C205 eq. 2.3.4.9)
* kaimal (IEC 61400-1 ed. 3, annex B): S(f) = 4 sigma^2 (L/U) / (1 + 6 f L/U)^(5/3),
  sigma = I U(z), with IEC's own length scale L = 8.1 Lambda_1, Lambda_1 = 0.7 z below 60 m
  and 42 m above (L = 5.67 z, 340.2 m).
* kaimal_dnv (DNV-RP-C205 §2.3.4.8): S(f) = sigma^2 (6.868 L_u/U) / (1 + 10.32 f L_u/U)^(5/3),
  with DNV's integral length scale L_u, which the scenario must give (``length_scale_m``):
  the RP's own rule for L_u is not at hand, and IEC's L is another length scale (the two
  forms are one curve only with L_u = (6 / 10.32) L = 0.581 L).

Points at or below z = 0 (in the water) get no wind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

PROFILES = ("uniform", "power", "npd")
GUST_SPECTRA = ("none", "npd", "kaimal", "kaimal_dnv")


def npd_profile(z: np.ndarray, u10: float) -> np.ndarray:
    """NPD mean wind speed (m/s) at heights z (m > 0) for the 10 m 1-hour mean u10 (m/s)."""
    c = 5.73e-2 * math.sqrt(1.0 + 0.148 * u10)
    return u10 * (1.0 + c * np.log(np.asarray(z, dtype=float) / 10.0))


def npd_gust_spectrum(f: np.ndarray, u10: float, z: np.ndarray) -> np.ndarray:
    """NPD (Frøya) spectrum of the longitudinal gust, m^2/s^2 per Hz; f in Hz, z in m."""
    n = 0.468
    zz = np.asarray(z, dtype=float) / 10.0
    ft = 172.0 * np.asarray(f, dtype=float) * zz ** (2.0 / 3.0) * (u10 / 10.0) ** -0.75
    return 320.0 * (u10 / 10.0) ** 2 * zz**0.45 / (1.0 + ft**n) ** (5.0 / (3.0 * n))


def kaimal_length_scale(z: np.ndarray) -> np.ndarray:
    """IEC 61400-1 (ed. 3) longitudinal integral length scale L, m, at heights z (m):
    L = 8.1 Lambda_1, Lambda_1 = 0.7 z below 60 m and 42 m above. IEC's form only."""
    zz = np.asarray(z, dtype=float)
    return 8.1 * np.where(zz < 60.0, 0.7 * zz, 42.0)


def kaimal_gust_spectrum(f: np.ndarray, sigma: np.ndarray, length: np.ndarray,
                         mean_speed: np.ndarray) -> np.ndarray:
    """Kaimal spectrum in IEC 61400-1's form, m^2/s^2 per Hz (f in Hz, sigma and mean_speed
    in m/s, length IEC's L in m; all broadcast): S(f) = 4 sigma^2 (L/U) / (1 + 6 f L/U)^(5/3).
    Its integral over f > 0 is sigma^2 exactly."""
    lu = np.asarray(length, dtype=float) / np.asarray(mean_speed, dtype=float)
    return 4.0 * np.asarray(sigma) ** 2 * lu / (1.0 + 6.0 * np.asarray(f) * lu) ** (5.0 / 3.0)


def kaimal_dnv_gust_spectrum(f: np.ndarray, sigma: np.ndarray, length: np.ndarray,
                             mean_speed: np.ndarray) -> np.ndarray:
    """Kaimal spectrum in DNV-RP-C205's form (§2.3.4.8), m^2/s^2 per Hz, with DNV's integral
    length scale L_u (m): S(f) = sigma^2 (6.868 L_u/U) / (1 + 10.32 f L_u/U)^(5/3). Its
    integral is 6.868 / 10.32 * 3/2 = 0.99826 sigma^2 (the RP's rounded constants)."""
    lu = np.asarray(length, dtype=float) / np.asarray(mean_speed, dtype=float)
    return (np.asarray(sigma) ** 2 * 6.868 * lu
            / (1.0 + 10.32 * np.asarray(f) * lu) ** (5.0 / 3.0))


def _readonly(values) -> np.ndarray:
    a = np.array(values, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class WindField:
    """A realised wind field (see the module notes).

    Attributes
    ----------
    speed : m/s, 1-hour mean at ``reference_height``
    direction : rad, towards, anticlockwise from +x
    reference_height : m
    profile : "uniform" | "power" | "npd"
    power_exponent : alpha of the power profile
    gust_spectrum : "none" | "npd" | "kaimal"
    turbulence_intensity, length_scale : Kaimal parameters; length_scale is IEC's L for
        "kaimal" (None: IEC's rule) and DNV's L_u for "kaimal_dnv" (required)
    gust_frequency, gust_bandwidth, gust_phase : arrays (M,) in Hz, Hz, rad
    """

    speed: float = 0.0
    direction: float = 0.0
    reference_height: float = 10.0
    profile: str = "npd"
    power_exponent: float = 0.12
    gust_spectrum: str = "none"
    turbulence_intensity: float = 0.1
    length_scale: float | None = None
    gust_frequency: np.ndarray = ()
    gust_bandwidth: np.ndarray = ()
    gust_phase: np.ndarray = ()

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            raise ValueError(f"wind profile must be one of {PROFILES}, got {self.profile!r}")
        if self.gust_spectrum not in GUST_SPECTRA:
            raise ValueError(f"gust spectrum must be one of {GUST_SPECTRA}")
        if self.gust_spectrum == "kaimal_dnv" and self.length_scale is None:
            raise ValueError("the kaimal_dnv gust spectrum needs DNV's length scale L_u")
        for name in ("gust_frequency", "gust_bandwidth", "gust_phase"):
            object.__setattr__(self, name, _readonly(getattr(self, name)))

    @classmethod
    def realise(cls, rng: np.random.Generator, *, components: int, f_min: float, f_max: float,
                **params) -> WindField:
        """Draw the gust components: one random frequency in each of ``components``
        log-spaced bins over [f_min, f_max] Hz, then the phases."""
        if params.get("gust_spectrum", "none") == "none" or params.get("speed", 0.0) == 0.0:
            return cls(**params)
        edges = np.geomspace(f_min, f_max, components + 1)
        freq = edges[:-1] + rng.random(components) * np.diff(edges)
        phase = rng.uniform(0.0, 2.0 * math.pi, components)
        return cls(**params, gust_frequency=freq, gust_bandwidth=np.diff(edges), gust_phase=phase)

    def mean_speed(self, z: np.ndarray) -> np.ndarray:
        """1-hour mean speed (m/s) at heights z (m); 0 at and below the water surface."""
        zz = np.asarray(z, dtype=float)
        above = zz > 0.0
        zp = np.where(above, zz, 1.0)
        if self.profile == "uniform":
            u = np.full_like(zp, self.speed)
        elif self.profile == "power":
            u = self.speed * (zp / self.reference_height) ** self.power_exponent
        else:
            u = np.maximum(npd_profile(zp, self.speed), 0.0)
        return np.where(above, u, 0.0)

    def gust_spectral_density(self, f: np.ndarray, z: np.ndarray) -> np.ndarray:
        """Target gust spectrum S(f; z), m^2/s^2 per Hz (f and z broadcast)."""
        if self.gust_spectrum == "none":
            return np.zeros(np.broadcast(np.asarray(f), np.asarray(z)).shape)
        zz = np.maximum(np.asarray(z, dtype=float), 1e-3)
        if self.gust_spectrum == "npd":
            return npd_gust_spectrum(f, self.speed, zz)
        mean = np.maximum(self.mean_speed(zz), 1e-9)
        sigma = self.turbulence_intensity * mean
        if self.gust_spectrum == "kaimal_dnv":
            return kaimal_dnv_gust_spectrum(f, sigma, self.length_scale, mean)
        length = kaimal_length_scale(zz) if self.length_scale is None else self.length_scale
        return kaimal_gust_spectrum(f, sigma, length, mean)

    def amplitudes_at_height(self, z: float) -> tuple[float, np.ndarray | None]:
        """(mean speed, gust amplitudes (M,)) at one height z (m): what a load model sampling
        the wind at a fixed height needs, u = mean + sum_j amp_j cos(2 pi f_j t + phi_j)."""
        mean = float(self.mean_speed(np.array(z)))
        if self.gust_frequency.size == 0 or z <= 0.0:
            return mean, None
        s = self.gust_spectral_density(self.gust_frequency, np.array(z))
        return mean, np.sqrt(2.0 * s * self.gust_bandwidth)

    def gust(self, z: np.ndarray, t: float) -> np.ndarray:
        """Longitudinal gust u'(z, t) in m/s at heights z (any shape); 0 in the water."""
        zz = np.asarray(z, dtype=float)
        if self.gust_frequency.size == 0:
            return np.zeros_like(zz)
        s = self.gust_spectral_density(self.gust_frequency, zz[..., None])
        amp = np.sqrt(2.0 * s * self.gust_bandwidth)
        series = np.cos(2.0 * math.pi * self.gust_frequency * t + self.gust_phase)
        return np.where(zz > 0.0, amp @ series, 0.0)

    def velocity(self, points: np.ndarray, t: float) -> np.ndarray:
        """Wind velocity (N, 3) in m/s at points (N, 3) in m and time t in s."""
        pts = np.asarray(points, dtype=float)
        z = pts[..., 2]
        speed = self.mean_speed(z) + self.gust(z, t)
        out = np.zeros(pts.shape)
        out[..., 0] = speed * math.cos(self.direction)
        out[..., 1] = speed * math.sin(self.direction)
        return out

    def to_dict(self) -> dict:
        return {
            "speed_m_s": self.speed, "direction_rad": self.direction,
            "reference_height_m": self.reference_height, "profile": self.profile,
            "power_exponent": self.power_exponent, "gust_spectrum": self.gust_spectrum,
            "turbulence_intensity": self.turbulence_intensity,
            "length_scale_m": self.length_scale,
            "gust_frequency_hz": self.gust_frequency.tolist(),
            "gust_bandwidth_hz": self.gust_bandwidth.tolist(),
            "gust_phase_rad": self.gust_phase.tolist(),
        }

    @classmethod
    def from_dict(cls, d: dict) -> WindField:
        return cls(
            speed=d["speed_m_s"], direction=d["direction_rad"],
            reference_height=d["reference_height_m"], profile=d["profile"],
            power_exponent=d["power_exponent"], gust_spectrum=d["gust_spectrum"],
            turbulence_intensity=d["turbulence_intensity"], length_scale=d["length_scale_m"],
            gust_frequency=d["gust_frequency_hz"], gust_bandwidth=d["gust_bandwidth_hz"],
            gust_phase=d["gust_phase_rad"],
        )
