"""``python -m robustlv.casegen CASE_DIR [--out DIR]``: regenerate a case from its vehicle description."""

import argparse
import sys

from robustlv.casegen.writer import write_case
from robustlv.errors import RobustlvError


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m robustlv.casegen", description=__doc__)
    parser.add_argument("case_dir", help="case folder holding vehicle_description.toml")
    parser.add_argument("--out", default=None, help="write into this folder instead of the case folder")
    args = parser.parse_args(argv)
    try:
        written = write_case(args.case_dir, args.out)
    except RobustlvError as exc:
        print(f"robustlv.casegen: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {len(written)} files")
    return 0


if __name__ == "__main__":
    sys.exit(main())
