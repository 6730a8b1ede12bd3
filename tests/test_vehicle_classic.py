"""The vehicle layer on every slice of the bundled classic two-stage launch vehicle (cases/classic_lv)."""

import pathlib

import control
import numpy as np
import pytest

import robustlv
from robustlv.vehicle import build_model, effector_partials, mixing_matrix, slosh_frequency_at

CLASSIC = pathlib.Path(__file__).resolve().parents[1] / "cases" / "classic_lv"
CASE = robustlv.load_case(CLASSIC)
SLICES = CASE.slice_names


@pytest.fixture(scope="module", params=SLICES)
def dataset(request):
    return CASE.slice(request.param)


def test_pitch_and_yaw_identical_with_slosh_and_flex(dataset):
    """Reference figures: cylindrical cross-section, pitch and yaw dynamics identical. Under the 90 deg
    rotation about x (z -> y, y -> -z) theta/dy = psi/dz, q/dy = r/dz, alpha/dy = -beta/dz,
    acc_z/dy = -acc_y/dz for the sum over all gimbals (whose roll moments cancel), flex modes included
    (the modal data has a mode in each plane)."""
    sys = build_model(dataset)
    dy = [u for u in sys.input_labels if u.startswith("dy_")]
    dz = [u for u in sys.input_labels if u.startswith("dz_")]
    pitch_out = ["theta", "q", "alpha", "acc_z", "theta_imu", "q_imu", "qalpha"]
    yaw_out = ["psi", "r", "beta", "acc_y", "psi_imu", "r_imu", "qbeta"]
    sign = np.array([1, 1, -1, -1, 1, 1, -1])
    pitch, yaw = sys[pitch_out, dy], sys[yaw_out, dz]
    for w in np.logspace(-2, 2.3, 20):
        p = pitch(1j * w).sum(axis=1)
        np.testing.assert_allclose(sign * yaw(1j * w).sum(axis=1), p, rtol=1e-6, atol=1e-9 * np.abs(p).max())


def test_mixing_identity_on_every_slice(dataset):
    """P K = I for the flight mixing logic: stage 1, 3 demands to 8 pitch + 8 yaw gimbals; stage 2,
    3 demands to 2 gimbals + 4 RCS jets (reference figures: vehicle)."""
    mix = mixing_matrix(dataset)
    p, _, cols = effector_partials(dataset)
    assert mix.matrix.shape == ((16, 3) if dataset.stage == 1 else (6, 3))
    assert mix.commands == cols
    np.testing.assert_allclose(p @ mix.matrix, np.eye(3), atol=1e-9 * np.abs(mix.matrix).max() * np.abs(p).max())


def test_static_four_dof_mixing(dataset):
    """Static-analysis mixing with every engine's throttle and the axial demand: 25 x 4 in stage 1,
    7 x 4 in stage 2 (reference figures), P K = I. The case's engines do not throttle, so the test
    gives the throttles a 10 % scale of its own."""
    _, _, cols = effector_partials(dataset, throttles="all", axial=True)
    limits = {e: np.radians(6.0) ** 2 for e in cols if e.startswith("d")}
    limits.update({e: 0.1 ** 2 for e in cols if e.startswith("throttle")})
    limits.update({e: 3.0 ** 2 for e in cols if e.startswith("rcs")})
    mix = mixing_matrix(dataset, throttles="all", axial=True, weights=limits)
    assert mix.matrix.shape == ((25, 4) if dataset.stage == 1 else (7, 4))
    p, rows, _ = effector_partials(dataset, throttles="all", axial=True)
    assert rows == ("roll", "pitch", "yaw", "axial")
    np.testing.assert_allclose(p @ mix.matrix, np.eye(4), atol=1e-8)


def test_time_to_double_at_max_q():
    """Reference figures, static analysis: stage 1 unstable in pitch and yaw, minimum T2 = 0.5 s at max-Q
    (T80). T2 = ln 2 / s_unstable of the rigid model, within 10 %, and smallest at T80."""
    t2 = {}
    for name in SLICES[:8]:
        poles = np.linalg.eigvals(build_model(CASE.slice(name), slosh=False, flex=False).A)
        t2[name] = np.log(2) / poles.real.max()
    assert min(t2, key=t2.get) == "T80"
    assert t2["T80"] == pytest.approx(0.5, rel=0.10)


def test_external_slosh_at_t350_matches_internal():
    """Reference section 5.3 on its own slice (T350): vehicle without slosh states plus two external
    spring-mass models (section 5.1) has the frequency response of the internal-slosh vehicle."""
    d = CASE.slice("T350")
    internal = build_model(d)
    external = build_model(d, external_slosh=True)
    tanks = []
    for t in d.slosh:
        w, z, m, ax = slosh_frequency_at(t, d.flight), t.damping, t.mass_slug, d.flight.axial_accel_ft_s2
        osc = np.array([[0.0, 1.0], [-w ** 2, -2 * z * w]])
        a = np.block([[osc, np.zeros((2, 2))], [np.zeros((2, 2)), osc]])
        b = np.array([[0.0, 0.0], [-1.0, 0.0], [0.0, 0.0], [0.0, -1.0]])
        c = np.array([[m * w ** 2, 2 * m * z * w, 0, 0], [0, 0, m * w ** 2, 2 * m * z * w],
                      [0, 0, -m * ax, 0], [m * ax, 0, 0, 0]])
        tanks.append(control.ss(a, b, c, np.zeros((4, 2)), inputs=[f"aslosh_{t.name}_y", f"aslosh_{t.name}_z"],
                                outputs=[f"fslosh_{t.name}_{k}" for k in "yz"] + [f"mslosh_{t.name}_{k}" for k in "yz"],
                                name=f"tank_{t.name}"))
    names = dict(inplist=internal.input_labels, outlist=internal.output_labels, inputs=internal.input_labels,
                 outputs=internal.output_labels)
    loop = control.interconnect([external] + tanks, **names)
    for w in np.logspace(-1, 2, 20):
        ref = internal(1j * w)
        np.testing.assert_allclose(loop(1j * w), ref, rtol=1e-7, atol=1e-9 * np.abs(ref).max())
