"""Mass properties of the vehicle as its tanks drain: mass, CG and inertias from lumped items.

Every item is a mass spread evenly over a station interval [x_aft, x_forward]
(a point when both are equal) with its own inertia about its CG. The whole
vehicle then has m = sum m_i, x_cg = sum m_i x_i / m and, by the parallel-axis
theorem, I_yy = I_zz = sum (I_t,i + m_i L_i^2 / 12 + m_i (x_i - x_cg)^2) and
I_xx = sum I_x,i, where I_t is the item's transverse inertia from its radial
extent. Liquid propellant sits at the aft end of its tank under thrust, as a
solid cylinder of the tank radius (I_x = m R^2 / 2, I_t = m R^2 / 4); shells
and rings of engines have I_x = m r^2, I_t = m r^2 / 2. Domes are ignored: each
tank is a flat-bottomed cylinder. A solid stage's grain is a tube over its
length whose port widens as it burns (:func:`grain_item`): its CG stays put.
"""

import dataclasses
import math

from robustlv.casegen.solid_motor import port_radius_ft


@dataclasses.dataclass(frozen=True)
class MassItem:
    """One lumped mass: name, mass (slug), station interval (ft) and own inertias about its CG."""

    name: str
    mass_slug: float
    x_forward_ft: float
    x_aft_ft: float
    ix_slug_ft2: float
    it_slug_ft2: float

    @property
    def x_ft(self):
        """Station of the item's CG."""
        return 0.5 * (self.x_forward_ft + self.x_aft_ft)


@dataclasses.dataclass(frozen=True)
class MassState:
    """Mass, CG station and inertias about the CG of a set of items."""

    mass_slug: float
    cg_x_ft: float
    ixx_slug_ft2: float
    iyy_slug_ft2: float
    izz_slug_ft2: float


def _shell(name, mass, x_forward, x_aft, radius):
    return MassItem(name, mass, x_forward, x_aft, mass * radius ** 2, 0.5 * mass * radius ** 2)


def propellant_load_slug(description, stage_number, remaining_fraction):
    """Propellant (slug) on board a stage with ``remaining_fraction`` of its usable load left (residual kept)."""
    stage = description.stage(stage_number)
    return stage.propellant_mass_slug * (stage.residual_fraction
                                         + (1.0 - stage.residual_fraction) * remaining_fraction)


def tank_loads(description, stage_number, remaining_fraction):
    """Propellant mass (slug) in each tank of a liquid stage with ``remaining_fraction`` of the usable load left.

    The usable load drains at the mixture ratio r, so oxidizer : fuel stays r : 1; the
    residual fraction stays in the tanks at burnout. A solid stage has no tanks (an empty dict).
    """
    stage = description.stage(stage_number)
    if not stage.tanks:
        return {}
    load = propellant_load_slug(description, stage_number, remaining_fraction)
    r = stage.mixture_ratio
    share = {"oxidizer": r / (1.0 + r), "fuel": 1.0 / (1.0 + r)}
    return {tank.name: load * share[tank.role] for tank in stage.tanks}


def grain_item(description, stage_number, remaining_fraction):
    """The solid grain of a stage as a thick tube of the grain length whose port widens as it burns.

    Its inertias about its own CG are those of a hollow cylinder of outer radius R
    and port r: I_x = m (R^2 + r^2) / 2, I_t = m (R^2 + r^2) / 4 (the length term is
    added by :func:`mass_state`).
    """
    motor = description.stage(stage_number).motor
    mass = propellant_load_slug(description, stage_number, remaining_fraction)
    r2 = port_radius_ft(motor, mass) ** 2 + motor.grain_outer_radius_ft ** 2
    return MassItem(f"stage{stage_number}_grain", mass, motor.grain_forward_x_ft,
                    motor.grain_forward_x_ft - motor.grain_length_ft, 0.5 * mass * r2, 0.25 * mass * r2)


def liquid_height_ft(description, tank, mass_slug):
    """Height of ``mass_slug`` of propellant in a flat-bottomed cylindrical tank: h = m / (rho pi R^2)."""
    return mass_slug / (tank.density_slug_ft3 * math.pi * tank.radius_ft ** 2)


def stage_items(description, stage_number, remaining_fraction):
    """Lumped items of one stage (structure, propellant, engines) at a fill level."""
    stage = description.stage(stage_number)
    skin = 0.5 * description.diameter_ft
    items = [_shell(f"stage{stage_number}_structure", stage.structure_mass_slug, stage.forward_x_ft,
                    stage.aft_x_ft, skin),
             _shell(f"stage{stage_number}_thrust_structure", stage.aft_structure_mass_slug,
                    stage.engines.gimbal_x_ft, stage.aft_x_ft, skin)]
    if stage.motor is not None and remaining_fraction > 0.0:
        items.append(grain_item(description, stage_number, remaining_fraction))
    loads = tank_loads(description, stage_number, remaining_fraction)
    for tank in stage.tanks:
        mass = loads[tank.name]
        height = liquid_height_ft(description, tank, mass)
        items.append(MassItem(f"stage{stage_number}_{tank.name}", mass, tank.aft_x_ft + height, tank.aft_x_ft,
                              0.5 * mass * tank.radius_ft ** 2, 0.25 * mass * tank.radius_ft ** 2))
    engines = stage.engines
    ring = engines.engine_mass_slug * engines.tvc_count if engines.ring_radius_ft > 0 else 0.0
    fixed = engines.engine_mass_slug * engines.count - ring
    x = engines.gimbal_x_ft
    if ring:
        items.append(_shell(f"stage{stage_number}_tvc_engines", ring, x, x, engines.ring_radius_ft))
    if fixed:
        items.append(MassItem(f"stage{stage_number}_fixed_engines", fixed, x, x, 0.0, 0.0))
    return items


def vehicle_items(description, stage_number, remaining_fraction, fairing_on=True):
    """Lumped items of the vehicle flying stage ``stage_number`` with its propellant at a fill level.

    Stage 1 carries stage 2 full; the payload is always on board, the fairing
    only while ``fairing_on``.
    """
    skin = 0.5 * description.diameter_ft
    pay, fairing = description.payload, description.fairing
    items = [_shell("payload", pay.mass_slug, pay.x_forward_ft, pay.x_aft_ft, 0.6 * skin)]
    if fairing_on:
        items.append(_shell("fairing", fairing.mass_slug, fairing.x_forward_ft, fairing.x_aft_ft, skin))
    if stage_number == 1:
        return items + stage_items(description, 2, 1.0) + stage_items(description, 1, remaining_fraction)
    return items + stage_items(description, 2, remaining_fraction)


def mass_state(items):
    """Mass, CG and inertias about the CG of ``items`` (see the module docstring)."""
    mass = sum(i.mass_slug for i in items)
    cg = sum(i.mass_slug * i.x_ft for i in items) / mass
    ixx = sum(i.ix_slug_ft2 for i in items)
    transverse = sum(i.it_slug_ft2 + i.mass_slug * ((i.x_forward_ft - i.x_aft_ft) ** 2 / 12.0
                                                   + (i.x_ft - cg) ** 2) for i in items)
    return MassState(mass_slug=mass, cg_x_ft=cg, ixx_slug_ft2=ixx, iyy_slug_ft2=transverse,
                     izz_slug_ft2=transverse)


def dry_mass_slug(description, stage_number, fairing_on=True):
    """Vehicle mass flying stage ``stage_number`` with no usable propellant left (residuals kept)."""
    return mass_state(vehicle_items(description, stage_number, 0.0, fairing_on)).mass_slug
