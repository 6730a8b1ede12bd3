"""A Monte Carlo sample's fast path equals the straightforward one on the max-Q slice T80.

The fast path (:class:`robustlv.montecarlo.sample.SampleEvaluator`) breaks the loops once per slice with a
matrix channel and closes it around each rebuilt vehicle as an upper LFT (:mod:`robustlv.montecarlo.loops`),
reads the rigid figures only (:func:`robustlv.analysis.margins.rigid_figures`) and evaluates ill-conditioned
loops from their block-modal form (:func:`robustlv.control.modal.block_modal_form`). The straightforward path assembles
the rebuilt vehicle with the nominal mixing and actuators, breaks it by signal names
(:func:`robustlv.montecarlo.sample.flown_by_nominal_fcs`) and takes :func:`robustlv.analysis.axis_margins`.

Independent reference: python-control on the straightforward loops, its ``frequency_response`` (slycot
``tb05ad``, a Hessenberg solve per frequency), ``stability_margins`` on a dense response and ``disk_margins``,
and numpy's eigenvalues of the closed loop built by python-control's ``feedback``.
"""

import control
import numpy as np
import pytest
from conftest import CLASSIC_CASE

from robustlv.analysis import axis_margins
from robustlv.analysis.margins import MARGIN_GRID
from robustlv.control.modal import block_modal_form, frequency_response, modal_form
from robustlv.control.plant import analysis_vehicle
from robustlv.data import load_case
from robustlv.montecarlo.sample import SampleEvaluator, flown_by_nominal_fcs
from robustlv.uncertainty import dataset_at

SAMPLES = (3, 11)
MARGIN_TOLERANCE = 1e-6
"""Relative tolerance of fast against straightforward figures: the two differ by the rounding of the LFT."""


@pytest.fixture(scope="module")
def t80():
    return load_case(CLASSIC_CASE).slice("T80")


@pytest.fixture(scope="module", params=["pitch", "lateral"])
def evaluator(request, t80):
    return SampleEvaluator(t80, request.param, [p.name for p in t80.uncertainty_set.parameters], 1, 1.0)


def straightforward(evaluator, index):
    perturbed = dataset_at(evaluator.dataset, evaluator.parameters, evaluator.deltas(index))
    loops = flown_by_nominal_fcs(evaluator.loops, perturbed)
    return perturbed, loops, axis_margins(perturbed, evaluator.axis, loops=loops,
                                          requirements=evaluator.requirements, rigid=False)


@pytest.mark.parametrize("index", SAMPLES)
def test_a_fast_sample_equals_the_straightforward_one(evaluator, index):
    """Every figure of the sample within 1e-6 (relative) of axis_margins on the loops broken by names; the
    largest pole real part within 1e-8 1/s of numpy's eigenvalues of the rebuilt closed loop."""
    fast = evaluator(index)
    _, loops, margins = straightforward(evaluator, index)
    expected = {"gain_low_db": max(m.gain_low_db for m in margins.loops),
                "gain_high_db": min(m.gain_high_db for m in margins.loops),
                "phase_deg": min(m.phase_deg for m in margins.loops),
                "disk_alpha": margins.multiloop.alpha, "disk_phase_deg": margins.multiloop.phase_deg}
    for name, value in expected.items():
        assert fast.figure(name) == pytest.approx(value, rel=MARGIN_TOLERANCE), name
    closed = evaluator.rebuild(fast.deltas)
    assert fast.max_pole_real == pytest.approx(np.linalg.eigvals(closed.A).real.max(), abs=1e-8)


@pytest.mark.parametrize("index", SAMPLES[:1])
def test_the_lft_loops_respond_as_python_control_on_the_straightforward_loops(evaluator, index):
    """Each loop of the fast path (LFT around the nominal channel; modal or block-modal response) against
    python-control's frequency_response of the loop broken by names, on MARGIN_GRID, and the multi-loop response
    derived from the first loop's closure (robustlv.montecarlo.loops.loops_from_one_closure) against the loops
    broken together by names: within 1e-6 of the largest gain over the grid (the ill-conditioned rigid roll loop,
    with eigenvector condition above 1e8 from its double integrator, evaluated in block-modal form, included)."""
    perturbed, loops, _ = straightforward(evaluator, index)
    fast = evaluator.broken.at(analysis_vehicle(perturbed), analysis_vehicle(perturbed, slosh=False, flex=False))
    pairs = [(fast.loops[d], loops.broken_loop(d)) for d in fast.loops]
    pairs += [(fast.rigid[d], loops.broken_loop(d, rigid=True)) for d in fast.rigid]
    pairs.append((fast.multiloop, loops.broken_loops(list(fast.loops))))
    blocks = 0
    for ours, reference in pairs:
        blocks += modal_form(ours.A, ours.B, ours.C) is None and block_modal_form(ours.A, ours.B, ours.C) is not None
        expected = np.moveaxis(np.asarray(control.frequency_response(reference, MARGIN_GRID).complex).reshape(
            reference.noutputs, reference.ninputs, -1), -1, 0)
        got = frequency_response(ours, MARGIN_GRID)
        assert np.max(np.abs(got - expected)) <= 1e-6 * np.max(np.abs(expected))
    reference = loops.broken_loops(list(fast.loops))
    expected = np.moveaxis(np.asarray(control.frequency_response(reference, MARGIN_GRID).complex).reshape(
        reference.noutputs, reference.ninputs, -1), -1, 0)
    got = fast.multiloop_response(MARGIN_GRID)
    assert np.max(np.abs(got - expected)) <= 1e-6 * np.max(np.abs(expected))
    if evaluator.axis == "lateral":
        assert blocks >= 1, "the lateral axis no longer exercises the block-modal path"


def test_pitch_margins_against_python_control(t80):
    """On the pitch loop broken by names: the fast sample's phase margin and low-frequency gain margin within
    0.1 deg and 0.05 dB of crossings python-control's stability_margins finds on a dense response, and its disk
    margin within 1e-3 of control.disk_margins on the same grid (python-control's disk margins are loop at a
    time, so the lateral axis's multi-loop one is checked against axis_margins above)."""
    evaluator = SampleEvaluator(t80, "pitch", [p.name for p in t80.uncertainty_set.parameters], 1, 1.0)
    index = SAMPLES[0]
    fast = evaluator(index)
    _, loops, _ = straightforward(evaluator, index)
    loop = loops.broken_loop("pitch")
    omega = np.unique(np.concatenate([np.logspace(-3, 3, 20000), MARGIN_GRID]))
    response = frequency_response(loop, omega)[:, 0, 0]
    gm, pm, _, _, _, _ = control.stability_margins((np.abs(response), np.degrees(np.angle(response)), omega),
                                                   returnall=True)
    pm = (np.atleast_1d(pm) + 180.0) % 360.0 - 180.0
    assert np.min(np.abs(pm - fast.phase_deg)) < 0.1
    assert np.min(np.abs(20 * np.log10(np.atleast_1d(gm)) - fast.gain_low_db)) < 0.05
    grid = np.unique(np.concatenate([MARGIN_GRID, np.logspace(-3, 3, 20000)]))
    dm, _, _ = control.disk_margins(loop, grid)
    assert fast.disk_alpha == pytest.approx(float(np.min(dm)), rel=1e-3)
