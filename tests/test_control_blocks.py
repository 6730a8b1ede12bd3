"""FCS building blocks: filters, incidence estimator, the named connection with algebraic loops.

Sources: analytic transfer functions evaluated at chosen frequencies, the
estimator's analytic steady state and pole, and python-control's
``feedback`` run side by side with :func:`robustlv.control.signals.connect`.
"""

import control
import numpy as np
import pytest

from robustlv.control.errors import ControlError
from robustlv.control.estimators import IncidenceEstimator, estimator_system
from robustlv.control.fcs import AxisLaw, FlightControlLaw, flight_control_system
from robustlv.control.filters import gain_block, integrator, low_pass, notch
from robustlv.control.signals import connect


def response(system, w):
    return complex(np.asarray(control.frequency_response(system, [w]).complex).reshape(-1)[0])


def test_low_pass_matches_its_transfer_function():
    """H = w^2 / (s^2 + 2 zeta w s + w^2): 1 at DC, 1 / (2 zeta) in magnitude and -90 deg at s = j w."""
    filt = low_pass(20.0, damping=0.4)
    assert abs(response(filt, 1e-6)) == pytest.approx(1.0, rel=1e-9)
    at_corner = response(filt, 20.0)
    assert abs(at_corner) == pytest.approx(1 / 0.8, rel=1e-9)
    assert np.degrees(np.angle(at_corner)) == pytest.approx(-90.0, abs=1e-9)


def test_notch_depth_is_the_damping_ratio():
    """(s^2 + 2 zz w s + w^2) / (s^2 + 2 zp w s + w^2) at s = j w is zz / zp; unit gain far away."""
    filt = notch(4.0, zero_damping=0.02, pole_damping=0.5)
    assert response(filt, 4.0) == pytest.approx(0.04, rel=1e-9)
    assert abs(response(filt, 400.0)) == pytest.approx(1.0, abs=1e-3)
    assert abs(response(filt, 0.004)) == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize("notch_frequency", [0.0, 3.0])
def test_estimator_solves_the_acceleration_equation(notch_frequency):
    """Analytic: at steady state x_est = (a - sum N_k delta_k) / N_i; the loop pole is at -bandwidth
    (without notch)."""
    est = IncidenceEstimator("alpha", "acc_z", -8.0, (("dy_1", 2.0), ("dy_2", 3.0)), 4.0,
                             notch_frequency_rad_s=notch_frequency, notch_zero_damping=0.05, notch_pole_damping=0.5)
    system = estimator_system(est)
    dc = np.asarray(control.dcgain(system)).reshape(-1)
    np.testing.assert_allclose(dc, [1 / -8.0, -2.0 / -8.0, -3.0 / -8.0], rtol=1e-9)
    if not notch_frequency:
        np.testing.assert_allclose(np.linalg.eigvals(system.A), [-4.0], rtol=1e-12)


def test_connect_solves_an_algebraic_loop_like_feedback():
    """Two systems with feed-through in a loop: connect by names equals control.feedback (positive)."""
    g = control.ss([[-1.0]], [[1.0]], [[2.0]], [[0.5]], inputs=["u"], outputs=["y"], states=["xg"], name="g")
    h = control.ss([[-3.0]], [[1.0]], [[1.0]], [[0.25]], inputs=["y"], outputs=["v"], states=["xh"], name="h")
    injection = gain_block([[1.0, 1.0]], ["w", "v"], ["u"], "sum")
    joined = connect([g, h, injection], ["w"], ["y"])
    reference = control.feedback(control.ss(g.A, g.B, g.C, g.D), control.ss(h.A, h.B, h.C, h.D), sign=1)
    for w in (0.0, 0.7, 5.0):
        assert response(joined, w) == pytest.approx(response(reference, w), rel=1e-12)
    assert list(joined.state_labels) == ["xg", "xh"]


def test_connect_refuses_ambiguous_or_missing_signals():
    a = integrator(input="u", output="y", name="a")
    b = integrator(input="u", output="y", name="b")
    with pytest.raises(ControlError, match="in two systems"):
        connect([a, b], ["u"], ["y"])
    with pytest.raises(ControlError, match="no output"):
        connect([a], ["u"], ["z"])


def test_fcs_state_feedback_signs_and_integral():
    """Static part of the pitch law: demand = -(K_theta (theta_imu - theta_cmd) + K_q q_imu) at DC with a
    fast low-pass; the theta integral makes the DC gain from a constant attitude error infinite."""
    law = FlightControlLaw(loops=(AxisLaw("pitch", ("theta", "q"), (2.0, 3.0)),), lowpass_bandwidth_rad_s=1e4)
    fcs = flight_control_system(law)
    dc = dict(zip(fcs.input_labels, np.asarray(control.dcgain(fcs)).reshape(-1)))
    assert dc == pytest.approx({"theta_imu": -2.0, "theta_cmd": 2.0, "q_imu": -3.0}, rel=1e-9)
    with_integral = flight_control_system(FlightControlLaw(
        loops=(AxisLaw("pitch", ("theta", "q", "theta_int"), (2.0, 3.0, 0.5)),), lowpass_bandwidth_rad_s=1e4))
    assert "theta_int" in with_integral.state_labels
    assert abs(response(with_integral, 1e-4)) > 1e3
