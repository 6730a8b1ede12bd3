"""Aerodynamic coefficients and their incidence derivatives from a stage's Mach x alpha table.

The table holds Ca, Cz and Cm about the moment reference centre on a grid
``[mach][alpha]``. Values and slopes come from one interpolating spline per
coefficient (:class:`scipy.interpolate.RectBivariateSpline`, linear in Mach,
cubic in alpha when the grid has four or more alpha points), so the derivative
is the exact slope of the interpolant. Queries outside the grid are clamped to
its edges. By the symmetry of a cylindrical body the lateral coefficients are
``Cy(beta) = Cz(alpha = beta)`` and ``Cn(beta) = -Cm(alpha = beta)``.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from scipy.interpolate import RectBivariateSpline

from robustlv.data.tables import AeroTable

COEFFICIENTS = ("ca", "cz", "cm")


@dataclasses.dataclass(frozen=True)
class AeroPoint:
    """Coefficients and alpha-slopes at one (Mach, alpha).

    Attributes
    ----------
    mach, alpha_rad : float
        Where they were evaluated (after clamping to the grid).
    ca, cz, cm : float
        Axial force (positive aft), normal force along +z, pitch moment about the MRC.
    ca_alpha_per_rad, cz_alpha_per_rad, cm_alpha_per_rad : float
        Their slopes with alpha (1/rad).
    """

    mach: float
    alpha_rad: float
    ca: float
    cz: float
    cm: float
    ca_alpha_per_rad: float
    cz_alpha_per_rad: float
    cm_alpha_per_rad: float


@functools.lru_cache(maxsize=16)
def _splines(table: AeroTable):
    alpha = np.radians(table.alpha_deg)
    kx = 1
    ky = min(3, len(alpha) - 1)
    return {name: RectBivariateSpline(np.asarray(table.mach, float), alpha,
                                      np.asarray(getattr(table, name), float), kx=kx, ky=ky, s=0)
            for name in COEFFICIENTS}


def aero_point(table: AeroTable, mach: float, alpha_rad: float) -> AeroPoint:
    """Coefficients of ``table`` and their alpha-derivatives at ``mach`` and ``alpha_rad``.

    Parameters
    ----------
    table : AeroTable
    mach : float
    alpha_rad : float
        Incidence in the pitch plane (or sideslip, through the body symmetry).

    Returns
    -------
    AeroPoint
    """
    mach = float(np.clip(mach, table.mach[0], table.mach[-1]))
    alpha = float(np.clip(alpha_rad, np.radians(table.alpha_deg[0]), np.radians(table.alpha_deg[-1])))
    splines = _splines(table)
    values = {name: float(s.ev(mach, alpha)) for name, s in splines.items()}
    slopes = {f"{name}_alpha_per_rad": float(s.ev(mach, alpha, dy=1)) for name, s in splines.items()}
    return AeroPoint(mach=mach, alpha_rad=alpha, **values, **slopes)


def aero_curves(table: AeroTable, mach, alpha_rad):
    """Coefficients and alpha-slopes at one Mach along an array of incidences (clamped to the grid).

    Returns
    -------
    dict of numpy.ndarray
        Keys ``ca``, ``cz``, ``cm`` and ``ca_alpha_per_rad``, ``cz_alpha_per_rad``, ``cm_alpha_per_rad``.
    """
    mach = float(np.clip(mach, table.mach[0], table.mach[-1]))
    alpha = np.clip(np.asarray(alpha_rad, float), np.radians(table.alpha_deg[0]), np.radians(table.alpha_deg[-1]))
    curves = {}
    for name, spline in _splines(table).items():
        curves[name] = spline.ev(np.full_like(alpha, mach), alpha)
        curves[f"{name}_alpha_per_rad"] = spline.ev(np.full_like(alpha, mach), alpha, dy=1)
    return curves


def cmq_at(table: AeroTable, mach):
    """Pitch damping derivative Cmq (1/rad) at ``mach``, linear in Mach; 0 when the table has none."""
    if not table.cmq_per_rad:
        return 0.0
    return float(np.interp(mach, table.mach, table.cmq_per_rad))


def cl_beta_at(table: AeroTable, mach: float) -> float:
    """Roll moment derivative Cl_beta (1/rad) at ``mach``, linear in Mach; 0 when the table has none."""
    if not table.cl_beta_per_rad:
        return 0.0
    return float(np.interp(mach, table.mach, table.cl_beta_per_rad))


def nearby_machs(table: AeroTable, mach: float, count: int = 5) -> tuple[float, ...]:
    """The ``count`` Mach breakpoints of ``table`` closest to ``mach``, in increasing order."""
    breakpoints = np.asarray(table.mach, float)
    order = np.argsort(np.abs(breakpoints - mach), kind="stable")[:count]
    return tuple(float(m) for m in np.sort(breakpoints[order]))
