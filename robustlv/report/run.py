"""Running the slices of a case as :mod:`robustlv.runner` tasks: cached, in this process or on Dask workers."""

import dataclasses

from robustlv.data.design import AXES
from robustlv.report.evaluate import REPORT_POINTS, evaluate_slice
from robustlv.report.slice_page import slice_page
from robustlv.report.summary import slice_summary
from robustlv.report.verdict import axis_verdict, robust
from robustlv.runner import Task, content_key, run_tasks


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


def slice_job(dataset, case_name, scale_uncertainty, with_page, points, axes, montecarlo=None):
    """Evaluate the ``axes`` of one slice (a task, run by a worker): its :class:`SliceResult`; ``montecarlo`` is the
    slice's entry of a ``montecarlo.json`` to show on its page."""
    outcome = evaluate_slice(dataset, scale_uncertainty=scale_uncertainty, plots=with_page, points=points,
                             axes=axes)
    return SliceResult(name=dataset.name, checks=outcome.checks, summary=slice_summary(outcome),
                       error=outcome.error, html=slice_page(outcome, case_name, montecarlo) if with_page else None)


def longest_first(case, names):
    """``names`` of ``case`` with the slices of most uncertain parameters first: the longest jobs start first, so
    the workers finish together (each parameter adds wires, so mu work grows with their number)."""

    def parameters(name):
        uncertainty = case.slice(name).uncertainty_set
        return 0 if uncertainty is None else len(uncertainty.parameters)

    return sorted(names, key=parameters, reverse=True)


def slice_tasks(case, names, *, scale_uncertainty=1.0, with_pages=True, points=REPORT_POINTS, montecarlo=None,
                axes=AXES):
    """One :class:`~robustlv.runner.Task` per slice of ``names``, longest first, each carrying the slice's
    dataset as loaded (includes, flex modes, uncertainty set and design) and keyed by it and the options
    (``montecarlo``: slice name to its ``montecarlo.json`` entry, shown on its page; ``axes``: the axes
    analysed)."""
    tasks = []
    for name in longest_first(case, names):
        args = (case.slice(name), case.name, float(scale_uncertainty), bool(with_pages), int(points), tuple(axes))
        if montecarlo is not None and with_pages:
            args += (montecarlo.get(name),)
        tasks.append(Task(label=name, function=slice_job, args=args, key=content_key("report.slice_job", *args)))
    return tasks


def slice_runs(case, names, *, scale_uncertainty=1.0, with_pages=True, workers=None, points=REPORT_POINTS,
               scheduler=None, cache=None, montecarlo=None, axes=AXES):
    """:func:`run_slices` with each result's origin: :class:`~robustlv.runner.Outcome` records in the order of
    ``names`` (``from_cache`` says which slices came from the cache); ``montecarlo`` and ``axes`` as
    :func:`slice_tasks`."""
    tasks = slice_tasks(case, names, scale_uncertainty=scale_uncertainty, with_pages=with_pages, points=points,
                        montecarlo=montecarlo, axes=axes)
    outcomes = {o.label: o for o in run_tasks(tasks, scheduler=scheduler, workers=workers, cache=cache)}
    return [outcomes[name] for name in names]


def run_slices(case, names, *, scale_uncertainty=1.0, with_pages=True, workers=None, points=REPORT_POINTS,
               scheduler=None, cache=None):
    """Evaluate ``names`` of the loaded ``case`` on ``points`` frequencies; results
    ``(name, summary, checks, page_html_or_None)`` in the order of ``names``.

    The slices run on the Dask scheduler at ``scheduler``, else on a local cluster of ``workers`` processes
    (default the CPU count; 1: in this process); with a :class:`~robustlv.runner.ResultCache` ``cache``, slices
    whose inputs have not changed are read from it. The results do not depend on where the slices ran.
    """
    return [o.value for o in slice_runs(case, names, scale_uncertainty=scale_uncertainty, with_pages=with_pages,
                                        workers=workers, points=points, scheduler=scheduler, cache=cache)]
