"""``robustlv new CASE_DIR --from DESCRIPTION.toml``: scaffold a case from a vehicle description.

Writes into CASE_DIR (new or empty; an existing case is never overwritten)
the description as ``vehicle_description.toml``, every generated dataset
(``case.toml``, stage base files and tables, slices, modal files, flex sets)
and, once, the hand-owned data: initial uncertainty sets and LQR designs
(weights, gains and FCS settings). The README's "Vehicle description" section
lists the description's fields, their units and meaning.
"""

import argparse

from robustlv.casegen.scaffold import new_case


def add_parser(sub):
    parser = sub.add_parser("new", help="scaffold a case from a vehicle description (DESCRIPTION.toml)",
                            description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                            epilog="Example:\n"
                                   "  robustlv new my_vehicle --from cases/solid_lv/vehicle_description.toml\n"
                                   "  robustlv report my_vehicle --out my_vehicle_report")
    parser.add_argument("case", metavar="CASE_DIR", help="folder to create the case in (new or empty)")
    parser.add_argument("--from", dest="description", required=True, metavar="DESCRIPTION.toml",
                        help="the vehicle description")
    parser.set_defaults(run=run)


def run(args):
    written = new_case(args.case, args.description)
    print(f"wrote {len(written)} files into {args.case}")
    return 0
