"""The solid motor's thrust against closed forms of the burn-rate law r = a p^n.

Independent results (Sutton and Biblarz, Rocket Propulsion Elements, 8th ed., ch. 12):

- a constant burning area burns at the constant pressure p = (a rho c* A_b / A_t)^(1/(1-n)) for
  t_b = y_end / (a p^n);
- a tube burning outward from its port, A_b = 2 pi s L with s = r_0 + y, regresses as
  ds/dt = C s^m, m = n / (1 - n), C = a (2 pi L a rho c* / A_t)^m, so
  s(t)^(1-m) = r_0^(1-m) + (1 - m) C t;
- any grain delivers the total vacuum impulse integral C_F p A_t dt = C_F c* m_p = Isp g0 m_p
  (mass balance mdot = p A_t / c*), here integrated with scipy.integrate.quad.
"""

import math
import pathlib

import pytest
from scipy.integrate import quad

from robustlv.casegen.atmosphere import G0_FT_S2
from robustlv.casegen.description import SolidMotor, read_description
from robustlv.casegen.solid_motor import PSF_PER_PSI, grain_mass_slug, motor_burn
from robustlv.errors import DatasetError

CASE = pathlib.Path(__file__).parent.parent / "cases" / "solid_lv"

BASE = dict(grain_forward_x_ft=-10.0, grain_length_ft=20.0, grain_outer_radius_ft=3.0, density_slug_ft3=3.4,
            burn_rate_ref_in_s=0.35, burn_rate_ref_pressure_psi=1000.0, pressure_exponent=0.35,
            characteristic_velocity_ft_s=5100.0, throat_area_ft2=1.0, thrust_coefficient_vacuum=1.8)


def _coefficient(motor):
    """a in ft/s per psf^n."""
    return motor.burn_rate_ref_in_s / 12.0 / (motor.burn_rate_ref_pressure_psi * PSF_PER_PSI) ** motor.pressure_exponent


def test_a_constant_area_burns_at_constant_pressure_for_web_over_rate():
    motor = SolidMotor(**BASE, web_ft=(0.0, 2.0), burning_area_ft2=(300.0, 300.0))
    a, n = _coefficient(motor), motor.pressure_exponent
    pressure = (a * motor.density_slug_ft3 * motor.characteristic_velocity_ft_s * 300.0 / motor.throat_area_ft2) \
        ** (1.0 / (1.0 - n))
    burn = motor_burn(motor)
    assert burn.burn_time_s == pytest.approx(2.0 / (a * pressure ** n), rel=1e-8)
    for t in (0.0, 0.3 * burn.burn_time_s, 0.9 * burn.burn_time_s):
        assert burn.chamber_pressure_psf(t) == pytest.approx(pressure, rel=1e-10)
        assert burn.vacuum_thrust_lbf(t) == pytest.approx(1.8 * pressure * 1.0, rel=1e-10)


def test_a_tube_burning_outward_follows_the_closed_form_regression():
    r0, length = 1.0, BASE["grain_length_ft"]
    outer = BASE["grain_outer_radius_ft"]
    # the tube's area is linear in the web, so a two-row table is exact
    motor = SolidMotor(**BASE, web_ft=(0.0, outer - r0),
                       burning_area_ft2=(2 * math.pi * r0 * length, 2 * math.pi * outer * length))
    a, n = _coefficient(motor), motor.pressure_exponent
    m = n / (1.0 - n)
    c = a * (2 * math.pi * length * a * motor.density_slug_ft3 * motor.characteristic_velocity_ft_s
             / motor.throat_area_ft2) ** m
    burn = motor_burn(motor)
    assert burn.burn_time_s == pytest.approx((outer ** (1 - m) - r0 ** (1 - m)) / ((1 - m) * c), rel=1e-7)
    for fraction in (0.1, 0.5, 0.95):
        t = fraction * burn.burn_time_s
        s = (r0 ** (1 - m) + (1 - m) * c * t) ** (1 / (1 - m))
        assert r0 + burn.web_ft(t) == pytest.approx(s, rel=1e-8)
    # progressive: the thrust at burnout over the thrust at ignition is (R / r_0)^(1 / (1 - n))
    ratio = burn.vacuum_thrust_lbf(burn.burn_time_s) / burn.vacuum_thrust_lbf(0.0)
    assert ratio == pytest.approx((outer / r0) ** (1.0 / (1.0 - n)), rel=1e-9)


def test_solid_lv_motor_delivers_its_total_impulse_and_isp():
    motor = read_description(CASE / "vehicle_description.toml").stage1.motor
    burn = motor_burn(motor)
    breaks = [0.0]
    # integrate piecewise between the times the table's rows are reached (kinks of the thrust curve)
    for web in motor.web_ft[1:-1]:
        lo, hi = 0.0, burn.burn_time_s
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if burn.web_ft(mid) < web else (lo, mid)
        breaks.append(0.5 * (lo + hi))
    breaks.append(burn.burn_time_s)
    impulse = sum(quad(burn.vacuum_thrust_lbf, t0, t1, epsabs=0, epsrel=1e-10, limit=200)[0]
                  for t0, t1 in zip(breaks, breaks[1:]))
    propellant = grain_mass_slug(motor)
    assert impulse == pytest.approx(motor.thrust_coefficient_vacuum * motor.characteristic_velocity_ft_s
                                    * propellant, rel=1e-6)
    assert impulse / (propellant * G0_FT_S2) == pytest.approx(burn.isp_vacuum_s, rel=1e-6)
    assert burn.isp_vacuum_s == pytest.approx(285.3, abs=0.1)


def test_a_port_table_that_does_not_start_at_zero_web_is_refused(tmp_path):
    text = (CASE / "vehicle_description.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("web_ft = [0.0,", "web_ft = [0.1,"))
    with pytest.raises(DatasetError) as info:
        read_description(bad)
    message = str(info.value)
    assert str(bad) in message and "stage1.motor.web_ft" in message and "from 0" in message


def test_the_grain_mass_is_the_density_times_the_area_integral():
    motor = SolidMotor(**BASE, web_ft=(0.0, 1.0, 2.0), burning_area_ft2=(100.0, 300.0, 200.0))
    assert grain_mass_slug(motor) == pytest.approx(3.4 * (200.0 + 250.0), rel=1e-12)
