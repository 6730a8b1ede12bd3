"""A Monte Carlo run of a case: the slices' mu certificates, the sample batches on the runner, ``montecarlo.json``
and the figures.

The robust-stability certificates and each axis's parameters come from a report's ``summary.json`` when one
is given (``mu_summary``), else from the slices' analyses, run as the ``check`` command runs them
(``robustlv.report.run.slice_runs`` without pages, on the same scheduler and cache: a slice
``robustlv check`` has analysed is read from the cache); see :mod:`robustlv.montecarlo.certificates`. The
samples then run in batches of
``BATCH_SAMPLES``, one :class:`robustlv.runner.Task` each, keyed by the slice's dataset as loaded, the axis, its
parameters, the seed, the scale factor and the sample numbers; every sample draws from its own generator
(:func:`robustlv.montecarlo.draws.sample_generator`), so the results do not depend on the batches nor on the
workers.

With ``six_dof`` the same draws are flown through the 6-DOF, one flight per sample and slice, one task each
(:mod:`robustlv.montecarlo.flights`; not cached: a flight depends on the whole case, not on one slice).
"""

import dataclasses
import json
import os
from collections.abc import Sequence

from robustlv import __version__
from robustlv.data import load_case, write_atomic
from robustlv.errors import RobustlvError
from robustlv.montecarlo.certificates import SliceCertificates, from_slice_result, from_summary
from robustlv.montecarlo.flights import (
    FLIGHT_MAP,
    flight_parameters,
    flight_seed,
    fly_sample,
    load_flight_map,
    mapped_parameters,
)
from robustlv.montecarlo.plots import histograms, margin_scatter
from robustlv.montecarlo.sample import sample_batch
from robustlv.montecarlo.statistics import certificate_check
from robustlv.montecarlo.summary import axis_entry, flights_entry, run_header
from robustlv.report.evaluate import REPORT_POINTS
from robustlv.report.run import slice_runs
from robustlv.report.write import prepare_folder, select_slices
from robustlv.runner import ResultCache, Task, content_key, run_tasks
from robustlv.sim6dof import nominal_parameters
from robustlv.uncertainty import parameter_ranges

BATCH_SAMPLES = 20
"""Samples per task: about 3 to 8 s of work on a max-Q slice, against a task overhead of milliseconds."""
JSON_FILE = "montecarlo.json"


@dataclasses.dataclass(frozen=True, kw_only=True)
class MonteCarloRun:
    """A run just written: ``montecarlo.json``'s content, the samples of each ``(slice, axis)``, the bugs found
    (one line each) and the tasks read from the cache."""

    summary: dict
    samples: dict
    bugs: tuple
    from_cache: tuple


def sample_tasks(dataset, certificate, samples, seed, scale_uncertainty):
    """The batches of one slice and axis as runner tasks."""
    tasks = []
    for start in range(0, samples, BATCH_SAMPLES):
        stop = min(start + BATCH_SAMPLES, samples)
        args = (dataset, certificate.axis, certificate.parameters, int(seed), float(scale_uncertainty), start, stop)
        tasks.append(Task(label=f"{dataset.name} {certificate.axis} {start}-{stop - 1}", function=sample_batch,
                          args=args, key=content_key("montecarlo.sample_batch", *args)))
    return tasks


def bug_line(slice_name, axis, check):
    """The one line that reports a contradicted certificate."""
    worst = check.contradicting[0]
    named = ", ".join(f"{k} {v:+.4g}" for k, v in worst.deltas.items())
    return (f"BUG: {slice_name} {axis}: {len(check.contradicting)} of {check.inside} samples inside the region "
            f"|delta| <= {check.radius:.4g} that robust-stability mu {check.rs_upper:.4g} certifies are unstable "
            f"(worst: sample {worst.index}, pole real part {worst.max_pole_real:.3g} 1/s at {named})")


def slice_certificates(case, names, *, mu_summary, scale_uncertainty, points, run):
    """The :class:`~robustlv.montecarlo.certificates.SliceCertificates` of ``names`` and the slice analyses'
    :class:`~robustlv.runner.Outcome` records (none when read from ``mu_summary``); ``run`` holds
    :func:`robustlv.runner.run_tasks`'s ``scheduler``, ``workers`` and ``cache``."""
    if mu_summary is not None:
        return from_summary(mu_summary, names, scale_uncertainty), []
    analyses = slice_runs(case, names, scale_uncertainty=scale_uncertainty, with_pages=False, points=points, **run)
    return [SliceCertificates(name=a.value.name, error=a.value.error,
                              axes=() if a.value.error else tuple(from_slice_result(a.value))) for a in analyses], \
        analyses


def run_montecarlo(case_path: str | os.PathLike, out: str | os.PathLike, *, samples: int,
                   slices: Sequence[str] | None = None, seed: int = 0, scale_uncertainty: float = 1.0,
                   scheduler: str | None = None, workers: int | None = None, cache: ResultCache | None = None,
                   points: int = REPORT_POINTS, mu_summary: dict | None = None, six_dof: bool = False,
                   flight_map: str | os.PathLike | None = None, until_s: float | None = None) -> MonteCarloRun:
    """Draw ``samples`` parameter combinations per slice and axis, evaluate them on the rebuilt vehicle and write
    ``out/montecarlo.json`` with ``<slice>_<axis>_histograms.png`` and ``<slice>_<axis>_scatter.png``.

    ``scheduler``, ``workers`` and ``cache`` are :func:`robustlv.runner.run_tasks`'s; ``points`` the frequencies
    of the slices' mu sweeps (the certificates), or ``mu_summary`` a report's ``summary.json`` to read them from.
    ``six_dof`` also flies every sample through the 6-DOF (to ``until_s``, default insertion) with the flight map
    ``flight_map`` (a file; default :data:`robustlv.montecarlo.flights.FLIGHT_MAP`), adding ``"6dof"`` to each
    slice.

    Returns
    -------
    MonteCarloRun
    """
    if samples < 1:
        raise RobustlvError(f"--samples {samples}: found no samples to draw; expected a whole number of at least 1.")
    case = load_case(case_path)
    names = select_slices(case, slices)
    if until_s is not None and not six_dof:
        raise RobustlvError(f"--until {until_s:g}: found a flight time without --6dof; expected --until with "
                            "--6dof only (it stops the 6-DOF flights of the samples).")
    flights_map = None
    if six_dof:
        flights_map = FLIGHT_MAP if flight_map is None else load_flight_map(flight_map, case,
                                                                            [case.slice(n) for n in names])
    out = prepare_folder(out)
    run = {"scheduler": scheduler, "workers": workers, "cache": cache}
    certified, analyses = slice_certificates(case, names, mu_summary=mu_summary,
                                             scale_uncertainty=scale_uncertainty, points=points, run=run)
    plan, tasks, slices_out = {}, [], {}
    for entry in certified:
        slices_out[entry.name] = {"error": entry.error, "axes": {}}
        for certificate in entry.axes:
            batch = sample_tasks(case.slice(entry.name), certificate, samples, seed, scale_uncertainty)
            plan[(entry.name, certificate.axis)] = (certificate, [t.label for t in batch])
            tasks += batch
    outcomes = {o.label: o for o in run_tasks(tasks, unit="sample batches", **run)}
    drawn, bugs = {}, []
    for (name, axis), (certificate, labels) in plan.items():
        dataset = case.slice(name)
        uncertainty = dataset.uncertainty_set.scaled(scale_uncertainty)
        outcome = [s for label in labels for s in outcomes[label].value]
        drawn[(name, axis)] = outcome
        slices_out[name]["axes"][axis] = axis_entry(outcome, parameter_ranges(dataset, uncertainty),
                                                    {s.name: s for s in uncertainty.parameters},
                                                    certificate.rs_upper)
        check = certificate_check(outcome, certificate.rs_upper)
        if check is not None and check.bug:
            bugs.append(bug_line(name, axis, check))
        title = f"{case.name} {name} {axis}"
        (out / f"{name}_{axis}_histograms.png").write_bytes(histograms(outcome, title))
        (out / f"{name}_{axis}_scatter.png").write_bytes(
            margin_scatter(outcome, title, None if check is None else check.radius))
    if flights_map is not None:
        fly_slices(case, certified, drawn, slices_out, flights_map, samples=samples, seed=seed,
                   scale_uncertainty=scale_uncertainty, until_s=until_s, run={**run, "cache": None})
    summary = {**run_header(case.name, __version__, samples, seed, scale_uncertainty), "slices": slices_out}
    write_atomic(out / JSON_FILE, json.dumps(summary, indent=2) + "\n")
    from_cache = tuple(o.label for o in [*analyses, *outcomes.values()] if o.from_cache)
    return MonteCarloRun(summary=summary, samples=drawn, bugs=tuple(bugs), from_cache=from_cache)


def fly_slices(case, certified, drawn, slices_out, flight_map, *, samples, seed, scale_uncertainty, until_s, run):
    """Fly every sample of every slice of ``certified`` through the 6-DOF and add its ``"6dof"`` entry to
    ``slices_out``; ``drawn`` holds the samples by ``(slice, axis)``."""
    nominal, plans, tasks = nominal_parameters(case), [], []
    for entry in certified:
        if not entry.axes:
            continue
        dataset = case.slice(entry.name)
        ranges = {p.name: p for p in parameter_ranges(dataset, dataset.uncertainty_set.scaled(scale_uncertainty))}
        mapped, not_flown = mapped_parameters(dataset, ranges.values(),
                                              {c.axis: set(c.parameters) for c in entry.axes}, flight_map)
        flights = []
        for index in range(samples):
            deltas = {m.name: drawn[(entry.name, m.axis)][index].deltas[m.name] for m in mapped}
            parameters, values = flight_parameters(nominal, mapped, ranges, deltas)
            args = (case, parameters, until_s, flight_seed(seed, entry.name, index))
            tasks.append(Task(label=f"{entry.name} 6dof {index}", function=fly_sample, args=args,
                              key=content_key("montecarlo.fly_sample", case.name, *args[1:])))
            flights.append((index, values, tasks[-1].label))
        plans.append((entry.name, mapped, not_flown, flights))
    outcomes = {o.label: o.value for o in run_tasks(tasks, unit="flights", **run)}
    for name, mapped, not_flown, flights in plans:
        slices_out[name]["6dof"] = flights_entry([(i, v, outcomes[label]) for i, v, label in flights], mapped,
                                                 not_flown, until_s)
