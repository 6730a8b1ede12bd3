"""Thrust and mass flow of a solid rocket motor from its grain and burn-rate law.

The propellant burns at the rate of Saint-Robert's (Vieille's) law

    r = a p^n,      a = r_ref / p_ref^n,

normal to the burning surface. In the steady state the gas the surface makes
leaves through the throat (Sutton and Biblarz, *Rocket Propulsion Elements*,
8th ed., eqs. 12-4 and 12-6):

    rho_p A_b r = p A_t / c*   =>   p = (a rho_p c* A_b / A_t)^(1 / (1 - n)),

with rho_p the propellant density, A_b the burning area, A_t the throat area and
c* the characteristic velocity. The thrust is F = C_F p A_t - p_atm A_e (C_F the
vacuum thrust coefficient, A_e the exit area), the mass flow mdot = p A_t / c*,
so the vacuum specific impulse is Isp = C_F c* / g0 at every instant.

The grain's burning area is a table A_b(y) of the web y burnt (the output of a
grain-design tool, piecewise linear between its rows; a star or finocyl grain's
shape is what sets it): the burn ends when the last web is reached, and the
propellant is rho_p times the volume integral_0^y_end A_b dy. The web follows
dy/dt = r(p(A_b(y))), integrated by SciPy (DOP853, dense output).

Two closed forms check it (tests/test_casegen_solid_motor.py): a constant area
burns at constant pressure for y_end / r(p); a tube of length L burning outward
from its port, A_b = 2 pi (r_0 + y) L, has s = r_0 + y with ds/dt = C s^m,
m = n / (1 - n), so s(t)^(1 - m) = r_0^(1 - m) + (1 - m) C t; and for any table the
total impulse in vacuum is integral F_vac dt = C_F c* m_p = Isp g0 m_p.

For the mass properties the grain is the tube of the case's inner radius R and
the grain length whose port r holds the propellant left,
r^2 = R^2 - m / (rho_p pi L) (:func:`port_radius_ft`).
"""

import dataclasses
import math

import numpy as np
from scipy.integrate import solve_ivp

from robustlv.casegen.atmosphere import G0_FT_S2

IN_PER_FT = 12.0
PSF_PER_PSI = 144.0


@dataclasses.dataclass(frozen=True)
class MotorBurn:
    """The burn of one motor: web burnt versus time (dense), and the thrust and flow it gives."""

    motor: object        # robustlv.casegen.description.SolidMotor
    burn_time_s: float
    web: object          # scipy OdeSolution: y(t) in ft

    def web_ft(self, time_s):
        """Web burnt at ``time_s`` after ignition (ft); the whole web after burnout."""
        m = self.motor
        if time_s <= 0.0:
            return 0.0
        if time_s >= self.burn_time_s:
            return m.web_ft[-1]
        return float(self.web(time_s)[0])

    def chamber_pressure_psf(self, time_s):
        """Chamber pressure at ``time_s`` (0 before ignition and after burnout)."""
        if time_s < 0.0 or time_s > self.burn_time_s:
            return 0.0
        return chamber_pressure_psf(self.motor, burning_area_ft2(self.motor, self.web_ft(time_s)))

    def vacuum_thrust_lbf(self, time_s):
        """Vacuum thrust C_F p A_t (lbf)."""
        m = self.motor
        return m.thrust_coefficient_vacuum * self.chamber_pressure_psf(time_s) * m.throat_area_ft2

    def mass_flow_slug_s(self, time_s):
        """Propellant flow p A_t / c* (slug/s)."""
        m = self.motor
        return self.chamber_pressure_psf(time_s) * m.throat_area_ft2 / m.characteristic_velocity_ft_s

    @property
    def isp_vacuum_s(self):
        """Vacuum specific impulse C_F c* / g0 (s)."""
        return self.motor.thrust_coefficient_vacuum * self.motor.characteristic_velocity_ft_s / G0_FT_S2

    @property
    def max_vacuum_thrust_lbf(self):
        """Largest vacuum thrust of the burn (at the largest burning area of the table)."""
        m = self.motor
        return m.thrust_coefficient_vacuum * chamber_pressure_psf(m, max(m.burning_area_ft2)) * m.throat_area_ft2


def burn_rate_ft_s(motor, pressure_psf):
    """Burn rate r = a p^n (ft/s) at chamber pressure ``pressure_psf``, with a = r_ref / p_ref^n."""
    reference = motor.burn_rate_ref_pressure_psi * PSF_PER_PSI
    return motor.burn_rate_ref_in_s / IN_PER_FT * (pressure_psf / reference) ** motor.pressure_exponent


def burning_area_ft2(motor, web_ft):
    """Burning area after a web ``web_ft`` has burnt: the grain's table, linear between rows."""
    return float(np.interp(web_ft, motor.web_ft, motor.burning_area_ft2))


def chamber_pressure_psf(motor, area_ft2):
    """Steady chamber pressure p = (a rho_p c* A_b / A_t)^(1 / (1 - n)) (module docstring), in psf."""
    reference = motor.burn_rate_ref_pressure_psi * PSF_PER_PSI
    n = motor.pressure_exponent
    a = motor.burn_rate_ref_in_s / IN_PER_FT / reference ** n
    return (a * motor.density_slug_ft3 * motor.characteristic_velocity_ft_s * area_ft2
            / motor.throat_area_ft2) ** (1.0 / (1.0 - n))


def grain_volume_ft3(motor):
    """Propellant volume integral A_b dy over the web (exact for the piecewise-linear table: trapezoids)."""
    y, area = np.asarray(motor.web_ft), np.asarray(motor.burning_area_ft2)
    return float(np.sum(0.5 * (area[1:] + area[:-1]) * np.diff(y)))


def grain_mass_slug(motor):
    """Propellant of the grain: rho_p integral A_b dy."""
    return motor.density_slug_ft3 * grain_volume_ft3(motor)


def port_radius_ft(motor, mass_slug):
    """Port radius when ``mass_slug`` of propellant is left: r^2 = R^2 - m / (rho_p pi L)."""
    r2 = motor.grain_outer_radius_ft ** 2 - mass_slug / (motor.density_slug_ft3 * math.pi * motor.grain_length_ft)
    return math.sqrt(max(r2, 0.0))


def motor_burn(motor):
    """Integrate the web regression dy/dt = r(p(A_b(y))) from ignition to burnout (module docstring)."""
    web_total = motor.web_ft[-1]

    def rate(_, y):
        return [burn_rate_ft_s(motor, chamber_pressure_psf(motor, burning_area_ft2(motor, min(y[0], web_total))))]

    def burnt_out(_, y):
        return y[0] - web_total

    burnt_out.terminal, burnt_out.direction = True, 1.0
    # the burn lasts about the web over the initial rate; integrate well past it, stop at the event
    horizon = 10.0 * web_total / rate(0.0, [0.0])[0]
    solution = solve_ivp(rate, (0.0, horizon), [0.0], method="DOP853", rtol=1e-11, atol=1e-12,
                         events=burnt_out, dense_output=True)
    if solution.status != 1:
        raise ValueError("the grain did not burn out within ten times its initial-rate burn time")
    return MotorBurn(motor=motor, burn_time_s=float(solution.t_events[0][0]), web=solution.sol)

