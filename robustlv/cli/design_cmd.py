"""``robustlv design CASE SLICE [--weight q.alpha=3 ...] [--write]``: try LQR weights, see before and after.

Shows, for the weights in the design file and for the changed ones: the gains,
the closed-loop poles and margins of the rigid design loop, and the robust
stability and robust performance peaks per axis. The design file is rewritten
(comments kept, atomically) only with ``--write``.
"""

import argparse
import dataclasses
import sys

import numpy as np

from robustlv.analysis import analyse_slice
from robustlv.cli.run_options import add_run_options, run_options
from robustlv.control.iteration import iterate_weights
from robustlv.control.lqr import design_file, write_design
from robustlv.data import load_case
from robustlv.errors import RobustlvError
from robustlv.runner import Task, content_key, run_tasks

AXES = ("pitch", "lateral")


def add_parser(sub):
    parser = sub.add_parser("design", help="recompute LQR gains from changed weights, before/after",
                            description=__doc__,
                            epilog="Examples:\n  robustlv design cases/classic_lv T80 --weight q.alpha=3\n"
                                   "  robustlv design cases/classic_lv T80 --weight q.alpha=3 --weight r.pitch=0.5 "
                                   "--write",
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="case folder")
    parser.add_argument("slice", help="slice name, e.g. T80")
    parser.add_argument("--weight", action="append", default=[], metavar="q.STATE=W|r.INPUT=W",
                        help="a Q weight on a design state or an R weight on a demand (repeatable)")
    parser.add_argument("--no-mu", action="store_true", help="skip the robust stability/performance peaks")
    parser.add_argument("--write", action="store_true", help="write the new weights and gains to the design file")
    add_run_options(parser)
    parser.set_defaults(run=run)


def parse_weights(items, design):
    """``q.alpha=3`` strings to ``{axis: {name: value}}``, checked against the design's states and inputs."""
    out = {axis: {} for axis in AXES}
    for item in items:
        key, sep, text = item.partition("=")
        kind, dot, name = key.strip().partition(".")
        if not sep or not dot or kind not in ("q", "r"):
            raise RobustlvError(f'--weight "{item}": expected q.STATE=VALUE or r.INPUT=VALUE, e.g. q.alpha=3')
        try:
            value = float(text)
        except ValueError:
            raise RobustlvError(f'--weight "{item}": found the value {text!r}; expected a number') from None
        names = {axis: getattr(design, axis).states if kind == "q" else getattr(design, axis).inputs for axis in AXES}
        axes = [axis for axis in AXES if name in names[axis]]
        if not axes:
            known = ", ".join(f"{axis}: {', '.join(names[axis])}" for axis in AXES)
            what = "state" if kind == "q" else "input"
            raise RobustlvError(f'--weight "{item}": found no design {what} "{name}"; expected one of {known}')
        if value < 0 or (kind == "r" and value == 0):
            raise RobustlvError(f'--weight "{item}": expected a non-negative Q weight or a positive R weight')
        out[axes[0]][name] = value
    return out


def _format_axis(label, iteration):
    design = iteration.design
    lines = [f"  {label}: Q {design.q_weights}  R {design.r_weights}"]
    for demand, row in zip(design.inputs, design.gains):
        lines.append(f"    K[{demand}] = [{', '.join(f'{g:.4g}' for g in row)}]  ({', '.join(design.states)})")
    poles = sorted(iteration.poles, key=lambda p: (p.real, p.imag))
    lines.append("    poles: " + ", ".join(f"{p.real:.3g}{p.imag:+.3g}j" if abs(p.imag) > 1e-9 else f"{p.real:.3g}"
                                         for p in poles[:8]) + (" ..." if len(poles) > 8 else ""))
    for demand, m in iteration.margins.items():
        lines.append(f"    {demand} loop: gain margin {m.gain_margin_db:.3g} dB, gain reduction "
                     f"{m.gain_reduction_margin_db:.3g} dB, phase margin {m.phase_margin_deg:.3g} deg at "
                     f"{m.crossover_rad_s:.3g} rad/s")
    return lines


def mu_lines(dataset, axis):
    """The robust stability and performance peaks of one axis of ``dataset``, as a line (a task: see
    :func:`robustness_lines`): the certified sweeps and their worst cases, without the region check and the
    sensitivity ranking, which a weight iteration does not show (``robustlv check`` and the report run them)."""
    try:
        result = analyse_slice(dataset, samples=0, region=False, sensitivity=False, axes=(axis,))
    except RobustlvError as exc:
        return f"  {axis}: not analysed ({exc})"
    a = result.axes[axis]
    return (f"  {axis}: RS mu {a.rs_peak.upper:.4g} at {a.rs_peak.frequency_rad_s:.3g} rad/s, "
            f"RP mu {a.rp_peak.upper:.4g} at {a.rp_peak.frequency_rad_s:.3g} rad/s")


def robustness_lines(before, after, args):
    """:func:`mu_lines` of each axis of the ``before`` and ``after`` datasets, run as four tasks (in parallel,
    cached): with ``before`` from the cache, the two axes of ``after`` run side by side."""
    runs = [(label, dataset, axis) for label, dataset in (("before", before), ("after", after)) for axis in AXES]
    tasks = [Task(label=f"{label} {axis}", function=mu_lines, args=(dataset, axis),
                  key=content_key("design.mu_lines", dataset, axis)) for label, dataset, axis in runs]
    lines = {o.label: o.value for o in run_tasks(tasks, unit="designs", **run_options(args))}
    return [text for label in ("before", "after")
            for text in [f"robustness {label}:"] + [lines[f"{label} {axis}"] for axis in AXES]]


def run(args):
    case = load_case(args.case)
    dataset = case.slice(args.slice)
    if dataset.control_design is None:
        raise RobustlvError(f"{dataset.source}: found no control design; expected a key design = \"<file>\"")
    weights = parse_weights(args.weight, dataset.control_design)
    before = {axis: iterate_weights(dataset, axis) for axis in AXES}
    after = {axis: iterate_weights(dataset, axis, **weights[axis]) for axis in AXES}
    new_design = dataclasses.replace(dataset.control_design, **{axis: after[axis].design for axis in AXES})
    changed = dataclasses.replace(dataset, control_design=new_design)
    lines = [f"{dataset.name}: LQR design, before and after"]
    for axis in AXES:
        lines += _format_axis(f"{axis} before", before[axis]) + _format_axis(f"{axis} after", after[axis])
    if not args.no_mu:
        stored = dataclasses.replace(dataset, control_design=dataclasses.replace(
            dataset.control_design, **{axis: before[axis].design for axis in AXES}))
        lines += robustness_lines(stored, changed, args)
    print("\n".join(lines))
    if args.write:
        path = design_file(dataset)
        sys.stdout.write(write_design(path, new_design))
        print(f"written {path}", file=sys.stderr)
    elif any(weights.values()) or not all(np.size(getattr(dataset.control_design, a).gains) for a in AXES):
        print("not written (use --write to store the new weights and gains)", file=sys.stderr)
    return 0
