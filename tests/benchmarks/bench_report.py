"""Wall time of the main job, ``robustlv report`` on all 13 slices of the bundled case, against a peer.

Measures, in one run on this machine:

* ``robustlv report cases/classic_lv`` as a user runs it (the CLI in a
  subprocess, slices in parallel processes, every page and image written);
  target: under 60 s on the 2-core machine;
* the peer: slycot ``ab13md`` upper bounds alone (no lower bound, no peak
  search, no certificate, no pages) on the max-Q slice's four RS and RP
  responses over the same report grid (see bench_analysis.py), one slice
  of the thirteen; ab13md takes seconds per matrix at this size, so it runs
  on every ``STRIDE``-th frequency and its time is scaled to the grid.

Run: ``python tests/benchmarks/bench_report.py`` (prints; asserts nothing).
"""

import os
import pathlib
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from bench_analysis import CASE, peer_time  # noqa: E402

from robustlv.analysis.robustness import frequency_grid  # noqa: E402
from robustlv.data import load_case  # noqa: E402
from robustlv.report.evaluate import REPORT_POINTS  # noqa: E402

TARGET_S = 60.0
STRIDE = 100


def report_time(folder):
    """Wall seconds of the CLI report and its exit code."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "robustlv.cli.main", "report", CASE, "--out", str(folder)],
                          capture_output=True, text=True)
    return time.perf_counter() - start, done.returncode, done.stderr


def main():
    with tempfile.TemporaryDirectory() as folder:
        wall, code, stderr = report_time(pathlib.Path(folder) / "report")
        pages = sorted(p.name for p in (pathlib.Path(folder) / "report").glob("*.html"))
    t80 = load_case(CASE).slice("T80")
    grid = frequency_grid(t80, points=REPORT_POINTS)
    sub, _ = peer_time(t80, grid[::STRIDE])
    peer = sub * (grid.size + 1) / (grid[::STRIDE].size + 1)
    print(f"robustlv report {CASE} (13 slices, {os.cpu_count()} cores): {wall:.1f} s, exit {code}, "
          f"{len(pages)} pages (target {TARGET_S:.0f} s: {'met' if wall < TARGET_S else 'missed'})")
    if code not in (0, 1):
        print(stderr)
    print(f"peer: slycot ab13md upper bounds of T80's RS and RP, both axes, same {REPORT_POINTS + 1} frequencies: "
          f"{peer:.1f} s (measured {sub:.1f} s on every {STRIDE}th frequency)")
    print(f"ratio full report (13 slices) / ab13md (upper bounds of one slice): {wall / peer:.2f}")


if __name__ == "__main__":
    main()
