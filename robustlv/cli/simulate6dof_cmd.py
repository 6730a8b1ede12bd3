"""``robustlv simulate6dof CASE``: the non-linear 6-DOF flight from lift-off to orbit insertion."""

import json
import pathlib

from robustlv.data import load_case
from robustlv.sim6dof import flight_vehicle, fly, nominal_parameters
from robustlv.sim6dof.dispersions import draw, load_dispersions
from robustlv.sim6dof.plots import write_plots
from robustlv.sim6dof.summary import flight_summary


def add_parser(sub):
    parser = sub.add_parser(
        "simulate6dof", help="6-DOF flight of both stages from the pad to orbit insertion",
        description="Fly the case's vehicle from lift-off to orbit insertion with every non-linear block (ECEF "
                    "6-DOF, J2 gravity, 1976 atmosphere, winds, per-engine thrust, aero tables, actuators, slosh, "
                    "RCS, guidance, FCS scheduled from the designs). Writes history.csv, PNG plots and "
                    "summary.json into --out. With --dispersions, --seed draws one sample of the dispersed "
                    "parameters (a Monte Carlo run is one seed per flight).",
        epilog="Example: robustlv simulate6dof cases/classic_lv --out flight")
    parser.add_argument("case", help="case folder (holding case.toml with [launch_site] and [orbit])")
    parser.add_argument("--until", type=float, default=None, metavar="T", help="stop at flight time T (s)")
    parser.add_argument("--out", default=".", metavar="DIR", help="folder for the outputs (created if missing)")
    parser.add_argument("--dispersions", default=None, metavar="FILE", help="dispersion file (TOML)")
    parser.add_argument("--seed", type=int, default=0, metavar="N", help="seed of the dispersions and gusts")
    parser.set_defaults(run=run)


def run(args):
    case = load_case(args.case)
    parameters = nominal_parameters(case)
    drawn = {}
    if args.dispersions:
        parameters, drawn = draw(load_dispersions(args.dispersions, parameters), parameters, args.seed)
    vehicle = flight_vehicle(case, parameters)
    flight = fly(vehicle, until_s=args.until, seed=args.seed)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    flight.history.write_csv(out / "history.csv")
    write_plots(flight.history, out, case.name)
    summary = flight_summary(vehicle, flight)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if drawn:
        (out / "dispersed.json").write_text(json.dumps({"seed": args.seed, "values": drawn}, indent=2) + "\n")
    ins, target = summary["insertion"], summary["target"]
    print(f"{case.name}: cut-off at {summary['events'].get('cut_off', flight.history.time_s[-1]):.1f} s, "
          f"{ins['perigee_nmi']:.1f} x {ins['apogee_nmi']:.1f} nmi at {ins['inclination_deg']:.2f} deg"
          + (f" (target {target['perigee_nmi']:.1f} x {target['apogee_nmi']:.1f} nmi at "
             f"{target['inclination_deg']:.2f} deg)" if target else "")
          + f"; max Q-alpha {summary['max_qalpha_psf_deg']:.0f} psf deg, {summary['realtime_factor']:.0f}x real time")
    print(f"wrote {out / 'summary.json'}, {out / 'history.csv'} and plots")
    return 0
