"""Aerodynamic forces and moments from six coefficient tables over (Mach, alpha, beta) (reference 6.8.2).

The case's stage tables give ``CA``, ``CZ`` and ``Cm`` over (Mach, incidence) for a body of
revolution; the six tables over (Mach, alpha, beta) follow from its symmetry
(:class:`robustlv.data.tables.AeroTable`): ``CA(M, alpha, beta) = CA(M, alpha_t)`` with the total
incidence ``alpha_t = sqrt(alpha^2 + beta^2)``, ``CZ = CZ(M, alpha)``, ``CY = CZ(M, beta)``,
``Cm = Cm(M, alpha)``, ``Cn = -Cm(M, beta)``, ``Cl = 0``. Outside the breakpoints the tables
hold their edge values. Forces in body axes ``F = Q S (-CA, CY, CZ)``; moments about the
moment reference centre ``Q S L (Cl, Cm + Cmq q L/(2V), Cn + Cnr r L/(2V))``, moved to the
CG by ``M_cg = M_mrc + (r_mrc - r_cg) x F``.
"""

import dataclasses
import math

import numpy as np

from robustlv.sim6dof.vectors import cross

COEFFICIENTS = ("ca", "cy", "cz", "cl", "cm", "cn")


@dataclasses.dataclass(frozen=True)
class AeroTables:
    """Six coefficients on a (Mach, alpha, beta) grid, ``table[i_mach, i_alpha, i_beta, k]`` in the
    order of ``COEFFICIENTS``, with the reference geometry and the damping per Mach."""

    mach: np.ndarray
    alpha_rad: np.ndarray
    beta_rad: np.ndarray
    table: np.ndarray
    cmq_per_rad: np.ndarray
    ref_area_ft2: float
    ref_length_ft: float
    mrc_ft: np.ndarray


def aero_tables(table, scales):
    """The :class:`AeroTables` of a case's :class:`robustlv.data.tables.AeroTable` (module docstring),
    the coefficients multiplied by ``scales`` (:class:`robustlv.sim6dof.parameters.AeroScales`)."""
    alpha = np.radians(table.alpha_deg)
    ca, cz, cm = (np.asarray(getattr(table, n), float) for n in ("ca", "cz", "cm"))
    grid = np.zeros((len(table.mach), len(alpha), len(alpha), 6))
    for i in range(len(table.mach)):
        for j, a in enumerate(alpha):
            for k, b in enumerate(alpha):
                total = min(math.hypot(a, b), alpha[-1])
                grid[i, j, k] = (scales.ca_scale * np.interp(total, alpha, ca[i]), scales.cn_scale * cz[i, k],
                                 scales.cn_scale * cz[i, j], 0.0, scales.cm_scale * cm[i, j],
                                 -scales.cm_scale * cm[i, k])
    cmq = np.asarray(table.cmq_per_rad if table.cmq_per_rad else [0.0] * len(table.mach), float)
    return AeroTables(np.asarray(table.mach, float), alpha, alpha.copy(), grid, cmq, table.ref_area_ft2,
                      table.ref_length_ft, np.asarray(table.mrc_ft, float))


def _bracket(grid, x):
    k = min(max(int(np.searchsorted(grid, x)) - 1, 0), len(grid) - 2)
    w = min(max((x - grid[k]) / (grid[k + 1] - grid[k]), 0.0), 1.0)
    return k, w


def coefficients(tables, mach, alpha_rad, beta_rad):
    """The six coefficients at one point, trilinear between the breakpoints (clamped at the edges)."""
    i, wi = _bracket(tables.mach, mach)
    j, wj = _bracket(tables.alpha_rad, alpha_rad)
    k, wk = _bracket(tables.beta_rad, beta_rad)
    cube = tables.table[i:i + 2, j:j + 2, k:k + 2]
    face = cube[0] + wi * (cube[1] - cube[0])
    edge = face[0] + wj * (face[1] - face[0])
    return edge[0] + wk * (edge[1] - edge[0])


def aero_loads(tables, mach, alpha_rad, beta_rad, qbar_psf, airspeed_ft_s, rates_rad_s, cg_ft):
    """Force (lbf) and moment about the CG (ft lbf), body axes (module docstring)."""
    ca, cy, cz, cl, cm, cn = coefficients(tables, mach, alpha_rad, beta_rad)
    qs = qbar_psf * tables.ref_area_ft2
    length = tables.ref_length_ft
    damping = float(np.interp(mach, tables.mach, tables.cmq_per_rad)) * length / (2.0 * max(airspeed_ft_s, 1.0))
    force = qs * np.array([-ca, cy, cz])
    moment = qs * length * np.array([cl, cm + damping * rates_rad_s[1], cn + damping * rates_rad_s[2]])
    arm = tables.mrc_ft - cg_ft
    return force, moment + cross(arm, force)
