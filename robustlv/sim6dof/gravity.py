"""Gravitational acceleration with the J2 zonal harmonic.

The potential ``U = -(GM / r) [1 - J2 (a / r)^2 (3 sin^2 lat_c - 1) / 2]`` with
``sin lat_c = z / r`` has the gradient (Vallado, *Fundamentals of Astrodynamics
and Applications*, 4th ed., eq. 8-30)::

    g_x = -(GM x / r^3) [1 + 1.5 J2 (a/r)^2 (1 - 5 z^2/r^2)]
    g_y = -(GM y / r^3) [1 + 1.5 J2 (a/r)^2 (1 - 5 z^2/r^2)]
    g_z = -(GM z / r^3) [1 + 1.5 J2 (a/r)^2 (3 - 5 z^2/r^2)]

in any frame whose z axis is the rotation axis (ECEF or ECI).
"""

import math

import numpy as np


def gravity_ft_s2(earth, r):
    """Gravitational acceleration (ft/s^2) at position ``r`` (ft) from the Earth's centre (module docstring)."""
    x, y, z = float(r[0]), float(r[1]), float(r[2])
    r2 = x * x + y * y + z * z
    rn = math.sqrt(r2)
    k = 1.5 * earth.j2 * earth.equatorial_radius_ft ** 2 / r2
    zz = 5.0 * z * z / r2
    mu_r3 = earth.gm_ft3_s2 / (r2 * rn)
    return np.array([-mu_r3 * x * (1.0 + k * (1.0 - zz)), -mu_r3 * y * (1.0 + k * (1.0 - zz)),
                     -mu_r3 * z * (1.0 + k * (3.0 - zz))])


def potential_ft2_s2(earth, r):
    """The potential ``U`` of the module docstring (ft^2/s^2), whose gradient is minus the acceleration."""
    rn = float(np.linalg.norm(r))
    s = float(r[2]) / rn
    return -earth.gm_ft3_s2 / rn * (1.0 - earth.j2 * (earth.equatorial_radius_ft / rn) ** 2 * (3 * s * s - 1) / 2)
