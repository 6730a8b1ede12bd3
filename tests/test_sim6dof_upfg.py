"""The stage-2 closed-loop guidance on its own: the conic state extrapolation against a numerical two-body
integration, and Unified Powered Flight Guidance steering a point-mass vacuum stage, integrated by SciPy, to its
target orbit and plane."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from robustlv.sim6dof import upfg
from robustlv.sim6dof.earth import WGS84
from robustlv.sim6dof.kepler import propagate, stumpff
from robustlv.sim6dof.orbit import NMI_FT, orbit_elements

MU = WGS84.gm_ft3_s2
RE = WGS84.equatorial_radius_ft


def _two_body(t, y):
    r = y[:3]
    return np.concatenate([y[3:], -MU * r / np.linalg.norm(r) ** 3])


@pytest.mark.parametrize("speed_ft_s, gamma_deg, dt_s", [
    (25600.0, 0.0, 3000.0),     # near-circular low orbit, over half a revolution
    (9000.0, 10.0, 300.0),      # a sub-orbital arc like the guidance's gravity coast
    (40000.0, 20.0, 2000.0),    # a hyperbola
])
def test_conic_extrapolation_matches_a_numerical_two_body_integration(speed_ft_s, gamma_deg, dt_s):
    """Source: scipy.integrate.solve_ivp (DOP853, rtol 1e-12) of r'' = -mu r / |r|^3, an independent
    integration of the equation the universal-variable solution solves in closed form."""
    r0 = (RE + 300000.0) * np.array([0.6, 0.8, 0.0])
    g = math.radians(gamma_deg)
    v0 = speed_ft_s * (math.cos(g) * np.array([-0.8 * 0.9, 0.6 * 0.9, math.sqrt(1 - 0.81)])
                       + math.sin(g) * np.array([0.6, 0.8, 0.0]))
    reference = solve_ivp(_two_body, (0.0, dt_s), np.concatenate([r0, v0]), method="DOP853", rtol=1e-12,
                          atol=1e-6).y[:, -1]
    r, v = propagate(MU, r0, v0, dt_s)
    assert np.max(np.abs(r - reference[:3])) < 1e-7 * np.linalg.norm(r0)
    assert np.max(np.abs(v - reference[3:])) < 1e-7 * np.linalg.norm(v0)


def test_stumpff_functions_are_continuous_across_their_series():
    """Source: the series c2 = 1/2 - psi/24, c3 = 1/6 - psi/120 that the closed forms tend to at psi = 0."""
    for psi in (1.0001e-6, -1.0001e-6):
        below = stumpff(psi * 0.9998)
        above = stumpff(psi)
        assert below == pytest.approx(above, abs=1e-10)


def test_upfg_steers_a_vacuum_stage_into_the_target_orbit_and_plane():
    """Source: the target itself, reached by a flight that SciPy integrates (point mass, central gravity, the
    constant thrust along the guidance's direction, held over each 1 s major cycle, cut-off on the target's
    energy by an integration event): the stage starts 6 nmi and 1.1 deg out of the target plane, 10 deg above
    the horizon at 250,000 ft and 9,000 ft/s (about stage 2 of classic_lv). The orbit is 100 nmi circular
    within 0.5 nmi, its plane the target's within 0.01 deg, and the converged first t_go predicts the burn to
    1 % (measured: 99.89 x 100.11 nmi, 0.0002 deg, 313.7 s flown against 312.3 s predicted)."""
    inclination = math.radians(28.5)
    normal = np.array([0.0, -math.sin(inclination), math.cos(inclination)])
    target = upfg.orbit_target(MU, RE, 100.0, 100.0, normal)
    stage = upfg.Stage(29850.0, 450.0 * 32.174)
    flow = stage.thrust_lbf / stage.exhaust_velocity_ft_s
    up = np.array([1.0, 0.0, 0.0])
    downrange = np.array([0.0, math.cos(inclination + 0.02), math.sin(inclination + 0.02)])
    r0 = (RE + 250000.0) * up + 6.0 * NMI_FT * normal
    g = math.radians(10.0)
    v0 = 9000.0 * (math.cos(g) * downrange + math.sin(g) * up)
    a_target = RE + 100.0 * NMI_FT

    def powered(t, y, direction):
        return np.concatenate([_two_body(t, y[:6])[:6] + np.r_[0, 0, 0, stage.thrust_lbf / y[6] * direction],
                               [-flow]])

    def energy_reached(t, y, direction):
        return -MU / (2 * a_target) - (0.5 * y[3:6] @ y[3:6] - MU / np.linalg.norm(y[:3]))

    energy_reached.terminal = True
    t, y = 0.0, np.concatenate([r0, v0, [900.0]])
    solution = upfg.engage(MU, target, stage, t, y[:3], y[3:6], y[6])
    predicted = solution.tgo_s
    while True:
        out = solve_ivp(powered, (t, t + upfg.CYCLE_S), y, args=(solution.direction(t),), events=energy_reached,
                        rtol=1e-10, atol=1e-6)
        t, y = out.t[-1], out.y[:, -1]
        if out.status == 1:
            break
        assert t < 2 * predicted
        if solution.tgo_s - (t - solution.time_s) > upfg.TERMINAL_S:
            solution = upfg.cycle(MU, target, stage, solution, t, y[:3], y[3:6], y[6])
    elements = orbit_elements(WGS84, y[:3], y[3:6])
    assert elements.perigee_nmi == pytest.approx(100.0, abs=0.5)
    assert elements.apogee_nmi == pytest.approx(100.0, abs=0.5)
    h = np.cross(y[:3], y[3:6])
    assert math.degrees(math.acos(h @ normal / np.linalg.norm(h))) < 0.01
    assert t == pytest.approx(predicted, rel=0.01)
