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
