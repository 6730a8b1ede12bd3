"""The 6-DOF linearised about the flown trajectory at a time, loop open, against the slice's linear model.

At a snapshot ``(x0, inputs)`` of the flight the gimbal angles, commands, RCS and gust are held (loop open,
the actuators frozen: they are inputs of the linear model) and the mass is frozen (the linear model is a time
slice). The state is reduced to ``z = (dr, dv, dtheta, dw, slosh)`` with the attitude as a small rotation of
the body, ``q = q0 (x) (1, dtheta/2)``, and mapped back by ``dtheta' = 2 vec(q* (x) q')``. The Jacobian
``dz'/dz`` is taken by central differences of the compiled right-hand side
(:func:`robustlv.sim6dof.flight.kernel_rates`), with steps of 1 ft, 1e-3 ft/s, 1e-6 rad, 1e-6 rad/s and
1e-5 ft (ft/s) for the slosh masses.

Its eigenvalues hold the rigid-body and slosh poles of
:func:`robustlv.vehicle.build_model` (rigid body and slosh, no flex) plus the slow modes of the trajectory
(position, speed, the orbit), which the frozen-speed linear model has not. Each linear-model pole above
``MIN_POLE_RAD_S`` in magnitude is matched to the nearest 6-DOF pole.
"""

import dataclasses

import numpy as np

from robustlv.sim6dof import quaternion
from robustlv.sim6dof.flight import kernel_rates
from robustlv.vehicle import build_model

MIN_POLE_RAD_S = 0.05
STEPS = (1.0, 1e-3, 1e-6, 1e-6, 1e-5)


@dataclasses.dataclass(frozen=True)
class PoleMatch:
    """One linear-model pole, the nearest 6-DOF pole, and what the pole is (``rigid`` or ``slosh``)."""

    kind: str
    linear: complex
    six_dof: complex

    @property
    def relative_difference(self):
        return abs(self.six_dof - self.linear) / abs(self.linear)


def _state(x0, z, n_t):
    x = x0.copy()
    x[0:6] += z[0:6]
    dq = np.concatenate([[1.0], 0.5 * z[6:9]])
    q = quaternion.multiply(x0[6:10], dq)
    x[6:10] = q / np.linalg.norm(q)
    x[10:13] += z[9:12]
    x[14:14 + 4 * n_t] += z[12:12 + 4 * n_t]
    return x


def _reduced_rate(vehicle, phase, held, t, x0, z):
    n_t = phase.n_tanks
    x = _state(x0, z, n_t)
    xdot, _ = kernel_rates(vehicle, phase, held, t, x)
    return np.concatenate([xdot[0:6], 2.0 * quaternion.multiply(quaternion.conjugate(x[6:10]), xdot[6:10])[1:],
                           xdot[10:13], xdot[14:14 + 4 * n_t]])


def jacobian(vehicle, snapshot):
    """``dz'/dz`` at a :attr:`Flight.snapshots` entry (module docstring)."""
    x0, phase, held, t = snapshot
    n = 12 + 4 * phase.n_tanks
    steps = np.concatenate([np.full(3, STEPS[0]), np.full(3, STEPS[1]), np.full(3, STEPS[2]), np.full(3, STEPS[3]),
                            np.full(4 * phase.n_tanks, STEPS[4])])
    columns = []
    for j in range(n):
        dz = np.zeros(n)
        dz[j] = steps[j]
        columns.append((_reduced_rate(vehicle, phase, held, t, x0, dz)
                        - _reduced_rate(vehicle, phase, held, t, x0, -dz)) / (2.0 * steps[j]))
    return np.column_stack(columns)


def compare_poles(vehicle, snapshot, dataset):
    """The :class:`PoleMatch` of every rigid and slosh pole of ``dataset``'s linear model at the snapshot."""
    six_dof = np.linalg.eigvals(jacobian(vehicle, snapshot))
    rigid = build_model(dataset, slosh=False, flex=False).poles()
    matches = []
    for pole in build_model(dataset, slosh=True, flex=False).poles():
        if abs(pole) < MIN_POLE_RAD_S:
            continue
        kind = "rigid" if np.min(np.abs(rigid - pole)) < 0.05 * abs(pole) else "slosh"
        nearest = six_dof[np.argmin(np.abs(six_dof - pole))]
        matches.append(PoleMatch(kind, complex(pole), complex(nearest)))
    return matches
