"""``robustlv report CASE``: the robustness report of a case, as HTML pages and a JSON summary."""

import argparse
import sys

from robustlv.cli.run_options import add_run_options, run_options
from robustlv.data.design import AXES
from robustlv.report.evaluate import REPORT_POINTS
from robustlv.report.verdict import FAIL
from robustlv.report.write import make_report


def add_parser(sub):
    parser = sub.add_parser(
        "report", help="robustness report per time slice (HTML + summary.json)",
        description="Analyse nominal performance, robust stability, robust performance and the loop and disk "
                    "margins per slice and axis, and write DIR/index.html, DIR/<slice>.html and DIR/summary.json.",
        epilog="Example: robustlv report cases/classic_lv --slices T80,T100 --out report",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="case folder (holding case.toml)")
    parser.add_argument("--slices", type=slice_list, default=None, help="comma-separated slice names (default all)")
    parser.add_argument("--out", default="report", help="output folder (default: report)")
    parser.add_argument("--scale-uncertainty", type=positive_float, default=1.0, metavar="K",
                        help="multiply every variation of the uncertainty sets by K")
    add_common_options(parser)
    parser.set_defaults(run=run)


def add_common_options(parser):
    """Options ``report`` and ``check`` share: where the slices run, the result cache and the frequency grid."""
    add_run_options(parser)
    parser.add_argument("--points", type=points_count, default=REPORT_POINTS,
                        help=f"log-spaced frequencies of the mu sweeps (default {REPORT_POINTS}; the peak is "
                             "refined between them)")


def points_count(text):
    if not text.isdigit() or int(text) < 10:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 10, found {text!r}")
    return int(text)


def slice_list(text):
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise argparse.ArgumentTypeError("expected slice names separated by commas, e.g. T80,T100")
    return names


def positive_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, found {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, found {text}")
    return value


def cached_note(names):
    """``; T80, T100 from the cache`` (nothing when no slice came from it)."""
    return f"; {', '.join(names)} from the cache" if names else ""


def run(args):
    written = make_report(args.case, args.out, slices=args.slices, scale_uncertainty=args.scale_uncertainty,
                          points=args.points, **run_options(args))
    results = written.results
    failed = [r.name + ("" if any(r.verdict(axis) == FAIL for axis in AXES) else " (waived)")
              for r in results if not r.robust]
    print(f"wrote {args.out}/index.html ({len(results)} slices; "
          f"{len(failed)} not robust{': ' + ', '.join(failed) if failed else ''}"
          f"{cached_note(written.from_cache)})", file=sys.stderr)
    return 0
