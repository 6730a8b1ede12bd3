"""Aerodynamic coefficients of a cylindrical body with a tangent-ogive nose, versus Mach and alpha.

Normal force: slender-body theory (Munk; Nielsen, "Missile Aerodynamics",
ch. 3) gives CN_alpha = 2 per radian on the base area for any nose, acting at
x_cp = l_n - V_n / S behind the tip (V_n the nose volume); robustlv scales it
by an empirical Mach factor (transonic rise) and adds the viscous crossflow of
Allen and Perkins (NACA TR 1048) with Jorgensen's efficiency,

    CN(alpha) = k(M) 2 sin(alpha) cos(alpha) + eta Cdc (A_p / S) sin^2(alpha),

whose crossflow part acts at the planform centroid of the whole body and
has zero slope at alpha = 0. The pitch moment about a reference station x_ref
is Cm = CN (x_cp - x_ref) / L (positive nose-up: unstable when the centre of
pressure is ahead). The body is axisymmetric, so the yaw plane repeats the
pitch plane: Cy(beta) = Cz(alpha = beta) and Cn(beta) = -Cm(alpha = beta).
"""

import dataclasses
import math

import numpy as np


@dataclasses.dataclass(frozen=True)
class BodyGeometry:
    """Planform and nose of the body used by the aerodynamic model (ft, ft^2, ft^3)."""

    length_ft: float
    diameter_ft: float
    nose_length_ft: float

    @property
    def base_area_ft2(self):
        return math.pi * 0.25 * self.diameter_ft ** 2


def reference_area_ft2(description):
    """Aerodynamic reference area of a description: the body cross-section pi D^2 / 4."""
    return math.pi * 0.25 * description.diameter_ft ** 2


def _ogive_radius(x, nose_length, radius):
    rho = (radius ** 2 + nose_length ** 2) / (2.0 * radius)
    return np.sqrt(rho ** 2 - (nose_length - x) ** 2) + radius - rho


def nose_volume_ft3(body, samples=2001):
    """Volume of the tangent-ogive nose, integral of pi r(x)^2 dx (trapezoid rule on ``samples`` points)."""
    x = np.linspace(0.0, body.nose_length_ft, samples)
    r = _ogive_radius(x, body.nose_length_ft, 0.5 * body.diameter_ft)
    return float(np.trapezoid(math.pi * r ** 2, x))


def nose_centre_of_pressure_ft(body):
    """Slender-body centre of pressure of the nose, distance aft of the tip: l_n - V_n / S."""
    return body.nose_length_ft - nose_volume_ft3(body) / body.base_area_ft2


def planform(body, samples=2001):
    """Planform area A_p (ft^2) and its centroid distance aft of the tip (ft)."""
    x = np.linspace(0.0, body.nose_length_ft, samples)
    width = 2.0 * _ogive_radius(x, body.nose_length_ft, 0.5 * body.diameter_ft)
    nose_area = float(np.trapezoid(width, x))
    nose_moment = float(np.trapezoid(width * x, x))
    cyl_length = body.length_ft - body.nose_length_ft
    cyl_area = body.diameter_ft * cyl_length
    area = nose_area + cyl_area
    return area, (nose_moment + cyl_area * (body.nose_length_ft + 0.5 * cyl_length)) / area


def axial_coefficient(shape, mach):
    """Zero-incidence axial force coefficient CA(M), linear in Mach between the description's points."""
    return float(np.interp(mach, shape.mach, shape.ca0))


def normal_force_slope(shape, mach):
    """Linear normal-force slope k(M) x 2 x scale (per rad, on the base area)."""
    return 2.0 * shape.normal_force_scale * float(np.interp(mach, shape.mach, shape.cn_alpha_mach_factor))


def coefficients(shape, body, mach, alpha_rad, x_ref_ft):
    """CA, Cz and Cm (about station ``x_ref_ft``, reference length = diameter) at one Mach and alpha."""
    s, c = math.sin(alpha_rad), math.cos(alpha_rad)
    linear = normal_force_slope(shape, mach) * s * c
    area, centroid = planform(body)
    crossflow = shape.crossflow_efficiency * shape.viscous_crossflow_cd * area / body.base_area_ft2 * s * abs(s)
    x_nose = -nose_centre_of_pressure_ft(body)
    x_body = -centroid
    cm = (linear * (x_nose - x_ref_ft) + crossflow * (x_body - x_ref_ft)) / body.diameter_ft
    return axial_coefficient(shape, mach) * c * c, -(linear + crossflow), cm


def derivatives_at(shape, body, mach, x_ref_ft):
    """Slice derivatives at zero incidence: (cz_alpha, cm_alpha about ``x_ref_ft``), per rad."""
    slope = normal_force_slope(shape, mach)
    x_nose = -nose_centre_of_pressure_ft(body)
    return -slope, slope * (x_nose - x_ref_ft) / body.diameter_ft
