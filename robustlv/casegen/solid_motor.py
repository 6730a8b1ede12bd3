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

The grain is a tube of outer radius R, length L and initial port radius r_0,
bonded to the case (outer surface inhibited) with inhibited ends: it burns
outward from the port, A_b(y) = 2 pi (r_0 + y) L after a web y has burnt, until
the port reaches the case (y = R - r_0) and the burn ends: a progressive thrust.
The web follows dy/dt = r(p(y)), integrated here by SciPy (DOP853); for this
grain it also has a closed form (used by the tests as the independent check),
s = r_0 + y, ds/dt = C s^m with m = n / (1 - n):

    s(t)^(1 - m) = r_0^(1 - m) + (1 - m) C t.
"""

import dataclasses
import math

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
            return m.grain_outer_radius_ft - m.grain_port_radius_ft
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
        """Largest vacuum thrust of the burn (at burnout: the tubular grain is progressive)."""
        return self.vacuum_thrust_lbf(self.burn_time_s)


def burn_rate_ft_s(motor, pressure_psf):
    """Burn rate r = a p^n (ft/s) at chamber pressure ``pressure_psf``, with a = r_ref / p_ref^n."""
    reference = motor.burn_rate_ref_pressure_psi * PSF_PER_PSI
    return motor.burn_rate_ref_in_s / IN_PER_FT * (pressure_psf / reference) ** motor.pressure_exponent


def burning_area_ft2(motor, web_ft):
    """Burning area of the tubular grain after a web ``web_ft`` has burnt: A_b = 2 pi (r_0 + y) L."""
    return 2.0 * math.pi * (motor.grain_port_radius_ft + web_ft) * motor.grain_length_ft


def chamber_pressure_psf(motor, area_ft2):
    """Steady chamber pressure p = (a rho_p c* A_b / A_t)^(1 / (1 - n)) (module docstring), in psf."""
    reference = motor.burn_rate_ref_pressure_psi * PSF_PER_PSI
    n = motor.pressure_exponent
    a = motor.burn_rate_ref_in_s / IN_PER_FT / reference ** n
    return (a * motor.density_slug_ft3 * motor.characteristic_velocity_ft_s * area_ft2
            / motor.throat_area_ft2) ** (1.0 / (1.0 - n))


def grain_mass_slug(motor):
    """Propellant of the grain: rho_p pi (R^2 - r_0^2) L."""
    return motor.density_slug_ft3 * math.pi * (motor.grain_outer_radius_ft ** 2 - motor.grain_port_radius_ft ** 2) \
        * motor.grain_length_ft


def port_radius_ft(motor, mass_slug):
    """Port radius when ``mass_slug`` of propellant is left: r^2 = R^2 - m / (rho_p pi L)."""
    r2 = motor.grain_outer_radius_ft ** 2 - mass_slug / (motor.density_slug_ft3 * math.pi * motor.grain_length_ft)
    return math.sqrt(max(r2, 0.0))


def motor_burn(motor):
    """Integrate the web regression dy/dt = r(p(A_b(y))) from ignition to burnout (module docstring)."""
    web_total = motor.grain_outer_radius_ft - motor.grain_port_radius_ft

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

