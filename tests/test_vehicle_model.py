"""Tests of robustlv.vehicle.build_model against first-principles results on the hand-written mini_lv case."""

import dataclasses
import pathlib

import numpy as np
import pytest

import robustlv
from robustlv.vehicle import build_model, slosh_frequency_at

MINI = pathlib.Path(__file__).parent / "fixtures" / "mini_lv"


@pytest.fixture(scope="module")
def t10():
    return robustlv.load_case(MINI).slice("T10")


def _replace(record, **changes):
    """A copy of a nested record with dotted-path changes, e.g. ``flight__qbar_psf=0``."""
    groups = {}
    for key, value in changes.items():
        head, _, tail = key.partition("__")
        if tail:
            groups.setdefault(head, {})[tail] = value
        else:
            record = dataclasses.replace(record, **{head: value})
    for head, sub in groups.items():
        record = dataclasses.replace(record, **{head: _replace(getattr(record, head), **sub)})
    return record


def _response(sys, outputs, inputs, omega):
    """Frequency response (n_omega, n_out, n_in) of sys from named inputs to named outputs."""
    sub = sys[list(outputs), list(inputs)]
    return np.array([np.atleast_2d(sub(1j * w)) for w in omega])


def test_rigid_pitch_pole_is_the_root_of_the_short_period_cubic(t10):
    """Pitch rigid body: theta' = q, q' = M_a alpha + M_q q, alpha' = Z_a alpha + q - (g sin theta0 / V) theta.

    det(sI - A) = s^3 - (M_q + Z_a) s^2 + (M_q Z_a - M_a) s + M_a g sin(theta0) / V, with
    M_a = Q S (L C_m_a - (x_mrc - x_cg) C_z_a) / I_yy (moment transferred from the MRC to the
    CG), M_q = Q S L C_mq (L / 2V) / I_yy, Z_a = Q S C_z_a / (m V). The model's unstable pole must
    be the positive real root of this independently written cubic.
    """
    d = t10
    f, a, m = d.flight, d.aero, d.mass
    qs = f.qbar_psf * a.ref_area_ft2
    m_a = qs * (a.ref_length_ft * a.cm_alpha_per_rad - (a.mrc_ft[0] - m.cg_ft[0]) * a.cz_alpha_per_rad) / m.iyy_slug_ft2
    m_q = qs * a.ref_length_ft * a.cmq_per_rad * a.ref_length_ft / (2 * f.velocity_ft_s) / m.iyy_slug_ft2
    z_a = qs * a.cz_alpha_per_rad / (m.mass_slug * f.velocity_ft_s)
    gs = f.gravity_ft_s2 * np.sin(np.radians(f.theta_deg)) / f.velocity_ft_s
    roots = np.roots([1.0, -(m_q + z_a), m_q * z_a - m_a, m_a * gs])
    expected = np.sort(np.repeat(roots[roots.real > 0].real, 2))  # pitch and yaw alike
    sys = build_model(d, slosh=False, flex=False)
    poles = np.linalg.eigvals(sys.A)
    unstable = poles[poles.real > 1e-9]
    np.testing.assert_allclose(np.sort(unstable.real), expected, rtol=1e-9)
    np.testing.assert_allclose(unstable.imag, 0.0, atol=1e-9)


def test_time_to_double_matches_ln2_over_sqrt_m_alpha(t10):
    """Short-period approximation (M_q = 0, Z_a / V small, gravity term small): s = sqrt(M_a), T2 = ln 2 / sqrt(M_a).

    Fast, heavy variant of T10 in horizontal flight (V = 3000 ft/s, 100x mass, theta_0 = 0) so that
    Z_a = -1.2e-5 1/s and the gravity term vanish against sqrt(M_a) = 0.43 1/s; T2 must agree to 0.1 %.
    """
    d = _replace(t10, aero__cmq_per_rad=0.0, flight__velocity_ft_s=3000.0, mass__mass_slug=3.0e5,
                 flight__theta_deg=0.0)
    a, m = d.aero, d.mass
    qs = d.flight.qbar_psf * a.ref_area_ft2
    m_a = qs * (a.ref_length_ft * a.cm_alpha_per_rad - (a.mrc_ft[0] - m.cg_ft[0]) * a.cz_alpha_per_rad) / m.iyy_slug_ft2
    pole = max(np.linalg.eigvals(build_model(d, slosh=False, flex=False).A).real)
    assert np.log(2) / pole == pytest.approx(np.log(2) / np.sqrt(m_a), rel=1e-3)


def test_slosh_poles_at_scaled_frequency_with_dataset_damping(t10):
    """A light slosh mass (0.01 slug) hardly loads the vehicle, so the slosh poles are those of
    z'' + 2 zeta w z' + w^2 z = 0 with w = w_1g sqrt(A_x / g0), twice (y and z): reference section 5.1, the
    frequencies "at 1g acceleration ... scaled proportionally to the square root of the vehicle acceleration",
    1 g being standard gravity whatever the local gravity at the slice's altitude (the pendulum's w^2 = A_x / l)."""
    tank = dataclasses.replace(t10.slosh[0], mass_slug=0.01)
    d = dataclasses.replace(t10, slosh=(tank,))
    w = tank.frequency_1g_rad_s * np.sqrt(d.flight.axial_accel_ft_s2 / (9.80665 / 0.3048))
    assert slosh_frequency_at(tank, d.flight) == pytest.approx(w, rel=1e-12)
    in_orbit = dataclasses.replace(d.flight, gravity_ft_s2=30.4)
    assert slosh_frequency_at(tank, in_orbit) == pytest.approx(w, rel=1e-12)
    expected = -tank.damping * w + 1j * w * np.sqrt(1 - tank.damping ** 2)
    poles = np.linalg.eigvals(build_model(d, flex=False).A)
    near = poles[np.abs(poles - expected) < 0.05 * w]
    assert near.size == 2
    np.testing.assert_allclose(near, expected, rtol=1e-5)


def test_flex_pole_at_mode_frequency_with_modal_damping(t10):
    """With a generalized mass so large that the vehicle's forces hardly excite the mode, its poles are
    those of eta'' + 2 zeta w eta' + w^2 eta = 0 (the modal equation with the dataset's w and zeta)."""
    mode = dataclasses.replace(t10.flex_modes[0], generalized_mass_slug=1.0e9)
    d = dataclasses.replace(t10, flex_modes=(mode,))
    w, z = mode.frequency_rad_s, mode.damping
    expected = -z * w + 1j * w * np.sqrt(1 - z ** 2)
    poles = np.linalg.eigvals(build_model(d, slosh=False).A)
    near = poles[np.abs(poles - expected) < 0.05 * w]
    assert near.size == 1
    np.testing.assert_allclose(near, expected, rtol=1e-7)


def test_tail_wags_dog_zero(t10):
    """In vacuum (Q = 0) the pitch rate obeys I_yy q' = -(T l delta + (m_e l_e l + I_e) delta'')
    (gimbal force T delta and nozzle reaction m_e l_e delta'' at the gimbal, l aft of the CG, plus the
    actuator's reaction couple I_e delta''; Greensite, Analysis and Design of Space Vehicle Flight
    Control Systems, tail-wags-dog). With delta'' = s^2 delta, q / delta vanishes at
    s = +-j sqrt(T l / (m_e l_e l + I_e)) and only there."""
    d = _replace(t10, flight__qbar_psf=0.0)
    e = d.tvc_engines[0]
    lever = d.mass.cg_ft[0] - e.position_ft[0]
    w_zero = np.sqrt(e.thrust_lbf * lever / (e.nozzle_mass_slug * e.nozzle_cg_to_gimbal_ft * lever
                                              + e.nozzle_inertia_slug_ft2))
    sys = build_model(d, slosh=False, flex=False, twd=True)
    omega = np.array([0.5 * w_zero, w_zero, 2.0 * w_zero])
    g = _response(sys, ["q"], ["dy_1", "ddy_1"], omega)[:, 0, :]
    total = g[:, 0] - omega ** 2 * g[:, 1]
    assert abs(total[1]) < 1e-9 * abs(g[1, 0])
    nozzle = e.nozzle_mass_slug * e.nozzle_cg_to_gimbal_ft * lever + e.nozzle_inertia_slug_ft2
    expected = -(e.thrust_lbf * lever - nozzle * omega ** 2) / (d.mass.iyy_slug_ft2 * 1j * omega)
    np.testing.assert_allclose(total, expected, rtol=1e-9, atol=1e-12)


def test_pitch_and_yaw_identical_for_the_cylindrical_vehicle(t10):
    """Rotating the body 90 deg about x maps (z, y) to (y, -z): theta <-> psi, q <-> r, alpha <-> -beta,
    acc_z <-> -acc_y, and the engine pair's dy <-> dz. The mini vehicle is axisymmetric except for its
    pitch-plane-only mode, so with flex off the pitch and yaw responses must agree to rounding."""
    sys = build_model(t10, flex=False)
    omega = np.logspace(-2, 2, 40)
    pitch = _response(sys, ["theta", "q", "alpha", "acc_z", "theta_imu", "qalpha"], ["dy_1", "dy_2"], omega).sum(2)
    yaw = _response(sys, ["psi", "r", "beta", "acc_y", "psi_imu", "qbeta"], ["dz_1", "dz_2"], omega).sum(2)
    np.testing.assert_allclose(yaw * np.array([1, 1, -1, -1, 1, -1]), pitch, rtol=1e-9, atol=1e-14)


def test_gust_gives_alpha_equal_to_gust_over_v_with_rotation_held(t10):
    """With the attitude held (theta = q = 0) the only equilibrium of alpha' = Z_a (alpha - alpha_w) + ...
    is zero aerodynamic normal force: the vehicle drifts with the wind, so alpha -> alpha_w = v_w / V
    for a gust along +z, and Q-alpha (aerodynamic incidence) -> 0. The slosh masses settle where their
    springs balance the tank's specific force, which then vanishes too."""
    sys = build_model(t10, flex=False)
    keep = [i for i, s in enumerate(sys.state_labels) if s in ("alpha",) or s.startswith("slosh_")]
    a = sys.A[np.ix_(keep, keep)]
    b = sys.B[keep, sys.input_labels.index("gust")]
    x = np.linalg.solve(a, -b)
    alpha = x[[sys.state_labels[i] for i in keep].index("alpha")]
    assert alpha == pytest.approx(1.0 / t10.flight.velocity_ft_s, rel=1e-12)
    c = sys.C[sys.output_labels.index("qalpha"), keep]
    dq = sys.D[sys.output_labels.index("qalpha"), sys.input_labels.index("gust")]
    assert abs(c @ x + dq) < 1e-12


@pytest.mark.parametrize("twd", [False, True])
@pytest.mark.parametrize("external_slosh", [False, True])
@pytest.mark.parametrize("slosh,flex", [(True, True), (False, False), (True, False)])
def test_signal_names_are_the_models_and_follow_the_effector_loads(t10, slosh, flex, twd, external_slosh):
    """signal_names lists the built model's states, inputs and outputs; the inputs are the effector loads of
    robustlv.vehicle.effectors in order (gimbals, gimbal accelerations with twd, throttles, RCS) then the gust, and
    with twd one load-torque output ``torque_<plane>_<i>`` per gimbal acceleration ``dd<plane>_<i>``."""
    from robustlv.vehicle.effectors import gimbal_loads, rcs_loads, tail_wags_dog_loads, throttle_loads
    from robustlv.vehicle.model import signal_names

    model = build_model(t10, slosh=slosh, flex=flex, twd=twd, external_slosh=external_slosh)
    states, inputs, outputs = signal_names(t10, slosh=slosh, flex=flex, twd=twd, external_slosh=external_slosh)
    assert (list(model.state_labels), list(model.input_labels), list(model.output_labels)) == (states, inputs,
                                                                                               outputs)
    accelerations = [ld.name for ld in tail_wags_dog_loads(t10)] if twd else []
    loads = [ld.name for ld in gimbal_loads(t10)] + accelerations + [ld.name for ld in throttle_loads(t10)]
    loads += [ld.name for ld in rcs_loads(t10)]
    assert inputs[:len(loads) + 1] == loads + ["gust"]
    assert [o for o in outputs if o.startswith("torque_")] == [f"torque_{n[2:]}" for n in accelerations]
