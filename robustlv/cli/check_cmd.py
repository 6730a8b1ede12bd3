"""``robustlv check CASE``: a CI gate per slice, axis and criterion on certified mu bounds and loop margins.

Criteria: ``np``, ``rs``, ``rp`` (mu peaks below the limit; a pass is proven
by a certified upper bound, a fail by an attained lower bound), ``margins``
(the classical margins of each full loop with slosh and flex: rigid gain and
phase margins, each mode's attenuation or phase margin, no Nichols
exclusion-zone entry) and ``disk`` (disk margins of each loop and of the
loops together), against the requirements of the slice's design file.
Exit 0 when every check passes or is waived by the slice's design (its
reason is printed; --strict ignores waivers), 1 when any fails, 2 on bad
input.
"""

import argparse

from robustlv.cli.report_cmd import add_common_options, cached_note, positive_float, slice_list
from robustlv.cli.run_options import run_options
from robustlv.data import load_case, write_atomic
from robustlv.data.design import AXES, CRITERIA
from robustlv.errors import RobustlvError
from robustlv.report.run import slice_runs
from robustlv.report.verdict import WAIVED, gate, junit_xml, unanalysed_checks
from robustlv.report.write import select_slices


def add_parser(sub):
    parser = sub.add_parser("check", help="fail (exit 1) when an axis loses robust performance",
                            description=__doc__,
                            epilog="Examples:\n  robustlv check cases/classic_lv\n"
                                   "  robustlv check cases/classic_lv --slices T80 --criteria rs,rp "
                                   "--scale-uncertainty 2 --junit mu.xml",
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="case folder")
    parser.add_argument("--slices", type=slice_list, default=None, help="comma-separated slice names (default all)")
    parser.add_argument("--axes", type=choice_list(AXES), default=list(AXES), help="pitch,lateral (default both)")
    parser.add_argument("--criteria", type=choice_list(CRITERIA), default=list(CRITERIA),
                        help=f"{','.join(CRITERIA)} (default all)")
    parser.add_argument("--max", type=positive_float, default=1.0, dest="limit",
                        help="limit on the mu peaks np, rs, rp (default 1)")
    parser.add_argument("--scale-uncertainty", type=positive_float, default=1.0, metavar="K",
                        help="multiply every variation of the uncertainty sets by K")
    parser.add_argument("--junit", metavar="FILE", help="also write JUnit XML to FILE")
    parser.add_argument("--strict", action="store_true",
                        help="ignore the designs' waivers: every check must pass on its bounds")
    add_common_options(parser)
    parser.set_defaults(run=run)


def choice_list(allowed):
    def parse(text):
        names = [n.strip() for n in text.split(",") if n.strip()]
        wrong = [n for n in names if n not in allowed]
        if wrong or not names:
            raise argparse.ArgumentTypeError(f"expected names among {','.join(allowed)}, found {text!r}")
        return names
    return parse


def run(args):
    case = load_case(args.case)
    names = select_slices(case, args.slices)
    checks, lines = [], []
    runs = slice_runs(case, names, scale_uncertainty=args.scale_uncertainty, with_pages=False, points=args.points,
                      axes=tuple(a for a in AXES if a in args.axes), **run_options(args))
    for result in (run.value for run in runs):
        if result.error:
            lines.append(f"{result.name:<6} not analysed: {result.error}  FAIL")
        judged = gate(unanalysed_checks(result.name) if result.error else result.checks, axes=args.axes,
                      criteria=args.criteria, limit=args.limit, strict=args.strict)
        checks += judged
        if not result.error:
            lines += [c.line() for c in judged]
    print("\n".join(lines))
    failed = [c for c in checks if not c.passed]
    if args.junit:
        try:
            write_atomic(args.junit, junit_xml(case.name, checks))
        except OSError as exc:
            raise RobustlvError(f"{args.junit}: found a file that cannot be written ({exc.strerror}); "
                                "expected a writable path for --junit.") from None
    axes = sorted({f"{c.slice} {c.axis}" for c in failed})
    waived = sum(c.status == WAIVED for c in checks)
    print(f"{len(checks) - len(failed) - waived} passed, {waived} waived, {len(failed)} failed"
          + (f" ({', '.join(axes)})" if axes else "")
          + cached_note([run.label for run in runs if run.from_cache]))
    return 1 if failed else 0
