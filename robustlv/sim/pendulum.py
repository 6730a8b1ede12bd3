"""The non-linear spherical-pendulum slosh model (reference sections 5.2 and 5.5) as a simulation block.

A slosh mass ``m`` hangs from a pivot on the tank centreline by a string of
length ``l``. In the pivot frame (body axes, frozen in attitude as the linear
vehicle is) it feels the effective gravity ``-A``, ``A = (A_x, a_y, a_z)`` the
specific force at the tank: the axial acceleration and the vehicle's
``aslosh_<tank>_y``, ``aslosh_<tank>_z``. With the angles of the reference,
``theta`` from the -x axis and ``phi`` about x, the mass is at
``r = l (-cos theta, sin theta cos phi, -sin theta sin phi)``; Lagrange's
equations with the viscous force ``-D r'`` (``D = 2 zeta w m``, ``w^2 = A_x / l``)
are the reference's equations 2 and 5:

``theta'' = phi'^2 cos theta sin theta - (A_x / l) sin theta - (A_xi / l) cos theta - (D/m) theta'``,
``phi'' = -2 theta' phi' cos theta / sin theta + A_t / (l sin theta) - (D/m) phi'``,

``A_xi = a_y cos phi - a_z sin phi``, ``A_t = a_y sin phi + a_z cos phi``.
They are integrated here in the equivalent Cartesian form, which has no
singularity at ``theta = 0`` (where the mass swings through the centreline):
states the lateral position ``y, z`` and velocity of the mass, with
``x = -sqrt(l^2 - y^2 - z^2)``, and

``r'' = -A - (D/m) r' + lambda r``,  ``lambda = (r . A - |r'|^2) / l^2``

(the string tension per unit mass is ``-lambda l``). The force of the mass on
the vehicle is minus its mass times its specific force (reference: "mass x
inertial acceleration"), ``F = -m (A + r'') = m ((D/m) r' - lambda r)``, applied
at the mass: on the external-slosh vehicle the lateral force at the slosh point
(``fslosh_*``) and the couple ``delta x F`` (``mslosh_*``) of its offset
``delta = (l + x, y, z)`` from the point at rest. At small angles these are the
spring-mass equations of :mod:`robustlv.sim.slosh` with ``w_s^2 = A_x / l``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.sim.errors import SimulationError
from robustlv.sim.slosh import slosh_inputs, slosh_outputs
from robustlv.vehicle import slosh_frequency_at


def pendulum_position(length_ft, theta_rad, phi_rad, theta_dot_rad_s=0.0, phi_dot_rad_s=0.0):
    """Lateral position and velocity ``(y, z, y', z')`` of the mass (ft, ft/s); reference 5.2 kinematics.

    ``Y_s = l sin theta cos phi``, ``Z_s = -l sin theta sin phi`` and their derivatives.
    """
    r, th, ph = length_ft, theta_rad, phi_rad
    return np.array([r * np.sin(th) * np.cos(ph), -r * np.sin(th) * np.sin(ph),
                     r * theta_dot_rad_s * np.cos(th) * np.cos(ph) - r * phi_dot_rad_s * np.sin(th) * np.sin(ph),
                     -r * theta_dot_rad_s * np.cos(th) * np.sin(ph) - r * phi_dot_rad_s * np.sin(th) * np.cos(ph)])


def pendulum_angles(length_ft, y, z, ydot, zdot):
    """``(theta, phi, theta', phi')`` (rad, rad/s) of lateral positions and velocities (arrays alike).

    Inverse of :func:`pendulum_position`: ``sin theta = rho / l`` with ``rho = sqrt(y^2 + z^2)``,
    ``phi = atan2(-z, y)``, ``phi' = (z y' - y z') / rho^2``, ``theta' = rho' / (l cos theta)``.
    """
    y, z, ydot, zdot = (np.asarray(v, float) for v in (y, z, ydot, zdot))
    rho2 = y * y + z * z
    rho = np.sqrt(rho2)
    theta = np.arcsin(np.clip(rho / length_ft, 0.0, 1.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        phi_dot = np.where(rho2 > 0, (z * ydot - y * zdot) / rho2, 0.0)
        theta_dot = np.where(rho > 0, (y * ydot + z * zdot) / (rho * length_ft * np.cos(theta)), 0.0)
    return theta, np.arctan2(-z, y), theta_dot, phi_dot


def pendulum_dynamics(length_ft, friction_per_s, lateral, specific_force):
    """Accelerations and specific force of the spherical pendulum in Cartesian form (module docstring).

    Parameters
    ----------
    length_ft, friction_per_s : float
        ``l`` and ``D/m``.
    lateral : array_like
        ``(y, z, y', z')`` of the mass relative to the pivot (ft, ft/s).
    specific_force : array_like
        ``A = (A_x, a_y, a_z)`` at the pivot (ft/s^2).

    Returns
    -------
    r, acceleration, reaction : numpy.ndarray
        The position ``(x, y, z)``, ``r''`` and ``-(A + r'')`` (the force on the vehicle per unit mass).
    """
    y, z, ydot, zdot = (float(v) for v in lateral)
    ax, ay, az = (float(v) for v in specific_force)
    l2 = length_ft * length_ft
    depth2 = l2 - y * y - z * z
    if depth2 <= 0:
        raise SimulationError("spherical pendulum", f"the mass at {math.sqrt(y * y + z * z):.4g} ft from the "
                              f"centreline, a string of {length_ft:g} ft", "theta below 90 deg")
    x = -math.sqrt(depth2)
    xdot = -(y * ydot + z * zdot) / x
    lam = (x * ax + y * ay + z * az - xdot * xdot - ydot * ydot - zdot * zdot) / l2
    reaction = np.array([friction_per_s * xdot - lam * x, friction_per_s * ydot - lam * y,
                         friction_per_s * zdot - lam * z])
    return np.array([x, y, z]), -reaction - np.array([ax, ay, az]), reaction


def mass_specific_force(pivot_specific_force, rate, rate_dot, length_ft, lateral):
    """The specific force the mass feels in a rotating vehicle: ``A`` of :func:`pendulum_dynamics` at the mass.

    In body axes turning at ``w`` the mass at ``r`` (from the pivot) moving at ``r'`` sees the pivot's specific
    force plus the frame's accelerations at ``r`` (Euler, centripetal and Coriolis):

        A = A_pivot + w' x r + w x (w x r) + 2 w x r'.

    At first order ``w' x r = -l w' x e_x``: the rotational acceleration at the mass station, which a
    spring-mass slosh model takes at the mass (``robustlv.vehicle.build_model``).

    Parameters
    ----------
    pivot_specific_force : array_like
        ``A_pivot`` (ft/s^2, body axes).
    rate, rate_dot : array_like
        ``w`` (rad/s) and ``w'`` (rad/s^2) of the body.
    length_ft : float
        ``l``.
    lateral : array_like
        ``(y, z, y', z')`` of the mass relative to the pivot (ft, ft/s).
    """
    y, z, ydot, zdot = (float(v) for v in lateral)
    x = -math.sqrt(max(length_ft * length_ft - y * y - z * z, 0.0))
    xdot = -(y * ydot + z * zdot) / x if x else 0.0
    r, v = np.array([x, y, z]), np.array([xdot, ydot, zdot])
    w, wdot = np.asarray(rate, float), np.asarray(rate_dot, float)
    return np.asarray(pivot_specific_force, float) + np.cross(wdot, r) + np.cross(w, np.cross(w, r)) \
        + 2.0 * np.cross(w, v)


@dataclasses.dataclass(frozen=True)
class SphericalPendulum:
    """One tank's spherical pendulum as a simulation block (:mod:`robustlv.sim.simulator`).

    Attributes
    ----------
    tank : str
        Tank name in the signal names.
    mass_slug, length_ft, damping, axial_accel_ft_s2 : float
        ``m``, ``l``, ``zeta`` and ``A_x``.
    initial : tuple
        ``(theta0, phi0, theta_dot0, phi_dot0)`` (rad, rad/s).
    """

    tank: str
    mass_slug: float
    length_ft: float
    damping: float
    axial_accel_ft_s2: float
    initial: tuple = (0.0, 0.0, 0.0, 0.0)

    sample_s = None

    @property
    def name(self) -> str:
        return f"pendulum_{self.tank}"

    @property
    def frequency_rad_s(self) -> float:
        """Small-angle frequency ``sqrt(A_x / l)``."""
        return float(np.sqrt(self.axial_accel_ft_s2 / self.length_ft))

    @property
    def states(self) -> tuple[str, ...]:
        t = self.tank
        return (f"pendulum_{t}_y", f"pendulum_{t}_z", f"pendulum_{t}_ydot", f"pendulum_{t}_zdot")

    @property
    def inputs(self) -> tuple[str, ...]:
        return slosh_inputs(self.tank)

    @property
    def outputs(self) -> tuple[str, ...]:
        return slosh_outputs(self.tank)

    def initial_state(self) -> np.ndarray:
        return pendulum_position(self.length_ft, *self.initial)

    def initial_mode(self) -> None:
        return None

    def _solve(self, x, u):
        return pendulum_dynamics(self.length_ft, 2.0 * self.damping * self.frequency_rad_s, x,
                                 (self.axial_accel_ft_s2, u[0], u[1]))

    def derivative(self, t: float, x: np.ndarray, u: np.ndarray, mode: None) -> np.ndarray:
        _, acceleration, _ = self._solve(x, u)
        return np.array([x[2], x[3], acceleration[1], acceleration[2]])

    def output(self, t: float, x: np.ndarray, u: np.ndarray, mode: None) -> np.ndarray:
        r, _, reaction = self._solve(x, u)
        fx, fy, fz = self.mass_slug * reaction
        dx, dy, dz = self.length_ft + r[0], r[1], r[2]
        return np.array([fy, fz, dz * fx - dx * fz, dx * fy - dy * fx])


def spherical_pendulums(dataset: SliceDataset, *, length_ft: Mapping[str, float] | None = None,
                        initial: Mapping[str, tuple[float, float, float, float]] | None = None
                        ) -> tuple[SphericalPendulum, ...]:
    """The slice's slosh tanks as :class:`SphericalPendulum` blocks.

    Parameters
    ----------
    dataset : SliceDataset
        Its slosh masses, damping ratios and axial acceleration.
    length_ft : dict, optional
        Tank name to pendulum length; default ``A_x / w_s^2``, the length whose small-angle
        frequency is the slice's slosh frequency (:func:`robustlv.vehicle.slosh_frequency_at`).
    initial : dict, optional
        Tank name to ``(theta0, phi0, theta_dot0, phi_dot0)`` (rad, rad/s).
    """
    length_ft, initial = dict(length_ft or {}), dict(initial or {})
    names = {t.name for t in dataset.slosh}
    for what, given in (("length", length_ft), ("initial angles", initial)):
        unknown = sorted(set(given) - names)
        if unknown:
            raise SimulationError(f"pendulum {what}", f"the tanks {unknown}", f"tanks of {dataset.name} among "
                                  f"{sorted(names)}")
    ax = dataset.flight.axial_accel_ft_s2
    blocks = []
    for t in dataset.slosh:
        length = length_ft.get(t.name, ax / slosh_frequency_at(t, dataset.flight) ** 2)
        if length <= 0:
            raise SimulationError(f"pendulum of {t.name}", f"a length of {length:g} ft", "a positive length")
        blocks.append(SphericalPendulum(t.name, t.mass_slug, float(length), t.damping, ax,
                                        tuple(float(v) for v in initial.get(t.name, (0.0, 0.0, 0.0, 0.0)))))
    return tuple(blocks)
