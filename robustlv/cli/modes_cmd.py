"""``robustlv modes list|strength|select``: finite-element modes, their strengths, and a slice's selected set.

``select`` prints the strength table, the selection and the diff it would
write; with ``--write`` it writes the flex-mode set and points the slice's
``[flex] modes_file`` / ``n_modes`` at it (validated by loading the whole case
first, comments kept, written atomically).
"""

import argparse
import pathlib
import sys

from robustlv.data import load_case
from robustlv.errors import RobustlvError
from robustlv.io import DEFAULT_DAMPING, is_nastran_output, read_nastran_modes
from robustlv.modes import (
    above_threshold,
    by_number,
    check_nodes,
    default_target,
    flex_mode_set,
    load_selection_map,
    mode_strength,
    read_modal_data,
    scale_modes,
    strength_chart,
    strongest,
    vehicle_locations,
    with_locations,
    write_selection,
)

EXAMPLES = """Examples:
  robustlv modes list --mod Stage2_100.mod --nod Stage2_100.nod
  robustlv modes list --mod stage2_sol103.f06 --nod stage2_grids.nod --damping 0.005
  robustlv modes strength --mod Stage2_100.mod --nod Stage2_100.nod --map stage2_map.toml --chart strength.png
  robustlv modes select cases/classic_lv T180 --mod M.mod --nod M.nod --map stage2_map.toml --threshold 0.01
  robustlv modes select cases/classic_lv T180 --mod M.mod --nod M.nod --map stage2_map.toml --modes 1,2,5 --write

--mod also takes the outputs of a Nastran SOL 103 run (.f06, .pch punch, .op2):
the node map's node IDs are then grid IDs, rigid-body modes are left out, the
eigenvectors are mass-normalised and every mode gets the --damping ratio.

The map file (TOML) gives the excitation and sensing points used to compare
mode strengths and the node of each vehicle location; see robustlv.modes.selection_map.
"""


def _modal_arguments(parser, with_map):
    parser.add_argument("--mod", required=True, type=pathlib.Path,
                        help="modal data: a .mod file, or a Nastran SOL 103 .f06, .pch or .op2 file")
    parser.add_argument("--nod", required=True, type=pathlib.Path,
                        help="node map file (.nod); for a Nastran output its node IDs are grid IDs")
    parser.add_argument("--damping", type=float, metavar="ZETA",
                        help=f"damping ratio of every mode of a Nastran output (SOL 103 computes none; default "
                             f"{DEFAULT_DAMPING:g}, the reference's); a .mod file carries its own")
    if with_map:
        parser.add_argument("--map", required=True, type=pathlib.Path,
                            help="selection map (TOML): excitation, sensing, locations, scaling")
        parser.add_argument("--chart", type=pathlib.Path, help="write a bar chart of the strengths (PNG)")


def add_parser(sub):
    parser = sub.add_parser("modes", help="flex-mode strengths and selection from modal data",
                            description=__doc__, epilog=EXAMPLES,
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    actions = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    listing = actions.add_parser("list", help="nodes and modes of a .mod/.nod pair")
    _modal_arguments(listing, with_map=False)
    strength = actions.add_parser("strength", help="table of mode strengths")
    _modal_arguments(strength, with_map=True)
    select = actions.add_parser("select", help="select modes for a slice and (with --write) save them",
                                epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    select.add_argument("case", help="case folder")
    select.add_argument("slice", help="slice name, e.g. T180")
    _modal_arguments(select, with_map=True)
    rule = select.add_mutually_exclusive_group(required=True)
    rule.add_argument("--strongest", type=int, metavar="N", help="keep the N strongest modes")
    rule.add_argument("--threshold", type=float, metavar="X",
                      help="keep the modes at least X times as strong as the strongest (0 < X <= 1)")
    rule.add_argument("--modes", metavar="LIST", help="keep these mode numbers, e.g. 1,2,5")
    select.add_argument("--at", action="append", default=[], metavar="NAME=NODE",
                        help="node of a vehicle location, overriding the map (repeatable)")
    select.add_argument("--title", default="", help="title of the flex-mode set")
    select.add_argument("--out", type=pathlib.Path, metavar="DIR",
                        help="folder of the set file (default: that of the slice's current set, else CASE/modes)")
    select.add_argument("--write", action="store_true", help="write the set and edit the slice (else: dry run)")
    parser.set_defaults(run=run)


def _int_list(text, what):
    try:
        return [int(item) for item in text.split(",") if item.strip()]
    except ValueError:
        raise RobustlvError(f'{what} "{text}": expected integers separated by commas, e.g. 1,2,5') from None


def _assignments(items):
    out = {}
    for item in items:
        name, _, node = item.partition("=")
        if not name.strip() or not node.strip().isdigit():
            raise RobustlvError(f'--at "{item}": expected NAME=NODE with a node number, e.g. imu=2')
        out[name.strip()] = int(node)
    return out


def _strength_table(modal, strengths, selected=()):
    top = max(strengths)
    lines = ["mode  freq rad/s  damping  gen mass slug      strength   relative" + ("  kept" if selected else "")]
    for mode, value in zip(modal.modes, strengths):
        mark = ("     *" if mode.number in selected else "") if selected else ""
        lines.append(f"{mode.number:>4}  {mode.frequency_rad_s:>10.3f}  {mode.damping:>7.4f}  "
                     f"{mode.generalized_mass:>13.5g}  {value:>12.4e}  {value / top:>9.3e}{mark}")
    return "\n".join(lines)


def _describe_points(points):
    return ", ".join(f"node {p.node} {p.direction} {p.kind}" for p in points)


def _read_modal(args):
    """The modal data of ``--mod``/``--nod`` and a line saying how a Nastran output was read (else empty)."""
    if not is_nastran_output(args.mod):
        if args.damping is not None:
            raise RobustlvError(f"--damping {args.damping:g}: found a .mod file ({args.mod}), which gives every "
                                "mode's damping itself; expected --damping only with a Nastran .f06, .pch or .op2")
        return read_modal_data(args.mod, args.nod), ""
    damping = DEFAULT_DAMPING if args.damping is None else args.damping
    read = read_nastran_modes(args.mod, args.nod, damping=damping)
    rigid = ", ".join(str(n) for n in read.rigid_body_modes) or "none"
    return read.modal, (f"Nastran SOL 103 output: eigenvectors mass-normalised (generalized mass 1 lbf-s^2/in), "
                        f"damping {damping:g} given to every mode, rigid-body modes left out: {rigid}")


def run(args):
    modal, how = _read_modal(args)
    if how:
        print(how)
    if args.action == "list":
        print(f"{args.mod}: {len(modal.modes)} modes at {len(modal.nodes)} nodes (finite-element units)")
        for node in modal.nodes:
            print(f"  node {node.number:>3}  ID {node.node_id:>8}  {node.description:<32} at {list(node.location)}")
        for mode in modal.modes:
            print(f"  mode {mode.number:>3}  {mode.frequency_rad_s:>10.3f} rad/s  damping {mode.damping:.4f}  "
                  f"generalized mass {mode.generalized_mass:.5g}")
        return 0
    selection_map = load_selection_map(args.map)
    if args.action == "select":
        selection_map = with_locations(selection_map, _assignments(args.at))
    check_nodes(selection_map, modal, args.map)
    modal = scale_modes(modal, selection_map.scaling)
    strengths = mode_strength(modal, selection_map.excitation, selection_map.sensing, selection_map.measure)
    numbers = modal.mode_numbers
    if args.action == "strength":
        print(_strength_table(modal, strengths))
        if args.chart:
            print(f"chart: {strength_chart(numbers, strengths, (), args.chart, modal.title)}")
        return 0
    if args.strongest is not None:
        chosen, rule = strongest(numbers, strengths, args.strongest), f"the {args.strongest} strongest"
    elif args.threshold is not None:
        chosen = above_threshold(numbers, strengths, args.threshold)
        rule = f"strength at least {args.threshold:g} times the strongest"
    else:
        chosen, rule = by_number(numbers, strengths, _int_list(args.modes, "--modes")), f"modes {args.modes}"
    case = load_case(args.case)
    dataset = case.slice(args.slice)
    locations = vehicle_locations(selection_map, dataset, args.map)
    scaling = selection_map.scaling
    notes = (f"{len(chosen)} of {len(numbers)} modes of {args.mod.name} (nodes {args.nod.name}) selected by "
             f"robustlv modes select, rule: {rule}; strongest first. Strength = peak gain of each mode from "
             f"{_describe_points(selection_map.excitation)} to {_describe_points(selection_map.sensing)} "
             f"({selection_map.measure} sensing). Scaled: generalized mass x{scaling.generalized_mass_factor:g}, "
             f"slopes x{scaling.slope_factor:g}, shapes x{scaling.shape_factor:g}, axis signs "
             f"{list(scaling.axis_signs)}. Locations: "
             + ", ".join(f"{name} node {node}" for name, node in locations.items()) + "."
             + (f" {how}." if how else ""))
    title = args.title or f"{dataset.name}: {len(chosen)} of {len(numbers)} modes of {args.mod.name}"
    mode_set = flex_mode_set(modal, chosen, locations, title=title, notes=notes)
    print(_strength_table(modal, strengths, chosen))
    print(f"kept {len(chosen)} of {len(numbers)} modes ({rule}): {', '.join(str(n) for n in chosen)}")
    if args.chart:
        print(f"chart: {strength_chart(numbers, strengths, chosen, args.chart, title, args.threshold)}")
    target = default_target(case, dataset.name, args.out)
    diff = write_selection(case, dataset.name, mode_set, target, dry_run=not args.write)
    sys.stdout.write(diff)
    print(f"written {target} and {case.slice_files[dataset.name]}" if args.write
          else "dry run: nothing written (add --write)", file=sys.stderr)
    return 0
