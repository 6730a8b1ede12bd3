"""Pass/fail verdicts from certified bounds, and JUnit XML for CI systems.

A pass needs the certified upper bound below the limit and certified at every
frequency (a covering of the whole axis, ``certified == "axis"``: then the pass
is a proof); an upper bound below the limit certified only at the frequencies
evaluated is GRID_ONLY, not a pass; a fail is proven when the attained lower bound reaches the limit; when
the bounds straddle the limit the check fails, saying it is not proven either way.
A check that does not pass but that the slice's design waives (its owner accepts
it, with a reason, e.g. cleared by non-linear simulation) is WAIVED: shown with
its bounds and reason, let through by the gate, skipped in JUnit.
"""

import dataclasses
from xml.sax.saxutils import escape, quoteattr

PASS, FAIL, STRADDLE, WAIVED = "PASS", "FAIL", "FAIL (bounds straddle the limit)", "WAIVED"
GRID_ONLY = "FAIL (upper bound certified on the grid only)"


@dataclasses.dataclass(frozen=True, kw_only=True)
class Check:
    """One slice/axis/criterion check."""

    slice: str
    axis: str
    criterion: str
    upper: float
    lower: float
    freq_rad_s: float
    limit: float
    waiver: str | None = None
    certified: str = "axis"

    @property
    def verdict(self):
        """PASS, FAIL, STRADDLE or GRID_ONLY from the bounds and where the upper bound holds."""
        if self.upper < self.limit:
            return PASS if self.certified == "axis" else GRID_ONLY
        if self.lower >= self.limit:
            return FAIL
        return STRADDLE

    @property
    def status(self):
        """The verdict, or WAIVED when it is not a pass and the design's owner has accepted that."""
        return WAIVED if self.verdict != PASS and self.waiver else self.verdict

    @property
    def passed(self):
        """True for a pass and for a waived check (the CI gate lets both through)."""
        return self.status in (PASS, WAIVED)

    def line(self):
        """One human line: value, bounds, frequency and the verdict with its reason."""
        if self.verdict == PASS:
            why = f"certified upper bound {self.upper:.4f} < {self.limit:g} at every frequency"
        elif self.verdict == GRID_ONLY:
            why = (f"upper bound {self.upper:.4f} < {self.limit:g} certified at the frequencies evaluated only "
                   "(no covering of the whole axis)")
        elif self.verdict == FAIL:
            why = f"attained lower bound {self.lower:.4f} >= {self.limit:g} (a perturbation inside the set breaks it)"
        else:
            why = f"lower {self.lower:.4f} < {self.limit:g} <= upper {self.upper:.4f}: neither proven"
        if self.status == WAIVED:
            why = f"{why}; waived by the design: {self.waiver}"
        return (f"{self.slice:<6} {self.axis:<8} {self.criterion.upper():<3} {self.upper:8.4f} "
                f"[{self.lower:.4f}, {self.upper:.4f}] at {self.freq_rad_s:8.3f} rad/s  {self.status}: {why}")


def junit_xml(case_name, checks):
    """JUnit XML text: one test case per check, a failure element for each check that did not pass."""
    failures = sum(not c.passed for c in checks)
    skipped = sum(c.status == WAIVED for c in checks)
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f"<testsuites><testsuite name={quoteattr('robustlv check ' + case_name)} tests=\"{len(checks)}\" "
             f"failures=\"{failures}\" errors=\"0\" skipped=\"{skipped}\">"]
    for c in checks:
        name = quoteattr(f"{c.slice}.{c.axis}.{c.criterion}")
        classname = quoteattr(f"robustlv.{case_name}.{c.slice}")
        if c.status == WAIVED:
            lines.append(f"<testcase classname={classname} name={name}><skipped message={quoteattr('waived')}>"
                         f"{escape(c.line())}</skipped></testcase>")
        elif c.passed:
            lines.append(f"<testcase classname={classname} name={name}/>")
        else:
            lines.append(f"<testcase classname={classname} name={name}><failure message={quoteattr(c.status)}>"
                         f"{escape(c.line())}</failure></testcase>")
    lines.append("</testsuite></testsuites>")
    return "\n".join(lines) + "\n"


def checks_of(name, robustness, limit=1.0, design=None):
    """:class:`Check` per axis and criterion of one slice's robustness, with the ``design``'s waivers."""
    out = []
    for axis, result in robustness.axes.items():
        peaks = {"np": result.np_peak, "rs": result.rs_peak, "rp": result.rp_peak}
        for criterion, peak in peaks.items():
            out.append(Check(slice=name, axis=axis, criterion=criterion, upper=peak.upper, lower=peak.lower,
                             freq_rad_s=peak.frequency_rad_s, limit=limit, certified=peak.certified,
                             waiver=None if design is None else design.waiver_for(axis, criterion)))
    return out


def axis_verdict(checks):
    """PASS when every check passes on its bounds, WAIVED when the others are all waived, else FAIL."""
    statuses = {c.status for c in checks}
    if statuses <= {PASS}:
        return PASS
    return WAIVED if statuses <= {PASS, WAIVED} else FAIL
