"""Thrust and propellant flow of a stage versus time since its ignition: liquid engines or a solid motor.

A liquid stage's engines burn at constant vacuum thrust F_vac and flow
n F_vac / (Isp_vac g0) until the usable propellant is gone. A solid stage's
one motor follows its grain and burn-rate law (:mod:`robustlv.casegen.solid_motor`).
Either way one engine's thrust at ambient pressure p is F = F_vac(t) - p A_e.
"""

import dataclasses
import functools

from robustlv.casegen.atmosphere import G0_FT_S2
from robustlv.casegen.solid_motor import motor_burn


@dataclasses.dataclass(frozen=True)
class StagePropulsion:
    """Thrust and flow of a stage's engines versus time since ignition (``burn`` None: liquid, constant)."""

    count: int
    exit_area_ft2: float
    burn_time_s: float
    constant_vacuum_thrust_lbf: float
    constant_flow_slug_s: float
    burn: object = None      # robustlv.casegen.solid_motor.MotorBurn of a solid stage

    def vacuum_thrust_lbf(self, time_s):
        """Vacuum thrust of one engine ``time_s`` after ignition (lbf)."""
        if self.burn is not None:
            return self.burn.vacuum_thrust_lbf(time_s)
        return self.constant_vacuum_thrust_lbf

    def engine_thrust_lbf(self, time_s, pressure_psf):
        """Thrust of one engine at ambient pressure: F = F_vac(t) - p A_e (lbf)."""
        return self.vacuum_thrust_lbf(time_s) - pressure_psf * self.exit_area_ft2

    def mass_flow_slug_s(self, time_s):
        """Propellant flow of the whole stage ``time_s`` after ignition (slug/s)."""
        if self.burn is not None:
            return self.burn.mass_flow_slug_s(time_s)
        return self.constant_flow_slug_s

    @property
    def max_vacuum_thrust_lbf(self):
        """Largest vacuum thrust of one engine over the burn (what its gimbal bearing carries)."""
        return self.burn.max_vacuum_thrust_lbf if self.burn is not None else self.constant_vacuum_thrust_lbf

    @property
    def isp_vacuum_s(self):
        """Vacuum specific impulse (s)."""
        if self.burn is not None:
            return self.burn.isp_vacuum_s
        return self.constant_vacuum_thrust_lbf * self.count / (self.constant_flow_slug_s * G0_FT_S2)


@functools.lru_cache(maxsize=64)
def stage_propulsion(stage):
    """The :class:`StagePropulsion` of a description's stage record (cached: the record is frozen)."""
    engines = stage.engines
    if stage.motor is not None:
        burn = motor_burn(stage.motor)
        return StagePropulsion(count=engines.count, exit_area_ft2=engines.exit_area_ft2,
                               burn_time_s=burn.burn_time_s, constant_vacuum_thrust_lbf=0.0,
                               constant_flow_slug_s=0.0, burn=burn)
    flow = engines.count * engines.vacuum_thrust_lbf / (engines.isp_vacuum_s * G0_FT_S2)
    usable = stage.propellant_mass_slug * (1.0 - stage.residual_fraction)
    return StagePropulsion(count=engines.count, exit_area_ft2=engines.exit_area_ft2, burn_time_s=usable / flow,
                           constant_vacuum_thrust_lbf=engines.vacuum_thrust_lbf, constant_flow_slug_s=flow)
