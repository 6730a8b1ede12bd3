"""``python -m robustlv.casegen CASE_DIR [--out DIR]``: regenerate a case from its vehicle description."""

import os

# One BLAS thread, as the robustlv command and the test suite use (set before numpy is first imported): the
# same reductions every time on one machine; across machines the 6-digit rounding of the writer decides the text.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import sys  # noqa: E402

from robustlv.casegen.writer import write_case  # noqa: E402
from robustlv.errors import RobustlvError  # noqa: E402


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
