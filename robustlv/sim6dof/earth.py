"""The WGS-84 Earth: constants, geodetic and ECEF positions, the local frame, ECEF to ECI.

Constants of NIMA TR8350.2 (WGS-84, 3rd edition, Table 3.1 and 3.2) in feet:
equatorial radius ``a = 6378137 m``, flattening ``f = 1/298.257223563``,
``GM = 3.986004418e14 m^3/s^2``, rotation rate ``w_e = 7.292115e-5 rad/s`` and
the second zonal harmonic ``J2 = 1.08262982131e-3`` (the EGM96 ``C20 = -J2 / sqrt(5)``).

ECEF: x through the Greenwich meridian on the equator, z along the rotation
axis. The ECI frame of the simulation coincides with ECEF at lift-off
(``t = 0``) and does not rotate: ``r_eci = Rz(w_e t) r_ecef``,
``v_eci = Rz(w_e t) (v_ecef + w_e x r_ecef)``.
"""

import dataclasses
import math

import numpy as np

FT_PER_M = 1.0 / 0.3048


@dataclasses.dataclass(frozen=True)
class Earth:
    """The central body; ``rotation_rad_s = 0`` or ``j2 = 0`` switch those effects off (the tests use both)."""

    equatorial_radius_ft: float = 6378137.0 * FT_PER_M
    flattening: float = 1.0 / 298.257223563
    gm_ft3_s2: float = 3.986004418e14 * FT_PER_M ** 3
    rotation_rad_s: float = 7.292115e-5
    j2: float = 1.08262982131e-3

    @property
    def eccentricity2(self):
        """First eccentricity squared ``e^2 = f (2 - f)``."""
        return self.flattening * (2.0 - self.flattening)

    @property
    def omega(self):
        """Rotation vector (rad/s) in ECEF (and ECI) axes."""
        return np.array([0.0, 0.0, self.rotation_rad_s])


WGS84 = Earth()


def geodetic_to_ecef(earth, latitude_rad, longitude_rad, altitude_ft):
    """ECEF position (ft) of a geodetic point: ``N = a / sqrt(1 - e^2 sin^2 lat)``,
    ``r = ((N + h) cos lat cos lon, (N + h) cos lat sin lon, (N (1 - e^2) + h) sin lat)``."""
    e2 = earth.eccentricity2
    s, c = math.sin(latitude_rad), math.cos(latitude_rad)
    n = earth.equatorial_radius_ft / math.sqrt(1.0 - e2 * s * s)
    return np.array([(n + altitude_ft) * c * math.cos(longitude_rad), (n + altitude_ft) * c * math.sin(longitude_rad),
                     (n * (1.0 - e2) + altitude_ft) * s])


def ecef_to_geodetic(earth, r):
    """Geodetic latitude, longitude (rad) and height above the ellipsoid (ft) of ECEF ``r``.

    Bowring's closed form (Bowring 1976) refined by two fixed-point iterations on
    ``tan lat = (z + e^2 N sin lat) / p``; exact to well below a micro-radian from the
    surface to orbital altitudes.
    """
    a, e2 = earth.equatorial_radius_ft, earth.eccentricity2
    x, y, z = float(r[0]), float(r[1]), float(r[2])
    p = math.hypot(x, y)
    b = a * (1.0 - earth.flattening)
    ep2 = (a * a - b * b) / (b * b)
    theta = math.atan2(z * a, p * b)
    lat = math.atan2(z + ep2 * b * math.sin(theta) ** 3, p - e2 * a * math.cos(theta) ** 3)
    for _ in range(2):
        n = a / math.sqrt(1.0 - e2 * math.sin(lat) ** 2)
        lat = math.atan2(z + e2 * n * math.sin(lat), p)
    s = math.sin(lat)
    n = a / math.sqrt(1.0 - e2 * s * s)
    c = math.cos(lat)
    height = p / c - n if abs(c) > 1e-9 else abs(z) - n * (1.0 - e2)
    return lat, math.atan2(y, x), height


def local_frame(latitude_rad, longitude_rad):
    """Unit vectors east, north and up (geodetic normal) in ECEF axes, as the rows of a 3x3 array."""
    sl, cl = math.sin(latitude_rad), math.cos(latitude_rad)
    so, co = math.sin(longitude_rad), math.cos(longitude_rad)
    return np.array([[-so, co, 0.0], [-sl * co, -sl * so, cl], [cl * co, cl * so, sl]])


def ecef_to_eci(earth, time_s, r_ecef, v_ecef):
    """Position and inertial velocity in the ECI frame of the module docstring."""
    angle = earth.rotation_rad_s * time_s
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    v_inertial = np.asarray(v_ecef, float) + earth.rotation_rad_s * np.array([-float(r_ecef[1]), float(r_ecef[0]), 0.0])
    return rot @ np.asarray(r_ecef, float), rot @ v_inertial


def eci_to_ecef(earth, time_s, r_eci, v_eci):
    """Inverse of :func:`ecef_to_eci`."""
    angle = earth.rotation_rad_s * time_s
    c, s = math.cos(angle), math.sin(angle)
    rot = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    r = rot @ np.asarray(r_eci, float)
    return r, rot @ np.asarray(v_eci, float) - earth.rotation_rad_s * np.array([-r[1], r[0], 0.0])
