"""Mass, CG, inertia and slosh parameters of the flying vehicle, scheduled with its mass.

The tables are those of the case generator's mass model
(``robustlv.casegen.mass_properties.mass_state`` of the lumped items at a fill
level, and ``robustlv.casegen.slosh.stage_slosh_modes``), sampled at fill levels
from empty to full and interpolated linearly in vehicle mass: the reference's
Figures 6.3 and 6.4 ("moments of inertia are scheduled as a function of vehicle mass").
"""

import dataclasses

import numpy as np

from robustlv.casegen.mass_properties import mass_state, vehicle_items
from robustlv.casegen.slosh import stage_slosh_modes

FILL_LEVELS = np.linspace(0.0, 1.0, 41)


@dataclasses.dataclass(frozen=True)
class MassSchedule:
    """One configuration (a stage flying, fairing on or off): columns over increasing vehicle mass.

    Attributes
    ----------
    mass_slug, cg_x_ft, ixx_slug_ft2, iyy_slug_ft2 : numpy.ndarray
        Vehicle mass, CG station and inertias about the CG (``izz = iyy``: an axisymmetric vehicle).
    tanks : tuple of str
        Tank names of the flying stage.
    slosh_mass_slug, slosh_x_ft, pendulum_length_ft, hinge_x_ft : numpy.ndarray
        Per tank (rows) over the mass columns: the first slosh mode's mass, station, pendulum
        length and pivot station.
    """

    mass_slug: np.ndarray
    cg_x_ft: np.ndarray
    ixx_slug_ft2: np.ndarray
    iyy_slug_ft2: np.ndarray
    tanks: tuple
    slosh_mass_slug: np.ndarray
    slosh_x_ft: np.ndarray
    pendulum_length_ft: np.ndarray
    hinge_x_ft: np.ndarray

    @property
    def dry_mass_slug(self):
        """Mass with no usable propellant left (residuals kept)."""
        return float(self.mass_slug[0])

    @property
    def full_mass_slug(self):
        return float(self.mass_slug[-1])

    def at(self, mass_slug):
        """``(cg_x, ixx, iyy, d iyy/dm, d ixx/dm)`` at vehicle mass ``mass_slug``."""
        m = self.mass_slug
        k = min(max(int(np.searchsorted(m, mass_slug)) - 1, 0), len(m) - 2)
        w = (mass_slug - m[k]) / (m[k + 1] - m[k])
        dm = m[k + 1] - m[k]

        def lerp(c):
            return c[k] + w * (c[k + 1] - c[k])

        return (lerp(self.cg_x_ft), lerp(self.ixx_slug_ft2), lerp(self.iyy_slug_ft2),
                (self.iyy_slug_ft2[k + 1] - self.iyy_slug_ft2[k]) / dm,
                (self.ixx_slug_ft2[k + 1] - self.ixx_slug_ft2[k]) / dm)

    def slosh_at(self, mass_slug):
        """Per tank ``(mass, station, pendulum length, pivot station)`` at vehicle mass ``mass_slug``."""
        m = self.mass_slug
        k = min(max(int(np.searchsorted(m, mass_slug)) - 1, 0), len(m) - 2)
        w = (mass_slug - m[k]) / (m[k + 1] - m[k])
        return tuple(c[:, k] + w * (c[:, k + 1] - c[:, k]) for c in
                     (self.slosh_mass_slug, self.slosh_x_ft, self.pendulum_length_ft, self.hinge_x_ft))


def mass_schedule(description, stage_number, fairing_on):
    """The :class:`MassSchedule` of ``description`` flying stage ``stage_number``."""
    states = [mass_state(vehicle_items(description, stage_number, f, fairing_on)) for f in FILL_LEVELS]
    modes = [stage_slosh_modes(description, stage_number, f) for f in FILL_LEVELS]

    def column(name):
        return np.array([getattr(s, name) for s in states])

    def tank_column(name):
        return np.array([[getattr(m[i], name) for m in modes] for i in range(len(modes[0]))])

    return MassSchedule(column("mass_slug"), column("cg_x_ft"), column("ixx_slug_ft2"), column("iyy_slug_ft2"),
                        tuple(m.name for m in modes[0]), tank_column("mass_slug"), tank_column("position_x_ft"),
                        tank_column("pendulum_length_ft"), tank_column("hinge_x_ft"))
