"""``robustlv casegen CASE [--out DIR]``: regenerate a bundled case from its vehicle description.

Rewrites every generated file of the case (slices, stage tables, modal files,
flex sets) from ``CASE/vehicle_description.toml``; the uncertainty sets and
control designs are never touched.
"""

import argparse

from robustlv.casegen.writer import write_case


def add_parser(sub):
    parser = sub.add_parser("casegen", help="regenerate a case from its vehicle_description.toml",
                            description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
                            epilog="Example:\n  robustlv casegen cases/classic_lv")
    parser.add_argument("case", help="case folder holding vehicle_description.toml")
    parser.add_argument("--out", default=None, help="write into this folder instead of the case folder")
    parser.set_defaults(run=run)


def run(args):
    written = write_case(args.case, args.out)
    print(f"wrote {len(written)} files")
    return 0
