"""Entry point of the ``robustlv`` command.

Exit codes: 0 success, 1 a check failed, 2 bad input or usage. Problems with
the user's input (:class:`robustlv.errors.RobustlvError`) are printed as one
paragraph on stderr, without a traceback.
"""

import os

# Small dense problems (mu, LMIs, Riccati) run many times slower with a multi-threaded BLAS on few cores;
# slices run in parallel processes instead. Set before numpy is first imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import importlib  # noqa: E402
import sys  # noqa: E402

from robustlv import __version__  # noqa: E402
from robustlv.errors import RobustlvError  # noqa: E402
from robustlv.mu.errors import MuError  # noqa: E402

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT = 0, 1, 2

# Subcommand name -> module under robustlv.cli with add_parser(subparsers) and run(args) -> int.
SUBCOMMANDS = ("summary", "report", "check", "design", "uncertainty", "static", "modes", "simulate", "simulate6dof",
               "casegen", "new", "export", "montecarlo")


def build_parser():
    parser = argparse.ArgumentParser(prog="robustlv", description="Launch-vehicle flight-control robustness analysis.",
                     formatter_class=argparse.RawDescriptionHelpFormatter,
                     epilog="Example: robustlv summary cases/classic_lv")
    parser.add_argument("--version", action="version", version=f"robustlv {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        importlib.import_module(f"robustlv.cli.{name}_cmd").add_parser(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_BAD_INPUT
    try:
        return args.run(args)
    except (RobustlvError, MuError) as exc:
        print(f"robustlv {args.command}: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("robustlv: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
