"""Running the slices of a case in parallel processes, with a progress bar on a terminal."""

import concurrent.futures
import dataclasses
import os
import sys

from robustlv.data import load_case
from robustlv.report.evaluate import REPORT_POINTS, evaluate_slice
from robustlv.report.slice_page import slice_page
from robustlv.report.summary import slice_summary
from robustlv.report.verdict import axis_verdict, robust


@dataclasses.dataclass(frozen=True, kw_only=True)
class SliceResult:
    """What a worker hands back for one slice: its checks (made once, by the evaluation), its ``summary.json``
    entry, its page, and why it could not be analysed (None when it was)."""

    name: str
    checks: tuple
    summary: dict
    html: str | None
    error: str | None

    def verdict(self, axis):
        """PASS, WAIVED or FAIL of one axis (FAIL when the slice was not analysed)."""
        checks = [c for c in self.checks if c.axis == axis]
        return axis_verdict(checks) if self.error is None and checks else "FAIL"

    @property
    def robust(self):
        """Analysed, and every check passes on its figures (waivers aside)."""
        return self.error is None and robust(self.checks)


def slice_job(case_root, name, scale_uncertainty, with_page, points):
    """Evaluate one slice in a worker: its :class:`SliceResult`."""
    case = load_case(case_root)
    outcome = evaluate_slice(case.slice(name), scale_uncertainty=scale_uncertainty, plots=with_page, points=points)
    return SliceResult(name=name, checks=outcome.checks, summary=slice_summary(outcome), error=outcome.error,
                       html=slice_page(outcome, case.name) if with_page else None)


class Progress:
    """``[#####.....] 5/13 slices`` on stderr when it is a terminal; silent otherwise."""

    def __init__(self, total, stream=None):
        self.total, self.done = total, 0
        self.stream = sys.stderr if stream is None else stream
        self.active = self.stream.isatty()

    def step(self, label):
        self.done += 1
        if self.active:
            filled = int(30 * self.done / self.total)
            self.stream.write(f"\r[{'#' * filled}{'.' * (30 - filled)}] {self.done}/{self.total} slices ({label})   ")
            if self.done == self.total:
                self.stream.write("\n")
            self.stream.flush()


def longest_first(case, names):
    """``names`` of ``case`` with the slices of most uncertain parameters first: the longest jobs start first, so
    the workers finish together (each parameter adds wires, so mu work grows with their number)."""

    def parameters(name):
        uncertainty = case.slice(name).uncertainty_set
        return 0 if uncertainty is None else len(uncertainty.parameters)

    return sorted(names, key=parameters, reverse=True)


def run_slices(case, names, *, scale_uncertainty=1.0, with_pages=True, workers=None, points=REPORT_POINTS):
    """Evaluate ``names`` of the loaded ``case`` in parallel on ``points`` frequencies (each worker loads it
    again from ``case.root``); results in the order of ``names``."""
    case_root = case.root
    workers = min(len(names), workers or os.cpu_count() or 1)
    progress = Progress(len(names))
    results = {}
    if workers <= 1:
        for name in names:
            results[name] = slice_job(case_root, name, scale_uncertainty, with_pages, points)
            progress.step(name)
    else:
        with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(slice_job, case_root, name, scale_uncertainty, with_pages, points): name
                       for name in longest_first(case, names)}
            for future in concurrent.futures.as_completed(futures):
                results[futures[future]] = future.result()
                progress.step(futures[future])
    return [results[name] for name in names]
