"""Linear spring-mass slosh wrapped around the external-slosh vehicle (reference sections 5.1 and 5.3).

Per tank, the masses displaced ``y_s``, ``z_s`` from the tank centreline obey
``z_s'' + 2 zeta w_s z_s' + w_s^2 z_s = -a_z`` (and alike in y) with ``a_z`` the
specific force of the tank at the slosh point (the vehicle's ``aslosh_<tank>_z``)
and ``w_s = w_1g sqrt(A_x / g)``; they put back on the vehicle the forces
``F_z = m_s (w_s^2 z_s + 2 zeta w_s z_s')`` at the slosh point and the couples
``M_y = -m_s A_x z_s``, ``M_z = +m_s A_x y_s`` of the displaced mass under the
axial acceleration ``A_x``. These are the equations of the vehicle's internal
slosh (:mod:`robustlv.vehicle.model`), so the two simulations agree.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.vehicle import slosh_frequency_at


def slosh_inputs(tank):
    """Signals a slosh element of ``tank`` reads: the lateral accelerations at the tank (ft/s^2)."""
    return (f"aslosh_{tank}_y", f"aslosh_{tank}_z")


def slosh_outputs(tank):
    """Signals it writes: slosh forces (lbf) and moments (ft-lb) on the vehicle, the external-slosh ports."""
    return (f"fslosh_{tank}_y", f"fslosh_{tank}_z", f"mslosh_{tank}_y", f"mslosh_{tank}_z")


@dataclasses.dataclass(frozen=True)
class SpringMassSlosh:
    """One tank's spring-mass model as a simulation block (:mod:`robustlv.sim.simulator`).

    Attributes
    ----------
    tank : str
        Tank name in the signal names.
    mass_slug, frequency_rad_s, damping, axial_accel_ft_s2 : float
        ``m_s``, ``w_s``, ``zeta`` and ``A_x`` of the module docstring.
    """

    tank: str
    mass_slug: float
    frequency_rad_s: float
    damping: float
    axial_accel_ft_s2: float

    sample_s = None

    @property
    def name(self) -> str:
        return f"slosh_{self.tank}"

    @property
    def states(self) -> tuple[str, ...]:
        t = self.tank
        return (f"slosh_{t}_y", f"slosh_{t}_ydot", f"slosh_{t}_z", f"slosh_{t}_zdot")

    @property
    def inputs(self) -> tuple[str, ...]:
        return slosh_inputs(self.tank)

    @property
    def outputs(self) -> tuple[str, ...]:
        return slosh_outputs(self.tank)

    def initial_state(self) -> np.ndarray:
        return np.zeros(4)

    def initial_mode(self) -> None:
        return None

    def derivative(self, t: float, x: np.ndarray, u: np.ndarray, mode: None) -> np.ndarray:
        w, z = self.frequency_rad_s, self.damping
        y, ydot, zs, zdot = x
        return np.array([ydot, -w * w * y - 2 * z * w * ydot - u[0], zdot, -w * w * zs - 2 * z * w * zdot - u[1]])

    def output(self, t: float, x: np.ndarray, u: np.ndarray, mode: None) -> np.ndarray:
        w, z, m = self.frequency_rad_s, self.damping, self.mass_slug
        y, ydot, zs, zdot = x
        return np.array([m * (w * w * y + 2 * z * w * ydot), m * (w * w * zs + 2 * z * w * zdot),
                         -m * self.axial_accel_ft_s2 * zs, m * self.axial_accel_ft_s2 * y])


def spring_mass_slosh(dataset: SliceDataset) -> tuple[SpringMassSlosh, ...]:
    """The slice's slosh tanks as :class:`SpringMassSlosh` blocks (mass, frequency and damping of the dataset)."""
    flight = dataset.flight
    return tuple(SpringMassSlosh(t.name, t.mass_slug, float(slosh_frequency_at(t, flight)), t.damping,
                                 flight.axial_accel_ft_s2) for t in dataset.slosh)
