"""The machine-readable summary of a robustness run (``summary.json``), from analysis results.

Shape::

    {"case": ..., "robustlv_version": ..., "slices": {"T80": {"time_s": ..., "qbar_psf": ..., "axes": {
        "pitch": {"np": {"peak", "freq_rad_s"}, "rs": {"upper", "lower", "freq_rad_s"},
                  "rp": {"upper", "lower", "freq_rad_s"},
                  "margins": {"gain_db", "phase_deg", "crossover_rad_s", "loop"},
                  "worst_case": {"rs": {...}, "rp": {...}}},
        "lateral": {...}}}}}

Non-finite numbers (an infinite gain margin) are written as null.
"""

import math

from robustlv.report.verdict import WAIVED, axis_verdict, checks_of

AXIS_LOOPS = {"pitch": ("pitch",), "lateral": ("roll", "yaw")}


def number(value):
    """A JSON-safe float: None for missing or non-finite values, 6 significant digits otherwise."""
    if value is None:
        return None
    value = float(value)
    return float(f"{value:.6g}") if math.isfinite(value) else None


def worst_case_summary(case):
    """The worst-case combination in physical units, or None."""
    if case is None:
        return None
    return {
        "kind": case.kind, "freq_rad_s": number(case.frequency_rad_s), "size": number(case.size),
        "verified": bool(case.verified),
        "rebuilt_max_pole_real": number(case.rebuilt_pole_real),
        "destabilising_scale": number(case.destabilising_scale),
        "parameters": {p.name: {"field": p.field, "unit": p.unit, "delta": number(p.delta),
                                "nominal": [number(v) for v in p.nominal], "value": [number(v) for v in p.value]}
                       for p in case.parameters},
    }


def margins_summary(margins, axis):
    """Rigid-body margins of an axis: the weakest of its loops (gain margin, then phase margin)."""
    loops = [name for name in AXIS_LOOPS[axis] if name in margins]
    if not loops:
        return None
    weakest = min(loops, key=lambda n: (margins[n].gain_margin_db, abs(margins[n].phase_margin_deg)))
    m = margins[weakest]
    return {"gain_db": number(m.gain_margin_db), "gain_reduction_db": number(m.gain_reduction_margin_db),
            "phase_deg": number(m.phase_margin_deg), "crossover_rad_s": number(m.crossover_rad_s),
            "loop": weakest}


def certified_summary(peak):
    """Where a peak's upper bound holds: ``certified`` ``"axis"`` (every frequency, by ``intervals`` certified
    intervals covering ``[0, inf]``) or ``"grid"`` (the frequencies evaluated only)."""
    return {"certified": peak.certified, "intervals": int(peak.intervals)}


def axis_summary(result, margins, checks):
    """One axis of a slice: NP, RS and RP peaks, margins, worst cases, its verdict from ``checks`` (the axis's
    :class:`~robustlv.report.verdict.Check` list) and the design's waivers of its failing criteria (criterion to
    reason)."""
    return {
        "np": {"peak": number(result.np_peak.upper), "freq_rad_s": number(result.np_peak.frequency_rad_s),
               **certified_summary(result.np_peak)},
        "rs": {"upper": number(result.rs_peak.upper), "lower": number(result.rs_peak.lower),
               "freq_rad_s": number(result.rs_peak.frequency_rad_s), **certified_summary(result.rs_peak)},
        "rp": {"upper": number(result.rp_peak.upper), "lower": number(result.rp_peak.lower),
               "freq_rad_s": number(result.rp_peak.frequency_rad_s), **certified_summary(result.rp_peak)},
        "margins": margins_summary(margins, result.axis) if margins is not None else None,
        "worst_case": {"rs": worst_case_summary(result.rs_worst_case),
                       "rp": worst_case_summary(result.rp_worst_case)},
        "parameters": list(result.parameters),
        "robust": bool(result.robust),
        "verdict": axis_verdict(checks),
        "waived": {c.criterion: c.waiver for c in checks if c.status == WAIVED},
    }


def slice_summary(dataset, robustness, loop_analysis, error=None):
    """Summary of one slice; ``error`` says why it could not be analysed (then ``axes`` is empty)."""
    out = {"stage": dataset.stage, "time_s": number(dataset.flight.time_s),
           "qbar_psf": number(dataset.flight.qbar_psf), "mach": number(dataset.flight.mach)}
    if error is not None:
        return {**out, "error": error, "robust": False, "axes": {}}
    margins = loop_analysis.rigid_margins if loop_analysis is not None else None
    checks = checks_of(dataset.name, robustness, design=dataset.control_design)
    return {**out, "error": None, "robust": bool(robustness.robust),
            "scale_uncertainty": number(robustness.scale_uncertainty),
            "sampling": None if robustness.sampling is None else {
                "samples": robustness.sampling.samples, "all_stable": bool(robustness.sampling.all_stable),
                "max_pole_real": number(robustness.sampling.max_pole_real)},
            "axes": {name: axis_summary(axis, margins, [c for c in checks if c.axis == name])
                     for name, axis in robustness.axes.items()}}
