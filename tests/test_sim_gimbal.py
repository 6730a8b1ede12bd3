"""Non-linear gimbal actuator (reference section 6.3): Coulomb friction, position and rate limits, seeded noise,
each checked by hand on one plane driven through a pass-through linear part."""

import dataclasses

import control
import numpy as np
import pytest

from robustlv.data import load_case
from robustlv.sim import gimbal_actuators, simulate

BREAKAWAY_FT_LBF = 1000.0


@pytest.fixture(scope="module")
def dataset():
    d = load_case("cases/classic_lv").slice("T350")
    actuator = dataclasses.replace(d.actuator, static_friction_ft_lbf=BREAKAWAY_FT_LBF, dynamic_friction_ft_lbf=800.0)
    return dataclasses.replace(d, actuator=actuator)


def _bench(block):
    """Commands ``cmd_<g>`` pass to ``<g>_cmd``; the load torques are zero; outputs ``angle_<g>`` read the gimbals."""
    gimbals = list(block.gimbals)
    inputs = gimbals + [f"d{g}" for g in gimbals] + [f"cmd_{g}" for g in gimbals]
    outputs = [f"{g}_cmd" for g in gimbals] + [f"torque_{g[1:]}" for g in gimbals] + [f"angle_{g}" for g in gimbals]
    n = len(gimbals)
    d = np.zeros((3 * n, 3 * n))
    d[:n, 2 * n:] = np.eye(n)
    d[2 * n:, :n] = np.eye(n)
    return control.ss(np.zeros((0, 0)), np.zeros((0, 3 * n)), np.zeros((3 * n, 0)), d, inputs=inputs,
                      outputs=outputs, name="bench")


def _run(block, command_deg, duration=1.5):
    t = np.linspace(0.0, duration, int(duration / 0.005) + 1)
    inputs = {f"cmd_{g}": np.radians(command_deg) for g in block.gimbals}
    return simulate(_bench(block), t, inputs=inputs, blocks=[block], method="RK45", rtol=1e-8, atol=1e-11)


def test_command_below_breakaway_does_not_move_the_gimbal(dataset):
    """Source: hand check of reference 6.3: K_T = 1/(1/675000 + 2/1350000) = 337,500 ft lbf/rad, so a 0.1 deg
    command pushes with at most 589 ft lbf < 1,000 ft lbf breakaway: the nozzle stays at exactly zero."""
    block = gimbal_actuators(dataset, friction=True)
    assert block.stiffness_ft_lbf_rad[0] == pytest.approx(337500.0)
    h = _run(block, 0.1)
    assert np.all(h["dy_1"] == 0.0) and np.all(h["dz_1"] == 0.0)
    assert h["xy_1"][-1] == pytest.approx(np.radians(0.1) * dataset.actuator.moment_arm_ft, rel=1e-6)


def test_command_above_breakaway_moves_and_sticks_within_the_friction_band(dataset):
    """Source: hand check: a 0.5 deg command breaks away (1,800 ft lbf > 1,000); the nozzle stops where the spring
    torque no longer exceeds the breakaway, within 1000 / 337500 rad = 0.17 deg of the command."""
    h = _run(gimbal_actuators(dataset, friction=True), 0.5, duration=3.0)
    final = np.degrees(h["dy_1"][-1])
    assert 0.0 < final and abs(final - 0.5) <= np.degrees(BREAKAWAY_FT_LBF / 337500.0) + 1e-9
    assert np.all(h.after(2.5)["dy_1_rate"] == 0.0)


def test_position_and_rate_limits(dataset):
    """Source: Engine.max_deflection_deg = 6 and Actuator.rate_limit_deg_s = 20 of the stage-2 data: a 10 deg
    command ends at 6 deg, and the shaft never strokes faster than 20 deg/s times the moment arm."""
    h = _run(gimbal_actuators(dataset, friction=False), 10.0, duration=1.5)
    stroke_rate = np.diff(h["xy_1"]) / np.diff(h.time_s)
    assert np.max(np.abs(stroke_rate)) <= np.radians(20.0) * dataset.actuator.moment_arm_ft * (1 + 1e-9)
    assert np.max(np.abs(stroke_rate)) == pytest.approx(np.radians(20.0), rel=1e-6)
    assert np.degrees(h["xy_1"][-1]) == pytest.approx(6.0, rel=1e-9)


def test_noise_is_seeded_and_enters_the_shaft_loop(dataset):
    """Source: the noise rule (samples N(0, sigma) from (seed, k), held over each period) and the exact discrete
    shaft loop x_{k+1} = a x_k + (1 - a) R n_k, a = exp(-k_loop dt), with a zero command and no limits reached."""
    sigma = np.radians(0.05)
    block = gimbal_actuators(dataset, friction=False, noise_deg=0.05, seed=7, period_s=0.005)
    h = _run(block, 0.0, duration=0.5)
    again = _run(block, 0.0, duration=0.5)
    assert np.array_equal(h.values, again.values)
    a = np.exp(-dataset.actuator.loop_gain_per_s * 0.005)
    x = h["xy_1"][::1]
    noise = np.array([sigma * np.random.default_rng([7, k]).standard_normal(2)[0] for k in range(x.size - 1)])
    assert x[1:] == pytest.approx(a * x[:-1] + (1 - a) * dataset.actuator.moment_arm_ft * noise, abs=1e-10)


def test_the_case_gimbal_friction_holds_a_small_command():
    """Source: hand check with the case's own friction (no dataset edit): the stage-2 bearing torque is mu F_vac r =
    0.015 x 29,850 lbf x 0.25 ft = 111.9 ft lbf breakaway (case README, vehicle_description.toml); a 0.01 deg
    command pushes with 337,500 x 1.745e-4 = 58.9 ft lbf < 111.9, so the nozzle of the case does not move, while
    without friction it swings to the command (and past it: the rocking mode)."""
    t350 = load_case("cases/classic_lv").slice("T350")
    assert t350.actuator.static_friction_ft_lbf == pytest.approx(0.015 * 29850.0 * 0.25, rel=1e-5)
    assert t350.actuator.dynamic_friction_ft_lbf == pytest.approx(0.01 * 29850.0 * 0.25, rel=1e-5)
    stuck = _run(gimbal_actuators(t350, friction=True), 0.01, duration=0.5)
    assert np.all(stuck["dy_1"] == 0.0)
    free = _run(gimbal_actuators(t350, friction=False), 0.01, duration=0.5)
    assert np.degrees(np.abs(free["dy_1"])).max() > 0.009
