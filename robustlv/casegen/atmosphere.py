"""The 1976 US Standard Atmosphere in English units (ft, slug, lbf, Rankine).

The atmosphere is the hydrostatic equation dp/dH = -rho g0 integrated over
layers of constant lapse rate in geopotential altitude H = r0 h / (r0 + h),
with the ideal-gas law rho = p / (R T) and the speed of sound a = sqrt(gamma R T).
Layer bases and lapse rates are those of the standard (NOAA/NASA/USAF, 1976,
Table 4) up to 84.852 km geopotential; above that the last layer's base
temperature is held constant, which is enough for the vanishing dynamic
pressure of an upper stage but is not the standard's thermosphere.
"""

import dataclasses
import math

FT_PER_M = 1.0 / 0.3048
G0_FT_S2 = 9.80665 * FT_PER_M
EARTH_RADIUS_FT = 6356766.0 * FT_PER_M  # the standard's r0 for geopotential altitude
_R_AIR = 287.05287  # J/(kg K), the standard's R* / M0
_GAMMA = 1.4
_LAYERS_KM_K_PER_KM = ((0.0, -6.5), (11.0, 0.0), (20.0, 1.0), (32.0, 2.8), (47.0, 0.0), (51.0, -2.8),
                       (71.0, -2.0), (84.852, 0.0))
_SEA_LEVEL_K, _SEA_LEVEL_PA = 288.15, 101325.0
_PA_PER_PSF = 47.880259
_KG_M3_PER_SLUG_FT3 = 515.378818


@dataclasses.dataclass(frozen=True)
class AtmosphereState:
    """Properties of the standard atmosphere at one altitude."""

    temperature_r: float
    pressure_psf: float
    density_slug_ft3: float
    speed_of_sound_ft_s: float


def _layer_bases():
    bases, temperature, pressure = [], _SEA_LEVEL_K, _SEA_LEVEL_PA
    for i, (h_km, lapse) in enumerate(_LAYERS_KM_K_PER_KM):
        bases.append((h_km * 1000.0, lapse / 1000.0, temperature, pressure))
        if i + 1 < len(_LAYERS_KM_K_PER_KM):
            dh = (_LAYERS_KM_K_PER_KM[i + 1][0] - h_km) * 1000.0
            temperature, pressure = _within_layer(dh, lapse / 1000.0, temperature, pressure)
    return tuple(bases)


def _within_layer(dh_m, lapse_k_m, base_k, base_pa):
    g0 = 9.80665
    if lapse_k_m == 0.0:
        return base_k, base_pa * math.exp(-g0 * dh_m / (_R_AIR * base_k))
    temperature = base_k + lapse_k_m * dh_m
    return temperature, base_pa * (temperature / base_k) ** (-g0 / (_R_AIR * lapse_k_m))


_BASES = _layer_bases()


def standard_atmosphere(altitude_ft):
    """Temperature, pressure, density and speed of sound at geometric altitude ``altitude_ft``.

    Parameters
    ----------
    altitude_ft : float
        Geometric altitude above sea level (ft); negative values down to -5,000 ft are allowed.

    Returns
    -------
    AtmosphereState
        T (deg R), p (psf), rho (slug/ft^3), a (ft/s).
    """
    h_m = altitude_ft / FT_PER_M
    geopotential_m = 6356766.0 * h_m / (6356766.0 + h_m)
    base = max((b for b in _BASES if b[0] <= geopotential_m), key=lambda b: b[0], default=_BASES[0])
    h_base, lapse, base_k, base_pa = base
    temperature, pressure = _within_layer(geopotential_m - h_base, lapse, base_k, base_pa)
    density = pressure / (_R_AIR * temperature)
    return AtmosphereState(temperature_r=temperature * 1.8, pressure_psf=pressure / _PA_PER_PSF,
                           density_slug_ft3=density / _KG_M3_PER_SLUG_FT3,
                           speed_of_sound_ft_s=math.sqrt(_GAMMA * _R_AIR * temperature) * FT_PER_M)


def gravity_ft_s2(altitude_ft):
    """Inverse-square gravity g = g0 (r0 / (r0 + h))^2 (ft/s^2) at geometric altitude ``altitude_ft``."""
    return G0_FT_S2 * (EARTH_RADIUS_FT / (EARTH_RADIUS_FT + altitude_ft)) ** 2
