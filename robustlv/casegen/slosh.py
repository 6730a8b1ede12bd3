"""First slosh mode of a flat-bottomed cylindrical tank by the pendulum analogy.

For liquid of depth h in a cylinder of radius R the first antisymmetric mode
(xi_1 = 1.841, first zero of J1') has, after Abramson (NASA SP-106, 1966,
chapter 6) and Dodge (SwRI, 2000, Table 3.1),

    m_1 / m_liquid = 2 tanh(xi_1 h / R) / (xi_1 (xi_1^2 - 1) h / R)
    H_1 = h / 2 - (2 R / xi_1) tanh(xi_1 h / (2 R))

with H_1 the height of the sloshing mass above the CG of the liquid at rest.
The pendulum that gives the case's 1-g frequency w_1g has length
l = g0 / w_1g^2 and hangs from a hinge l above the sloshing mass; in flight the
frequency scales as w_1g sqrt(a_axial / g0).
"""

import dataclasses
import math

from robustlv.casegen.atmosphere import G0_FT_S2
from robustlv.casegen.mass_properties import liquid_height_ft, tank_loads

XI_1 = 1.8412


@dataclasses.dataclass(frozen=True)
class SloshMode:
    """Pendulum parameters of one tank at one fill level."""

    name: str
    mass_slug: float
    position_x_ft: float
    frequency_1g_rad_s: float
    pendulum_length_ft: float
    hinge_x_ft: float
    tank_radius_ft: float


def slosh_mass_fraction(height_ft, radius_ft):
    """Sloshing fraction m_1 / m_liquid of the first mode (module docstring)."""
    if height_ft <= 0:
        return 0.0
    ratio = height_ft / radius_ft
    return 2.0 * math.tanh(XI_1 * ratio) / (XI_1 * (XI_1 ** 2 - 1.0) * ratio)


def slosh_mass_height_ft(height_ft, radius_ft):
    """Height H_1 of the sloshing mass above the CG of the liquid (module docstring)."""
    return 0.5 * height_ft - 2.0 * radius_ft / XI_1 * math.tanh(XI_1 * height_ft / (2.0 * radius_ft))


def stage_slosh_modes(description, stage_number, remaining_fraction):
    """First slosh mode of each tank of a stage with ``remaining_fraction`` of its usable load left (none for a
    solid stage)."""
    stage = description.stage(stage_number)
    if not stage.tanks:
        return ()
    loads = tank_loads(description, stage_number, remaining_fraction)
    omega = stage.slosh_frequency_1g_rad_s
    length = G0_FT_S2 / omega ** 2
    modes = []
    for tank in stage.tanks:
        liquid = loads[tank.name]
        height = liquid_height_ft(description, tank, liquid)
        x = tank.aft_x_ft + 0.5 * height + slosh_mass_height_ft(height, tank.radius_ft)
        modes.append(SloshMode(name=tank.name, mass_slug=liquid * slosh_mass_fraction(height, tank.radius_ft),
                               position_x_ft=x, frequency_1g_rad_s=omega, pendulum_length_ft=length,
                               hinge_x_ft=x + length, tank_radius_ft=tank.radius_ft))
    return tuple(modes)
