"""Osculating orbit of an ECI state: perigee and apogee altitudes, inclination, flight-path angle.

Two-body relations (Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., sec. 2.4):
specific energy ``E = v^2/2 - mu/r``, semi-major axis ``a = -mu / (2E)``, angular momentum
``h = r x v``, eccentricity ``e = sqrt(1 - h^2 / (mu a))``; perigee and apogee radii ``a (1 -+ e)``,
reported as altitudes above the equatorial radius; inclination ``acos(h_z / |h|)``;
flight-path angle ``asin(r . v / (|r| |v|))``.
"""

import dataclasses
import math

import numpy as np

from robustlv.sim6dof.vectors import cross

NMI_FT = 1852.0 / 0.3048


@dataclasses.dataclass(frozen=True)
class OrbitElements:
    semi_major_axis_ft: float
    eccentricity: float
    perigee_nmi: float
    apogee_nmi: float
    inclination_deg: float
    flight_path_deg: float


def orbit_elements(earth, r_eci, v_eci):
    """The :class:`OrbitElements` of ``(r, v)`` in ECI (ft, ft/s)."""
    r_eci, v_eci = np.asarray(r_eci, float), np.asarray(v_eci, float)
    mu = earth.gm_ft3_s2
    r, v = float(np.linalg.norm(r_eci)), float(np.linalg.norm(v_eci))
    energy = 0.5 * v * v - mu / r
    a = -mu / (2.0 * energy)
    h = cross(r_eci, v_eci)
    hn = float(np.linalg.norm(h))
    e = math.sqrt(max(0.0, 1.0 - hn * hn / (mu * a))) if a > 0 else math.sqrt(1.0 + 2 * energy * hn * hn / mu ** 2)
    re = earth.equatorial_radius_ft
    apogee = (a * (1.0 + e) - re) / NMI_FT if a > 0 else math.inf
    return OrbitElements(a, e, (a * (1.0 - e) - re) / NMI_FT, apogee, math.degrees(math.acos(h[2] / hn)),
                         math.degrees(math.asin(float(r_eci @ v_eci) / (r * v))))
