"""Variable-mass rigid body in Earth-centred, Earth-fixed coordinates with quaternion attitude.

State ``(r, v, q, w, m)``: ECEF position ``r`` and velocity ``v`` relative to the
rotating Earth (ECEF axes), the quaternion ``q`` of the body frame in ECEF
(:mod:`robustlv.sim6dof.quaternion`), the body rate ``w`` relative to inertial
space in body axes, and the mass ``m``. With ``F`` the non-gravitational force
in body axes, ``M`` the moment about the CG, ``J`` the inertia about the CG and
``Omega`` the Earth's rotation vector (the equations of the "Custom Variable
Mass 6DOF ECEF (Quaternion)" block of the reference document's section 6.1, as
in Stevens, Lewis & Johnson, *Aircraft Control and Simulation*, 3rd ed., sec. 1.7)::

    r' = v
    v' = C(q) F / m + g(r) - 2 Omega x v - Omega x (Omega x r)
    q' = q (x) (0, w - C(q)^T Omega) / 2
    J w' = M - w x (J w) - J' w
    m' = -m_dot

The thrust already holds the momentum of the exhaust, so the mass flow enters
only through ``m`` and ``J'``.
"""

import numpy as np

from robustlv.sim6dof import quaternion
from robustlv.sim6dof.gravity import gravity_ft_s2
from robustlv.sim6dof.vectors import cross

POSITION, VELOCITY, ATTITUDE, RATE, MASS = slice(0, 3), slice(3, 6), slice(6, 10), slice(10, 13), 13
SIZE = 14


def body_derivative(earth, state, force_body, moment_body, inertia, inertia_rate, mass_rate):
    """Time derivative of the 14 rigid-body states (module docstring).

    Parameters
    ----------
    earth : Earth
    state : numpy.ndarray
        ``(r, v, q, w, m)``.
    force_body, moment_body : numpy.ndarray
        Non-gravitational force (lbf) and moment about the CG (ft lbf), body axes.
    inertia, inertia_rate : numpy.ndarray
        ``J`` and ``J'`` (3x3, slug ft^2 and slug ft^2/s).
    mass_rate : float
        ``m'`` (slug/s, negative while burning).
    """
    r, v, q, w, m = state[POSITION], state[VELOCITY], state[ATTITUDE], state[RATE], state[MASS]
    c = quaternion.to_matrix(q)
    omega = earth.omega
    out = np.empty(SIZE)
    out[POSITION] = v
    out[VELOCITY] = (c @ force_body) / m + gravity_ft_s2(earth, r) - 2.0 * cross(omega, v) \
        - cross(omega, cross(omega, r))
    out[ATTITUDE] = quaternion.rate(q, w - c.T @ omega)
    out[RATE] = np.linalg.solve(inertia, moment_body - cross(w, inertia @ w) - inertia_rate @ w)
    out[MASS] = mass_rate
    return out
