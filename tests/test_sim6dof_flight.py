"""The 6-DOF flight of classic_lv: the compiled kernel against the Python right-hand side and the sim blocks it
repeats, and the whole flight from the pad to cut-off (events, inclination, loads, insertion)."""

import dataclasses

import numpy as np
import pytest
from conftest import CLASSIC_CASE

from robustlv.data import load_case
from robustlv.sim.pendulum import pendulum_dynamics
from robustlv.sim6dof import flight_vehicle, fly, nominal_parameters
from robustlv.sim6dof.flight import Held, Phase, initial_state, kernel_rates, rates
from robustlv.sim6dof.parameters import WindProfile
from robustlv.static.performance import Dispersions


@pytest.fixture(scope="module")
def case():
    """classic_lv, which carries its launch site and target orbit."""
    return load_case(CLASSIC_CASE)


@pytest.fixture(scope="module")
def whole_flight(case):
    vehicle = flight_vehicle(case)
    return vehicle, fly(vehicle)


def _disturbed_state(vehicle, phase, rng):
    """A state off the pad: moving, rotating, gimbals deflected, slosh masses displaced."""
    x = initial_state(vehicle, phase)
    x[3:6] += rng.normal(0.0, 300.0, 3)
    x[10:13] += rng.normal(0.0, 0.02, 3)
    x[0:3] += 20000.0 * x[0:3] / np.linalg.norm(x[0:3])
    n_t = phase.n_tanks
    for k in range(n_t):
        x[14 + 4 * k:18 + 4 * k] = rng.normal(0.0, [0.3, 0.3, 0.2, 0.2])
    x[14 + 4 * n_t:] = rng.normal(0.0, 0.01, 3 * phase.n_planes)
    return x


@pytest.mark.parametrize("stage_number", [1, 2])
def test_compiled_kernel_matches_the_python_right_hand_side(case, stage_number):
    """Source: a second implementation side by side: flight.rates, which calls robustlv.sim.pendulum and
    robustlv.sim.gimbal themselves, at a disturbed state with wind, gust, RCS and load torques. The only
    difference is the kernel's tabulated atmosphere (log-linear every 100 ft: 1e-6 relative)."""
    parameters = dataclasses.replace(nominal_parameters(case), wind=WindProfile(peak_speed_ft_s=150.0))
    vehicle = flight_vehicle(case, parameters)
    stage = vehicle.stages[stage_number - 1]
    phase = Phase(stage, True, True, stage.roll_rcs)
    rng = np.random.default_rng(stage_number)
    x = _disturbed_state(vehicle, phase, rng)
    jets = rng.choice([-3.0, 0.0, 3.0], len(stage.jet_positions_ft)).astype(float)
    held = Held(rng.normal(0.0, 0.02, phase.n_planes), rng.normal(0.0, 50.0, phase.n_planes), jets, 12.0,
                np.full(phase.n_tanks, 0.01), stage.actuators.initial_mode())
    reference = rates(vehicle, phase, held, 30.0, x)
    compiled, _ = kernel_rates(vehicle, phase, held, 30.0, x)
    scale = np.maximum(np.abs(reference), 1e-6)
    assert np.max(np.abs(compiled - reference) / scale) < 1e-4
    assert np.allclose(compiled, reference, rtol=1e-4, atol=1e-9)


def test_the_pendulum_block_agrees_with_the_kernel_small_angle_frequency():
    """Source: robustlv.sim.pendulum (the reused block): at small angles its lateral acceleration is
    -(A_x / l) y, the spring-mass slosh frequency w^2 = A_x / l that the mass schedule's l = g0 / w_1g^2 gives."""
    length = 32.174 / 3.11 ** 2
    _, acceleration, _ = pendulum_dynamics(length, 0.0, (1e-4, 0.0, 0.0, 0.0), (2 * 32.174, 0.0, 0.0))
    assert acceleration[1] == pytest.approx(-(2 * 32.174 / length) * 1e-4, rel=1e-6)


def test_whole_flight_events_inclination_and_loads(case, whole_flight):
    """Source: the issue's whole-flight checks. The events follow the description (stage-1 burn of its usable
    propellant at n F_vac / (Isp g0), the coast, the fairing at its time); the largest Q-alpha stays below the
    static analysis's dispersed bound Qbar_max x alpha_max (robustlv.static.performance with its default 4 deg
    dispersion). The pitch attitude follows its command within 3.5 deg in powered flight after 30 s (measured
    2.73 deg at 120.4 s with T10, T30 and T60 retuned; 1.99 before); from separation to 5 s after ignition it
    drifts to 4.79 deg (5.85 before the retuning): stage 2
    separates at about 4 psf, not the reference's 0.5, and its 3-lbf jets cannot hold the aerodynamic torque
    over the 10 s coast (the bundled trajectory's separation is open work). The inclination is part of the
    insertion check below."""
    vehicle, flight = whole_flight
    events = flight.events
    assert list(events) == ["lift_off", "separation", "ignition", "fairing_jettison", "cut_off"]
    engines = vehicle.stages[0].engines
    schedule = vehicle.stages[0].mass[True]
    burn = (schedule.full_mass_slug - schedule.dry_mass_slug) / engines.mass_flow_slug_s
    assert events["separation"] == pytest.approx(burn, abs=0.02)
    assert events["ignition"] == pytest.approx(events["separation"] + vehicle.parameters.coast_s, abs=1e-9)
    h = flight.history
    bound = max(case.stage(1).trajectory.qbar_psf) * Dispersions().alpha_max_deg
    assert np.max(np.abs(h["qalpha_psf_deg"])) < bound
    error = np.abs(h["theta_error_deg"])
    coast = (h.time_s >= events["separation"]) & (h.time_s <= events["ignition"] + 5.0)
    assert np.max(error[(h.time_s > 30.0) & ~coast]) < 3.5
    assert np.max(error[coast]) < 7.0


def test_whole_flight_reaches_the_target_orbit(case, whole_flight):
    """Source: the issue's insertion check: perigee and apogee within a few nmi (here 5) and the inclination
    within 0.1 deg of the case's target orbit (classic_lv: 100 nmi circular at 28.5 deg), reached by stage 2's
    closed-loop guidance (robustlv.sim6dof.upfg) and the cut-off on the target's energy. Measured: 99.98 x
    100.79 nmi at 28.501 deg, at the target's radius within 2 ft and 1.4 ft/s above its speed (the energy cut-off
    is taken at the 0.02 s step, 2.3 ft/s; each ft/s above circular raises the apogee 0.55 nmi). The cut-off
    comes before the propellant runs out, and the flight path is horizontal within 0.1 deg."""
    vehicle, flight = whole_flight
    h = flight.history
    assert h["inclination_deg"][-1] == pytest.approx(case.orbit.inclination_deg, abs=0.1)
    assert h["perigee_nmi"][-1] == pytest.approx(case.orbit.perigee_nmi, abs=5.0)
    assert h["apogee_nmi"][-1] == pytest.approx(case.orbit.apogee_nmi, abs=5.0)
    assert abs(h["inertial_gamma_deg"][-1]) < 0.1
    assert h["mass_slug"][-1] > vehicle.stages[1].mass[False].dry_mass_slug
