"""T350 slosh (reference section 5 and REFERENCE-FIGURES "Non-linear slosh (T350)"): the linear LOX mode under TVC
control, and the spherical-pendulum simulation with non-linear actuators and RCS roll settling into a limit cycle."""

import dataclasses

import numpy as np
import pytest

from robustlv.control.modes import slosh_damping
from robustlv.data import load_case
from robustlv.sim import simulation_loop
from robustlv.sim.run import run_scenario
from robustlv.sim.scenario import BUILT_IN


@pytest.fixture(scope="module")
def t350():
    return load_case("cases/classic_lv").slice("T350")


def _with_damping(dataset, zeta):
    return dataclasses.replace(dataset, slosh=tuple(dataclasses.replace(t, damping=zeta) for t in dataset.slosh))


def test_linear_lox_mode_is_phase_unstable_and_lh2_phase_stable(t350):
    """Source: reference 5 / REFERENCE-FIGURES: at T350 the loop removes damping from the LOX mode (phase-unstable,
    the LOX mass between the centre of rotation and the CG) and adds it to the LH2 mode (phase-stable); the linear
    LOX mode is unstable at zeta 0.002. Closed-loop damping from the eigenvalues of the simulation loop
    (robustlv.control.modes.slosh_damping). The reference's mode is still unstable at 0.02; the case's loop takes
    0.0025 of it (closed loop 0.0175, case README), so at 0.02 the test asserts the loss of damping only."""
    dataset = _with_damping(t350, 0.002)
    modes = {m.tank: m for m in slosh_damping(simulation_loop(dataset, roll="rcs"), dataset)}
    assert modes["LOX"].closed_loop_damping < 0.0
    assert modes["LH2"].closed_loop_damping > 0.002
    dataset = _with_damping(t350, 0.02)
    modes = {m.tank: m for m in slosh_damping(simulation_loop(dataset, roll="rcs"), dataset)}
    assert modes["LOX"].closed_loop_damping < 0.02
    assert modes["LH2"].closed_loop_damping > 0.02


def _swing_peaks(history, tank, start_s, end_s):
    window = history.after(start_s)
    keep = window.time_s <= end_s
    return float(np.degrees(window[f"pendulum_{tank}_theta"][keep]).max())


def test_pendulum_slosh_with_spin_decays_inside_the_limits():
    """Source: REFERENCE-FIGURES "Non-linear slosh (T350)": "acceptable limit cycles from zeta = 0.01, including an
    initial spin rate of 200 deg/s": the evidence of T350's waiver (design/T350.toml), fast. Built-in scenario
    slosh-t350 (non-linear actuators with the case's gimbal friction, RCS roll, LOX pendulum from 10 deg spinning
    at 200 deg/s, LH2 from 5 deg) for its first 6 s: the spinning LOX swing and the LH2 swing come down from their
    initial angles (the non-linear pendulum does not grow as the linear LOX mode does), and the gimbals stay far
    inside their 6 deg limit (robustlv run, 40 s: LOX swing 10 -> 3.6 deg, gimbals below 0.25 deg; the slow test
    below carries the full 30 s)."""
    t350 = load_case("cases/classic_lv").slice("T350")
    history = run_scenario(t350, dataclasses.replace(BUILT_IN["slosh-t350"], duration_s=6.0))
    assert _swing_peaks(history, "LOX", 3.0, 6.0) < _swing_peaks(history, "LOX", 0.0, 3.0) <= 10.0 + 1e-6
    assert _swing_peaks(history, "LH2", 3.0, 6.0) < _swing_peaks(history, "LH2", 0.0, 3.0)
    assert np.degrees(np.abs(history["dy_1"])).max() < 1.0 and np.degrees(np.abs(history["dz_1"])).max() < 1.0


@pytest.mark.slow
def test_pendulum_slosh_with_spin_settles_into_a_bounded_limit_cycle(t350):
    """Source: REFERENCE-FIGURES: "acceptable limit cycles from zeta = 0.01, including an initial spin rate of
    200 deg/s", initial attitude [-1, -2, 2] deg, commands [+5, +5, -5] deg. Built-in scenario slosh-t350 (LOX
    pendulum from 10 deg spinning at 200 deg/s, LH2 from 5 deg), 30 s. Over the last 10 s (robustlv run: LOX
    swing 3.9-5.3 deg and falling, gimbals within 0.09 deg, roll 4.7-5.4 deg) the pendulums have come down from
    their initial angles, the gimbals cycle at under a tenth of a degree, far inside the 6 deg limit, and the
    attitude holds near the commands (roll inside the RCS deadband of 0.5 deg). The LOX pendulum of the short
    stage-2 tank carries 190 slug (case README), four times the deep tank's, and settles more slowly."""
    history = run_scenario(t350, BUILT_IN["slosh-t350"])
    late = history.after(20.0)
    assert np.degrees(late["pendulum_LOX_theta"]).max() < 6.0
    assert np.degrees(late["pendulum_LH2_theta"]).max() < 5.0
    assert np.degrees(np.abs(late["dy_1"])).max() < 0.1 and np.degrees(np.abs(late["dz_1"])).max() < 0.1
    assert np.abs(np.degrees(late["theta"]) - 5.0).max() < 1.5
    assert np.abs(np.degrees(late["psi"]) + 5.0).max() < 1.5
    assert np.abs(np.degrees(late["phi"]) - 5.0).max() < 0.5 + 0.1
