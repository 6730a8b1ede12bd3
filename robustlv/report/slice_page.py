"""The HTML page of one slice: robustness per axis, mu plots, margins, loop plots, worst cases, uncertainty set."""

import numpy as np

from robustlv.control.modes import mode_frequencies
from robustlv.report.figures import mu_plot, sigma_plot
from robustlv.report.html import esc, figure, fmt, heading, page, paragraph, table
from robustlv.report.verdict import PASS, WAIVED, checks_of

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
                              f"{outcome.model_size['outputs']} outputs"),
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
    for check in checks_of(outcome.dataset.name, r, design=outcome.dataset.control_design):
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


def _margins_section(outcome):
    loops = outcome.loops
    if loops is None:
        return ""
    rows = []
    for kind, margins in (("rigid", loops.rigid_margins), ("slosh and flex", loops.margins)):
        for loop, m in margins.items():
            rows.append((f"{loop} ({kind})", fmt(m.gain_margin_db, 3), fmt(m.gain_reduction_margin_db, 3),
                         fmt(m.phase_margin_deg, 3), fmt(m.crossover_rad_s, 3)))
    peaks = [(f"{loop}: {p.name.replace('_', ' ')}", fmt(p.frequency_rad_s, 4), fmt(p.gain_db, 3),
              fmt(p.phase_deg, 4), p.stabilisation) for loop, items in loops.mode_peaks.items() for p in items]
    slosh = [(s.tank, fmt(s.open_loop_damping, 3), fmt(s.closed_loop_damping, 3),
              fmt(s.closed_loop_frequency_rad_s, 4), "phase-stable" if s.phase_stable else "phase-unstable")
             for s in loops.slosh]
    body = [heading("Stability margins"),
            paragraph(f"Closed loop with slosh and flex: largest pole real part {loops.max_real_pole:.4g} 1/s; "
                      f"gust sensitivity peak {loops.gust_peak:.3g} (1 = the allowed dispersion)."),
            table(("loop", "gain margin (dB)", "gain reduction (dB)", "phase margin (deg)", "crossover (rad/s)"),
                  rows)]
    if peaks:
        body.append(table(("loop: mode", "peak at (rad/s)", "gain (dB)", "phase (deg)", "stabilised by"), peaks))
    if slosh:
        body.append(table(("slosh tank", "open-loop damping", "closed-loop damping", "frequency (rad/s)", "effect"),
                          slosh))
    return "\n".join(body)


def _loop_plots_section(outcome):
    plots = outcome.loop_plots
    if not plots:
        return ""
    body = [heading("Loop plots"),
            paragraph("Each loop broken at its acceleration demand with the other loops closed. Nichols charts "
                      "show the 40 deg / 8 dB exclusion diamonds around the critical points.")]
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


def slice_page(outcome, case_name):
    """HTML text of one slice's page."""
    d = outcome.dataset
    title = f"{case_name} {d.name}: robustness at t = {d.flight.time_s:g} s"
    parts = [paragraph(d.title) if d.title else "", heading("Flight condition and model"), _flight_table(outcome)]
    if outcome.error:
        parts.append(heading("Not analysed"))
        parts.append(f'<p class="note"><b>{esc(outcome.error)}</b></p>')
    else:
        parts += [_robustness_section(outcome), _worst_case_section(outcome), _uncertainty_section(outcome)]
    parts += [_margins_section(outcome), _loop_plots_section(outcome)]
    return page(title, "\n".join(p for p in parts if p), nav=(("summary", "index.html"),))
