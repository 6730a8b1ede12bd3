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
    the LOX mass between the centre of rotation and the CG) and adds it to the LH2 mode (phase-stable). Closed-loop
    damping from the eigenvalues of the simulation loop (robustlv.control.modes.slosh_damping). The reference's
    linear LOX mode is unstable at zeta 0.002; the bundled case keeps about 0.0004 (see the sim notes)."""
    for zeta in (0.002, 0.02):
        dataset = _with_damping(t350, zeta)
        modes = {m.tank: m for m in slosh_damping(simulation_loop(dataset, roll="rcs"), dataset)}
        assert modes["LOX"].closed_loop_damping < zeta
        assert modes["LH2"].closed_loop_damping > zeta


@pytest.mark.slow
def test_pendulum_slosh_with_spin_settles_into_a_bounded_limit_cycle(t350):
    """Source: REFERENCE-FIGURES: "acceptable limit cycles from zeta = 0.01, including an initial spin rate of
    200 deg/s", initial attitude [-1, -2, 2] deg, commands [+5, +5, -5] deg. Built-in scenario slosh-t350 (LOX
    pendulum from 10 deg spinning at 200 deg/s, LH2 from 5 deg), 30 s. Over the last 10 s (robustlv run: LOX
    swirl 1.5-3.4 deg, gimbals within 0.022 deg, roll 5.06-5.43 deg) the pendulums have come down from their
    initial angles, the gimbals cycle at a few hundredths of a degree, far inside the 6 deg limit, and the
    attitude holds near the commands (roll inside the RCS deadband of 0.5 deg)."""
    history = run_scenario(t350, BUILT_IN["slosh-t350"])
    late = history.after(20.0)
    assert np.degrees(late["pendulum_LOX_theta"]).max() < 5.0
    assert np.degrees(late["pendulum_LH2_theta"]).max() < 5.0
    assert np.degrees(np.abs(late["dy_1"])).max() < 0.05 and np.degrees(np.abs(late["dz_1"])).max() < 0.05
    assert np.abs(np.degrees(late["theta"]) - 5.0).max() < 1.5
    assert np.abs(np.degrees(late["psi"]) + 5.0).max() < 1.5
    assert np.abs(np.degrees(late["phi"]) - 5.0).max() < 0.5 + 0.1
