"""Pass/fail verdicts of a slice, computed once, and JUnit XML for CI systems.

Two kinds of check. A mu check (:class:`Check`: np, rs, rp) passes when the
certified upper bound is below the limit (then the pass is a proof); a fail
is proven when the attained lower bound reaches the limit; when the bounds
straddle the limit the check fails, saying it is not proven either way. A
margin check (:class:`MarginCheck`: margins, disk, and the rebuilt vehicle's
one-at-a-time ends under rs) compares one figure of one loop or mode with
its requirement. A check that does not pass but that the slice's design
waives (its owner accepts it, with a reason, e.g. cleared by non-linear
simulation) is WAIVED: shown with its figures and reason, let through by the
gate, skipped in JUnit.

:func:`checks_of` makes every check of a slice (stored on the slice's
outcome); :func:`gate` applies ``--axes``, ``--criteria``, ``--max`` and
``--strict`` to them, in one place.

A robust-stability check whose certified region the rebuilt vehicle
contradicts (:mod:`robustlv.analysis.region_check`: an unstable sample
inside it) fails, naming the sample's parameters.
"""

import dataclasses
import math
from xml.sax.saxutils import escape, quoteattr

from robustlv.data.design import AXES, CRITERIA

PASS, FAIL, STRADDLE, WAIVED = "PASS", "FAIL", "FAIL (bounds straddle the limit)", "WAIVED"
MU_CRITERIA = ("np", "rs", "rp")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Check:
    """One slice/axis/mu-criterion check."""

    slice: str
    axis: str
    criterion: str
    upper: float
    lower: float
    freq_rad_s: float
    limit: float
    waiver: str | None = None
    contradicted: str | None = None
    """Why the rebuilt vehicle contradicts the certificate (an unstable sample inside the certified region)."""

    @property
    def verdict(self):
        """PASS, FAIL or STRADDLE from the bounds; FAIL whatever they say when the rebuilt vehicle contradicts them."""
        if self.contradicted:
            return FAIL
        if self.upper < self.limit:
            return PASS
        if self.lower >= self.limit:
            return FAIL
        return STRADDLE

    @property
    def name(self):
        """``slice.axis.criterion``: the JUnit test-case name."""
        return f"{self.slice}.{self.axis}.{self.criterion}"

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
            why = f"certified upper bound {self.upper:.4f} < {self.limit:g}"
        elif self.contradicted:
            why = f"the rebuilt vehicle contradicts the certificate: {self.contradicted}"
        elif self.verdict == FAIL:
            why = f"attained lower bound {self.lower:.4f} >= {self.limit:g} (a perturbation inside the set breaks it)"
        else:
            why = f"lower {self.lower:.4f} < {self.limit:g} <= upper {self.upper:.4f}: neither proven"
        if self.status == WAIVED:
            why = f"{why}; waived by the design: {self.waiver}"
        return (f"{self.slice:<6} {self.axis:<8} {self.criterion.upper():<7} {self.upper:8.4f} "
                f"[{self.lower:.4f}, {self.upper:.4f}] at {self.freq_rad_s:8.3f} rad/s  {self.status}: {why}")


@dataclasses.dataclass(frozen=True, kw_only=True)
class MarginCheck:
    """One figure of one loop (or mode) of a slice's axis against its requirement.

    ``at_most`` False: the figure must reach ``required`` (a margin); True: it must not exceed it (a count of
    exclusion-zone entries, of destabilising parameter ends). ``loop`` is the demand of the broken loop (empty
    for a check of the whole vehicle); ``figure`` names what is measured, e.g. ``"flex_1 phase-stabilised
    margin"``; ``where`` adds what the reader needs to find it.
    """

    slice: str
    axis: str
    criterion: str
    loop: str
    figure: str
    value: float
    required: float
    unit: str
    freq_rad_s: float
    at_most: bool = False
    where: str = ""
    waiver: str | None = None

    @property
    def verdict(self):
        """PASS or FAIL from the figure alone."""
        if self.at_most:
            return PASS if self.value <= self.required else FAIL
        return PASS if self.value >= self.required else FAIL

    status = Check.status
    passed = Check.passed

    @property
    def name(self):
        """``slice.axis.criterion.loop.figure``: the JUnit test-case name."""
        return ".".join(p for p in (self.slice, self.axis, self.criterion, self.loop, self.figure) if p)

    def line(self):
        """One human line: loop, figure, value against the requirement, the verdict."""
        relation = ("<=" if self.at_most else ">=") if self.verdict == PASS else (">" if self.at_most else "<")
        at = f" at {self.freq_rad_s:.4g} rad/s" if math.isfinite(self.freq_rad_s) else ""
        unit = f" {self.unit}" if self.unit else ""
        why = f"{_text(self.value)}{unit} {relation} {_text(self.required)}{unit} required"
        if self.where:
            why = f"{why} ({self.where})"
        if self.status == WAIVED:
            why = f"{why}; waived by the design: {self.waiver}"
        loop = f"{self.loop} loop, " if self.loop else ""
        return (f"{self.slice:<6} {self.axis:<8} {self.criterion.upper():<7} {loop}{self.figure}{at}: "
                f"{self.status}: {why}")


def _text(value):
    return f"{value:.4g}" if math.isfinite(value) else ("+inf" if value > 0 else "-inf")


def junit_xml(case_name, checks):
    """JUnit XML text: one test case per check, a failure element for each check that did not pass."""
    failures = sum(not c.passed for c in checks)
    skipped = sum(c.status == WAIVED for c in checks)
    lines = ['<?xml version="1.0" encoding="UTF-8"?>',
             f"<testsuites><testsuite name={quoteattr('robustlv check ' + case_name)} tests=\"{len(checks)}\" "
             f"failures=\"{failures}\" errors=\"0\" skipped=\"{skipped}\">"]
    for c in checks:
        name = quoteattr(c.name)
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


def _mu_checks(name, axis, result, waiver):
    """The np, rs, rp checks of one axis; rs contradicted when the rebuilt vehicle has an unstable sample inside
    the certified region."""
    peaks = {"np": result.np_peak, "rs": result.rs_peak, "rp": result.rp_peak}
    region = result.region_check
    contradicted = region.describe() if region is not None and not region.passed else None
    return [Check(slice=name, axis=axis, criterion=criterion, upper=peak.upper, lower=peak.lower,
                  freq_rad_s=peak.frequency_rad_s, limit=1.0, waiver=waiver(criterion),
                  contradicted=contradicted if criterion == "rs" else None)
            for criterion, peak in peaks.items()]


def _margin_checks(name, axis, margins, requirements, waiver):
    """The ``margins`` and ``disk`` checks of one axis's :class:`robustlv.analysis.margins.AxisMargins`."""
    r = requirements
    out = []

    def add(criterion, loop, figure, value, required, unit, freq, **extra):
        out.append(MarginCheck(slice=name, axis=axis, criterion=criterion, loop=loop, figure=figure,
                               value=float(value), required=float(required), unit=unit, freq_rad_s=float(freq),
                               waiver=waiver(criterion), **extra))

    for m in margins.loops:
        add("margins", m.loop, "low-frequency gain margin", -m.gain_low_db, r.rigid_gain_db, "dB",
            m.gain_low_rad_s, where="gain reduction")
        add("margins", m.loop, "high-frequency rigid gain margin", m.gain_high_db, r.rigid_gain_db, "dB",
            m.gain_high_rad_s)
        add("margins", m.loop, "rigid phase margin", m.phase_deg, r.rigid_phase_deg, "deg", m.crossover_rad_s)
        for mode in m.modes:
            if mode.stabilised == "gain":
                add("margins", m.loop, f"{mode.name} gain-stabilised attenuation", mode.margin_db,
                    r.mode_attenuation_db, "dB", mode.freq_rad_s)
            else:
                add("margins", m.loop, f"{mode.name} phase-stabilised margin", mode.margin_deg, r.mode_phase_deg,
                    "deg", mode.freq_rad_s)
        if not r.zone_entries_allowed:
            deepest = max(m.nichols_entries, key=lambda e: e.depth, default=None)
            where = (f"{r.zone_gain_db:g} dB / {r.zone_phase_deg:g} deg zones" if deepest is None else
                     f"deepest at {deepest.gain_db:.3g} dB, {deepest.phase_deg:.4g} deg; entries at "
                     + ", ".join(f"{e.freq_rad_s:.4g}" for e in m.nichols_entries) + " rad/s")
            add("margins", m.loop, "Nichols exclusion-zone entries", len(m.nichols_entries), 0, "",
                deepest.freq_rad_s if deepest else math.nan, at_most=True, where=where)
    for d in margins.loop_at_a_time:
        add("disk", d.loop, "disk margin alpha (loop at a time)", d.alpha, r.disk_alpha_min, "", d.freq_rad_s,
            where=f"gain {_text(d.gain_db[0])}/{_text(d.gain_db[1])} dB, phase +-{_text(d.phase_deg)} deg")
    if len(margins.loop_at_a_time) > 1:
        d = margins.multiloop
        add("disk", d.loop, "disk margin alpha (all loops at once)", d.alpha, r.disk_alpha_min, "", d.freq_rad_s,
            where=f"gain {_text(d.gain_db[0])}/{_text(d.gain_db[1])} dB, phase +-{_text(d.phase_deg)} deg")
    return out


def _one_at_a_time_checks(name, robustness, waiver_for):
    """The rebuilt vehicle with each parameter alone at an end of its range: an rs check of the axes holding it."""
    alone = robustness.one_at_a_time
    if alone is None:
        return []
    out = []
    for axis, result in robustness.axes.items():
        ends = [f"{p} {d:+g}" for p, d in alone.destabilising if p in result.parameters]
        out.append(MarginCheck(slice=name, axis=axis, criterion="rs", loop="", figure="one-at-a-time ends "
                               "destabilising the rebuilt vehicle", value=len(ends), required=0, unit="",
                               freq_rad_s=math.nan, at_most=True, where=", ".join(ends),
                               waiver=waiver_for(axis, "rs")))
    return out


def checks_of(name, robustness, design=None):
    """Every check of one slice: mu (np, rs, rp, limit 1), the rebuilt vehicle's parameter ends (rs), and, when
    the robustness holds margins, the ``margins`` and ``disk`` checks against the design's requirements; each
    with the ``design``'s waiver of its axis and criterion."""

    def waiver_for(axis, criterion):
        return None if design is None else design.waiver_for(axis, criterion)

    out = []
    for axis, result in robustness.axes.items():
        def axis_waiver(criterion, axis=axis):
            return waiver_for(axis, criterion)

        out += _mu_checks(name, axis, result, axis_waiver)
        if result.margins is not None and design is not None:
            out += _margin_checks(name, axis, result.margins, design.requirements, axis_waiver)
    return out + _one_at_a_time_checks(name, robustness, waiver_for)


def unanalysed_checks(name, axes=AXES, criteria=CRITERIA):
    """Failing checks of a slice that could not be analysed (its bounds infinite), one per axis and criterion."""
    return [Check(slice=name, axis=axis, criterion=criterion, upper=math.inf, lower=math.inf, freq_rad_s=math.nan,
                  limit=1.0) for axis in axes for criterion in criteria]


def gate(checks, *, axes=AXES, criteria=CRITERIA, limit=1.0, strict=False):
    """The checks ``robustlv check`` judges: those of ``axes`` and ``criteria``, the mu checks against ``limit``,
    without the designs' waivers when ``strict``."""
    out = []
    for c in checks:
        if c.axis not in axes or c.criterion not in criteria:
            continue
        if isinstance(c, Check):
            c = dataclasses.replace(c, limit=limit)
        out.append(dataclasses.replace(c, waiver=None) if strict else c)
    return out


def axis_verdict(checks):
    """PASS when every check passes on its figures, WAIVED when the others are all waived, else FAIL."""
    statuses = {c.status for c in checks}
    if statuses <= {PASS}:
        return PASS
    return WAIVED if statuses <= {PASS, WAIVED} else FAIL


def robust(checks):
    """Every check passes on its figures, waivers aside."""
    return all(c.verdict == PASS for c in checks)
