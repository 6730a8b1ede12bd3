"""Closed loops around the bundled vehicle: wires passed through by name, integral action, pitch = yaw.

Sources: identical paths built two ways (an uncertainty wire that copies the
gust input must respond as the gust does), the analytic steady state of
integral action (zero attitude error at T10, zero alpha at max-Q with the
alpha integral), and the reference figure that pitch and yaw are identical
(cylindrical vehicle).
"""

import control
import numpy as np
import pytest
from conftest import CLASSIC_CASE

from robustlv.control.loops import close_loop, open_loop
from robustlv.control.margins import loop_margins
from robustlv.control.plant import analysis_vehicle
from robustlv.data import load_case


@pytest.fixture(scope="module")
def classic():
    return load_case(CLASSIC_CASE)


def with_wires(vehicle):
    """The vehicle with an input ``wp_cma[1]`` entering as ``gust`` does and an output ``zp_cma[1]`` = alpha."""
    g = list(vehicle.input_labels).index("gust")
    a = list(vehicle.output_labels).index("alpha")
    return control.ss(vehicle.A, np.hstack([vehicle.B, vehicle.B[:, [g]]]), np.vstack([vehicle.C, vehicle.C[[a]]]),
                      np.block([[vehicle.D, vehicle.D[:, [g]]], [vehicle.D[[a]], vehicle.D[a, g]]]),
                      states=list(vehicle.state_labels), inputs=list(vehicle.input_labels) + ["wp_cma[1]"],
                      outputs=list(vehicle.output_labels) + ["zp_cma[1]"], name="vehicle_with_wires")


def frequency_responses(system, inputs, outputs, omega):
    i = [list(system.input_labels).index(u) for u in inputs]
    o = [list(system.output_labels).index(y) for y in outputs]
    return np.asarray(control.frequency_response(system, omega).complex)[np.ix_(o, i)]


def test_close_loop_passes_uncertainty_wires_through(classic):
    dataset = classic.slice("T80")
    closed = close_loop(with_wires(analysis_vehicle(dataset)), dataset, extra_inputs=["wp_cma[1]"],
                        extra_outputs=["zp_cma[1]"])
    assert list(closed.input_labels) == ["phi_cmd", "theta_cmd", "psi_cmd", "gust", "wp_cma[1]"]
    assert closed.output_labels[-1] == "zp_cma[1]"
    omega = np.array([0.1, 1.0, 4.0, 20.0])
    via_gust = frequency_responses(closed, ["gust"], ["alpha"], omega)
    np.testing.assert_allclose(frequency_responses(closed, ["wp_cma[1]"], ["alpha"], omega), via_gust, rtol=1e-9)
    np.testing.assert_allclose(frequency_responses(closed, ["gust"], ["zp_cma[1]"], omega), via_gust, rtol=1e-9)


def test_integral_action_in_steady_state(classic):
    """T10 (theta integral): the measured attitude theta_imu (theta plus the flex slope at the IMU) follows
    theta_cmd with unit DC gain. T80 (alpha integral, load relief), rigid vehicle: a steady gust leaves no
    aerodynamic incidence (qalpha = Q (alpha - alpha_w) -> 0, the accelerometer equation being exact at rest;
    without feedback it would be of the order of Q / V per ft/s)."""
    t10 = classic.slice("T10")
    for vehicle in (analysis_vehicle(t10, slosh=False, flex=False), analysis_vehicle(t10)):
        closed = close_loop(vehicle, t10, outputs=["theta_imu"])
        dc = np.asarray(control.dcgain(closed))
        assert dc[0, list(closed.input_labels).index("theta_cmd")] == pytest.approx(1.0, rel=1e-6)
    t80 = classic.slice("T80")
    closed = close_loop(analysis_vehicle(t80, slosh=False, flex=False), t80, outputs=["qalpha"])
    no_relief = t80.flight.qbar_psf / t80.flight.velocity_ft_s
    assert abs(np.asarray(control.dcgain(closed))[0, list(closed.input_labels).index("gust")]) < 1e-9 * no_relief


def test_pitch_and_yaw_loops_are_identical(classic):
    """Reference figure: the cross-section is cylindrical and the yaw law is the pitch law, so the pitch and
    yaw loops have the same margins."""
    dataset = classic.slice("T60")
    vehicle = analysis_vehicle(dataset, slosh=False, flex=False)
    pitch = loop_margins(open_loop(vehicle, dataset, "pitch"))
    yaw = loop_margins(open_loop(vehicle, dataset, "yaw"))
    assert yaw.gain_margin_db == pytest.approx(pitch.gain_margin_db, abs=1e-6)
    assert yaw.phase_margin_deg == pytest.approx(pitch.phase_margin_deg, abs=1e-6)
    assert yaw.crossover_rad_s == pytest.approx(pitch.crossover_rad_s, rel=1e-8)
