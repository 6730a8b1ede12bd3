"""``robustlv montecarlo CASE``: Monte Carlo dispersions in the frequency domain, beside mu.

Per slice and axis, --samples N parameter combinations are drawn inside the uncertainty set's ranges (uniform,
or the truncated normal a parameter's ``distribution = "normal"`` and ``sigma`` ask for), the vehicle rebuilt
for each (not the LFT) and flown by the nominal FCS: closed-loop stability, full-loop gain and phase margins and
disk margins. DIR/montecarlo.json holds, per slice and axis, the samples, the unstable ones, the 1, 5 and 50 %
margins, the worst sample's parameters and the mu certificate tried on the samples; DIR/<slice>_<axis>_*.png the
histograms and the margin scatter. With --6dof the same draws are also flown through the 6-DOF simulation
(to insertion, or to --until T), their insertion (perigee, apogee, inclination) and loads (max Q-alpha, max
gimbal) per sample, percentiles and worst flight written under each slice's "6dof". The certificates and
each axis's parameters come from the slices' mu analyses (as robustlv check runs them, cached) or, with
--mu FILE, from a report's summary.json. A sample
inside the region robust-stability mu certifies that is unstable is a bug, reported on stderr (exit 1). Exit 0
otherwise, 2 on bad input.
"""

import argparse
import sys

from robustlv.cli.report_cmd import add_common_options, positive_float, slice_list
from robustlv.cli.run_options import run_options
from robustlv.montecarlo import JSON_FILE, run_montecarlo


def add_parser(sub):
    parser = sub.add_parser("montecarlo", help="Monte Carlo dispersions: stability and margins of sampled vehicles",
                            description=__doc__,
                            epilog="Example: robustlv montecarlo cases/classic_lv --slices T80 --samples 1000 "
                                   "--seed 1 --out montecarlo",
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="case folder (holding case.toml)")
    parser.add_argument("--slices", type=slice_list, default=None, help="comma-separated slice names (default all)")
    parser.add_argument("--samples", type=sample_count, required=True, metavar="N",
                        help="parameter combinations drawn per slice and axis")
    parser.add_argument("--seed", type=seed_number, default=0, metavar="S", help="seed of the draws (default 0)")
    parser.add_argument("--scale-uncertainty", type=positive_float, default=1.0, metavar="K",
                        help="multiply every variation of the uncertainty sets by K")
    parser.add_argument("--out", default="montecarlo", metavar="DIR", help="output folder (default: montecarlo)")
    parser.add_argument("--mu", metavar="SUMMARY", default=None,
                        help="read the mu certificates from a report's summary.json made at the same "
                             "--scale-uncertainty (default: analyse the slices, as robustlv check does, or read "
                             "them from the cache)")
    parser.add_argument("--6dof", dest="six_dof", nargs="?", const=True, default=False, metavar="MAP",
                        help="also fly every sample through the 6-DOF (insertion and loads in montecarlo.json); "
                             "MAP: a flight map file (TOML [[map]] field, flight) instead of the default one "
                             "(normal-force and moment slopes, thrust)")
    parser.add_argument("--until", type=positive_float, default=None, metavar="T",
                        help="with --6dof, stop each flight at flight time T (s) instead of insertion")
    add_common_options(parser)
    parser.set_defaults(run=run)


def sample_count(text):
    """A whole number (``run_montecarlo`` refuses 0 in one paragraph)."""
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"expected a whole number of samples of at least 1, found {text!r}")
    return int(text)


def seed_number(text):
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 0, found {text!r}")
    return int(text)


def cache_note(written):
    """``; 3 slice analyses and 12 sample batches from the cache`` (nothing when none came from it)."""
    slices = sum(" " not in label for label in written.from_cache)
    batches = len(written.from_cache) - slices
    return f"; {slices} slice analyses and {batches} sample batches from the cache" if written.from_cache else ""


def run(args):
    written = run_montecarlo(args.case, args.out, samples=args.samples, slices=args.slices, seed=args.seed,
                             scale_uncertainty=args.scale_uncertainty, points=args.points, mu_summary=args.mu,
                             six_dof=bool(args.six_dof),
                             flight_map=args.six_dof if isinstance(args.six_dof, str) else None,
                             until_s=args.until, **run_options(args))
    for line in written.bugs:
        print(f"robustlv montecarlo: {line}", file=sys.stderr)
    unstable = sum(a["unstable"] for s in written.summary["slices"].values() for a in s["axes"].values())
    print(f"wrote {args.out}/{JSON_FILE} ({len(written.summary['slices'])} slices, {args.samples} samples per "
          f"axis; {unstable} unstable; {len(written.bugs)} contradicted certificates"
          f"{cache_note(written)})", file=sys.stderr)
    return 1 if written.bugs else 0
