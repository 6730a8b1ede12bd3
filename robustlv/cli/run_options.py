"""Options of the commands that run slices as tasks: where they run (``--scheduler``, ``--workers``) and the
result cache (``--cache``, ``--no-cache``)."""

import argparse
import pathlib

from robustlv.data.case import CASE_FILE
from robustlv.errors import RobustlvError
from robustlv.runner import ResultCache, default_cache_folder


def add_run_options(parser):
    """Add ``--scheduler ADDRESS``, ``--workers N`` (alias ``--jobs N``), ``--cache DIR`` and ``--no-cache``."""
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help="run on the workers of the running Dask scheduler at ADDRESS (tcp://host:8786); "
                             "default: a local cluster of this machine")
    parser.add_argument("--workers", "--jobs", dest="workers", type=worker_count, default=None, metavar="N",
                        help="worker processes of the local cluster (default: the CPU count; 1 runs in this "
                             "process); --jobs N is the same option")
    cache = parser.add_mutually_exclusive_group()
    cache.add_argument("--cache", metavar="DIR", default=None,
                       help="folder of the result cache (default: CASE/.robustlv-cache)")
    cache.add_argument("--no-cache", action="store_true", help="compute everything; read and store nothing")


def worker_count(text):
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 1, found {text!r}")
    return int(text)


def run_options(args):
    """``scheduler``, ``workers`` and ``cache`` keywords for :func:`robustlv.report.run.run_slices` from the
    parsed options (``args.case`` is the case folder or its ``case.toml``)."""
    if args.scheduler is not None and args.workers is not None:
        raise RobustlvError(f"--workers {args.workers} with --scheduler {args.scheduler}: found both; expected "
                            "one of them (--workers sizes the local cluster, a scheduler brings its own workers).")
    case = pathlib.Path(args.case)
    cache = None if args.no_cache else ResultCache(
        args.cache if args.cache is not None else default_cache_folder(case.parent if case.name == CASE_FILE else case))
    return {"scheduler": args.scheduler, "workers": args.workers, "cache": cache}
