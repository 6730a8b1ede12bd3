"""The worst-case disk margin over the uncertainty set (robustlv.analysis.worst_disk) on the toy rigid-body vehicle.

The toy of test_uncertainty_ifl under an LQR state feedback (test_analysis_toy's, or one with low gains and a
first-order actuator the design ignores), broken at the pitch gimbal input of its first engine, the other gimbals
closed. Independent references:

* brute force: the toy vehicle rebuilt (toy_build at dataset_at, not the LFT) on a dense grid of the parameter
  box, each loop's disk margin by python-control's ``disk_margins`` on a dense frequency grid; its minimum must lie
  between the certified bound and the attained worst case (the attained one is a point of the box, so the
  brute force, which samples the box, can reach it only to the grid's resolution);
* with no uncertainty, python-control's ``disk_margins`` of the nominal loop;
* python-control's ``feedback`` of the broken loop, which must give back the toy's closed loop, and of the
  rebuilt loop at a destabilising worst case, which must be unstable.
"""

import json

import control
import numpy as np
import pytest
from test_analysis_toy import OMEGA, toy_close_for
from test_uncertainty_ifl import STATES, mini_t10, toy_build

from robustlv.analysis import analyse_slice
from robustlv.analysis.rebuilt import Rebuilder
from robustlv.analysis.worst_disk import CONFIRM_RTOL, disk_system, worst_case_disk_margin
from robustlv.mu import RealScalar, mu_sweep
from robustlv.report.summary import worst_disk_entry
from robustlv.uncertainty import PITCH, dataset_at, extract_ifl, named_ss, subsystem

DEMAND = "dy_1"
ACTUATOR_RAD_S = 4.0
"""A first-order actuator (rad/s) the LQR was not designed with; with the LQR's low gains (control weight 100,
against test_analysis_toy's 0.01) it leaves a loop whose disk margin the parameters move."""
SCALE = 3.0
"""The toy's uncertainty set scaled 3 times: robustly stable (mu 0.4), and the disk margin falls from 1.7 to 0.5."""
LFT_RTOL = 0.03
"""The toy's LFT is exact in each parameter, not in the products of thrust and CG (the gimbal moment arm): at the
worst case the rebuilt toy's disk margin is 2 % above the LFT's."""
DENSE = np.logspace(-2, 3, 1000)
STATE_WEIGHTS = np.diag([1, 1, 0.1, 1, 1, 0.1, 1, 1.0])
CONTROL_WEIGHT = 100.0


def lqr_gains(dataset, weight=CONTROL_WEIGHT):
    """LQR gains for the toy (python-control's lqr on the nominal toy, test_analysis_toy's state weights; control
    weight ``weight``, test_analysis_toy's is 0.01)."""
    nominal = toy_build(dataset)
    gimbals = [u for u in nominal.input_labels if u != "gust"]
    b = nominal.B[:, [list(nominal.input_labels).index(u) for u in gimbals]]
    k, _, _ = control.lqr(nominal.A, b, STATE_WEIGHTS, weight * np.eye(len(gimbals)))
    return gimbals, k


def toy_breaking(dataset, demand=DEMAND, lag=ACTUATOR_RAD_S, weight=CONTROL_WEIGHT):
    """``close(plant, extra_inputs, extra_outputs)``: the LQR on every gimbal but ``demand``, the loop broken at
    ``demand`` (inputs ``demand`` + extra, outputs ``<demand>_loop`` = K_demand x + extra), with a first-order
    actuator ``lag / (s + lag)`` on ``demand`` (None: none)."""
    gimbals, k = lqr_gains(dataset, weight)
    i = gimbals.index(demand)
    others = [g for g in gimbals if g != demand]
    k_others = np.delete(k, i, axis=0)

    def close(plant, extra_inputs=(), extra_outputs=()):
        inputs, outputs = list(plant.input_labels), list(plant.output_labels)
        s = [outputs.index(x) for x in STATES]
        u = [inputs.index(g) for g in others]
        keep = [inputs.index(demand)] + [inputs.index(w) for w in extra_inputs]
        e = [outputs.index(z) for z in extra_outputs]
        assert not np.any(plant.D[np.ix_(s, u)])  # no algebraic loop through the gains
        c_s, d_s = plant.C[s, :], plant.D[np.ix_(s, keep)]
        a = plant.A - plant.B[:, u] @ k_others @ c_s
        b = plant.B[:, keep] - plant.B[:, u] @ k_others @ d_s
        c = np.vstack([k[i] @ c_s, plant.C[e, :] - plant.D[np.ix_(e, u)] @ k_others @ c_s])
        d = np.vstack([k[i] @ d_s, plant.D[np.ix_(e, keep)] - plant.D[np.ix_(e, u)] @ k_others @ d_s])
        states = list(plant.state_labels)
        if lag is not None:  # the actuator's state in front of the demand's column
            n = a.shape[0]
            a = np.block([[a, b[:, :1]], [np.zeros((1, n)), -lag * np.ones((1, 1))]])
            b = np.block([[np.zeros((n, 1)), b[:, 1:]], [lag * np.ones((1, 1)), np.zeros((1, b.shape[1] - 1))]])
            c, d = np.hstack([c, d[:, :1]]), np.hstack([np.zeros((d.shape[0], 1)), d[:, 1:]])
            states.append("actuator")
        return named_ss(a, b, c, d, states=states,
                        inputs=[demand, *extra_inputs], outputs=[f"{demand}_loop", *extra_outputs])

    return close


@pytest.fixture(scope="module")
def toy():
    dataset = mini_t10()
    uset = dataset.uncertainty_set.scaled(SCALE)
    ifl = extract_ifl(dataset, uset, build=toy_build)
    blocks = ifl.delta_blocks(PITCH)
    close = toy_breaking(dataset)
    wires_in = [w for b in blocks for w in b.wire_inputs]
    wires_out = [z for b in blocks for z in b.wire_outputs]
    broken = close(ifl.plant, wires_in, wires_out)
    rebuild = Rebuilder(dataset, ifl.parameters, build=toy_build, close=close)
    # Robust stability of this loop's closed loop: the wire channels of N (closing the break closes the loop).
    rs = mu_sweep(subsystem(disk_system(broken, DEMAND, wires_in, wires_out), wires_in, wires_out),
                  [RealScalar(b.size) for b in blocks], OMEGA)
    worst = worst_case_disk_margin(broken, DEMAND, ifl, blocks, OMEGA, rebuild, rs_upper=rs.peak_upper)
    return dataset, ifl, close, rs, worst


def _disk_margin(loop):
    """python-control's disk margin on DENSE (0 when the loop closes unstably)."""
    closed = control.feedback(loop, 1)
    if np.linalg.eigvals(closed.A).real.max() >= 0:
        return 0.0
    return float(control.disk_margins(loop, DENSE)[0])


def test_broken_loop_closes_back_to_the_lqr_closed_loop():
    """Source: python-control's feedback of the broken loop (no actuator) has the closed-loop poles python-control's
    lqr reports for its design."""
    dataset = mini_t10()
    nominal = toy_build(dataset)
    gimbals, _ = lqr_gains(dataset)
    b = nominal.B[:, [list(nominal.input_labels).index(u) for u in gimbals]]
    _, _, poles = control.lqr(nominal.A, b, STATE_WEIGHTS, CONTROL_WEIGHT * np.eye(len(gimbals)))
    closed = control.feedback(toy_breaking(dataset, lag=None)(nominal), 1)
    ours = np.linalg.eigvals(closed.A)
    assert len(ours) == len(poles)
    # python-control returns the poles in single precision
    assert all(np.min(np.abs(ours - p)) < 1e-6 * max(1.0, abs(p)) for p in poles)


def test_brute_force_minimum_lies_between_the_certified_bound_and_the_attained_worst_case(toy):
    """Source: python-control's disk_margins on the rebuilt toy at 5^3 points of the box (every vertex among
    them)."""
    dataset, ifl, close, rs, worst = toy
    assert rs.peak_upper < 1 and worst.certified == "grid"
    names = [p.name for p in ifl.parameters]
    levels = np.linspace(-1.0, 1.0, 5)
    brute = np.inf
    for point in np.array(np.meshgrid(*[levels] * len(names))).reshape(len(names), -1).T:
        vehicle = toy_build(dataset_at(dataset, ifl.parameters, dict(zip(names, point))))
        brute = min(brute, _disk_margin(close(vehicle)))
    nominal = _disk_margin(close(toy_build(dataset)))
    assert brute < 0.9 * nominal  # the box moves the margin: the test has something to find
    assert worst.alpha_certified <= worst.alpha
    assert worst.alpha_certified <= brute * (1 + LFT_RTOL)
    assert brute <= worst.alpha * (1 + LFT_RTOL)
    assert worst.alpha <= brute * (1 + LFT_RTOL)
    assert worst.alpha_certified >= 0.9 * worst.alpha


def test_attained_worst_case_is_checked_on_the_rebuilt_toy(toy):
    """Source: python-control's disk_margins of the toy rebuilt at the worst-case parameters: the record's rebuilt
    figure is that margin, within the LFT's inexactness of alpha, and ``confirmed`` says whether within 2 %."""
    dataset, ifl, close, _, worst = toy
    deltas = {p.name: p.delta for p in worst.parameters}
    assert set(deltas) == {p.name for p in ifl.parameters}
    assert all(-1.0 <= d <= 1.0 for d in deltas.values())
    rebuilt = _disk_margin(close(toy_build(dataset_at(dataset, ifl.parameters, deltas))))
    assert worst.rebuilt_alpha == pytest.approx(rebuilt, rel=1e-3)
    assert worst.alpha == pytest.approx(rebuilt, rel=LFT_RTOL)
    assert worst.confirmed == (abs(worst.rebuilt_alpha - worst.alpha) <= CONFIRM_RTOL * worst.alpha)


def test_without_uncertainty_it_is_the_nominal_disk_margin(toy):
    """Source: python-control's disk_margins of the nominal loop (no blocks: the worst case is the loop itself)."""
    dataset, ifl, close, _, _ = toy
    broken = close(toy_build(dataset))
    rebuild = Rebuilder(dataset, ifl.parameters, build=toy_build, close=close)
    worst = worst_case_disk_margin(broken, DEMAND, ifl, (), OMEGA, rebuild)
    assert worst.alpha == pytest.approx(_disk_margin(broken), rel=1e-4)
    assert worst.alpha_certified == pytest.approx(worst.alpha, rel=1e-9) and worst.parameters == ()
    assert worst.confirmed


def test_disk_channel_is_the_balanced_sensitivity(toy):
    """Source: python-control's feedback: with the wires closed at zero, N's channel is S - 1/2 (skew 0) and
    S (skew 1)."""
    dataset, _, close, _, _ = toy
    broken = close(toy_build(dataset))
    s = control.feedback(1, broken)
    w = np.array([0.3, 2.0, 11.0])
    for skew, shift in ((0.0, -0.5), (1.0, 0.0)):
        n = disk_system(broken, DEMAND, [], [], skew)
        np.testing.assert_allclose(n(1j * w), s(1j * w) + shift, rtol=1e-9)


def test_summary_entry_names_the_issue_keys(toy):
    """The contract of summary.json: disk.worst_case holds alpha, freq_rad_s and parameters (the RS worst case's
    form: field, unit, delta, nominal, value), beside the bound and the rebuilt vehicle's figure."""
    _, ifl, _, _, worst = toy
    entry = json.loads(json.dumps(worst_disk_entry(worst)))
    assert {"alpha", "freq_rad_s", "parameters", "alpha_certified", "certified", "loop", "rebuilt_alpha",
            "confirmed", "gain_db", "phase_deg"} <= set(entry)
    assert entry["loop"] == DEMAND and entry["alpha"] == pytest.approx(worst.alpha, rel=1e-5)
    assert set(entry["parameters"]) == {p.name for p in ifl.parameters}
    for value in entry["parameters"].values():
        assert set(value) == {"field", "unit", "delta", "nominal", "value"}
    assert entry["gain_db"][0] < 0 < entry["gain_db"][1]


def test_slice_page_shows_the_worst_case_beside_the_nominal_margin(toy):
    """The slice page's margin section lists each loop's worst case: nominal and worst-case alpha, the bound, the
    rebuilt vehicle's figure and the parameters."""
    from types import SimpleNamespace

    from robustlv.analysis.disk import disk_margin
    from robustlv.analysis.margins import AxisMargins
    from robustlv.report.slice_page import _full_margins_section

    dataset, _, close, _, worst = toy
    nominal = disk_margin(close(toy_build(dataset)), DENSE, name=DEMAND)
    margins = AxisMargins(axis=PITCH, loops=(), rigid={}, loop_at_a_time=(nominal,), multiloop=nominal,
                          worst_cases=(worst,))
    assert margins.worst_case is worst
    outcome = SimpleNamespace(dataset=dataset, checks=(),
                              robustness=SimpleNamespace(axes={PITCH: SimpleNamespace(margins=margins)}))
    html = _full_margins_section(outcome)
    assert "Worst-case disk margin" in html
    for figure in (nominal.alpha, worst.alpha, worst.alpha_certified, worst.rebuilt_alpha):
        assert f"{figure:.3g}" in html
    assert all(p.name in html for p in worst.parameters)


def test_a_set_that_destabilises_the_loop_has_no_disk_margin():
    """Source: python-control's feedback of the rebuilt toy's loop at the worst-case parameters has an unstable
    pole. test_analysis_toy's design (control weight 0.01, no actuator) with its uncertainty set scaled 8 times:
    robust stability's lower bound exceeds 1, so the worst case is the RS one and alpha 0."""
    dataset = mini_t10()
    scale = 8.0
    result = analyse_slice(dataset, build=toy_build, close=toy_close_for(dataset), omega=OMEGA, samples=0,
                           region=False, scale_uncertainty=scale)
    axis = result.axes[PITCH]
    assert axis.rs_peak.lower > 1 and axis.rs_worst_case.size <= 1
    ifl = extract_ifl(dataset, dataset.uncertainty_set.scaled(scale), build=toy_build)
    blocks = ifl.delta_blocks(PITCH)
    close = toy_breaking(dataset, lag=None, weight=0.01)
    broken = close(ifl.plant, [w for b in blocks for w in b.wire_inputs], [z for b in blocks for z in b.wire_outputs])
    rebuild = Rebuilder(dataset, ifl.parameters, build=toy_build, close=close)
    worst = worst_case_disk_margin(broken, DEMAND, ifl, blocks, OMEGA, rebuild, rs_upper=axis.rs_peak.upper,
                                   rs_worst_case=axis.rs_worst_case)
    assert worst.alpha == 0.0 and worst.alpha_certified == 0.0 and worst.certified == "none"
    assert worst.gain_db == (0.0, 0.0) and worst.phase_deg == 0.0
    deltas = {p.name: p.delta for p in worst.parameters}
    closed = control.feedback(close(toy_build(dataset_at(dataset, ifl.parameters, deltas))), 1)
    assert np.linalg.eigvals(closed.A).real.max() >= 0
    assert worst.rebuilt_alpha == 0.0 and worst.confirmed
