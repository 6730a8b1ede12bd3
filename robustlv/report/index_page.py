"""The summary page of a report: one row per slice and axis, and the peaks versus flight time."""

from robustlv.report.figures import peaks_versus_time
from robustlv.report.html import figure, fmt, link_table, page, paragraph

HEADERS = ("slice", "axis", "time (s)", "Q-bar (psf)", "NP peak", "NP at (rad/s)", "RS upper", "RS lower",
           "RS at (rad/s)", "RP upper", "RP lower", "RP at (rad/s)", "low gain margin (dB)",
           "rigid gain margin (dB)", "phase margin (deg)", "weakest mode", "disk alpha", "verdict")


def weakest_mode(margins):
    """``name: margin`` of the mode of the summary's weakest loop with the smallest margin relative to 6 dB or
    30 deg (the review defaults), or "-"."""
    modes = margins.get("modes") or []
    if not modes:
        return "-"

    def reserve(mode):
        value = mode.get("margin_db", mode.get("margin_deg"))
        return float("inf") if value is None else value / (6.0 if "margin_db" in mode else 30.0)

    mode = min(modes, key=reserve)
    value = f"{fmt(mode['margin_db'], 3)} dB" if "margin_db" in mode else f"{fmt(mode['margin_deg'], 3)} deg"
    return f"{mode['name']}: {value}"


def index_page(case_name, summaries, version):
    """HTML text of ``index.html`` from the per-slice summaries (``summary.json``'s ``slices``)."""
    rows, classes, links = [], [], []
    for name, s in summaries.items():
        if s["error"]:
            rows.append((name, "-", fmt(s["time_s"], 4), fmt(s["qbar_psf"], 4), *["-"] * 13, "NOT ANALYSED"))
            classes.append([None] * 17 + ["fail"])
            links.append(f"{name}.html")
            continue
        for axis, a in s["axes"].items():
            m, disk = a["margins"] or {}, (a["disk"] or {}).get("multiloop") or {}
            verdict = a["verdict"]
            rows.append((name, axis, fmt(s["time_s"], 4), fmt(s["qbar_psf"], 4), fmt(a["np"]["peak"], 3),
                         fmt(a["np"]["freq_rad_s"], 3), fmt(a["rs"]["upper"], 3), fmt(a["rs"]["lower"], 3),
                         fmt(a["rs"]["freq_rad_s"], 3), fmt(a["rp"]["upper"], 3), fmt(a["rp"]["lower"], 3),
                         fmt(a["rp"]["freq_rad_s"], 3), fmt(m.get("gain_low_db"), 3), fmt(m.get("gain_high_db"), 3),
                         fmt(m.get("phase_deg"), 3), weakest_mode(m), fmt(disk.get("alpha"), 3), verdict))
            classes.append([None] * 17 + [verdict.lower()])
            links.append(f"{name}.html")
    times = [s["time_s"] for s in summaries.values()]
    series = {}
    for axis in ("pitch", "lateral"):
        for key, label in (("np", "NP"), ("rs", "RS"), ("rp", "RP")):
            field = "peak" if key == "np" else "upper"
            series[f"{axis} {label}"] = [s["axes"].get(axis, {}).get(key, {}).get(field) if s["axes"] else None
                                         for s in summaries.values()]
    body = [paragraph(f"robustlv {version}. One row per slice and axis: nominal performance (NP, sigma_max of "
                      "the scaled gust response), robust stability (RS) and robust performance (RP) mu peaks, "
                      "upper bounds certified by D,G-scaling LMIs (on sub-boxes of the parameter box near the "
                      "peak) and lower bounds attained by a perturbation; "
                      "margins of the weakest full loop of the axis (slosh and flex in the loop; a gain margin "
                      "that no rigid crossing sets is blank) with its weakest mode, and the disk margin of the "
                      "axis's loops together. PASS: every certified upper bound below 1 and every margin at its "
                      "requirement; WAIVED: a failing criterion the slice's design accepts, with its reason on "
                      "the slice's page."),
            link_table(HEADERS, rows, links, classes=classes),
            figure(peaks_versus_time(times, series, f"{case_name}: peak NP sigma and mu upper bounds"),
                   "peaks versus flight time (s); 1 is the limit")]
    return page(f"{case_name}: robustness report", "\n".join(body))
