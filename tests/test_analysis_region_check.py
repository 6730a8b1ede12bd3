"""The certified region checked on the rebuilt vehicle; the rebuilt closed loop; the vehicle's own worst case.

Sources: the closed loop rebuilt by closing the vehicle model directly by
signal names (python-control interconnection through the control layer),
against :func:`robustlv.analysis.rebuilt_closed_loop`'s one-time channel; the
analytic Routh-Hurwitz boundary of the 1 / m toy of test_uncertainty_rational;
and, for the bundled T30 with the nine parameters its uncertainty set held
when the issue measured it and its design before the retuning (lightly damped mode at 18.3 rad/s;
conftest.classic_t30_before_retuning), the
first-order (secant) LFT the IFL workflow used to build, whose certified
region holds unstable vertices of the rebuilt vehicle (about 1 % inside it).
"""

import dataclasses

import numpy as np
import pytest
from conftest import classic_t30_before_retuning
from test_uncertainty_rational import ROUTH_DELTA, toy_setup

from robustlv.analysis import largest_pole_real, rebuilt_closed_loop, region_check
from robustlv.analysis.loop import control_layer_close
from robustlv.analysis.nested_peaks import ray_seeded_sweep
from robustlv.analysis.rebuilt import Rebuilder
from robustlv.analysis.robustness import ANALYSIS_MU_OPTIONS, frequency_grid, with_zero
from robustlv.analysis.worst_case import vehicle_worst_case
from robustlv.control.plant import analysis_vehicle
from robustlv.errors import RobustlvError
from robustlv.mu import RealScalar
from robustlv.uncertainty import PITCH, augmented_plant, dataset_at, extract_ifl, lower_lft, stacked, subsystem
from robustlv.uncertainty.ifl import _check_in_range
from robustlv.uncertainty.rational import realise

MEASURED_SET = ("mass", "cg_x", "iyy", "izz", "cm_alpha", "cz_alpha", "thrust", "lox_mass", "lox_frequency")
"""T30's uncertain parameters at the measurement of the first-order LFT's false certificate (every vertex of a
nine-parameter box is sampled)."""


@pytest.fixture(scope="module")
def t30():
    t30 = classic_t30_before_retuning()
    kept = tuple(p for p in t30.uncertainty_set.parameters if p.name in MEASURED_SET)
    assert len(kept) == len(MEASURED_SET)
    return dataclasses.replace(t30, uncertainty_set=dataclasses.replace(t30.uncertainty_set, parameters=kept))


def test_rebuilt_closed_loop_is_the_loop_closed_directly(t30):
    """Source: the rebuilt vehicle closed by the control layer by names (what the analysis did per sample)."""
    ifl = extract_ifl(t30, build=analysis_vehicle)
    close = control_layer_close(t30)
    rng = np.random.default_rng(11)
    for _ in range(3):
        deltas = {p.name: float(rng.uniform(-1.3, 1.3)) for p in ifl.parameters}
        ours = rebuilt_closed_loop(t30, deltas)
        direct = close(analysis_vehicle(dataset_at(t30, ifl.parameters, deltas)), (), ())
        assert list(ours.state_labels) == list(direct.state_labels)
        assert list(ours.input_labels) == list(direct.input_labels)
        assert list(ours.output_labels) == list(direct.output_labels) == ["qalpha", "qbeta"]
        np.testing.assert_allclose(stacked(ours), stacked(direct), rtol=0, atol=1e-9 * np.abs(stacked(direct)).max())
    rebuild = Rebuilder(t30, ifl.parameters)
    assert rebuild.largest_pole_real(deltas) == pytest.approx(largest_pole_real(direct), abs=1e-9)
    with pytest.raises(RobustlvError, match="found deltas for \\['massx'\\]"):
        rebuilt_closed_loop(t30, {"massx": 1.0})


def test_vehicle_worst_case_search_reaches_the_routh_boundary():
    """Source: analytic Routh-Hurwitz boundary (delta 2.5) of the 1 / m toy, searched from an unstable 3.0."""
    dataset, build, controller = toy_setup()
    ifl = extract_ifl(dataset, build=build)

    def pole(deltas):
        return largest_pole_real(lower_lft(build(dataset_at(dataset, ifl.parameters, deltas)), controller))

    size, deltas = vehicle_worst_case(pole, {"mass": 3.0})
    assert size == pytest.approx(ROUTH_DELTA, rel=1e-3) and pole(deltas) >= 0.0


def first_order(ifl, dataset):
    """The IFL model with each parameter's first-order (secant) wires only: the LFT robustlv used to build."""
    p0 = stacked(ifl.nominal)
    parameters = []
    for p in ifl.parameters:
        for delta in (1.0, -1.0):
            _check_in_range(dataset, p, delta)
        ends = [stacked(analysis_vehicle(dataset_at(dataset, [p], {p.name: d}))) - p0 for d in (1.0, -1.0)]
        t_plus, t_minus = 1 / (1 - p.skew), -1 / (1 + p.skew)
        secant = (ends[0] - ends[1]) / (t_plus - t_minus)
        r = realise([secant, np.zeros_like(secant)], ifl.svd_tolerance, 1e-13)
        # one wire axis for the whole change is enough here: the test keeps every wire in the pitch analysis
        parameters.append(dataclasses.replace(
            p, columns=r.columns, rows=r.rows, feedthrough=p.skew * np.eye(len(r.singular_values)),
            singular_values=r.singular_values, wire_axes=(PITCH,) * len(r.singular_values), order=1))
    return dataclasses.replace(ifl, parameters=tuple(parameters), plant=augmented_plant(ifl.nominal, parameters))


def pitch_rs_upper(ifl, dataset):
    close = control_layer_close(dataset)
    blocks = ifl.delta_blocks(PITCH)
    wp = [w for b in blocks for w in b.wire_inputs]
    zp = [z for b in blocks for z in b.wire_outputs]
    loop = close(ifl.plant, [w for p in ifl.parameters for w in p.wire_inputs],
                 [z for p in ifl.parameters for z in p.wire_outputs])
    sweep, _ = ray_seeded_sweep(subsystem(loop, wp, zp), [RealScalar(b.size) for b in blocks],
                                with_zero(frequency_grid(dataset, 120)), ANALYSIS_MU_OPTIONS)
    return sweep.peak_upper, [ifl.parameter(p) for p in dict.fromkeys(b.parameter for b in blocks)]


@pytest.fixture(scope="module")
def t30_lfts(t30):
    """T30's exact LFT and its first-order (secant) truncation, with the rebuilt vehicle."""
    exact = extract_ifl(t30, build=analysis_vehicle)
    return exact, first_order(exact, t30), Rebuilder(t30, exact.parameters)


def test_region_check_catches_the_first_order_lft(t30, t30_lfts):
    """Sources: the rebuilt T30 vehicle at every vertex (and 1,000 interior points) of the certified region of
    the first-order LFT, where some are unstable (the issue's own measurement on the earlier vehicle: 4 vertices
    at radius 1.30, a pole of real part +2.6e-4 at 18.3 rad/s); the check names the sample's parameters."""
    exact, truncated, rebuild = t30_lfts
    mu_first, parameters = pitch_rs_upper(truncated, t30)
    caught = region_check(t30, parameters, mu_first, rebuild.largest_pole_real)
    assert caught.all_vertices and caught.vertices == 2 ** len(parameters) and caught.interior == 1000
    assert not caught.passed and caught.max_pole_real > 0.0
    worst = caught.unstable[0]
    assert max(abs(d) for d in worst.deltas.values()) == pytest.approx(caught.radius, rel=1e-12)
    assert largest_pole_real(rebuilt_closed_loop(t30, worst.deltas)) == pytest.approx(worst.max_pole_real, abs=1e-9)
    assert "unstable" in caught.describe() and all(name in caught.describe() for name in worst.deltas)


@pytest.mark.xfail(strict=True, reason="on the orbital classic_lv (T30 low-pass 22 rad/s) the exact LFT's pitch "
                   "region at radius 1.25 holds 6 unstable vertices of the rebuilt vehicle (pole +1.1e-3, all eight "
                   "parameters at a corner): the certificate is contradicted. The cause is the products of "
                   "parameters, which a one-at-a-time LFT cannot hold (the next test): open work")
def test_region_check_passes_the_exact_lft(t30, t30_lfts):
    """Source: the rebuilt T30 vehicle at every vertex and 1,000 interior points of the exact LFT's certified
    region, which must all be stable for the certificate to stand."""
    exact, truncated, rebuild = t30_lfts
    mu_exact, parameters = pitch_rs_upper(exact, t30)
    held = region_check(t30, parameters, mu_exact, rebuild.largest_pole_real)
    assert held.passed and held.max_pole_real < 0.0, held.describe()


UNSTABLE_VERTEX = {"mass": -1, "cg_x": -1, "iyy": 1, "cm_alpha": 1, "cz_alpha": 1, "thrust": 1, "lox_mass": 1,
                   "lox_frequency": 1}
"""The direction of the worst of the six unstable vertices of the exact LFT's certified pitch region (radius
1.2496 = 0.999 / 0.7994, found by the region check of the test above)."""


def test_the_unstable_vertices_come_from_products_of_parameters(t30):
    """Source: the rebuilt vehicle at one vertex of the exact LFT's region against the model an exact
    one-at-a-time LFT represents there, ``P0 + sum_i (P(delta_i e_i) - P0)`` (each parameter's change exact, their
    sum additive). The rebuilt loop is unstable (pole +1.1e-3), the additive one stable (-5.9e-4): what the LFT
    misses is the cross terms, 6.5 % of the change, the largest from ``iyy`` and ``cm_alpha`` together (the
    pitch acceleration ``Q S l C_m_alpha alpha / I_yy`` is a product of the two; the entry that moves most is the
    gimbal's load torque from alpha)."""
    exact = extract_ifl(t30, build=analysis_vehicle)
    rebuild = Rebuilder(t30, exact.parameters)
    deltas = {name: 1.2496 * sign for name, sign in UNSTABLE_VERTEX.items()}

    def change(moved):
        return stacked(analysis_vehicle(dataset_at(t30, exact.parameters, moved))) - stacked(analysis_vehicle(t30))

    joint = change(deltas)
    alone = {name: change({name: value}) for name, value in deltas.items()}
    additive = sum(alone.values())
    assert rebuild.largest_pole_real_of_change(joint) > 5e-4
    assert rebuild.largest_pole_real_of_change(additive) < -3e-4
    cross = np.linalg.norm(joint - additive) / np.linalg.norm(joint)
    assert 0.03 < cross < 0.1

    def pair_cross(x, y):
        return np.linalg.norm(change({x: deltas[x], y: deltas[y]}) - alone[x] - alone[y])

    pairs = {(x, y): pair_cross(x, y) for i, x in enumerate(deltas) for y in list(deltas)[i + 1:]}
    assert max(pairs, key=pairs.get) == ("iyy", "cm_alpha")
