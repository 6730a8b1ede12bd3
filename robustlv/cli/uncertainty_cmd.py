"""``robustlv uncertainty list|show|set|add|remove CASE SLICE ...``: edit a slice's uncertainty set safely.

Every edit is validated against the slice before it is written, keeps the
file's comments and layout, and is written atomically; ``--dry-run`` prints
the diff and writes nothing.
"""

import argparse
import sys
import tomllib

from robustlv.data import load_case
from robustlv.data.uncertainty_edit import (
    EDITABLE,
    add_parameter,
    parameter_rows,
    remove_parameter,
    set_fields,
    uncertainty_file,
)
from robustlv.errors import RobustlvError

EXAMPLES = """Examples:
  robustlv uncertainty list cases/classic_lv T80
  robustlv uncertainty show cases/classic_lv T80 cm_alpha
  robustlv uncertainty set cases/classic_lv T80 cm_alpha percent=25 --dry-run
  robustlv uncertainty add cases/classic_lv T80 cz_alpha field=aero.cz_alpha_per_rad percent=10 note="tunnel"
  robustlv uncertainty remove cases/classic_lv T80 cz_alpha
"""


def add_parser(sub):
    parser = sub.add_parser("uncertainty", help="list or edit a slice's uncertainty set",
                            description=__doc__, epilog=EXAMPLES,
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("action", choices=("list", "show", "set", "add", "remove"))
    parser.add_argument("case", help="case folder")
    parser.add_argument("slice", help="slice name, e.g. T80")
    parser.add_argument("name", nargs="?", help="parameter name (show, set, add, remove)")
    parser.add_argument("assignments", nargs="*", metavar="KEY=VALUE",
                        help=f"keys to set (set, add): {', '.join(EDITABLE)}; VALUE is a TOML value or plain "
                             "text; an empty VALUE removes the key")
    parser.add_argument("--dry-run", action="store_true", help="print the diff, write nothing")
    parser.set_defaults(run=run)


def parse_assignments(items):
    """``KEY=VALUE`` strings to a dict; VALUE parsed as TOML (numbers, quoted strings), else kept as text."""
    values = {}
    for item in items:
        if "=" not in item:
            raise RobustlvError(f'"{item}": expected KEY=VALUE, e.g. percent=20')
        key, text = item.split("=", 1)
        if text == "":
            values[key.strip()] = None
            continue
        try:
            values[key.strip()] = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            values[key.strip()] = text
    return values


def _variation(parameter):
    if parameter.percent is not None:
        down = parameter.percent_minus if parameter.percent_minus is not None else parameter.percent
        return f"+{parameter.percent:g}/-{down:g} %"
    down = parameter.absolute_minus if parameter.absolute_minus is not None else parameter.absolute
    return f"+{parameter.absolute:g}/-{down:g}"


def run(args):
    case = load_case(args.case)
    dataset = case.slice(args.slice)
    if args.action == "list":
        rows = parameter_rows(dataset)
        print(f"{dataset.name}: {len(rows)} uncertain parameters ({uncertainty_file(dataset)})")
        for parameter, values in rows:
            nominal = ", ".join(f"{v[1]:.6g}" for v in values)
            print(f"  {parameter.name:<18} {parameter.field:<40} {_variation(parameter):<14} nominal {nominal}")
        return 0
    if not args.name:
        raise RobustlvError(f"robustlv uncertainty {args.action} needs a parameter name")
    if args.action == "show":
        for parameter, values in parameter_rows(dataset):
            if parameter.name == args.name:
                print(f"{parameter.name}: {parameter.field}, variation {_variation(parameter)}")
                for where, nominal, low, high in values:
                    print(f"  {where}: nominal {nominal:.6g}, range [{low:.6g}, {high:.6g}]")
                if parameter.note:
                    print(f"  note: {parameter.note}")
                return 0
        names = [p.name for p, _ in parameter_rows(dataset)]
        raise RobustlvError(f'{uncertainty_file(dataset)}: no parameter "{args.name}"; it has {", ".join(names)}')
    values = parse_assignments(args.assignments)
    if args.action == "add":
        diff = add_parameter(dataset, {"name": args.name, **values}, dry_run=args.dry_run)
    elif args.action == "set":
        if not values:
            raise RobustlvError("robustlv uncertainty set needs at least one KEY=VALUE")
        diff = set_fields(dataset, args.name, values, dry_run=args.dry_run)
    else:
        diff = remove_parameter(dataset, args.name, dry_run=args.dry_run)
    sys.stdout.write(diff)
    print(("dry run: nothing written" if args.dry_run else f"written {uncertainty_file(dataset)}"),
          file=sys.stderr)
    return 0
