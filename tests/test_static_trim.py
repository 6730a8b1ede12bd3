"""Trim along the trajectory: hand-computed moment balances of a toy vehicle, and the bundled case."""

import dataclasses
import json

import cvxpy as cp
import numpy as np
import pytest
from conftest import CLASSIC_CASE, MINI_CASE

from robustlv import load_case
from robustlv.data.vehicle import Aerodynamics, Engine, FlightCondition, MassProperties
from robustlv.errors import DatasetError
from robustlv.static import load_trim, slice_at, stage_data, static_effectors, trim_along, trim_slice
from robustlv.static.trim import REGULARISATION, disturbance_accelerations, trim_history_from_json

T, L_ARM, ROLL_ARM = 50000.0, 33.0, 2.5    # thrust per TVC engine, CG to gimbal plane, engine offset (ft)
QS = 450.0 * 78.54


def toy_vehicle(cm0=0.1, cz0=-0.05):
    """Two gimballing engines at z = +-2.5 ft, 33 ft aft of the CG, and a fixed centre engine that throttles."""
    base = load_case(MINI_CASE).slice("T60")
    engines = (
        Engine(name="E1", position_ft=(-95.0, 0.0, 2.5), thrust_lbf=T, gimbal_pitch=True, gimbal_yaw=True,
               max_deflection_deg=6.0),
        Engine(name="E2", position_ft=(-95.0, 0.0, -2.5), thrust_lbf=T, gimbal_pitch=True, gimbal_yaw=True,
               max_deflection_deg=6.0),
        Engine(name="E3", position_ft=(-95.0, 0.0, 0.0), thrust_lbf=40000.0, throttle_range=(0.9, 1.1)),
    )
    aero = Aerodynamics(ref_area_ft2=78.54, ref_length_ft=10.0, mrc_ft=(-50.0, 0.0, 0.0), ca=0.3,
                        cz_alpha_per_rad=-2.5, cm_alpha_per_rad=8.0, cy_beta_per_rad=-2.5, cn_beta_per_rad=-8.0,
                        cz0=cz0, cm0=cm0)
    mass = MassProperties(mass_slug=2200.0, cg_ft=(-62.0, 0.0, 0.0), ixx_slug_ft2=3e4, iyy_slug_ft2=2e6,
                          izz_slug_ft2=2e6)
    flight = FlightCondition(time_s=60.0, mach=1.3, velocity_ft_s=1300.0, qbar_psf=450.0, altitude_ft=3e4,
                             axial_accel_ft_s2=60.0)
    return dataclasses.replace(base, engines=engines, aero=aero, mass=mass, flight=flight, slosh=())


def by_name(solution):
    return dict(zip(solution.names, solution.command))


def test_toy_trim_matches_hand_moment_balance():
    # Hand balance (small angles): pitch  -2 T l dy + M_aero = 0, M_aero = QS (L Cm0 - (x_mrc - x_cg) Cz0);
    # yaw  -T l (dz1 + dz2) + N = 0;  roll  -2.5 T dz1 + 2.5 T dz2 + L = 0 (E1 at z = +2.5: M_x = -z F_y);
    # axial  (2 T + T3 (1 + tau) - QS Ca) / m = A_x.
    roll, yaw = 500.0, 2000.0
    solution = trim_slice(toy_vehicle(), (roll, 0.0, yaw))
    u = by_name(solution)
    m_aero = QS * (10.0 * 0.1 - (-50.0 + 62.0) * -0.05)
    dy = m_aero / (2 * T * L_ARM)
    assert u["dy_1"] == pytest.approx(dy, rel=1e-9) and u["dy_2"] == pytest.approx(dy, rel=1e-9)
    assert u["dz_1"] == pytest.approx(yaw / (2 * T * L_ARM) + roll / (2 * ROLL_ARM * T), rel=1e-9)
    assert u["dz_2"] == pytest.approx(yaw / (2 * T * L_ARM) - roll / (2 * ROLL_ARM * T), rel=1e-9)
    tau = (2200.0 * 60.0 - (2 * T + 40000.0 - QS * 0.3)) / 40000.0
    assert u["throttle_3"] == pytest.approx(tau, rel=1e-9)
    assert solution.trimmed
    assert np.abs(solution.residual_moment_ft_lbf).max() < 1e-6 and abs(solution.residual[3]) < 1e-9


def test_initial_trim_selects_the_nearest_balance():
    # Differential pitch gimbaling of E1/E2 makes no moment (both on the y = 0 line), so the trim is unique
    # only up to it: from an initial guess dy = (+a, -a) the nearest balance is (dy + a, dy - a).
    a = np.radians(1.0)
    free = trim_slice(toy_vehicle(), (0.0, 0.0, 0.0))
    names = free.names
    initial = np.array([{"dy_1": a, "dy_2": -a}.get(n, 0.0) for n in names])
    started = by_name(trim_slice(toy_vehicle(), (0.0, 0.0, 0.0), initial))
    dy = by_name(free)["dy_1"]
    assert started["dy_1"] == pytest.approx(dy + a, rel=1e-8) and started["dy_2"] == pytest.approx(dy - a, rel=1e-8)


def test_untrimmable_moment_saturates_the_gimbals_and_reports_the_residual():
    # Needed deflection 1.5 x the 6 deg limit: both gimbals at +6 deg, residual M - 2 T l dmax (hand).
    limit = np.radians(6.0)
    m_needed = 1.5 * 2 * T * L_ARM * limit
    cm0 = m_needed / (QS * 10.0)
    solution = trim_slice(toy_vehicle(cm0=cm0, cz0=0.0))
    u = by_name(solution)
    assert u["dy_1"] == pytest.approx(limit, rel=1e-9) and u["dy_2"] == pytest.approx(limit, rel=1e-9)
    assert solution.residual_moment_ft_lbf[1] == pytest.approx(m_needed - 2 * T * L_ARM * limit, rel=1e-6)
    assert not solution.trimmed


@pytest.fixture(scope="module")
def classic():
    return load_case(CLASSIC_CASE)


def test_bundled_stage1_trims_to_zero_residuals_with_25_controls(classic):
    data = stage_data(classic, 1)
    assert len(static_effectors(slice_at(data, 80.0)).names) == 25     # reference: 8 + 8 gimbals + 9 throttles
    history = trim_along(data)
    assert history.trimmed.all()
    assert np.abs(history.residual_moment_ft_lbf).max() < 1e-6 and np.abs(history.residual_axial_ft_s2).max() < 1e-9


def test_bundled_stage2_trim_balances_the_external_torques(classic):
    # Reference section 1.2: 1,000 ft-lb pitch and yaw, 10 ft-lb roll. At the lowest Q-bar of stage 2 the one
    # TVC engine balances pitch by -T l dy + 1000 + M_aero = 0 and yaw by -T l dz + 1000 = 0 (hand, small
    # angles; M_aero = QS (L Cm - (x_mrc - x_cg) Cz) from the slice's coefficients, zero sideslip).
    data = stage_data(classic, 2)
    assert len(static_effectors(slice_at(data, 300.0)).names) == 7    # reference: 2 gimbals, 4 RCS, 1 throttle
    history = trim_along(data)
    assert history.trimmed.all() and np.abs(history.residual_moment_ft_lbf).max() < 1e-6
    assert data.trajectory.disturbance_torque_ft_lbf == (10.0, 1000.0, 1000.0)
    i = int(np.argmin(data.trajectory.qbar_psf))
    vehicle = slice_at(data, data.trajectory.time_s[i])
    engine, aero = vehicle.tvc_engines[0], vehicle.aero
    arm = vehicle.mass.cg_ft[0] - engine.position_ft[0]
    qs = vehicle.flight.qbar_psf * aero.ref_area_ft2
    m_aero = qs * (aero.ref_length_ft * aero.cm0 - (aero.mrc_ft[0] - vehicle.mass.cg_ft[0]) * aero.cz0)
    u = dict(zip(history.names, history.command[i]))
    # The RCS jets, aft of the CG, take a share of order 1e-6 of these moments in the minimum-effort trim.
    assert u["dy_1"] == pytest.approx((1000.0 + m_aero) / (engine.thrust_lbf * arm), rel=1e-4)
    assert u["dz_1"] == pytest.approx(1000.0 / (engine.thrust_lbf * arm), rel=1e-4)


def test_saved_trim_round_trips_and_initialises_the_next(classic, tmp_path):
    data = stage_data(classic, 2)
    times = data.trajectory.time_s[:20]
    first = trim_along(data, times)
    path = tmp_path / "trim.json"
    path.write_text(json.dumps(first.to_json()))
    saved = load_trim(path)
    assert np.array_equal(saved.command, first.command) and saved.names == first.names
    again = trim_along(data, times, previous=saved)
    np.testing.assert_allclose(again.command, first.command, atol=1e-12)


def test_broken_trim_file_is_a_dataset_error(tmp_path):
    path = tmp_path / "trim.json"
    path.write_text('{"stage": 1}')
    with pytest.raises(DatasetError, match="without time_s"):
        load_trim(path)
    with pytest.raises(DatasetError, match="rows of 2 commands"):
        trim_history_from_json({"stage": 1, "time_s": [0, 1], "names": ["dy_1", "dz_1"], "command": [[0, 0]],
                                "residual_moment_ft_lbf": [], "residual_axial_ft_s2": [], "trimmed": []})


def test_bounded_trim_matches_a_cvxpy_solution_of_the_same_problem():
    # Second implementation: the module docstring's bounded, weighted, regularised least squares solved by cvxpy
    # (Clarabel) on a toy whose pitch and yaw needs exceed the gimbal limits while roll does not.
    torque = (3000.0, 0.0, 2.5 * 2 * T * L_ARM * np.radians(6.0))
    vehicle = toy_vehicle(cm0=1.2 * 2 * T * L_ARM * np.radians(6.0) / (QS * 10.0), cz0=0.0)
    effectors = static_effectors(vehicle)
    b, s = effectors.partials, effectors.half_range
    d = disturbance_accelerations(vehicle, torque)
    w = 1.0 / (np.abs(b) @ s)
    u = cp.Variable(len(s))
    objective = cp.sum_squares(cp.multiply(w, b @ u + d)) + REGULARISATION ** 2 * cp.sum_squares(cp.multiply(1 / s, u))
    cp.Problem(cp.Minimize(objective), [u >= effectors.lower, u <= effectors.upper]).solve(solver=cp.CLARABEL)
    solution = trim_slice(vehicle, torque)
    assert not solution.trimmed
    np.testing.assert_allclose(solution.command, u.value, atol=1e-6 * s.max())


def test_offset_thrust_line_is_trimmed_by_hand():
    # The throttling centre engine moved 0.5 ft off the axis (z = +0.5) puts T3 x 0.5 ft of nose-up pitch
    # moment on the vehicle (M_y = z F_x); with no aero moment the gimbals balance it: 2 T l dy = 0.5 T3 plus
    # the moment of the centre engine's throttle change, which the hand balance includes as
    # 0.5 T3 (1 + tau) (tau from the axial balance, as in the first toy test).
    base = toy_vehicle(cm0=0.0, cz0=0.0)
    engines = base.engines[:2] + (dataclasses.replace(base.engines[2], position_ft=(-95.0, 0.0, 0.5)),)
    u = by_name(trim_slice(dataclasses.replace(base, engines=engines)))
    tau = (2200.0 * 60.0 - (2 * T + 40000.0 - QS * 0.3)) / 40000.0
    assert u["throttle_3"] == pytest.approx(tau, rel=1e-6)
    assert u["dy_1"] + u["dy_2"] == pytest.approx(0.5 * 40000.0 * (1 + tau) / (T * L_ARM), rel=1e-6)
