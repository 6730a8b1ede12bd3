"""Winds: a shear profile over altitude plus seeded Dryden gusts (reference Figure 6.10).

The profile is :class:`robustlv.sim6dof.parameters.WindProfile`'s trapezoid in altitude, a
horizontal wind in the local east-north plane. The gust is the Dryden lateral turbulence of
:func:`robustlv.sim.gusts.dryden_gust`, sampled at the integration step for an airspeed of
``GUST_AIRSPEED_FT_S`` (the max-Q airspeed of a launch vehicle; the spectrum is frozen at it) and
blown along the case's gust direction in body axes.
"""

import math

import numpy as np

from robustlv.sim.gusts import dryden_gust

GUST_AIRSPEED_FT_S = 1300.0


def shear_speed_ft_s(wind, altitude_ft):
    """Horizontal wind speed of the trapezoid profile at ``altitude_ft``."""
    peak, top = wind.peak_altitude_ft, wind.peak_altitude_ft + wind.shear_band_ft
    if altitude_ft <= 0.0 or altitude_ft >= top + wind.shear_band_ft:
        return 0.0
    if altitude_ft < peak:
        return wind.peak_speed_ft_s * altitude_ft / peak
    if altitude_ft <= top:
        return wind.peak_speed_ft_s
    return wind.peak_speed_ft_s * (top + wind.shear_band_ft - altitude_ft) / wind.shear_band_ft


def wind_east_north(wind, altitude_ft):
    """Wind velocity (east, north) in ft/s at ``altitude_ft``."""
    speed = shear_speed_ft_s(wind, altitude_ft)
    az = math.radians(wind.toward_azimuth_deg)
    return speed * math.sin(az), speed * math.cos(az)


def gust_samples(wind, duration_s, step_s, seed):
    """Dryden gust speeds (ft/s) at ``k step_s`` for ``k = 0..`` covering ``duration_s``; zeros without gusts."""
    n = math.ceil(duration_s / step_s) + 2
    if wind.gust_sigma_ft_s == 0.0:
        return np.zeros(n)
    return dryden_gust(np.arange(n) * step_s, sigma_ft_s=wind.gust_sigma_ft_s, length_ft=wind.gust_length_ft,
                       velocity_ft_s=GUST_AIRSPEED_FT_S, seed=seed)
