"""Verdicts of robustness checks and their JUnit XML (robustlv.report.verdict).

Source of the expected values: the rule itself (a pass needs the certified upper bound below the limit, a
proven fail the attained lower bound at or above it, a waiver lets a non-pass through without hiding it) and
the JUnit XML format as CI systems read it (testsuite counts, failure and skipped elements), parsed back with
the standard library.
"""

import xml.etree.ElementTree as ET

from robustlv.report.verdict import FAIL, PASS, STRADDLE, WAIVED, Check, junit_xml


def _check(upper, lower, waiver=None):
    return Check(slice="T350", axis="pitch", criterion="rs", upper=upper, lower=lower, freq_rad_s=4.0, limit=1.0,
                 waiver=waiver)


def test_verdicts_from_the_bounds():
    assert _check(0.9, 0.8).status == PASS and _check(0.9, 0.8).passed
    assert _check(7.3, 7.3).status == FAIL and not _check(7.3, 7.3).passed
    assert _check(1.2, 0.8).status == STRADDLE and not _check(1.2, 0.8).passed


def test_a_waiver_lets_a_fail_through_and_says_why():
    waived = _check(7.3, 7.3, waiver="accepted by non-linear simulation")
    assert waived.status == WAIVED and waived.passed and waived.verdict == FAIL
    assert "waived by the design: accepted by non-linear simulation" in waived.line()
    assert _check(0.9, 0.8, waiver="unused").status == PASS   # a passing check stays a pass


def test_junit_counts_failures_and_skips_waivers():
    checks = [_check(0.9, 0.8), _check(7.3, 7.3), _check(7.3, 7.3, waiver="accepted")]
    suite = ET.fromstring(junit_xml("classic_lv", checks)).find("testsuite")
    assert (suite.get("tests"), suite.get("failures"), suite.get("skipped")) == ("3", "1", "1")
    cases = suite.findall("testcase")
    assert cases[0].find("failure") is None and cases[0].find("skipped") is None
    assert cases[1].find("failure") is not None
    assert "accepted" in cases[2].find("skipped").text


def _margin(value, required=30.0, at_most=False, waiver=None, criterion="margins"):
    from robustlv.report.verdict import MarginCheck
    return MarginCheck(slice="T30", axis="pitch", criterion=criterion, loop="pitch",
                       figure="flex_1 phase-stabilised margin", value=value, required=required, unit="deg",
                       freq_rad_s=18.4, at_most=at_most, waiver=waiver)


def test_a_failing_margin_check_names_the_loop_the_mode_and_the_figure():
    check = _margin(1.06)
    assert check.status == FAIL and not check.passed
    line = check.line()
    assert "pitch loop, flex_1 phase-stabilised margin at 18.4 rad/s: FAIL: 1.06 deg < 30 deg required" in line
    assert _margin(31.0).status == PASS
    assert _margin(2.0, required=0.0, at_most=True).status == FAIL and _margin(0.0, 0.0, at_most=True).passed


def test_gate_applies_axes_criteria_limit_and_strict_in_one_place():
    from robustlv.report.verdict import gate
    checks = [_check(0.9, 0.8), _check(7.3, 7.3, waiver="accepted"), _margin(1.0, waiver="accepted"),
              _margin(40.0, criterion="disk")]
    assert [c.status for c in gate(checks)] == [PASS, WAIVED, WAIVED, PASS]
    assert [c.status for c in gate(checks, strict=True)] == [PASS, FAIL, FAIL, PASS]
    assert [c.status for c in gate(checks, limit=0.85)] == [STRADDLE, WAIVED, WAIVED, PASS]
    assert [c.criterion for c in gate(checks, criteria=("disk",))] == ["disk"]
    assert gate(checks, axes=("lateral",)) == []
    # the margin check keeps its requirement whatever --max says
    assert gate([_margin(1.0)], limit=0.01)[0].required == 30.0


def test_junit_names_margin_checks_by_loop_and_figure():
    suite = ET.fromstring(junit_xml("classic_lv", [_margin(1.0)])).find("testsuite")
    assert suite.find("testcase").get("name") == "T30.pitch.margins.pitch.flex_1 phase-stabilised margin"
