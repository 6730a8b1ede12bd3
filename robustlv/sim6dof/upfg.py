"""Closed-loop stage-2 ascent guidance: Unified Powered Flight Guidance (UPFG), the Space Shuttle's powered
explicit guidance, in its standard-ascent mode for one constant-thrust stage.

Sources: T. J. Brand, D. W. Brown, J. P. Higgins, *Space Shuttle GN&C Equation Document No. 24: Unified
Powered Flight Guidance*, C. S. Draper Laboratory, 1973 (NASA NTRS 19740004402), and W. McHenry, T. Brand,
A. Long, B. Cockrell, J. Thibodeau, "Space Shuttle Ascent Guidance, Navigation, and Control", *J. Astronaut.
Sci.* 27 (1), 1979. The blocks below are the document's, in ECI, with the state known (the flight's
navigation is the truth) and the thrust, exhaust velocity and mass of the stage's model.

The thrust direction follows the linear-tangent law (optimal for a vacuum stage in a uniform field:
Bryson and Ho, *Applied Optimal Control*, sec. 2.7)

    i_F(t) = unit(lambda + lambda_dot (t - t_lambda)),

re-targeted every major cycle from the velocity to be gained ``v_go`` and the position to be gained ``r_go``:

1. Sensed velocity: ``v_go -= dv_sensed``, ``dv_sensed = v - v_prev - (g(r) + g(r_prev)) dt / 2`` (the
   non-gravitational velocity change since the last cycle, central gravity ``g``).
2. Burn time and thrust integrals of the stage (``F`` thrust, ``v_e`` exhaust velocity, ``m`` mass,
   ``tau = m v_e / F``): ``L = |v_go|``, ``t_go = tau (1 - exp(-L / v_e))``, ``J = tau L - v_e t_go``,
   ``S = -J + t_go L``, ``Q = S tau - v_e t_go^2 / 2``, ``P = Q tau - v_e t_go^3 / 6``, ``H = J t_go - Q``.
3. Turning rate: ``lambda = unit(v_go)``; ``r_grav *= (t_go / t_go,prev)^2``;
   ``r_go = r_d - (r + v t_go + r_grav)``, whose downrange component (along ``i_z = unit(r_d x i_y)``) is free
   and set so that ``lambda . r_go = S``, then ``r_go += r_bias``;
   ``lambda_dot = (r_go - S lambda) / (Q - S J / L)``, ``t_lambda = t + J / L``.
4. The thrust the steering gives, with ``phi = angle(i_F, lambda)`` and ``phi_dot = -phi L / J``:
   ``v_thrust = (L - L phi^2/2 - J phi phi_dot - H phi_dot^2/2) lambda - (L phi + J phi_dot) unit(lambda_dot)``,
   ``r_thrust = (S - S phi^2/2 - Q phi phi_dot - P phi_dot^2/2) lambda - (S phi + Q phi_dot) unit(lambda_dot)``;
   ``v_bias = v_go - v_thrust``, ``r_bias = r_go - r_thrust``.
5. Gravity over the burn: the conic coast (:func:`robustlv.sim6dof.kepler.propagate`) over ``t_go`` of
   ``r_c1 = r - r_thrust / 10 - v_thrust t_go / 30``, ``v_c1 = v + 1.2 r_thrust / t_go - v_thrust / 10``
   to ``(r_c2, v_c2)``: ``v_grav = v_c2 - v_c1``, ``r_grav = r_c2 - r_c1 - v_c1 t_go``.
6. Target: ``r_p = r + v t_go + r_grav + r_thrust`` projected on the target plane (normal ``i_y``),
   ``r_d = r_target unit(r_p)``, ``i_x = unit(r_d)``, ``i_z = i_x x i_y``,
   ``v_d = v_target (sin(gamma_d) i_x + cos(gamma_d) i_z)``; ``v_go = v_d - v - v_grav + v_bias``.

``i_y = -unit(h)`` of the target orbit (``h`` its angular momentum), so ``i_z`` points downrange. Guidance
starts by iterating the cycle at the engagement state until ``t_go`` settles (the document's pre-thrust
convergence), from ``r_d`` at the current position projected on the plane, ``v_go = v_d - v`` and
``r_grav = g(r) / 2`` (one second of gravity, scaled by ``t_go^2`` in block 3). Below ``TERMINAL_S`` of
``t_go`` the cycles stop (the solution is singular at ``t_go = 0``) and the last law flies on to the cut-off,
which the flight makes on the target orbit's energy.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from robustlv.sim6dof.kepler import propagate
from robustlv.sim6dof.orbit import NMI_FT
from robustlv.sim6dof.vectors import cross

CYCLE_S = 1.0
TERMINAL_S = 5.0
CONVERGENCE_S = 0.01
CONVERGENCE_ITERATIONS = 50


@dataclasses.dataclass(frozen=True)
class Target:
    """Cut-off conditions: radius, speed and flight-path angle at cut-off, and the plane's ``i_y``."""

    radius_ft: float
    speed_ft_s: float
    flight_path_rad: float
    plane_iy: np.ndarray


@dataclasses.dataclass(frozen=True)
class Stage:
    """The burning stage as guidance sees it: thrust and exhaust velocity (constant)."""

    thrust_lbf: float
    exhaust_velocity_ft_s: float


@dataclasses.dataclass(frozen=True)
class Solution:
    """One major cycle's result: its inputs for the next cycle and the steering law.

    Attributes
    ----------
    time_s : float
    position_ft, velocity_ft_s : numpy.ndarray
        The state the cycle ran at (ECI).
    vgo, rd, rgrav, rbias : numpy.ndarray
        ``v_go``, ``r_d``, ``r_grav``, ``r_bias`` of the module docstring.
    tgo_s : float
    lambda_, lambda_dot : numpy.ndarray
    t_lambda_s : float
    """

    time_s: float
    position_ft: np.ndarray
    velocity_ft_s: np.ndarray
    vgo: np.ndarray
    rd: np.ndarray
    rgrav: np.ndarray
    rbias: np.ndarray
    tgo_s: float
    lambda_: np.ndarray
    lambda_dot: np.ndarray
    t_lambda_s: float

    def direction(self, time_s):
        """``i_F`` at ``time_s`` (ECI, unit)."""
        return _unit(self.lambda_ + self.lambda_dot * (time_s - self.t_lambda_s))


def _unit(x):
    n = float(np.linalg.norm(x))
    return x / n if n > 0.0 else x


def _central_gravity(mu, r):
    rn = float(np.linalg.norm(r))
    return -mu * r / rn ** 3


def orbit_target(mu, equatorial_radius_ft, perigee_nmi, apogee_nmi, plane_normal):
    """Cut-off at the perigee of the target orbit (altitudes above the equatorial radius), horizontal, with
    the perigee speed ``sqrt(mu (2 / r_p - 1 / a))``, in the plane of unit angular momentum ``plane_normal``."""
    rp = equatorial_radius_ft + perigee_nmi * NMI_FT
    a = equatorial_radius_ft + 0.5 * (perigee_nmi + apogee_nmi) * NMI_FT
    return Target(rp, math.sqrt(mu * (2.0 / rp - 1.0 / a)), 0.0, -np.asarray(plane_normal, float))


def engage(mu, target, stage, time_s, r, v, mass_slug):
    """The converged first solution at the engagement state (module docstring)."""
    r, v = np.asarray(r, float), np.asarray(v, float)
    iy = target.plane_iy
    rd = target.radius_ft * _unit(r - float(r @ iy) * iy)
    vgo = target.speed_ft_s * _unit(cross(rd, iy)) - v
    solution = Solution(time_s, r, v, vgo, rd, 0.5 * _central_gravity(mu, r), np.zeros(3), 1.0, _unit(vgo),
                        np.zeros(3), time_s)
    for _ in range(CONVERGENCE_ITERATIONS):
        previous = solution.tgo_s
        solution = cycle(mu, target, stage, solution, time_s, r, v, mass_slug)
        if abs(solution.tgo_s - previous) < CONVERGENCE_S:
            break
    return solution


def cycle(mu, target, stage, previous, time_s, r, v, mass_slug):
    """One major cycle (blocks 1 to 6 of the module docstring) from the ``previous`` solution."""
    r, v = np.asarray(r, float), np.asarray(v, float)
    dt = time_s - previous.time_s
    sensed = v - previous.velocity_ft_s - 0.5 * dt * (_central_gravity(mu, r)
                                                      + _central_gravity(mu, previous.position_ft))
    vgo = previous.vgo - sensed
    ve = stage.exhaust_velocity_ft_s
    tau = mass_slug * ve / stage.thrust_lbf
    L = float(np.linalg.norm(vgo))
    tgo = tau * (1.0 - math.exp(-L / ve))
    J = tau * L - ve * tgo
    S = -J + tgo * L
    Q = S * tau - 0.5 * ve * tgo ** 2
    P = Q * tau - ve * tgo ** 3 / 6.0
    H = J * tgo - Q
    lam = _unit(vgo)
    rgrav = (tgo / previous.tgo_s) ** 2 * previous.rgrav
    rgo = previous.rd - (r + v * tgo + rgrav)
    iz = _unit(cross(previous.rd, target.plane_iy))
    rgo_xy = rgo - float(iz @ rgo) * iz
    rgo = rgo_xy + (S - float(lam @ rgo_xy)) / float(lam @ iz) * iz + previous.rbias
    lam_dot = (rgo - S * lam) / (Q - S * J / L)
    i_f = _unit(lam - lam_dot * J / L)
    phi = math.acos(max(-1.0, min(1.0, float(i_f @ lam))))
    phi_dot = -phi * L / J
    turn = _unit(lam_dot)
    v_thrust = (L - 0.5 * L * phi ** 2 - J * phi * phi_dot - 0.5 * H * phi_dot ** 2) * lam \
        - (L * phi + J * phi_dot) * turn
    r_thrust = (S - 0.5 * S * phi ** 2 - Q * phi * phi_dot - 0.5 * P * phi_dot ** 2) * lam \
        - (S * phi + Q * phi_dot) * turn
    v_bias = vgo - v_thrust
    r_bias = rgo - r_thrust
    r_c1 = r - 0.1 * r_thrust - (tgo / 30.0) * v_thrust
    v_c1 = v + 1.2 * r_thrust / tgo - 0.1 * v_thrust
    r_c2, v_c2 = propagate(mu, r_c1, v_c1, tgo)
    v_grav = v_c2 - v_c1
    rgrav = r_c2 - r_c1 - v_c1 * tgo
    iy = target.plane_iy
    rp = r + v * tgo + rgrav + r_thrust
    rp = rp - float(rp @ iy) * iy
    rd = target.radius_ft * _unit(rp)
    ix = _unit(rd)
    iz = cross(ix, iy)
    vd = target.speed_ft_s * (math.sin(target.flight_path_rad) * ix + math.cos(target.flight_path_rad) * iz)
    vgo = vd - v - v_grav + v_bias
    return Solution(time_s, r, v, vgo, rd, rgrav, r_bias, tgo, lam, lam_dot, time_s + J / L)
