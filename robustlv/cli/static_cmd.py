"""``robustlv static CASE --stage N``: trim and static performance along the trajectory, with plots."""

import argparse
import math

from robustlv.data import load_case
from robustlv.errors import RobustlvError
from robustlv.static import Dispersions, load_trim, stage_data, write_static_analysis
from robustlv.static.condition import DEFAULT_THROTTLE_ROOM


def add_parser(sub):
    parser = sub.add_parser(
        "static", help="trim and static performance along the trajectory",
        description="Trim the engines along a stage's trajectory, compute time to double, Q-alpha loading, "
                    "control authority and maximum accelerations under worst-case dispersions, and draw the "
                    "controllability vector diagrams at one time. Writes CSV/JSON tables and PNG plots.",
        epilog="Example: robustlv static cases/classic_lv --stage 1 --out static1 --time 80",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="case folder (holding case.toml)")
    parser.add_argument("--stage", type=int, choices=(1, 2), required=True, help="stage to analyse")
    parser.add_argument("--out", help="output folder (default static_stage<N>)")
    parser.add_argument("--time", type=float, help="flight time of the vector diagrams, s (default: max-Q)")
    parser.add_argument("--trim-init", help="a trim_stage<N>.json of an earlier run to start the trim from")
    parser.add_argument("--alpha-max", type=float, default=4.0, help="alpha dispersion, deg (default 4)")
    parser.add_argument("--beta-max", type=float, default=4.0, help="beta dispersion, deg (default 4)")
    parser.add_argument("--throttle-room", type=float, default=DEFAULT_THROTTLE_ROOM,
                        help="throttle range +-fraction for the trim, for engines whose data give none "
                             f"(default {DEFAULT_THROTTLE_ROOM:g})")
    parser.add_argument("--gust", type=float, default=30.0, help="wind-gust speed, ft/s (default 30)")
    parser.set_defaults(run=run)


def _summary(result):
    perf, trim = result.performance, result.trim
    t_q, _ = perf.worst("qbar_psf")
    t_t2, t2_inverse = perf.worst("t2_inverse_pitch_per_s")
    t_qa, q_alpha = perf.worst("q_alpha_psf_deg")
    t_auth, auth = perf.worst("authority_pitch_plus")
    t2 = 1.0 / t2_inverse if t2_inverse > 0 else math.inf
    lines = [f"stage {perf.stage}: {len(perf['time_s'])} trajectory times, max-Q at {t_q:g} s",
             f"trimmed at {int(trim.trimmed.sum())} of {len(trim.trimmed)} times",
             f"min T2 (pitch) {t2:.3g} s at {t_t2:g} s (T2 inverse {t2_inverse:.3g} 1/s)",
             f"max Q-alpha {q_alpha:.4g} psf-deg at {t_qa:g} s (Qbar x (|alpha0| + "
             f"{perf.dispersions.alpha_max_deg:g} deg))",
             f"max pitch authority needed for +{perf.dispersions.alpha_max_deg:g} deg alpha: {100 * auth:.3g} % "
             f"at {t_auth:g} s",
             f"{len(result.files)} files written to {result.files[0].parent}"]
    return "\n".join(lines)


def run(args):
    case = load_case(args.case)
    data = stage_data(case, args.stage, throttle_room=args.throttle_room)
    traj = data.trajectory
    if args.time is not None and not traj.time_s[0] <= args.time <= traj.time_s[-1]:
        raise RobustlvError(f"--time {args.time:g} s is outside the stage-{args.stage} trajectory; expected a "
                            f"time from {traj.time_s[0]:g} to {traj.time_s[-1]:g} s.")
    initial = load_trim(args.trim_init) if args.trim_init else None
    if initial is not None and initial.stage != args.stage:
        raise RobustlvError(f"{args.trim_init}: found a stage-{initial.stage} trim; expected a trim of stage "
                            f"{args.stage} to start the stage-{args.stage} trim from.")
    dispersions = Dispersions(alpha_max_deg=args.alpha_max, beta_max_deg=args.beta_max, gust_ft_s=args.gust)
    result = write_static_analysis(data, args.out or f"static_stage{args.stage}", time_s=args.time,
                                   dispersions=dispersions, initial_trim=initial)
    print(_summary(result))
    return 0
