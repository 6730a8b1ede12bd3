"""Robustness analysis on the hand-made rigid-body builder of test_uncertainty_ifl with an LQR state feedback.

Independent references: python-control's frequency response for nominal
performance, a brute-force search along random directions of the LFT for
robust stability, and the rebuilt toy vehicle for the worst cases.
"""

import control
import numpy as np
import pytest
from test_uncertainty_ifl import STATES, mini_t10, toy_build

from robustlv.analysis import PerformanceScaling, analyse_slice, largest_pole_real
from robustlv.errors import RobustlvError
from robustlv.report.verdict import checks_of, robust
from robustlv.uncertainty import PITCH, dataset_at, extract_ifl, lower_lft, named_ss, subsystem, upper_lft

OMEGA = np.logspace(-1, 2, 60)


def toy_close_for(dataset):
    """LQR state feedback on every toy state, gains from the nominal toy model (python-control's lqr)."""
    nominal = toy_build(dataset)
    gimbals = [u for u in nominal.input_labels if u != "gust"]
    b = nominal.B[:, [list(nominal.input_labels).index(u) for u in gimbals]]
    k, _, _ = control.lqr(nominal.A, b, np.diag([1, 1, 0.1, 1, 1, 0.1, 1, 1.0]), 1e-2 * np.eye(len(gimbals)))
    controller = named_ss(np.zeros((0, 0)), np.zeros((0, 8)), np.zeros((len(gimbals), 0)), -k, states=[],
                          inputs=STATES, outputs=gimbals)

    def close(plant, extra_inputs=(), extra_outputs=()):
        return lower_lft(plant, controller, keep_outputs=["qalpha", "qbeta"] + list(extra_outputs))

    return close


@pytest.fixture(scope="module")
def nominal_result():
    dataset = mini_t10()
    return analyse_slice(dataset, build=toy_build, close=toy_close_for(dataset), omega=OMEGA, samples=8)


@pytest.fixture(scope="module")
def scaled_result():
    dataset = mini_t10()
    return analyse_slice(dataset, build=toy_build, close=toy_close_for(dataset), omega=OMEGA, samples=0,
                         scale_uncertainty=30.0)


def test_lower_lft_matches_python_control_feedback():
    """Source: python-control's feedback (u = -K y with the same gains), names aside."""
    dataset = mini_t10()
    plant = toy_build(dataset)
    ours = toy_close_for(dataset)(plant)
    assert list(ours.output_labels) == ["qalpha", "qbeta"]
    gimbals = [u for u in plant.input_labels if u != "gust"]
    nominal = toy_build(dataset)
    b = nominal.B[:, [list(nominal.input_labels).index(u) for u in gimbals]]
    k, _, _ = control.lqr(nominal.A, b, np.diag([1, 1, 0.1, 1, 1, 0.1, 1, 1.0]), 1e-2 * np.eye(len(gimbals)))
    np.testing.assert_allclose(ours.A, nominal.A - b @ k, atol=1e-9)


def test_nominal_performance_is_the_scaled_gust_gain(nominal_result):
    """Source: python-control's frequency response of the closed toy loop, scaled by 25 ft/s / (Q 0.068 rad)."""
    dataset = mini_t10()
    loop = toy_close_for(dataset)(toy_build(dataset))
    curve = nominal_result.axes[PITCH].nominal_performance
    assert curve.omega[0] == 0.0 and np.array_equal(curve.omega[1:], OMEGA)
    g = control.frequency_response(subsystem(loop, ["gust"], ["qalpha"]), curve.omega).magnitude.ravel()
    np.testing.assert_allclose(curve.upper, g * 25.0 / (dataset.flight.qbar_psf * 0.068), rtol=1e-8)
    assert nominal_result.axes[PITCH].np_peak.upper >= curve.upper.max() * (1 - 1e-12)


def test_robust_stability_bounds_bracket_brute_force(nominal_result):
    """Source: brute force: along random sign directions of the pitch deltas, the smallest scale that
    destabilises the LFT closed loop (bisection on its poles) is at least 1 / mu_upper."""
    dataset = mini_t10()
    ifl = extract_ifl(dataset, build=toy_build)
    wp = [w for p in ifl.parameters for w in p.wire_inputs]
    zp = [z for p in ifl.parameters for z in p.wire_outputs]
    loop = toy_close_for(dataset)(ifl.plant, wp, zp)
    blocks = ifl.delta_blocks(PITCH)
    bwp = [w for b in blocks for w in b.wire_inputs]
    bzp = [z for b in blocks for z in b.wire_outputs]
    rng = np.random.default_rng(3)
    smallest = np.inf
    for _ in range(12):
        direction = np.concatenate([np.full(b.size, s) for b, s in zip(blocks, rng.choice([-1, 1], len(blocks)))])

        def pole(scale):
            return largest_pole_real(upper_lft(loop, np.diag(scale * direction), bwp, bzp))

        high = 1.0
        while pole(high) < 0 and high < 1e4:
            high *= 2
        low = high / 2 if high > 1 else 0.0
        for _ in range(40):
            mid = 0.5 * (low + high)
            low, high = (low, mid) if pole(mid) >= 0 else (mid, high)
        smallest = min(smallest, high)
    rs = nominal_result.axes[PITCH].rs_peak
    assert 1.0 / smallest <= rs.upper * (1 + 1e-6)
    assert rs.lower <= rs.upper
    # the lower bound's perturbation puts an LFT pole on the imaginary axis
    assert abs(nominal_result.axes[PITCH].rs_worst_case.lft_pole_real) < 1e-6


def test_sampling_inside_certified_region_is_stable(nominal_result):
    """Source: the rebuilt toy vehicle closed at random deltas inside |delta| < 1 / mu_upper."""
    assert nominal_result.sampling.samples == 8 and nominal_result.sampling.all_stable


def test_scaled_up_set_loses_robust_stability_on_the_rebuilt_vehicle(scaled_result):
    """Source: the rebuilt toy vehicle at the mu lower bound's worst-case parameters (not the LFT). The toy's
    TVC moment is thrust times the CG arm over Iyy, a product of two parameters that the one-at-a-time LFT
    (exact in each parameter alone) does not hold: at 30 times the set the rebuilt vehicle crosses 2 % further
    out along the LFT's worst case, so that case is not confirmed within 0.5 %; the vehicle's own worst case,
    searched from it, is inside the stated box and destabilises the rebuilt toy."""
    axis = scaled_result.axes[PITCH]
    assert axis.rs_peak.lower > 1.0
    worst = axis.rs_worst_case
    assert not worst.verified and 1.005 < worst.destabilising_scale < 1.05
    assert all(abs(p.delta) <= 1.0 for p in worst.parameters)
    assert worst.vehicle_size < 1.0
    vehicle = {p.name: p.delta for p in worst.vehicle_parameters}
    dataset = mini_t10()
    ifl = extract_ifl(dataset, dataset.uncertainty_set.scaled(30.0), build=toy_build)
    rebuilt = toy_close_for(dataset)(toy_build(dataset_at(dataset, ifl.parameters, vehicle)))
    assert largest_pole_real(rebuilt) >= 0.0
    cm = next(p for p in worst.parameters if p.name == "cm_alpha")
    # cm_alpha moves by delta times 30 x 20 % of its nominal value
    assert cm.value[0] == pytest.approx(cm.nominal[0] * (1 + 6.0 * cm.delta), rel=1e-12)


def test_one_at_a_time_ends_agree_with_mu_verdict(nominal_result, scaled_result):
    """Source: the rebuilt toy vehicle at each parameter end; robust stability certified (mu_upper < 1) means no
    end destabilises; at 30 times the set (the most that keeps the thrust positive) the lower cm_alpha end (-500 %
    of nominal, the moment slope reversed against the LQR gains) does on its own."""
    assert nominal_result.axes[PITCH].rs_peak.upper < 1 and not nominal_result.one_at_a_time.destabilising
    assert ("cm_alpha", -1.0) in scaled_result.one_at_a_time.destabilising
    checks = checks_of("toy", scaled_result)
    assert not robust(checks)
    alone = [c for c in checks if getattr(c, "figure", "").startswith("one-at-a-time") and c.axis == PITCH]
    assert alone[0].verdict == "FAIL" and "cm_alpha -1" in alone[0].where


def test_robust_performance_worst_case_misses_the_scaled_requirement(nominal_result):
    """Source: the rebuilt toy vehicle's scaled gust gain at the worst case reaches mu_lower."""
    worst = nominal_result.axes[PITCH].rp_worst_case
    assert worst.verified
    assert worst.performance_gain >= nominal_result.axes[PITCH].rp_peak.lower * (1 - 0.02)


def test_analyse_case_refuses_scalings_of_unknown_slices():
    """Source: robustlv error contract (a scaling for a slice the case does not have is a typo)."""
    from conftest import MINI_CASE

    from robustlv.analysis import analyse_case
    from robustlv.data import load_case

    with pytest.raises(RobustlvError, match="T99"):
        analyse_case(load_case(MINI_CASE), slices=[], scalings={"T99": PerformanceScaling()})


def test_bad_scaling_is_refused():
    """Source: robustlv error contract."""
    with pytest.raises(RobustlvError, match="positive"):
        PerformanceScaling(gust_ft_s=0.0)
