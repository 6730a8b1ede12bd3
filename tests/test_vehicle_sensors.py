"""Sensor outputs, products of inertia, RCS and flex excitation, checked against hand-derived formulas."""

import dataclasses
import pathlib

import pytest

import robustlv
from robustlv.data import RcsJet
from robustlv.vehicle import build_model

MINI = pathlib.Path(__file__).parent / "fixtures" / "mini_lv"


@pytest.fixture(scope="module")
def vacuum():
    """mini_lv T10 with Q = 0, so that only the effectors load the vehicle."""
    d = robustlv.load_case(MINI).slice("T10")
    return dataclasses.replace(d, flight=dataclasses.replace(d.flight, qbar_psf=0.0))


def _d(sys, output, inp):
    return sys.D[sys.output_labels.index(output), sys.input_labels.index(inp)]


def test_accelerometer_reads_translation_plus_rotation(vacuum):
    """Rigid, Q = 0: a gimbal step gives at once F_z = -T delta and q' = -T l delta / I_yy; an accelerometer
    r_x = x_acc - x_cg forward of the CG reads f_z = F_z / m + (w' x r)_z = -T/m + T l r_x / I_yy per rad."""
    d = vacuum
    e = d.tvc_engines[0]
    lever, r_x = d.mass.cg_ft[0] - e.position_ft[0], d.sensors.accelerometer_ft[0] - d.mass.cg_ft[0]
    sys = build_model(d, slosh=False, flex=False)
    expected = -e.thrust_lbf / d.mass.mass_slug + e.thrust_lbf * lever * r_x / d.mass.iyy_slug_ft2
    assert _d(sys, "acc_z", "dy_1") == pytest.approx(expected, rel=1e-12)
    assert _d(sys, "acc_y", "dz_1") == pytest.approx(-expected, rel=1e-12)


def test_products_of_inertia_couple_roll_and_yaw(vacuum):
    """A roll jet (tangential force at the skin) with I_xz != 0: the classical Euler-equation solution
    p' = (I_zz L + I_xz N) / (I_xx I_zz - I_xz^2), r' = (I_xz L + I_xx N) / (I_xx I_zz - I_xz^2)
    (Etkin, Dynamics of Flight), with the jet's L = -z F_y and N = x_r F_y about the CG."""
    jet = RcsJet(name="R1", position_ft=(-20.0, 0.0, 5.0), force_direction=(0.0, 1.0, 0.0), thrust_lbf=3.0)
    d = dataclasses.replace(vacuum, rcs_jets=(jet,), mass=dataclasses.replace(vacuum.mass, ixz_slug_ft2=5000.0))
    m = d.mass
    roll = -(jet.position_ft[2] - m.cg_ft[2]) * 1.0
    yaw = (jet.position_ft[0] - m.cg_ft[0]) * 1.0
    det = m.ixx_slug_ft2 * m.izz_slug_ft2 - m.ixz_slug_ft2 ** 2
    sys = build_model(d, slosh=False, flex=False)
    col = sys.B[:, sys.input_labels.index("rcs_R1")]
    p_dot, r_dot = col[sys.state_labels.index("p")], col[sys.state_labels.index("r")]
    assert p_dot == pytest.approx((m.izz_slug_ft2 * roll + m.ixz_slug_ft2 * yaw) / det, rel=1e-12)
    assert r_dot == pytest.approx((m.ixz_slug_ft2 * roll + m.ixx_slug_ft2 * yaw) / det, rel=1e-12)
    assert col[sys.state_labels.index("beta")] == pytest.approx(1.0 / (m.mass_slug * d.flight.velocity_ft_s))


def test_flex_excitation_and_imu_slope(vacuum):
    """Modal equation m_g eta'' = phi_E1 . F: a gimbal angle loads the mode by phi_z(E1) (-T) / m_g; the IMU
    attitude adds the slope, theta_imu = theta + sigma_y(imu) eta, and its gyro sigma_y(imu) eta'."""
    d = vacuum
    mode, e = d.flex_modes[0], d.tvc_engines[0]
    sys = build_model(d, slosh=False)
    b = sys.B[sys.state_labels.index("eta_1_dot"), sys.input_labels.index("dy_1")]
    assert b == pytest.approx(mode.points["E1"].shape[2] * -e.thrust_lbf / mode.generalized_mass_slug, rel=1e-12)
    c = sys.C[sys.output_labels.index("theta_imu")]
    assert c[sys.state_labels.index("eta_1")] == pytest.approx(mode.points["imu"].slope[1])
    assert c[sys.state_labels.index("theta")] == 1.0
    gyro = sys.C[sys.output_labels.index("q_imu")]
    assert gyro[sys.state_labels.index("eta_1_dot")] == pytest.approx(mode.points["imu"].slope[1])


def test_thrust_follows_the_local_slope(vacuum):
    """Every engine's thrust turns with the structure at its gimbal: F_z = -T sigma_y eta, so in vacuum
    alpha' = F_z / (m V) gets -sum_e T_e sigma_y(e) / (m V) per unit eta."""
    d = vacuum
    mode = d.flex_modes[0]
    sys = build_model(d, slosh=False)
    expected = -sum(e.thrust_lbf * mode.points[e.name].slope[1] for e in d.engines) / (
        d.mass.mass_slug * d.flight.velocity_ft_s)
    a = sys.A[sys.state_labels.index("alpha"), sys.state_labels.index("eta_1")]
    assert a == pytest.approx(expected, rel=1e-12)


def test_load_torque_is_the_recoil_of_the_vehicle(vacuum):
    """Nozzle about its gimbal (l aft of the CG), Q = 0, rigid: a gimbal acceleration ddy recoils the vehicle,
    q' = -(I_e + m_e l_e l) ddy / I_yy and F_z = -m_e l_e ddy, so the torque the vehicle's motion puts on the
    nozzle, -I_e q' - m_e l_e f_z(gimbal) with f_z = F_z / m + l q', is
    [(I_e + m_e l_e l)^2 / I_yy + (m_e l_e)^2 / m] ddy (the reduced effective nozzle inertia). A gimbal angle
    dy gives q' = -T l dy / I_yy, F_z = -T dy and, with the nozzle CG displaced under A_x, the torque
    [I_e T l / I_yy + m_e l_e (T / m + T l^2 / I_yy - A_x)] dy. In yaw the engine's offset z_e from the
    axis makes the recoil roll the vehicle too, adding (z_e m_e l_e)^2 / I_xx to the ddz torque."""
    d = vacuum
    e = d.tvc_engines[0]
    lever, ml, ie = d.mass.cg_ft[0] - e.position_ft[0], e.nozzle_mass_slug * e.nozzle_cg_to_gimbal_ft, \
        e.nozzle_inertia_slug_ft2
    m, iyy, t, ax = d.mass.mass_slug, d.mass.iyy_slug_ft2, e.thrust_lbf, d.flight.axial_accel_ft_s2
    sys = build_model(d, slosh=False, flex=False, twd=True)
    assert _d(sys, "torque_y_1", "ddy_1") == pytest.approx((ie + ml * lever) ** 2 / iyy + ml ** 2 / m, rel=1e-12)
    assert _d(sys, "torque_y_1", "dy_1") == pytest.approx(ie * t * lever / iyy + ml * (t / m + t * lever ** 2 / iyy
                                                                                       - ax), rel=1e-12)
    z_e = e.position_ft[2] - d.mass.cg_ft[2]
    assert _d(sys, "torque_z_1", "ddz_1") == pytest.approx((ie + ml * lever) ** 2 / d.mass.izz_slug_ft2 + ml ** 2 / m
                                                           + (z_e * ml) ** 2 / d.mass.ixx_slug_ft2, rel=1e-12)
