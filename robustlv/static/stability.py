"""Static stability of the rigid vehicle: incidence partials, time to double, Cn-beta-dynamic and LCDP.

Moments are taken about the CG. Per radian of alpha the aerodynamic force
changes by ``Qbar S (0, 0, Cz_alpha)`` at the moment reference centre and the
moment by ``Qbar S L (0, Cm_alpha, 0)``; per radian of beta by
``Qbar S (0, Cy_beta, 0)`` and ``Qbar S L (Cl_beta, 0, Cn_beta)``. With the arm
``r = r_mrc - r_cg`` the angular-acceleration partials are
``J^-1 (Qbar S L c + r x dF)``; for an axisymmetric body on the x axis

    M_alpha = Qbar S (L Cm_alpha - (x_mrc - x_cg) Cz_alpha) / Iyy
    N_beta  = Qbar S (L Cn_beta  + (x_mrc - x_cg) Cy_beta) / Izz

The vehicle diverges in pitch when ``M_alpha > 0`` and in yaw when ``N_beta < 0``
(``beta = -psi`` for a fixed velocity vector).
"""

from __future__ import annotations

import math

import numpy as np

from robustlv.data.slice import SliceDataset


def incidence_partials(dataset: SliceDataset) -> tuple[np.ndarray, np.ndarray]:
    """Angular accelerations (roll, pitch, yaw) about the CG per radian of alpha and of beta.

    Returns
    -------
    per_alpha, per_beta : numpy.ndarray
        rad/s^2 per rad (see the module docstring).
    per_alpha_z, per_beta_y : float
        Normal (z) acceleration per rad of alpha and side (y) acceleration per rad of beta (ft/s^2).
    """
    aero, qs = dataset.aero, dataset.flight.qbar_psf * dataset.aero.ref_area_ft2
    arm = np.asarray(aero.mrc_ft, float) - np.asarray(dataset.mass.cg_ft, float)
    j = dataset.mass.inertia_matrix()
    force_alpha = qs * np.array([0.0, 0.0, aero.cz_alpha_per_rad])
    force_beta = qs * np.array([0.0, aero.cy_beta_per_rad, 0.0])
    moment_alpha = qs * aero.ref_length_ft * np.array([0.0, aero.cm_alpha_per_rad, 0.0]) + np.cross(arm, force_alpha)
    moment_beta = (qs * aero.ref_length_ft * np.array([aero.cl_beta_per_rad, 0.0, aero.cn_beta_per_rad])
                   + np.cross(arm, force_beta))
    m = dataset.mass.mass_slug
    return (np.linalg.solve(j, moment_alpha), np.linalg.solve(j, moment_beta), force_alpha[2] / m,
            force_beta[1] / m)


def time_to_double(divergence_per_s2: float) -> float:
    """Time for a static divergence to double: T2 = ln 2 / sqrt(M_alpha) (s); infinite when stable.

    ``divergence_per_s2`` is M_alpha in pitch or -N_beta in yaw: the rigid attitude obeys
    ``theta'' = M_alpha theta``, whose growing solution ``exp(sqrt(M_alpha) t)`` doubles in T2.
    """
    if divergence_per_s2 <= 0:
        return math.inf
    return math.log(2.0) / math.sqrt(divergence_per_s2)


def cn_beta_about_cg(dataset: SliceDataset) -> float:
    """Yaw-moment derivative about the CG: Cn_beta + (x_mrc - x_cg) Cy_beta / L (1/rad)."""
    aero = dataset.aero
    arm = aero.mrc_ft[0] - dataset.mass.cg_ft[0]
    return aero.cn_beta_per_rad + arm * aero.cy_beta_per_rad / aero.ref_length_ft


def cn_beta_dynamic(dataset: SliceDataset) -> float:
    """Dynamic directional stability: Cn_beta,dyn = Cn_beta cos(alpha) - (Izz / Ixx) Cl_beta sin(alpha).

    Moul and Paulson's departure criterion (NACA RM L58E16, 1958), with Cn_beta about the
    CG. A negative value means the vehicle diverges in yaw without control.
    """
    alpha = math.radians(dataset.flight.alpha_deg)
    ratio = dataset.mass.izz_slug_ft2 / dataset.mass.ixx_slug_ft2
    return cn_beta_about_cg(dataset) * math.cos(alpha) - ratio * dataset.aero.cl_beta_per_rad * math.sin(alpha)


def lateral_control_departure(dataset: SliceDataset, yaw_per_roll_command: float,
                              roll_per_roll_command: float) -> float:
    """LCDP normalised by Cn_beta: 1 - (Cl_beta / Cn_beta) (N_da / L_da).

    Weissman's lateral control departure parameter (J. Aircraft 12(12), 1975, and AFFDL-TR-72-139)
    is ``LCDP = Cn_beta - Cl_beta Cn_da / Cl_da``, with ``da`` the roll control; here the roll
    control is the mixing's roll command and ``Cn_da / Cl_da`` the ratio of the yaw to the
    roll moment it makes (``N_da / L_da = Izz r_dot / (Ixx p_dot)`` per unit roll demand).
    Divided by Cn_beta (about the CG) the value is 1 when rolling adds no yaw divergence,
    the ideal, and is below 0 when roll control reverses the directional stability.
    """
    if dataset.aero.cl_beta_per_rad == 0.0:
        return 1.0
    n_over_l = (dataset.mass.izz_slug_ft2 * yaw_per_roll_command) / (dataset.mass.ixx_slug_ft2
                                                                     * roll_per_roll_command)
    return 1.0 - dataset.aero.cl_beta_per_rad / cn_beta_about_cg(dataset) * n_over_l
