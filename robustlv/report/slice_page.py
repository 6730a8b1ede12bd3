"""The HTML page of one slice: robustness per axis, mu plots, margins, loop plots, worst cases, uncertainty set."""

import numpy as np

from robustlv.analysis.worst_disk import CONFIRM_RTOL
from robustlv.control.modes import mode_frequencies
from robustlv.report.figures import mu_plot, sigma_plot
from robustlv.report.html import esc, figure, fmt, heading, page, paragraph, table
from robustlv.report.montecarlo_section import montecarlo_section
from robustlv.report.verdict import PASS, WAIVED, Check

LOOP_PLOTS = (("roll", "roll loop"), ("pitch", "pitch loop"), ("yaw", "yaw loop"))
VERDICT_CLASS = {PASS: "pass", WAIVED: "waived"}
"""CSS class of a verdict cell (every other verdict is a fail)."""
CRITERIA = (("np", "nominal performance"), ("rs", "robust stability"), ("rp", "robust performance"))


def features(outcome):
    """Named frequencies (rad/s) a mu peak can be explained by: slosh, flex modes, loop crossovers."""
    named = [(name.replace("_", " "), w) for name, w in mode_frequencies(outcome.dataset)]
    if outcome.loops is not None:
        named += [(f"{loop} crossover", m.crossover_rad_s) for loop, m in outcome.loops.rigid_margins.items()
                  if np.isfinite(m.crossover_rad_s)]
    return named


def explain(frequency, named):
    """The feature nearest (in log frequency, within 25 %) to a peak, as words."""
    if not named or frequency <= 0:
        return ""
    name, w = min(named, key=lambda f: abs(np.log(f[1] / frequency)))
    return f"near the {name} ({w:.3g} rad/s)" if abs(np.log(w / frequency)) < np.log(1.25) else ""


def _flight_table(outcome):
    d = outcome.dataset
    f = d.flight
    rows = [("stage", d.stage), ("flight time (s)", fmt(f.time_s, 4)), ("Mach", fmt(f.mach)),
            ("velocity (ft/s)", fmt(f.velocity_ft_s, 4)), ("Q-bar (psf)", fmt(f.qbar_psf, 4)),
            ("altitude (ft)", fmt(f.altitude_ft, 5)), ("mass (slug)", fmt(d.mass.mass_slug, 5)),
            ("total thrust (lbf)", fmt(sum(e.thrust_lbf for e in d.engines), 6)),
            ("vehicle model", f"{outcome.model_size['states']} states, {outcome.model_size['inputs']} inputs, "
                              f"{outcome.model_size['outputs']} outputs" if outcome.model_size else "not built"),
            ("slosh tanks / flex modes", f"{len(d.slosh)} / {d.flex.n_modes}")]
    return table(("quantity", "value"), rows)


def _worst_point(worst_case, peak):
    """(frequency, lower bound) of a worst case to mark on its mu plot; None when there is none."""
    if worst_case is None or not np.isfinite(worst_case.frequency_rad_s):
        return None
    return worst_case.frequency_rad_s, peak.lower


def _robustness_section(outcome):
    r = outcome.robustness
    named = features(outcome)
    labels = dict(CRITERIA)
    rows, classes = [], []
    waived = []
    for check in [c for c in outcome.checks if isinstance(c, Check)]:
        result = r.axes[check.axis]
        rows.append((f"{check.axis} {labels[check.criterion]}", fmt(check.upper, 4), fmt(check.lower, 4),
                     fmt(check.freq_rad_s, 4), explain(check.freq_rad_s, named),
                     f"{len(result.parameters)} / {sum(result.block_sizes)}", check.status))
        classes.append([None] * 6 + [VERDICT_CLASS.get(check.status, "fail")])
        if check.status == WAIVED and check.waiver not in waived:
            waived.append(check.waiver)
    body = [heading("Robustness"),
            paragraph(f"Uncertainty scaled by {r.scale_uncertainty:g}; performance: gust {r.gust_ft_s:g} ft/s in, "
                      f"incidence divided by {r.incidence_max_rad:g} rad out. Upper bounds are certified by "
                      "D,G-scaling LMIs, on sub-boxes of the parameter box near the peak; lower bounds by "
                      "perturbations that attain them. A check passes when the certified upper bound is below 1."),
            table(("axis and criterion", "peak upper", "peak lower", "at (rad/s)", "explained by",
                   "parameters / wires", "verdict"), rows, classes=classes)]
    body += [paragraph(f"WAIVED by the design: {reason}") for reason in waived]
    for axis, result in r.axes.items():
        c = result.robust_stability
        body.append(figure(mu_plot(c.omega, c.upper, c.lower, f"{outcome.dataset.name} {axis}: robust stability mu",
                                   peak=(result.rs_peak.frequency_rad_s, result.rs_peak.upper),
                                   worst=_worst_point(result.rs_worst_case, result.rs_peak)),
                           f"{axis} robust stability: mu bounds over frequency (rad/s)"))
        c = result.robust_performance
        body.append(figure(mu_plot(c.omega, c.upper, c.lower,
                                   f"{outcome.dataset.name} {axis}: robust performance mu",
                                   peak=(result.rp_peak.frequency_rad_s, result.rp_peak.upper),
                                   worst=_worst_point(result.rp_worst_case, result.rp_peak)),
                           f"{axis} robust performance: mu bounds over frequency (rad/s)"))
        c = result.nominal_performance
        body.append(figure(sigma_plot(c.omega, c.upper, f"{outcome.dataset.name} {axis}: nominal performance"),
                           f"{axis} nominal performance: sigma_max of the scaled gust-to-incidence response"))
    if r.sampling is not None:
        s = r.sampling
        body.append(paragraph(f"Sampling check: {s.samples} random parameter combinations inside the certified "
                              f"region, rebuilt and closed: largest closed-loop pole real part "
                              f"{s.max_pole_real:.4g} 1/s ({'all stable' if s.all_stable else 'NOT all stable'})."))
    for axis, result in r.axes.items():
        if result.region_check is not None:
            body.append(paragraph(f"Certified region of {axis} robust stability on the rebuilt vehicle: "
                                  f"{result.region_check.describe()}."))
    return "\n".join(body)


def _worst_case_section(outcome):
    body = [heading("Worst-case parameter combinations")]
    for axis, result in outcome.robustness.axes.items():
        for label, case in (("robust stability", result.rs_worst_case), ("robust performance", result.rp_worst_case)):
            if case is None:
                continue
            rows = [(p.name, p.field, p.unit, fmt(p.delta, 4), ", ".join(fmt(v, 6) for v in p.nominal),
                     ", ".join(fmt(v, 6) for v in p.value)) for p in case.parameters]
            check = ("confirmed on the rebuilt vehicle" if case.verified else "NOT confirmed on the rebuilt vehicle")
            extra = (f"; rebuilt closed loop unstable from {case.destabilising_scale:.4g} x this perturbation"
                     if case.destabilising_scale is not None else "")
            body.append(heading(f"{axis}, {label}: at {case.frequency_rad_s:.4g} rad/s, size {case.size:.4g}", 3))
            own = (f" The rebuilt vehicle's own worst case, searched from it: size {case.vehicle_size:.4g} (attained "
                   f"lower bound {1.0 / case.vehicle_size:.4g} of mu for the vehicle)." if case.vehicle_size else "")
            body.append(paragraph(f"The lower bound's perturbation mapped back to the dataset ({check}{extra}; "
                                  f"largest pole real part of the rebuilt loop {case.rebuilt_pole_real:.4g} 1/s)."
                                  + own))
            body.append(table(("parameter", "field", "unit", "delta", "nominal", "worst case"), rows))
    return "\n".join(body)


def _sensitivity_section(outcome):
    body = [heading("What drives the robustness peaks"),
            paragraph("The change of each peak's upper bound with one parameter's range 10 % wider, at the peak "
                      "frequency (first order in the range, by the envelope theorem), largest first.")]
    for axis, result in outcome.robustness.axes.items():
        for label, peak, ranked in (("robust stability", result.rs_peak, result.rs_sensitivity),
                                    ("robust performance", result.rp_peak, result.rp_sensitivity)):
            if not ranked:
                continue
            body.append(heading(f"{axis}, {label}: peak {peak.upper:.4g} at {peak.frequency_rad_s:.4g} rad/s", 3))
            body.append(table(("parameter", "change of the peak"), [(s.parameter, fmt(s.d_peak, 3)) for s in ranked]))
    return "\n".join(body)


def _uncertainty_section(outcome):
    rows = []
    notes = {p.name: p.note for p in outcome.dataset.uncertainty_set.parameters}
    for p in outcome.robustness.parameters:
        nominal = ", ".join(fmt(v, 5) for _, v in p.nominal)
        variation = ", ".join(f"+{fmt(a, 3)}/-{fmt(b, 3)}" for a, b in zip(p.plus, p.minus))
        rows.append((p.name, p.field, f"{nominal} {p.unit}", variation, len(p.singular_values),
                     ", ".join(fmt(s, 3) for s in p.singular_values), fmt(p.nonlinearity, 3),
                     ", ".join(sorted(set(p.wire_axes))), notes.get(p.name, "")))
    return "\n".join([heading("Uncertainty set"),
                      paragraph("One parameter at a time is perturbed at six levels; the change of [A B; C D] is "
                                "fitted as a rational function of the parameter and realised by SVD as normalised "
                                "wires (the parameter repeated as its dependence needs). Non-linearity is the "
                                "residual the LFT leaves at those levels and at levels not fitted, relative to "
                                "the change (rounding level: exact)."),
                      table(("parameter", "field", "nominal", "variation", "rank", "singular values",
                             "non-linearity", "axes", "note"), rows)])


def _figure(value, digits=3):
    return fmt(value, digits) if value is not None and np.isfinite(value) else ("none" if value is None else
                                                                               ("+inf" if value > 0 else "-inf"))


def _full_margins_section(outcome):
    """Classical margins of the full loops, the modes' stabilisation, disk margins and every margin check."""
    r = outcome.robustness
    if r is None or all(a.margins is None for a in r.axes.values()):
        return ""
    requirements = outcome.dataset.control_design.requirements
    loops, modes, disks, worst, checks, classes = [], [], [], [], [], []
    for axis, result in r.axes.items():
        m = result.margins
        if m is None:
            continue
        for loop in m.loops:
            loops.append((f"{axis}: {loop.loop}", _figure(loop.gain_low_db), _figure(loop.gain_high_db),
                          _figure(loop.phase_deg), _figure(loop.crossover_rad_s), _figure(loop.delay_s, 3),
                          ", ".join(f"{e.freq_rad_s:.4g}" for e in loop.nichols_entries) or "none"))
            for mode in loop.modes:
                margin = (f"{_figure(mode.margin_db)} dB attenuation" if mode.stabilised == "gain"
                          else f"{_figure(mode.margin_deg)} deg from critical")
                modes.append((f"{loop.loop}: {mode.name.replace('_', ' ')}", mode.kind, f"{mode.stabilised}-stabilised",
                              margin, _figure(mode.freq_rad_s, 4)))
        for d in (*m.loop_at_a_time, *((m.multiloop,) if len(m.loop_at_a_time) > 1 else ())):
            gains = f"{_figure(d.gain_db[0])} / {_figure(d.gain_db[1])}"
            disks.append((f"{axis}: {d.loop}", _figure(d.alpha, 3), gains, _figure(d.phase_deg),
                          _figure(d.freq_rad_s, 4), _figure(d.skew, 2)))
        nominal = {d.loop: d.alpha for d in m.loop_at_a_time}
        for w in m.worst_cases:
            worst.append((f"{axis}: {w.loop}", _figure(nominal.get(w.loop), 3), _figure(w.alpha, 3),
                          _figure(w.alpha_certified, 3) if w.certified == "grid" else "not certified",
                          f"{_figure(w.gain_db[0])} / {_figure(w.gain_db[1])}", _figure(w.phase_deg),
                          _figure(w.freq_rad_s, 4), _figure(w.rebuilt_alpha, 3),
                          "confirmed" if w.confirmed else "NOT confirmed",
                          ", ".join(f"{p.name} {p.delta:+.2f}" for p in w.parameters) or "none"))
    for c in outcome.checks:
        if c.criterion in ("margins", "disk") and c.status != PASS:
            checks.append((c.axis, c.criterion, c.loop, c.figure, _figure(c.value, 4), _figure(c.required, 3),
                           _figure(c.freq_rad_s, 4), c.status))
            classes.append([None] * 7 + [VERDICT_CLASS.get(c.status, "fail")])
    body = [heading("Loop margins with slosh and flex"),
            paragraph("Each loop broken at its acceleration demand (the common input of its actuators), the other "
                      "loops closed, on the same model the mu analysis closes: rigid body, aerodynamics, slosh, "
                      "flex, actuators, sensors, filters and estimators (robustlv.analysis.broken_loop). "
                      f"Requirements of the design file: rigid {requirements.rigid_gain_db:g} dB / "
                      f"{requirements.rigid_phase_deg:g} deg, gain-stabilised modes "
                      f"{requirements.mode_attenuation_db:g} dB, phase-stabilised modes "
                      f"{requirements.mode_phase_deg:g} deg, Nichols zones {requirements.zone_gain_db:g} dB / "
                      f"{requirements.zone_phase_deg:g} deg "
                      f"({'entries allowed' if requirements.zone_entries_allowed else 'no entry'}), disk margin "
                      f"alpha at least {requirements.disk_alpha_min:g} (skew {requirements.disk_skew:g})."),
            table(("loop", "low-frequency gain margin (dB)", "rigid gain margin (dB)", "phase margin (deg)",
                   "crossover (rad/s)", "delay margin (s)", "Nichols zone entries (rad/s)"), loops)]
    if modes:
        body.append(table(("loop: mode", "kind", "stabilised", "margin", "at (rad/s)"), modes))
    if disks:
        body.append(table(("disk margin", "alpha", "gain range (dB)", "phase (deg)", "at (rad/s)", "skew"), disks))
    if worst:
        body.append(paragraph("Worst-case disk margin of each loop over the uncertainty set "
                              "(robustlv.analysis.worst_disk, as MATLAB's wcdiskmargin): the smallest disk margin "
                              "found over the parameter box, attained by the combination listed (normalised "
                              "deltas), its certified lower bound at the frequencies evaluated, and the disk margin "
                              "of the rebuilt vehicle's loop at that combination (confirmed within "
                              f"{100 * CONFIRM_RTOL:g} %). Reported, not gated."))
        body.append(table(("loop", "nominal alpha", "worst-case alpha", "certified bound", "gain range (dB)",
                           "phase (deg)", "at (rad/s)", "rebuilt alpha", "rebuilt vehicle", "worst case"), worst))
    body.append(table(("axis", "criterion", "loop", "figure", "value", "required", "at (rad/s)", "verdict"), checks,
                      classes=classes) if checks else paragraph("Every margin and disk-margin check passes."))
    return "\n".join(body)


def _margins_section(outcome):
    loops = outcome.loops
    if loops is None:
        return ""
    rows = []
    for loop, m in loops.rigid_margins.items():
        rows.append((f"{loop} (rigid)", fmt(m.gain_margin_db, 3), fmt(m.gain_reduction_margin_db, 3),
                     fmt(m.phase_margin_deg, 3), fmt(m.crossover_rad_s, 3)))
    slosh = [(s.tank, fmt(s.open_loop_damping, 3), fmt(s.closed_loop_damping, 3),
              fmt(s.closed_loop_frequency_rad_s, 4), "phase-stable" if s.phase_stable else "phase-unstable")
             for s in loops.slosh]
    body = [heading("Rigid-body margins and slosh damping"),
            paragraph(f"Closed loop with slosh and flex: largest pole real part {loops.max_real_pole:.4g} 1/s; "
                      f"gust sensitivity peak {loops.gust_peak:.3g} (1 = the allowed dispersion)."),
            table(("loop", "gain margin (dB)", "gain reduction (dB)", "phase margin (deg)", "crossover (rad/s)"),
                  rows)]
    if slosh:
        body.append(table(("slosh tank", "open-loop damping", "closed-loop damping", "frequency (rad/s)", "effect"),
                          slosh))
    return "\n".join(body)


def _loop_plots_section(outcome):
    plots = outcome.loop_plots
    if not plots:
        return ""
    body = [heading("Loop plots"),
            paragraph("Each loop with slosh and flex broken at its acceleration demand with the other loops closed. "
                      "Nichols charts show the 40 deg / 8 dB exclusion diamonds around the critical points.")]
    for loop, label in LOOP_PLOTS:
        for kind in ("nichols", "bode", "nyquist"):
            key = f"{loop}_{kind}"
            if key in plots:
                body.append(figure(plots[key], f"{label}: {kind.capitalize()}"))
    for key, caption in (("gust_sensitivity", "gust sensitivity (scaled)"),
                         ("step", "1 deg attitude steps"), ("gust", "wind-gust pulse response")):
        if key in plots:
            body.append(figure(plots[key], caption))
    return "\n".join(body)


def slice_page(outcome, case_name, montecarlo=None):
    """HTML text of one slice's page; ``montecarlo``, the slice's entry of a ``montecarlo.json``, is shown beside
    mu (:mod:`robustlv.report.montecarlo_section`)."""
    d = outcome.dataset
    title = f"{case_name} {d.name}: robustness at t = {d.flight.time_s:g} s"
    parts = [paragraph(d.title) if d.title else "", heading("Flight condition and model"), _flight_table(outcome)]
    if outcome.error:
        parts.append(heading("Not analysed"))
        parts.append(f'<p class="note"><b>{esc(outcome.error)}</b></p>')
    else:
        parts += [_robustness_section(outcome),
                  montecarlo_section(montecarlo, {a: r.rs_peak.upper for a, r in outcome.robustness.axes.items()}),
                  _worst_case_section(outcome), _sensitivity_section(outcome),
                  _uncertainty_section(outcome)]
    parts += [_full_margins_section(outcome), _margins_section(outcome), _loop_plots_section(outcome)]
    return page(title, "\n".join(p for p in parts if p), nav=(("summary", "index.html"),))
