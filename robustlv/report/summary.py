"""The machine-readable summary of a robustness run (``summary.json``), from a slice's outcome.

Shape::

    {"case": ..., "robustlv_version": ..., "slices": {"T80": {"time_s": ..., "qbar_psf": ..., "axes": {
        "pitch": {"np": {"peak", "freq_rad_s", "certified", "intervals"},
                  "rs": {"upper", "lower", "freq_rad_s", "certified", "intervals",
                         "sensitivity": [{"parameter", "d_peak"}]},
                  "rp": {...the same},
                  "margins": {"loop", "gain_low_db", "gain_high_db", "phase_deg", "delay_s", "crossover_rad_s",
                              "modes": [{"name", "kind", "stabilised", "margin_db" | "margin_deg", "freq_rad_s"}],
                              "nichols_entries": [{"freq_rad_s", "gain_db", "phase_deg", "depth"}],
                              "loops": {demand: {the same figures}}},
                  "disk": {"loop_at_a_time": {"loop", "alpha", "gain_db": [low, high], "phase_deg", "freq_rad_s"},
                           "multiloop": {...},
                           "worst_case": {"loop", "alpha", "alpha_certified", "certified", "freq_rad_s",
                                          "gain_db": [low, high], "phase_deg", "skew", "rebuilt_alpha",
                                          "confirmed", "parameters": {name: {"field", "unit", "delta",
                                                                             "nominal", "value"}}}},
                  "rigid_margins": {"gain_db", "gain_reduction_db", "phase_deg", "crossover_rad_s", "loop"},
                  "worst_case": {"rs": {...}, "rp": {...}}, "parameters": [...],
                  "region_check": {"radius", "vertices", "interior", "unstable", "max_pole_real", ...},
                  "robust", "verdict", "waived", "failed": [check lines]},
        "lateral": {...}}}}}

Each axis entry is built from ``AXIS_FIELDS``, one function per key: a new
per-axis figure is one more entry there. For the lateral axis ``margins``
gives the weakest of the roll and yaw loops at the top (its name in
``loop``) and both under ``loops``; ``disk.loop_at_a_time`` the loop of the
smaller disk, ``disk.worst_case`` the loop of the smaller worst-case disk over
the uncertainty set (:mod:`robustlv.analysis.worst_disk`: ``alpha`` attained
by ``parameters`` and checked on the rebuilt vehicle, ``alpha_certified`` the
certified lower bound, 0 when not certified). Non-finite numbers (an infinite gain margin) are written as null.
"""

import math

from robustlv.report.verdict import WAIVED, axis_verdict, robust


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
        "vehicle_size": number(case.vehicle_size),
        "vehicle_lower": number(1.0 / case.vehicle_size) if case.vehicle_size else None,
        "vehicle_parameters": {p.name: number(p.delta) for p in case.vehicle_parameters},
        "parameters": parameters_summary(case.parameters),
    }


def parameters_summary(parameters):
    """Worst-case parameters (:class:`robustlv.analysis.WorstCaseParameter`) by name: field, unit, normalised
    delta, nominal and worst-case physical values."""
    return {p.name: {"field": p.field, "unit": p.unit, "delta": number(p.delta),
                     "nominal": [number(v) for v in p.nominal], "value": [number(v) for v in p.value]}
            for p in parameters}


def region_check_summary(check):
    """The certified region sampled on the rebuilt vehicle (:mod:`robustlv.analysis.region_check`), or None."""
    if check is None:
        return None
    return {"radius": number(check.radius), "vertices": check.vertices, "interior": check.interior,
            "all_vertices": check.all_vertices, "unstable": check.unstable_count,
            "max_pole_real": number(check.max_pole_real),
            "unstable_samples": [{"deltas": {k: number(v) for k, v in s.deltas.items()},
                                  "max_pole_real": number(s.max_pole_real)} for s in check.unstable],
            "capped": {k: number(v) for k, v in check.capped.items()}}


def rigid_margins_summary(margins):
    """Rigid-body margins of an axis (loop without slosh and flex): the weakest of its loops (gain margin, then
    phase margin)."""
    if margins is None or not margins.rigid:
        return None
    weakest = min(margins.rigid, key=lambda n: (margins.rigid[n].gain_margin_db,
                                                abs(margins.rigid[n].phase_margin_deg)))
    m = margins.rigid[weakest]
    return {"gain_db": number(m.gain_margin_db), "gain_reduction_db": number(m.gain_reduction_margin_db),
            "phase_deg": number(m.phase_margin_deg), "crossover_rad_s": number(m.crossover_rad_s),
            "loop": weakest}


def certified_summary(peak):
    """Where a peak's upper bound holds: ``certified`` ``"axis"`` (every frequency, by ``intervals`` certified
    intervals covering ``[0, inf]``) or ``"grid"`` (the frequencies evaluated only)."""
    return {"certified": peak.certified, "intervals": int(peak.intervals)}


def mode_summary(mode):
    """One slosh or flex mode: how it is stabilised and its margin."""
    out = {"name": mode.name, "kind": mode.kind, "stabilised": mode.stabilised, "freq_rad_s": number(mode.freq_rad_s)}
    if mode.stabilised == "gain":
        out["margin_db"] = number(mode.margin_db)
    else:
        out["margin_deg"] = number(mode.margin_deg)
    return out


def loop_summary(m):
    """Classical margins of one full loop (:class:`robustlv.analysis.margins.FullLoopMargins`)."""
    return {"loop": m.loop, "gain_low_db": number(m.gain_low_db), "gain_high_db": number(m.gain_high_db),
            "phase_deg": number(m.phase_deg), "delay_s": number(m.delay_s),
            "crossover_rad_s": number(m.crossover_rad_s), "modes": [mode_summary(x) for x in m.modes],
            "nichols_entries": [{"freq_rad_s": number(e.freq_rad_s), "gain_db": number(e.gain_db),
                                 "phase_deg": number(e.phase_deg), "depth": number(e.depth)}
                                for e in m.nichols_entries]}


def _failures(loop, checks):
    return sum(not c.passed for c in checks if getattr(c, "loop", None) == loop.loop and c.criterion == "margins")


def margins_summary(result, checks):
    """Full-loop margins of an axis: the loop with the most failing margin checks (then the smaller phase
    margin) at the top, every loop under ``loops``."""
    margins = result.margins
    if margins is None:
        return None
    weakest = max(margins.loops, key=lambda m: (_failures(m, checks), -m.phase_deg))
    return {**loop_summary(weakest), "loops": {m.loop: loop_summary(m) for m in margins.loops}}


def disk_entry(d):
    """One disk margin: alpha, the gain range and phase it guarantees, where it is smallest."""
    return {"loop": d.loop, "alpha": number(d.alpha), "skew": number(d.skew),
            "gain_db": [number(d.gain_db[0]), number(d.gain_db[1])], "phase_deg": number(d.phase_deg),
            "freq_rad_s": number(d.freq_rad_s)}


def worst_disk_entry(w):
    """The worst-case disk margin of a loop over the uncertainty set, or None when it was not computed."""
    if w is None:
        return None
    return {"loop": w.loop, "alpha": number(w.alpha), "alpha_certified": number(w.alpha_certified),
            "certified": w.certified, "freq_rad_s": number(w.freq_rad_s),
            "gain_db": [number(w.gain_db[0]), number(w.gain_db[1])], "phase_deg": number(w.phase_deg),
            "skew": number(w.skew), "rebuilt_alpha": number(w.rebuilt_alpha), "confirmed": bool(w.confirmed),
            "parameters": parameters_summary(w.parameters)}


def disk_summary(result, checks):
    """Disk margins of an axis: the weaker loop alone, the loops at once, and the weaker loop's worst case over
    the uncertainty set."""
    margins = result.margins
    if margins is None:
        return None
    return {"loop_at_a_time": disk_entry(margins.weakest_disk), "multiloop": disk_entry(margins.multiloop),
            "worst_case": worst_disk_entry(margins.worst_case)}


def _peak_bounds(peak, sensitivity):
    return {"upper": number(peak.upper), "lower": number(peak.lower), "freq_rad_s": number(peak.frequency_rad_s),
            **certified_summary(peak), "sensitivity": sensitivity_summary(sensitivity)}


def sensitivity_summary(sensitivity):
    """``[{"parameter", "d_peak"}]``, largest first: the change of the peak's upper bound with that parameter's
    range 10 % wider (:mod:`robustlv.analysis.sensitivity`); None when not computed (``robustlv check``)."""
    if sensitivity is None:
        return None
    return [{"parameter": s.parameter, "d_peak": number(s.d_peak)} for s in sensitivity]


AXIS_FIELDS = (
    ("np", lambda r, c: {"peak": number(r.np_peak.upper), "freq_rad_s": number(r.np_peak.frequency_rad_s),
                         **certified_summary(r.np_peak)}),
    ("rs", lambda r, c: _peak_bounds(r.rs_peak, r.rs_sensitivity)),
    ("rp", lambda r, c: _peak_bounds(r.rp_peak, r.rp_sensitivity)),
    ("margins", margins_summary),
    ("disk", disk_summary),
    ("rigid_margins", lambda r, c: rigid_margins_summary(r.margins)),
    ("worst_case", lambda r, c: {"rs": worst_case_summary(r.rs_worst_case),
                                 "rp": worst_case_summary(r.rp_worst_case)}),
    ("parameters", lambda r, c: list(r.parameters)),
    ("region_check", lambda r, c: region_check_summary(r.region_check)),
    ("robust", lambda r, c: robust(c)),
    ("verdict", lambda r, c: axis_verdict(c)),
    ("waived", lambda r, c: {x.criterion: x.waiver for x in c if x.status == WAIVED}),
    ("failed", lambda r, c: [x.line() for x in c if x.verdict != "PASS"]),
)
"""``(key, function(axis result, axis checks))`` of every per-axis entry of ``summary.json``."""


def axis_summary(result, checks):
    """One axis of a slice (:class:`robustlv.analysis.AxisRobustness`) with its checks."""
    return {key: make(result, checks) for key, make in AXIS_FIELDS}


def slice_summary(outcome):
    """Summary of one slice's :class:`robustlv.report.evaluate.SliceOutcome`; a slice that could not be
    analysed has its ``error`` and empty ``axes``."""
    dataset, robustness = outcome.dataset, outcome.robustness
    out = {"stage": dataset.stage, "time_s": number(dataset.flight.time_s),
           "qbar_psf": number(dataset.flight.qbar_psf), "mach": number(dataset.flight.mach)}
    if outcome.error is not None:
        return {**out, "error": outcome.error, "robust": False, "axes": {}}
    return {**out, "error": None, "robust": outcome.robust,
            "scale_uncertainty": number(robustness.scale_uncertainty),
            "sampling": None if robustness.sampling is None else {
                "samples": robustness.sampling.samples, "all_stable": bool(robustness.sampling.all_stable),
                "max_pole_real": number(robustness.sampling.max_pole_real)},
            "axes": {name: axis_summary(axis, outcome.axis_checks(name)) for name, axis in robustness.axes.items()}}
