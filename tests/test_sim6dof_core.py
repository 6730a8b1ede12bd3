"""Core blocks of the 6-DOF flight against independent results: rigid-body invariants, quaternion norm, J2
gravity closed form and WGS-84 normal gravity, a Keplerian coast against the analytic orbit, the thrust
equation, the engine gimbal loads and the air data by hand."""

import math

import numpy as np
import pytest

from robustlv.casegen.atmosphere import standard_atmosphere
from robustlv.data import load_case
from robustlv.sim6dof import quaternion
from robustlv.sim6dof.aerodynamics import aero_tables, coefficients
from robustlv.sim6dof.air_data import air_data
from robustlv.sim6dof.earth import (
    WGS84,
    Earth,
    ecef_to_eci,
    ecef_to_geodetic,
    eci_to_ecef,
    geodetic_to_ecef,
)
from robustlv.sim6dof.gravity import gravity_ft_s2
from robustlv.sim6dof.orbit import NMI_FT, orbit_elements
from robustlv.sim6dof.parameters import AeroScales
from robustlv.sim6dof.propulsion import EngineSet, engine_loads
from robustlv.sim6dof.rigid_body import (
    ATTITUDE,
    MASS,
    POSITION,
    RATE,
    SIZE,
    VELOCITY,
    body_derivative,
)

FT = 1.0 / 0.3048


def _rk4(f, x, dt, n):
    for _ in range(n):
        k1 = f(x)
        k2 = f(x + 0.5 * dt * k1)
        k3 = f(x + 0.5 * dt * k2)
        k4 = f(x + dt * k3)
        x = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def test_torque_free_body_keeps_energy_angular_momentum_and_unit_quaternion():
    """Source: Euler's torque-free motion (Goldstein, Classical Mechanics, sec. 5.6): T = w.Jw/2 and the inertial
    angular momentum C J w are constant; q stays a unit quaternion (no renormalisation here). Asymmetric body
    spinning near its unstable intermediate axis, 60 s."""
    space = Earth(gm_ft3_s2=0.0, rotation_rad_s=0.0, j2=0.0)
    inertia = np.diag([1000.0, 3000.0, 4000.0])
    x = np.zeros(SIZE)
    x[POSITION] = (2.1e7, 0.0, 0.0)
    x[ATTITUDE] = (1.0, 0.0, 0.0, 0.0)
    x[RATE] = (0.01, 0.5, 0.02)
    x[MASS] = 100.0

    def f(s):
        return body_derivative(space, s, np.zeros(3), np.zeros(3), inertia, np.zeros((3, 3)), 0.0)

    def invariants(s):
        w = s[RATE]
        return 0.5 * w @ inertia @ w, quaternion.to_matrix(s[ATTITUDE]) @ (inertia @ w)

    energy0, momentum0 = invariants(x)
    end = _rk4(f, x, 0.01, 6000)
    energy, momentum = invariants(end)
    assert abs(np.linalg.norm(end[ATTITUDE]) - 1.0) < 1e-9
    assert abs(energy - energy0) < 1e-8 * energy0
    assert np.linalg.norm(momentum - momentum0) < 1e-8 * np.linalg.norm(momentum0)
    assert np.ptp([end[RATE][0], x[RATE][0]]) > 0.1  # it tumbled: the intermediate axis is unstable


def test_j2_gravity_closed_form_at_equator_and_pole():
    """Source: the J2 field on the axes (Vallado, Fundamentals of Astrodynamics, eq. 8-30): at the equator
    g = mu/r^2 (1 + 1.5 J2 (a/r)^2), at the pole g = mu/r^2 (1 - 3 J2 (a/r)^2)."""
    a, mu, j2 = WGS84.equatorial_radius_ft, WGS84.gm_ft3_s2, WGS84.j2
    r = a + 300000.0
    equator = gravity_ft_s2(WGS84, (0.0, -r, 0.0))
    pole = gravity_ft_s2(WGS84, (0.0, 0.0, r))
    assert equator == pytest.approx([0.0, mu / r ** 2 * (1 + 1.5 * j2 * (a / r) ** 2), 0.0], rel=1e-13, abs=1e-12)
    assert pole == pytest.approx([0.0, 0.0, -mu / r ** 2 * (1 - 3 * j2 * (a / r) ** 2)], rel=1e-13, abs=1e-12)


def test_j2_gravity_plus_rotation_is_wgs84_normal_gravity_on_the_ellipsoid():
    """Source: WGS-84 Somigliana normal gravity (NIMA TR8350.2, eq. 4-1): 9.7803253359 m/s^2 at the equator,
    9.8321849378 at the pole. A J2 field plus the centrifugal term gives it to the size of the omitted
    zonal terms (1e-5)."""
    w = WGS84.omega
    for lat, expected in ((0.0, 9.7803253359), (90.0, 9.8321849378)):
        r = geodetic_to_ecef(WGS84, math.radians(lat), 0.3, 0.0)
        g = gravity_ft_s2(WGS84, r) - np.cross(w, np.cross(w, r))
        assert np.linalg.norm(g) / FT == pytest.approx(expected, rel=2e-5)


def test_geodetic_round_trip():
    """Source: geodetic_to_ecef is the closed-form definition (NIMA TR8350.2 eq. 4-14); its inverse returns the
    point from the pad to orbital height."""
    for lat, lon, h in ((28.5, -80.6, 10.0), (-60.0, 170.0, 600000.0), (89.9, 0.0, 3000.0)):
        back = ecef_to_geodetic(WGS84, geodetic_to_ecef(WGS84, math.radians(lat), math.radians(lon), h))
        assert math.degrees(back[0]) == pytest.approx(lat, abs=1e-9)
        assert math.degrees(back[1]) == pytest.approx(lon, abs=1e-9)
        assert back[2] == pytest.approx(h, abs=1e-4)


def _kepler(mu, r0, v0, t):
    """Two-body position at time t by Kepler's equation (Vallado, algorithm 8 form through the elements)."""
    r0n = np.linalg.norm(r0)
    a = 1.0 / (2.0 / r0n - v0 @ v0 / mu)
    h = np.cross(r0, v0)
    e_vec = np.cross(v0, h) / mu - r0 / r0n
    e = np.linalg.norm(e_vec)
    nu0 = math.atan2(np.cross(e_vec, r0) @ h / np.linalg.norm(h), e_vec @ r0)
    big_e0 = 2 * math.atan(math.sqrt((1 - e) / (1 + e)) * math.tan(nu0 / 2))
    m = big_e0 - e * math.sin(big_e0) + math.sqrt(mu / a ** 3) * t
    big_e = m
    for _ in range(50):
        big_e -= (big_e - e * math.sin(big_e) - m) / (1 - e * math.cos(big_e))
    nu = 2 * math.atan2(math.sqrt(1 + e) * math.sin(big_e / 2), math.sqrt(1 - e) * math.cos(big_e / 2))
    p_hat = e_vec / e
    q_hat = np.cross(h, p_hat) / np.linalg.norm(h)
    r = a * (1 - e * math.cos(big_e))
    return r * (math.cos(nu) * p_hat + math.sin(nu) * q_hat)


def test_keplerian_coast_in_rotating_ecef_matches_the_analytic_orbit():
    """Source: the two-body solution by Kepler's equation. A point-mass Earth (J2 off) with its rotation on: the
    state is integrated in ECEF (Coriolis and centrifugal terms) for 1.2 orbits of a 100 x 400 nmi ellipse and
    compared in ECI; also the orbit elements stay those of the start."""
    earth = Earth(j2=0.0)
    r_eci = np.array([earth.equatorial_radius_ft + 100 * NMI_FT, 0.0, 0.0])
    vp = math.sqrt(earth.gm_ft3_s2 * (2 / r_eci[0] - 2 / (r_eci[0] * 2 + 300 * NMI_FT)))
    v_eci = vp * np.array([0.0, math.cos(0.5), math.sin(0.5)])
    r, v = eci_to_ecef(earth, 0.0, r_eci, v_eci)
    x = np.zeros(SIZE)
    x[POSITION], x[VELOCITY], x[ATTITUDE], x[MASS] = r, v, (1.0, 0.0, 0.0, 0.0), 1.0
    start = orbit_elements(earth, r_eci, v_eci)
    duration, dt = 1.2 * 2 * math.pi * math.sqrt(start.semi_major_axis_ft ** 3 / earth.gm_ft3_s2), 0.5
    n = round(duration / dt)

    def f(s):
        return body_derivative(earth, s, np.zeros(3), np.zeros(3), np.eye(3), np.zeros((3, 3)), 0.0)

    end = _rk4(f, x, dt, n)
    r_end, v_end = ecef_to_eci(earth, n * dt, end[POSITION], end[VELOCITY])
    assert np.linalg.norm(r_end - _kepler(earth.gm_ft3_s2, r_eci, v_eci, n * dt)) < 5.0
    final = orbit_elements(earth, r_end, v_end)
    assert final.perigee_nmi == pytest.approx(100.0, abs=1e-3)
    assert final.apogee_nmi == pytest.approx(400.0, abs=1e-3)
    assert final.inclination_deg == pytest.approx(math.degrees(0.5), abs=1e-6)


def test_thrust_is_the_vacuum_thrust_formula_and_the_case_generator_agrees():
    """Source: F = F_vac - p A_e (Sutton, Rocket Propulsion Elements, eq. 3-21) by hand at sea level and at the T80
    altitude, against the thrust the case generator wrote into slice T80 (its own formula and atmosphere)."""
    case = load_case("cases/classic_lv")
    t80 = case.slice("T80")
    engines = EngineSet(np.zeros((9, 3)), -np.ones(9, int), -np.ones(9, int), 28456.9, 2.7084, 409.984)
    assert engines.thrust_lbf(2116.2166) == pytest.approx(28456.9 - 2116.2166 * 2.7084, rel=1e-12)
    p80 = standard_atmosphere(t80.flight.altitude_ft).pressure_psf
    assert engines.thrust_lbf(p80) == pytest.approx(t80.engines[0].thrust_lbf, rel=2e-5)   # 6 written digits
    assert engines.mass_flow_slug_s == pytest.approx(9 * 28456.9 / (409.984 * 32.174049), rel=1e-6)


def test_engine_gimbal_loads_by_hand():
    """Source: by hand, an engine 50 ft aft of the CG with T = 1000 lbf: dy = +0.1 rad gives the force
    T (cos 0.1, 0, -sin 0.1) and the pitch moment -50 T sin 0.1 (nose down, as robustlv.vehicle.effectors);
    dz = +0.1 gives +y force and yaw moment -50 T sin 0.1 (nose left)."""
    engines = EngineSet(np.array([[-60.0, 0.0, 0.0]]), np.array([0]), np.array([1]), 1000.0, 0.0, 400.0)
    force, moment, _ = engine_loads(engines, 1000.0, np.array([0.1]), np.array([0.0]), np.array([-10.0, 0, 0]))
    assert force == pytest.approx([1000 * math.cos(0.1), 0.0, -1000 * math.sin(0.1)])
    assert moment == pytest.approx([0.0, -50 * 1000 * math.sin(0.1), 0.0])
    force, moment, _ = engine_loads(engines, 1000.0, np.array([0.0]), np.array([0.1]), np.array([-10.0, 0, 0]))
    assert force == pytest.approx([1000 * math.cos(0.1), 1000 * math.sin(0.1), 0.0])
    assert moment == pytest.approx([0.0, 0.0, -50 * 1000 * math.sin(0.1)])


def test_air_data_by_hand():
    """Source: by hand, v = (1000, 50, 100) ft/s: alpha = atan(0.1), beta = asin(50/|v|), Qbar = rho V^2/2."""
    ad = air_data(np.array([1000.0, 50.0, 100.0]), 0.002, 1000.0)
    speed = math.sqrt(1000 ** 2 + 50 ** 2 + 100 ** 2)
    assert ad.alpha_rad == pytest.approx(math.atan(0.1))
    assert ad.beta_rad == pytest.approx(math.asin(50 / speed))
    assert ad.qbar_psf == pytest.approx(0.001 * speed ** 2)
    assert ad.mach == pytest.approx(speed / 1000)
    assert ad.qalpha_psf_deg == pytest.approx(ad.qbar_psf * math.degrees(math.atan(0.1)))


def test_aero_tables_follow_the_body_symmetry():
    """Source: the case's AeroTable symmetry rules (Cy(beta) = Cz(alpha = beta), Cn(beta) = -Cm(alpha = beta),
    CA over the total incidence) checked on the stage-1 table at a breakpoint."""
    table = load_case("cases/classic_lv").stage(1).aero_table
    tables = aero_tables(table, AeroScales())
    i, j = table.mach.index(2.0), table.alpha_deg.index(4.0)
    ca, cy, cz, cl, cm, cn = coefficients(tables, 2.0, 0.0, math.radians(4.0))
    assert cy == pytest.approx(table.cz[i][j]) and cn == pytest.approx(-table.cm[i][j]) and cl == 0.0
    assert ca == pytest.approx(table.ca[i][j]) and cz == pytest.approx(table.cz[i][table.alpha_deg.index(0.0)])
    _, _, cz, _, cm, _ = coefficients(tables, 2.0, math.radians(4.0), 0.0)
    assert cz == pytest.approx(table.cz[i][j]) and cm == pytest.approx(table.cm[i][j])


def test_quaternion_matrix_round_trip_and_error_angles():
    """Source: by hand, a 0.01 rad rotation about body y from the command reads as a pitch error of
    2 sin(0.005) rad (the small-angle error of error_angles, 4e-8 below the angle)."""
    q = np.array([0.3, -0.5, 0.7, 0.2])
    q /= np.linalg.norm(q)
    assert quaternion.from_matrix(quaternion.to_matrix(q)) == pytest.approx(q * np.sign(q[0]))
    small = np.array([math.cos(0.005), 0.0, math.sin(0.005), 0.0])
    assert quaternion.error_angles(q, quaternion.multiply(q, small)) == pytest.approx([0.0, 2 * math.sin(0.005), 0.0],
                                                                                   abs=1e-12)
