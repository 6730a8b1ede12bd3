"""``robustlv summary CASE``: a table of a case's slices (or JSON with ``--json``)."""

import argparse
import json

from robustlv.casegen.orbit import case_insertion
from robustlv.data import load_case


def add_parser(sub):
    parser = sub.add_parser(
        "summary", help="table of the case's slices",
        description=("Load every dataset of a case, validate it, and print one row per time slice; for a case "
                     "with [launch_site] and [orbit], also the orbit the last stage's trajectory ends on "
                     "(JSON key \"insertion\", with the intended orbit under \"target\")."),
        epilog="Example: robustlv summary cases/classic_lv --json",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="case folder (holding case.toml)")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.set_defaults(run=run)


def slice_row(dataset):
    """The summary numbers of one slice."""
    return {
        "stage": dataset.stage,
        "time_s": dataset.flight.time_s,
        "mach": dataset.flight.mach,
        "velocity_ft_s": dataset.flight.velocity_ft_s,
        "qbar_psf": dataset.flight.qbar_psf,
        "mass_slug": dataset.mass.mass_slug,
        "thrust_lbf": sum(e.thrust_lbf for e in dataset.engines),
        "n_flex_modes": dataset.flex.n_modes,
        "n_uncertain": len(dataset.uncertainty_set.parameters) if dataset.uncertainty_set else 0,
    }


def insertion_object(case):
    """The ``insertion`` object: the orbit at the end of the last trajectory table, its ``target``; or None."""
    orbits = case_insertion(case)
    if orbits is None:
        return None
    insertion, target = orbits
    return {**insertion.as_dict(), "target": target.as_dict()}


def format_insertion(insertion):
    """One line per orbit of an ``insertion`` object."""
    def line(what, o):
        return (f"{what:<10}{o['altitude_ft']:>11.0f} ft {o['inertial_velocity_ft_s']:>9.1f} ft/s "
                f"gamma {o['flight_path_deg']:>7.3f} deg  perigee {o['perigee_nmi']:>7.2f} nmi  "
                f"apogee {o['apogee_nmi']:>7.2f} nmi  inclination {o['inclination_deg']:.2f} deg")
    return "\n".join([line("insertion", insertion), line("target", insertion["target"])])


def format_table(case_name, rows):
    """Fixed-width text table of ``{slice: row}``, the slice column as wide as the longest name."""
    header = ("slice", "stage", "time s", "Mach", "V ft/s", "Qbar psf", "mass slug", "thrust lbf",
              "flex", "uncert")
    width = max([6] + [len(name) for name in rows]) + 1
    lines = [f"case {case_name}: {len(rows)} slices",
             f"{header[0]:<{width}}" + "{:>6}{:>8}{:>7}{:>9}{:>10}{:>11}{:>12}{:>6}{:>8}".format(*header[1:])]
    for name, r in rows.items():
        lines.append(f"{name:<{width}}{r['stage']:>6}{r['time_s']:>8.1f}{r['mach']:>7.2f}{r['velocity_ft_s']:>9.1f}"
                     f"{r['qbar_psf']:>10.1f}{r['mass_slug']:>11.1f}{r['thrust_lbf']:>12.0f}"
                     f"{r['n_flex_modes']:>6}{r['n_uncertain']:>8}")
    return "\n".join(lines)


def run(args):
    case = load_case(args.case)
    rows = {name: slice_row(case.slice(name)) for name in case.slice_names}
    insertion = insertion_object(case)
    if args.json:
        out = {"case": case.name, "slices": rows}
        if insertion is not None:
            out["insertion"] = insertion
        print(json.dumps(out, indent=2))
    else:
        print(format_table(case.name, rows))
        if insertion is not None:
            print(format_insertion(insertion))
    return 0
