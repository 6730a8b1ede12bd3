"""``summary.json`` per axis (robustlv.report.summary): the keys the issue of record names, from real records.

Sources: the keys and shapes are the interface (``margins``: gain_low_db, gain_high_db, phase_deg, delay_s,
crossover_rad_s, modes, nichols_entries; ``disk``: loop_at_a_time, multiloop (alpha, gain_db [low, high],
phase_deg), worst_case; ``rigid_margins``); the numbers are the records' own (robustlv.analysis.axis_margins of
the bundled T30, retuned to meet its margins, and T100, whose first bending mode has 11 deg of phase margin in
pitch), and the checks the verdict's.
"""

import json

import numpy as np
import pytest
from conftest import CLASSIC_CASE

from robustlv.analysis import AxisRobustness, Curve, Peak, axis_margins
from robustlv.control.slice_analysis import slice_loops
from robustlv.data import load_case
from robustlv.report.summary import AXIS_FIELDS, axis_summary
from robustlv.report.verdict import FAIL, _margin_checks


def _pitch(name):
    dataset = load_case(CLASSIC_CASE).slice(name)
    margins = axis_margins(dataset, "pitch", loops=slice_loops(dataset))
    curve = Curve(omega=np.array([1.0]), upper=np.array([0.5]), lower=np.array([0.5]))
    peak = Peak(upper=0.5, lower=0.49, frequency_rad_s=1.0)
    result = AxisRobustness(axis="pitch", parameters=("mass",), block_sizes=(1,), nominal_performance=curve,
                            robust_stability=curve, robust_performance=curve, np_peak=peak, rs_peak=peak,
                            rp_peak=peak, rs_worst_case=None, rp_worst_case=None, margins=margins)
    design = dataset.control_design
    checks = _margin_checks(name, "pitch", margins, design.requirements,
                            lambda criterion: design.waiver_for("pitch", criterion))
    return result, checks


@pytest.fixture(scope="module")
def t30_pitch():
    return _pitch("T30")


@pytest.fixture(scope="module")
def t100_pitch():
    return _pitch("T100")


def test_axis_entry_keys(t30_pitch):
    result, checks = t30_pitch
    entry = json.loads(json.dumps(axis_summary(result, checks)))
    assert list(entry) == [key for key, _ in AXIS_FIELDS]
    margins = entry["margins"]
    assert {"gain_low_db", "gain_high_db", "phase_deg", "delay_s", "crossover_rad_s", "modes",
            "nichols_entries"} <= set(margins)
    for mode in margins["modes"]:
        assert mode["kind"] in ("slosh", "flex") and mode["stabilised"] in ("gain", "phase")
        assert ("margin_db" in mode) == (mode["stabilised"] == "gain") and ("margin_deg" in mode) != (
            "margin_db" in mode)
        assert mode["freq_rad_s"] > 0
    for key in ("loop_at_a_time", "multiloop"):
        disk = entry["disk"][key]
        assert disk["alpha"] > 0 and len(disk["gain_db"]) == 2 and disk["gain_db"][0] < 0 < disk["gain_db"][1]
        assert disk["phase_deg"] > 0
    assert "worst_case" in entry["disk"]
    assert set(entry["rigid_margins"]) == {"gain_db", "gain_reduction_db", "phase_deg", "crossover_rad_s", "loop"}


def test_the_weak_bending_mode_fails_and_is_named(t100_pitch):
    result, checks = t100_pitch
    entry = axis_summary(result, checks)
    flex = next(m for m in entry["margins"]["modes"] if m["name"] == "flex_1")
    # 11 deg from a critical point with the T100 design on the orbital vehicle, below the 30 deg required
    assert flex["stabilised"] == "phase" and flex["margin_deg"] < 30
    assert entry["verdict"] == FAIL and entry["robust"] is False
    assert any("flex_1 phase-stabilised margin" in line and "pitch loop" in line for line in entry["failed"])


def test_the_retuned_t30_meets_every_margin(t30_pitch):
    """T30's design retuned for the full uncertainty set: every margin and disk check of the pitch loop passes
    (first bending mode 44 deg from a critical point, LOX slosh 42 deg, disk alpha 0.69)."""
    result, checks = t30_pitch
    entry = axis_summary(result, checks)
    assert not entry["failed"] and entry["robust"] is True
    flex = next(m for m in entry["margins"]["modes"] if m["name"] == "flex_1")
    assert flex["stabilised"] == "phase" and flex["margin_deg"] >= 30
