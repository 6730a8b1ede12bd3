"""Physical consistency of robustlv.casegen's atmosphere and ascent trajectory."""

import math
import pathlib

import numpy as np
import pytest

from robustlv.casegen.atmosphere import G0_FT_S2, standard_atmosphere
from robustlv.casegen.description import read_description
from robustlv.casegen.trajectory import simulate_ascent

DESCRIPTION = pathlib.Path(__file__).parent.parent / "cases" / "classic_lv" / "vehicle_description.toml"


@pytest.fixture(scope="module")
def ascent():
    description = read_description(DESCRIPTION)
    return description, simulate_ascent(description)


# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), English-unit tables: altitude ft ->
# (temperature deg R, pressure psf, density slug/ft^3, speed of sound ft/s).
PUBLISHED = {0.0: (518.67, 2116.2, 2.3769e-3, 1116.45), 10000.0: (483.04, 1455.6, 1.7556e-3, 1077.4),
             30000.0: (411.86, 629.66, 8.9068e-4, 994.85), 50000.0: (389.97, 243.61, 3.6391e-4, 968.08)}


@pytest.mark.parametrize("altitude_ft", sorted(PUBLISHED))
def test_atmosphere_matches_the_published_1976_tables(altitude_ft):
    air = standard_atmosphere(altitude_ft)
    temperature, pressure, density, sound = PUBLISHED[altitude_ft]
    assert air.temperature_r == pytest.approx(temperature, rel=2e-4)
    assert air.pressure_psf == pytest.approx(pressure, rel=3e-4)
    assert air.density_slug_ft3 == pytest.approx(density, rel=3e-4)
    assert air.speed_of_sound_ft_s == pytest.approx(sound, rel=2e-4)


def _stage(points, number):
    return [p for p in points if p.stage == number and (number == 1 or not p.fairing_on)]


@pytest.mark.parametrize("stage", [1, 2])
def test_mass_decreases_with_the_propellant_flow(ascent, stage):
    description, points = ascent
    pts = _stage(points, stage)
    t = np.array([p.time_s for p in pts])
    m = np.array([p.mass_slug for p in pts])
    cluster = description.stage(stage).engines
    flow = cluster.count * cluster.vacuum_thrust_lbf / (cluster.isp_vacuum_s * G0_FT_S2)   # n F_vac / (Isp g0)
    np.testing.assert_allclose(np.diff(m) / np.diff(t), -flow, rtol=1e-8)


@pytest.mark.parametrize("stage", [1, 2])
def test_velocity_integrates_the_acceleration(ascent, stage):
    # dV/dt = (T cos(alpha) - D) / m - g sin(gamma); trapezoid integration of the sampled right-hand side
    _, points = ascent
    pts = _stage(points, stage)
    t = np.array([p.time_s for p in pts])
    accel = np.array([(p.thrust_lbf * math.cos(math.radians(p.alpha_deg)) - p.drag_lbf) / p.mass_slug
                      - p.gravity_ft_s2 * math.sin(math.radians(p.gamma_deg)) for p in pts])
    gained = np.concatenate([[0.0], np.cumsum(0.5 * (accel[1:] + accel[:-1]) * np.diff(t))])
    v = np.array([p.velocity_ft_s for p in pts])
    np.testing.assert_allclose(v - v[0], gained, atol=2e-4 * v.max())


def test_qbar_mach_and_thrust_follow_the_atmosphere(ascent):
    description, points = ascent
    for p in points[1:]:
        air = standard_atmosphere(p.altitude_ft)
        assert p.qbar_psf == pytest.approx(0.5 * air.density_slug_ft3 * p.velocity_ft_s ** 2, rel=1e-12)
        assert p.mach == pytest.approx(p.velocity_ft_s / air.speed_of_sound_ft_s, rel=1e-12)
        cluster = description.stage(p.stage).engines
        assert p.thrust_lbf == pytest.approx(cluster.count * (cluster.vacuum_thrust_lbf
                                                              - air.pressure_psf * cluster.exit_area_ft2))


def test_altitude_integrates_the_climb_rate(ascent):
    _, points = ascent
    pts = _stage(points, 1)
    t = np.array([p.time_s for p in pts])
    climb = np.array([p.velocity_ft_s * math.sin(math.radians(p.gamma_deg)) for p in pts])
    gained = np.concatenate([[0.0], np.cumsum(0.5 * (climb[1:] + climb[:-1]) * np.diff(t))])
    h = np.array([p.altitude_ft for p in pts])
    np.testing.assert_allclose(h - h[0], gained, atol=1e-3 * h.max())
