"""Conic (two-body) state extrapolation by universal variables: the coast that the powered-flight
guidance integrates gravity over (:mod:`robustlv.sim6dof.upfg`).

Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., sec. 2.3, algorithm 8 (KEPLER).
With ``r0 = |r_0|``, ``sigma0 = r_0 . v_0 / sqrt(mu)``, ``alpha = 2 / r0 - v0^2 / mu`` (the reciprocal
of the semi-major axis) and ``psi = alpha chi^2``, the universal anomaly ``chi`` of the time ``dt``
solves Kepler's equation

    sqrt(mu) dt = chi^3 c3(psi) + sigma0 chi^2 c2(psi) + r0 chi (1 - psi c3(psi)),

by Newton's method (its derivative is the radius ``r = chi^2 c2 + sigma0 chi (1 - psi c3) + r0 (1 - psi c2)``),
with the Stumpff functions ``c2 = (1 - cos sqrt(psi)) / psi``, ``c3 = (sqrt(psi) - sin sqrt(psi)) / psi^1.5``
(their hyperbolic forms for ``psi < 0``, the series' ``1/2``, ``1/6`` at 0). Then the Lagrange coefficients

    f = 1 - chi^2 c2 / r0,   g = dt - chi^3 c3 / sqrt(mu),
    f' = sqrt(mu) chi (psi c3 - 1) / (r r0),   g' = 1 - chi^2 c2 / r,

give ``r = f r_0 + g v_0`` and ``v = f' r_0 + g' v_0``.
"""

import math

import numpy as np

NEWTON_TOLERANCE = 1e-9
NEWTON_ITERATIONS = 50


def stumpff(psi):
    """``(c2, c3)`` of ``psi`` (module docstring)."""
    if psi > 1e-6:
        s = math.sqrt(psi)
        return (1.0 - math.cos(s)) / psi, (s - math.sin(s)) / (s * psi)
    if psi < -1e-6:
        s = math.sqrt(-psi)
        return (math.cosh(s) - 1.0) / -psi, (math.sinh(s) - s) / (s * -psi)
    return 0.5 - psi / 24.0, 1.0 / 6.0 - psi / 120.0


def propagate(mu, r0_vec, v0_vec, dt):
    """Position and velocity ``dt`` after ``(r0_vec, v0_vec)`` on the conic of ``mu`` (module docstring)."""
    r0_vec, v0_vec = np.asarray(r0_vec, float), np.asarray(v0_vec, float)
    r0 = float(np.linalg.norm(r0_vec))
    sqrt_mu = math.sqrt(mu)
    sigma0 = float(r0_vec @ v0_vec) / sqrt_mu
    alpha = 2.0 / r0 - float(v0_vec @ v0_vec) / mu
    chi = sqrt_mu * dt * alpha if alpha > 1e-12 else sqrt_mu * dt / r0
    for _ in range(NEWTON_ITERATIONS):
        psi = alpha * chi * chi
        c2, c3 = stumpff(psi)
        r = chi * chi * c2 + sigma0 * chi * (1.0 - psi * c3) + r0 * (1.0 - psi * c2)
        step = (sqrt_mu * dt - chi ** 3 * c3 - sigma0 * chi * chi * c2 - r0 * chi * (1.0 - psi * c3)) / r
        chi += step
        if abs(step) < NEWTON_TOLERANCE * max(1.0, abs(chi)):
            break
    psi = alpha * chi * chi
    c2, c3 = stumpff(psi)
    r = chi * chi * c2 + sigma0 * chi * (1.0 - psi * c3) + r0 * (1.0 - psi * c2)
    f = 1.0 - chi * chi * c2 / r0
    g = dt - chi ** 3 * c3 / sqrt_mu
    f_dot = sqrt_mu * chi * (psi * c3 - 1.0) / (r * r0)
    g_dot = 1.0 - chi * chi * c2 / r
    return f * r0_vec + g * v0_vec, f_dot * r0_vec + g_dot * v0_vec
