"""Air data: velocity relative to the wind, alpha, beta, Q-bar, Mach, and the load measures (reference 6.1).

With ``v_b`` the velocity relative to the air in body axes, ``V = |v_b|``::

    alpha = atan2(v_z, v_x),   beta = asin(v_y / V),   Qbar = rho V^2 / 2,   Mach = V / a

and the load measures ``Q-alpha = Qbar alpha``, ``Q-beta = Qbar beta`` (psf deg at the edges).
"""

import dataclasses
import math


@dataclasses.dataclass(frozen=True)
class AirData:
    """Air data at one instant (angles in rad)."""

    airspeed_ft_s: float
    alpha_rad: float
    beta_rad: float
    qbar_psf: float
    mach: float

    @property
    def qalpha_psf_deg(self):
        return self.qbar_psf * math.degrees(self.alpha_rad)

    @property
    def qbeta_psf_deg(self):
        return self.qbar_psf * math.degrees(self.beta_rad)


def air_data(velocity_body_ft_s, density_slug_ft3, speed_of_sound_ft_s):
    """The :class:`AirData` of a body-axis velocity relative to the air (module docstring)."""
    vx, vy, vz = (float(v) for v in velocity_body_ft_s)
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    if speed < 1e-6:
        return AirData(0.0, 0.0, 0.0, 0.0, 0.0)
    return AirData(speed, math.atan2(vz, vx), math.asin(max(-1.0, min(1.0, vy / speed))),
                   0.5 * density_slug_ft3 * speed * speed, speed / speed_of_sound_ft_s)
