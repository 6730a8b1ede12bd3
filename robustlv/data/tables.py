"""Stage-level tables used by static analysis, trim and simulation.

Each table is a set of equal-length columns over one independent variable
(flight time, or vehicle mass); aerodynamic tables are grids over Mach and
incidence.
"""

from __future__ import annotations

import dataclasses
import typing

import numpy as np

from robustlv.data.schema import spec


def _column_problems(record, independent, increasing=True):
    hints = typing.get_type_hints(type(record))
    fields = [f.name for f in dataclasses.fields(record) if hints[f.name] == tuple[float, ...]]
    n = len(getattr(record, independent))
    for name in fields:
        if len(getattr(record, name)) != n:
            yield (name, f"{len(getattr(record, name))} values", f"{n} values, one per {independent}")
    x = np.asarray(getattr(record, independent))
    step = np.diff(x) if increasing else -np.diff(x)
    if n < 2 or np.any(step <= 0):
        order = "increasing" if increasing else "decreasing"
        yield (independent, "values that are not strictly " + order, f"at least 2 strictly {order} values")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Trajectory:
    """A point-mass ascent trajectory versus flight time."""

    time_s: tuple[float, ...] = spec("s", "flight time")
    altitude_ft: tuple[float, ...] = spec("ft", "altitude")
    velocity_ft_s: tuple[float, ...] = spec("ft/s", "airspeed (no wind)")
    mach: tuple[float, ...] = spec("-", "Mach number", low=0)
    qbar_psf: tuple[float, ...] = spec("psf", "dynamic pressure", low=0)
    gamma_deg: tuple[float, ...] = spec("deg", "flight-path angle above the horizontal")
    alpha_deg: tuple[float, ...] = spec("deg", "angle of attack")
    mass_slug: tuple[float, ...] = spec("slug", "vehicle mass", low=0, low_open=True)
    thrust_lbf: tuple[float, ...] = spec("lbf", "total thrust", low=0)
    drag_lbf: tuple[float, ...] = spec("lbf", "drag", low=0)
    axial_accel_ft_s2: tuple[float, ...] = spec("ft/s^2", "(thrust - drag) / mass")
    gravity_ft_s2: tuple[float, ...] = spec("ft/s^2", "local gravity", low=0)
    density_slug_ft3: tuple[float, ...] = spec("slug/ft^3", "air density of the atmosphere used", low=0)
    speed_of_sound_ft_s: tuple[float, ...] = spec("ft/s", "speed of sound of the atmosphere used", low=0,
                                                  low_open=True)
    disturbance_torque_ft_lbf: tuple[float, float, float] = spec(
        "ft lbf", "external disturbance torques (roll, pitch, yaw), e.g. thrust misalignment",
        default=(0.0, 0.0, 0.0))

    def _problems(self):
        yield from _column_problems(self, "time_s")

    def at(self, column: str, time_s: float) -> float:
        """Column value at ``time_s`` by linear interpolation."""
        return float(np.interp(time_s, self.time_s, getattr(self, column)))


@dataclasses.dataclass(frozen=True, kw_only=True)
class MassTable:
    """Vehicle mass properties versus vehicle mass as the tanks drain."""

    mass_slug: tuple[float, ...] = spec("slug", "vehicle mass, decreasing", low=0, low_open=True)
    cg_x_ft: tuple[float, ...] = spec("ft", "CG station (vehicle frame, negative aft of the nose)")
    ixx_slug_ft2: tuple[float, ...] = spec("slug ft^2", "roll inertia about the CG", low=0, low_open=True)
    iyy_slug_ft2: tuple[float, ...] = spec("slug ft^2", "pitch inertia about the CG", low=0, low_open=True)
    izz_slug_ft2: tuple[float, ...] = spec("slug ft^2", "yaw inertia about the CG", low=0, low_open=True)

    def _problems(self):
        yield from _column_problems(self, "mass_slug", increasing=False)

    def at(self, column: str, mass_slug: float) -> float:
        """Column value at vehicle mass ``mass_slug`` by linear interpolation."""
        return float(np.interp(mass_slug, self.mass_slug[::-1], getattr(self, column)[::-1]))


@dataclasses.dataclass(frozen=True, kw_only=True)
class SloshTableTank:
    """Slosh parameters of one tank versus vehicle mass (columns of the parent table's length)."""

    name: str = spec("-", "tank name (LOX, LH2)")
    mass_slug: tuple[float, ...] = spec("slug", "sloshing mass", low=0)
    position_x_ft: tuple[float, ...] = spec("ft", "sloshing-mass station (vehicle frame)")
    frequency_1g_rad_s: tuple[float, ...] = spec("rad/s", "slosh frequency at 1 g", low=0, low_open=True)
    damping: tuple[float, ...] = spec("-", "damping ratio", low=0, high=1, high_open=True)
    pendulum_length_ft: tuple[float, ...] = spec("ft", "pendulum length", low=0)
    hinge_x_ft: tuple[float, ...] = spec("ft", "pendulum hinge station (vehicle frame)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class SloshTable:
    """Propellant slosh parameters versus vehicle mass."""

    vehicle_mass_slug: tuple[float, ...] = spec("slug", "vehicle mass, decreasing", low=0, low_open=True)
    tanks: tuple[SloshTableTank, ...] = spec("-", "one entry per tank")

    def _problems(self):
        yield from _column_problems(self, "vehicle_mass_slug", increasing=False)
        n = len(self.vehicle_mass_slug)
        for tank in self.tanks:
            for f in dataclasses.fields(tank):
                column = getattr(tank, f.name)
                if isinstance(column, tuple) and len(column) != n:
                    yield (f"tanks[{tank.name}].{f.name}", f"{len(column)} values", f"{n} values")


@dataclasses.dataclass(frozen=True, kw_only=True)
class AeroTable:
    """Aerodynamic coefficients on a Mach x alpha grid (pitch; yaw identical for a cylindrical body).

    Each coefficient grid is indexed [mach][alpha]; moments are about ``mrc_ft``.
    By body symmetry Cy(beta) = Cz(alpha = beta) and Cn(beta) = -Cm(alpha = beta).
    """

    ref_area_ft2: float = spec("ft^2", "reference area", low=0, low_open=True)
    ref_length_ft: float = spec("ft", "reference length", low=0, low_open=True)
    mrc_ft: tuple[float, float, float] = spec("ft", "moment reference centre")
    mach: tuple[float, ...] = spec("-", "Mach breakpoints", low=0)
    alpha_deg: tuple[float, ...] = spec("deg", "incidence breakpoints")
    ca: tuple[tuple[float, ...], ...] = spec("-", "axial force coefficient (drag, positive aft)")
    cz: tuple[tuple[float, ...], ...] = spec("-", "normal force coefficient along +z")
    cm: tuple[tuple[float, ...], ...] = spec("-", "pitch moment coefficient about the MRC")
    cmq_per_rad: tuple[float, ...] = spec("1/rad", "pitch damping per q L/(2V), per Mach", default=())
    cl_beta_per_rad: tuple[float, ...] = spec("1/rad", "roll moment per sideslip, per Mach", default=())

    def _problems(self):
        for name in ("ca", "cz", "cm"):
            grid = getattr(self, name)
            if len(grid) != len(self.mach) or any(len(row) != len(self.alpha_deg) for row in grid):
                yield (name, f"a {len(grid)}-row grid", f"{len(self.mach)} rows (Mach) of "
                       f"{len(self.alpha_deg)} values (alpha)")
        for name in ("cmq_per_rad", "cl_beta_per_rad"):
            if getattr(self, name) and len(getattr(self, name)) != len(self.mach):
                yield (name, f"{len(getattr(self, name))} values", f"{len(self.mach)}, one per Mach")
        for name in ("mach", "alpha_deg"):
            if np.any(np.diff(getattr(self, name)) <= 0):
                yield (name, "values that are not strictly increasing", "strictly increasing breakpoints")
