"""Linear gimbal actuator against its analytic transfer functions (reference section 6.3 structure)."""

import dataclasses
import pathlib

import numpy as np
import pytest

import robustlv
from robustlv.errors import DatasetError
from robustlv.vehicle.actuator import actuator_bank, actuator_model

MINI = pathlib.Path(__file__).parent / "fixtures" / "mini_lv"


@pytest.fixture(scope="module")
def t10():
    return robustlv.load_case(MINI).slice("T10")


def test_combined_stiffness_is_the_series_spring(t10):
    """Three springs in series: 1/K = 1/4e6 + 1/6e6 + 1/8e6 ft lbf/rad, K = 24e6/13 (hand arithmetic)."""
    assert t10.actuator.combined_stiffness() == pytest.approx(24e6 / 13, rel=1e-12)


@pytest.mark.parametrize("zeta", [0.0, 0.1])
def test_actuator_transfer_functions(t10, zeta):
    """x' = k (R u - x), I delta'' = (K_T + c s)(x/R - delta) + T_load (c = 2 zeta sqrt(K_T I)) give
    delta/u = k/(s+k) (K_T + c s)/(I s^2 + c s + K_T), delta/T_load = 1/(I s^2 + c s + K_T),
    delta''/u = s^2 delta/u, x/u = k R/(s+k); the rocking poles are those of s^2 + 2 zeta w s + w^2,
    w^2 = K_T / I."""
    act, eng = dataclasses.replace(t10.actuator, rocking_damping=zeta), t10.tvc_engines[0]
    sys = actuator_model(act, eng, 1, "y")
    assert np.allclose(actuator_model(t10.actuator, eng, 1, "y", rocking_damping=zeta).A, sys.A, rtol=0, atol=0)
    assert sys.input_labels == ["dy_1_cmd", "torque_y_1"] and sys.output_labels == ["dy_1", "ddy_1", "xy_1"]
    k, arm, kt, inertia = act.loop_gain_per_s, act.moment_arm_ft, act.combined_stiffness(), eng.nozzle_inertia_slug_ft2
    c = 2 * zeta * np.sqrt(kt * inertia)
    for w in (0.0, 3.0, 30.0, 300.0):
        s = 1j * w
        g = sys(s)
        rock = inertia * s ** 2 + c * s + kt
        cmd = k / (s + k) * (kt + c * s) / rock
        np.testing.assert_allclose(g[:, 0], [cmd, s ** 2 * cmd, k * arm / (s + k)], rtol=1e-10, atol=1e-12 * kt)
        np.testing.assert_allclose(g[:, 1], [1 / rock, s ** 2 / rock, 0.0], rtol=1e-10, atol=1e-15)
    wn = np.sqrt(kt / inertia)
    expected = np.sort_complex(np.array([-k, -zeta * wn + 1j * wn * np.sqrt(1 - zeta ** 2),
                                         -zeta * wn - 1j * wn * np.sqrt(1 - zeta ** 2)]))
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(sys.A)), expected, rtol=1e-10)


def test_bank_is_every_plane_of_every_tvc_engine(t10):
    """The bank is block-diagonal: each plane's response equals actuator_model's, with no cross terms."""
    bank = actuator_bank(t10)
    assert bank.input_labels[:4] == ["dy_1_cmd", "dz_1_cmd", "dy_2_cmd", "dz_2_cmd"]
    one = actuator_model(t10.actuator, t10.tvc_engines[1], 2, "z")
    g = bank[["dz_2", "ddz_2", "xz_2", "dy_1"], ["dz_2_cmd", "torque_z_2"]](3j)
    np.testing.assert_allclose(g[:3], one(3j), rtol=1e-12)
    np.testing.assert_allclose(g[3], 0.0, atol=0)


def test_engine_without_inertia_refused(t10):
    engine = dataclasses.replace(t10.tvc_engines[0], nozzle_inertia_slug_ft2=0.0)
    d = dataclasses.replace(t10, engines=(engine,) + t10.engines[1:])
    with pytest.raises(DatasetError, match=r"engines\[E1\]\.nozzle_inertia_slug_ft2: found 0; expected the positive"):
        actuator_bank(d)
