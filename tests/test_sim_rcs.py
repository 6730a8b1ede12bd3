"""RCS jet selection and phase-plane logic (reference section 6.7) by hand, on a pure-inertia roll axis and on the
classic_lv stage-2 jets."""

import control
import numpy as np
import pytest

from robustlv.data import load_case
from robustlv.sim import simulate
from robustlv.sim.rcs import PhasePlane, jet_torques, phase_plane_request, reaction_control, select_jets

# Hand layout, CG at the origin (torque r x f worked by hand):
# A at (0, 1, 0) force +z 1 lbf -> (1, 0, 0); B at (-10, 1, 0) force +z 1 lbf -> (1, 10, 0);
# C at (0, 0, 1) force -y 0.8 lbf -> (0.8, 0, 0); D at (0, 0, 1) force -y 0.6 lbf -> (0.6, 0, 0); rows + then -.
HAND = np.array([[1, 0, 0], [-1, 0, 0], [1, 10, 0], [-1, -10, 0], [0.8, 0, 0], [-0.8, 0, 0], [0.6, 0, 0],
                 [-0.6, 0, 0]], float)


def test_best_jet_and_those_above_72_percent():
    """Source: reference 6.7 rule worked by hand on HAND: for +roll A+ and B+ give 1, C+ 0.8 >= 0.72, D+ 0.6 < 0.72."""
    assert np.flatnonzero(select_jets(HAND, [1, 0, 0])).tolist() == [0, 2, 4]


def test_off_axis_direction_keeps_only_the_best():
    """Source: by hand, e_u = (1, 0.1, 0)/|.|: B+ gives 2.0/1.005, the next A+ 1/1.005 is below 72 % of it."""
    assert np.flatnonzero(select_jets(HAND, [1, 0.1, 0])).tolist() == [2]
    assert np.flatnonzero(select_jets(HAND, [0, -1, 0])).tolist() == [3]


def test_max_jets_and_no_direction():
    """Source: by hand: at most two of A+, B+, C+ (the two largest, A+ and B+); no direction fires nothing."""
    assert np.flatnonzero(select_jets(HAND, [1, 0, 0], max_jets=2)).tolist() == [0, 2]
    assert not select_jets(HAND, [0, 0, 0]).any()


def test_classic_lv_roll_fires_all_four_jets_as_a_pure_couple():
    """Source: REFERENCE-FIGURES (4 tangential +-3 lbf jets, + nozzles of left/right along -z, top/bottom along -y)
    worked by hand: each jet gives 3 lbf x 6.1 ft = 18.3 ft lbf of roll, and its pitch or yaw torque is cancelled by
    the opposite jet, so a +roll request fires all four, 73.2 ft lbf of pure roll."""
    dataset = load_case("cases/classic_lv").slice("T350")
    torques = jet_torques(dataset)
    assert np.abs(torques[:, 0]) == pytest.approx([18.3] * 8)
    rcs = reaction_control(dataset, deadband_deg=0.5, hysteresis_deg=0.1)
    _, (requests, forces) = rcs.update(0, 0.0, np.zeros(0), np.array([-0.1, 0.0, 0.0]), rcs.initial_mode())
    assert requests == (1,)
    assert np.count_nonzero(forces) == 4
    couple = sum(f / j.thrust_lbf * torques[2 * i] for i, (f, j) in enumerate(zip(forces, dataset.rcs_jets)))
    assert couple == pytest.approx([73.2, 0.0, 0.0], abs=1e-9)


def test_phase_plane_switching_lines_with_hysteresis():
    """Source: the switching lines worked by hand, s = e + tau w, d = 1, h = 0.2, tau = 2."""
    plane = PhasePlane(1.0, 0.2, 2.0)
    assert phase_plane_request(plane, 0.5, 0.3, 0) == -1          # s = 1.1 > d
    assert phase_plane_request(plane, 0.5, 0.2, -1) == -1         # s = 0.9: inside the hysteresis, keeps firing
    assert phase_plane_request(plane, 0.5, 0.1, -1) == 0          # s = 0.7 < d - h: stops
    assert phase_plane_request(plane, 0.5, 0.2, 0) == 0           # s = 0.9 coasting: stays off
    assert phase_plane_request(plane, -0.5, -0.3, 0) == 1         # s = -1.1 < -d


def _roll_axis(rcs, inertia):
    """Pure inertia I p' = sum of jet roll torques + disturbance (input ``disturbance``, ft lbf)."""
    names = list(rcs.outputs)
    b = np.zeros((2, len(names) + 2))
    b[1, :len(names)] = rcs.torques[0::2, 0] / inertia
    b[1, len(names)] = 1.0 / inertia
    return control.ss([[0, 1], [0, 0]], b, np.eye(2), np.zeros((2, len(names) + 2)), states=["phi", "p"],
                      inputs=names + ["disturbance", "phi_cmd"], outputs=["phi_imu", "p_imu"], name="roll_axis")


def test_phase_plane_drives_pure_inertia_into_the_deadband():
    """Source: phase-plane behaviour (reference 6.7): from 3 deg the roll error slides down the switching line
    into the deadband, then cycles inside it, |e| < d, with a residual rate below h / tau."""
    dataset = load_case("cases/classic_lv").slice("T350")
    rcs = reaction_control(dataset, deadband_deg=0.5, hysteresis_deg=0.1, rate_gain_s=1.0, period_s=0.02)
    t = np.linspace(0.0, 30.0, 1501)
    h = simulate(_roll_axis(rcs, dataset.mass.ixx_slug_ft2), t, blocks=[rcs], initial={"phi": np.radians(3.0)},
                 method="RK45", rtol=1e-8, atol=1e-11)
    late = h.after(15.0)
    assert np.max(np.abs(np.degrees(late["phi_imu"]))) < 0.5
    assert np.max(np.abs(np.degrees(late["p_imu"]))) < 0.1


def test_disturbance_limit_cycle_sits_on_the_deadband():
    """Source: phase-plane limit cycle under a constant disturbance (reference 6.7 logic; stage-2 roll disturbance
    10 ft lb, REFERENCE-FIGURES): the error is held on the switching line at the deadband edge, firing again and
    again, between d - h and d (with tau w of the cycle about zero)."""
    dataset = load_case("cases/classic_lv").slice("T350")
    deadband, hysteresis = 0.5, 0.1
    rcs = reaction_control(dataset, deadband_deg=deadband, hysteresis_deg=hysteresis, rate_gain_s=1.0,
                           period_s=0.02)
    t = np.linspace(0.0, 60.0, 3001)
    h = simulate(_roll_axis(rcs, dataset.mass.ixx_slug_ft2), t, blocks=[rcs], inputs={"disturbance": 10.0},
                 method="RK45", rtol=1e-8, atol=1e-11)
    late = h.after(30.0)
    error = np.degrees(late["phi_imu"])
    assert error.max() < deadband + 0.02
    assert error.min() > deadband - hysteresis - 0.3
    firings = np.count_nonzero(np.diff((late["rcs_RCS_top"] != 0).astype(int)) == 1)
    assert firings >= 3
