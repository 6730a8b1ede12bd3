"""The Monte Carlo beside mu on a slice page (``robustlv report --montecarlo DIR/montecarlo.json``).

The report does not run a Monte Carlo: it shows the one a ``robustlv montecarlo`` run wrote
(:mod:`robustlv.montecarlo.summary`), per axis beside the slice's robust-stability mu: the samples, the unstable
ones, the 1, 5 and 50 % margins, the worst sample and whether the certificate the run tried held on the samples
inside its region (a sample there that is unstable is a bug, shown as one).
"""

import json
import math
import pathlib

from robustlv.errors import DatasetError
from robustlv.report.html import esc, fmt, heading, paragraph, table

SHOWN = (("gain_low_db", "low-frequency gain margin (dB)"), ("gain_high_db", "rigid gain margin (dB)"),
         ("phase_deg", "phase margin (deg)"), ("disk_alpha", "disk margin alpha"))


def load_montecarlo(path, scale_uncertainty):
    """The per-slice entries (slice name to entry) of the ``montecarlo.json`` at ``path``; a file that cannot be
    read, is not a Monte Carlo summary or was drawn at another uncertainty scale than the report's is a
    :class:`robustlv.errors.DatasetError`."""
    try:
        data = json.loads(pathlib.Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise DatasetError(path, "", f"a file that cannot be read ({exc.strerror or exc})",
                           "the montecarlo.json a robustlv montecarlo run wrote (--montecarlo FILE)") from None
    except ValueError as exc:
        raise DatasetError(path, "", f"text that is not JSON ({exc})", "the montecarlo.json of robustlv montecarlo") \
            from None
    if not isinstance(data, dict) or not isinstance(data.get("slices"), dict) or "samples" not in data:
        raise DatasetError(path, "slices", "no per-slice Monte Carlo entries",
                           "the montecarlo.json a robustlv montecarlo run wrote")
    scale = data.get("scale_uncertainty")
    if not isinstance(scale, (int, float)) or not math.isclose(scale, scale_uncertainty, rel_tol=1e-9):
        raise DatasetError(path, "scale_uncertainty", repr(scale),
                           f"{scale_uncertainty:g}, the report's --scale-uncertainty (the samples and mu must "
                           "cover the same ranges)")
    return {name: {**entry, "seed": data.get("seed")} for name, entry in data["slices"].items()}


def _row(axis, entry, rs_upper):
    certificate = entry.get("certificate")
    if certificate is None:
        held = "no certificate"
    elif certificate["bug"]:
        held = f"BUG: {certificate['inside_unstable']} of {certificate['inside']} inside unstable"
    else:
        held = f"held on {certificate['inside']} samples inside"
    margins = [" / ".join(fmt(entry["percentiles"][key][p], 3) if entry["percentiles"][key][p] is not None
                          else "none" for p in ("1", "5", "50")) for key, _ in SHOWN]
    return (axis, fmt(rs_upper, 4) if rs_upper is not None else "none",
            fmt(certificate["radius"], 4) if certificate else "none", held, entry["samples"], entry["unstable"],
            *margins)


def montecarlo_section(entry, rs_uppers):
    """HTML of one slice's Monte Carlo ``entry`` (of :func:`load_montecarlo`) beside the report's
    robust-stability mu upper bounds ``rs_uppers`` (axis to bound); empty without an entry."""
    if entry is None:
        return ""
    if entry.get("error"):
        return "\n".join([heading("Monte Carlo dispersions"),
                          paragraph(f"Not sampled: {entry['error']}")])
    rows, classes, worst = [], [], []
    for axis, data in entry["axes"].items():
        rows.append(_row(axis, data, rs_uppers.get(axis)))
        bug = data.get("certificate") and data["certificate"]["bug"]
        classes.append([None, None, None, "fail" if bug else "pass"] + [None] * (len(rows[-1]) - 4))
        w = data["worst"]
        named = ", ".join(f"{name} {fmt(p['delta'], 3)}" for name, p in w["parameters"].items())
        worst.append(f"{axis}: sample {w['index']} ({w['why']}, pole real part {fmt(w['max_pole_real'], 3)} 1/s, "
                     f"disk alpha {fmt(w['disk_alpha'], 3)}) at {named}.")
    headers = ("axis", "rs mu upper (this report)", "certified radius tried", "certificate on the samples",
               "samples", "unstable", *(f"{label}: 1 / 5 / 50 %" for _, label in SHOWN))
    return "\n".join([
        heading("Monte Carlo dispersions beside mu"),
        paragraph(f"robustlv montecarlo (seed {entry.get('seed')}): each axis's parameters drawn inside their "
                  "ranges, the vehicle rebuilt and flown by the nominal FCS for each sample. The margins are those "
                  "of the stable samples met by 99, 95 and 50 % of them; the certificate is the robust-stability "
                  "mu the run tried: every sample with max |delta| inside its radius must be stable."),
        table(headers, rows, classes=classes),
        *(f'<p class="note">Worst sample, {esc(line)}</p>' for line in worst)])
