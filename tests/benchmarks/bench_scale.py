"""Scaling of the report and of the Monte Carlo on Dask workers, the driver's serial share, and the cached re-run.

Measures, in one run on this machine, on the bundled case (all slices and the
report grid by default; ``--slices`` and ``--points`` for a shorter run):

* the serial run (``workers=1``: every slice in this process) of the full
  report, pages and images written: the peer of every ratio below;
* the same report on a running Dask cluster of 1 and of 2 single-thread worker
  processes (started beforehand, so the ratio is the runner's, not Python's
  start-up), and on the embedded local cluster a user gets by default (start-up
  included): speed-up against the serial run; all of them must be identical;
* the driver's serial fraction ``s``: the time of a re-run that reads every slice
  from the cache (loading the case, keying, reading results, writing pages: what
  the driver does whatever the number of workers) over the serial run's; from
  it Amdahl's expected speed-up ``1 / (s + (1 - s) / n)`` at 64 workers (and at
  the number of slices, which bounds the workers that can be busy);
* a re-run after editing one slice's uncertainty set, as a fraction of the full
  serial run (target at most 1/8);
* the task overhead per slice: tasks that ship a slice's dataset to a worker and
  return as many bytes as its real result, but analyse nothing, on the 1-worker
  cluster, against the mean analysis time of a slice (target under 2 %).

The Monte Carlo (``robustlv montecarlo``, ``--mc-samples`` per axis, 1,000 by default, on ``--mc-slice``,
the max-Q slice T80 by default) is measured the same way: serial (in-process), on a running cluster of 1 and
2 workers, and the driver's serial fraction from a re-run that reads every sample batch from the cache (loading,
keying, reading, the statistics, the figures and the JSON), with Amdahl at 64 workers. Its mu certificates are
read from a summary of the slice's analysis made once beforehand (``--mc-points`` frequencies, 10 by default:
the certificate's accuracy does not change the samples' cost), so the runs time the samples alone.

Then the cost of one sample on that slice, per axis (:class:`robustlv.montecarlo.sample.SampleEvaluator`: the
rebuild, the closed loop's stability, the full-loop rigid margins and the disk margin from loops closed as LFTs
around channels built once per slice), wall and CPU time (the machine may be shared), against two peers on the
same draws: the straightforward path it replaced (the closed loop's stability by
:meth:`robustlv.analysis.Rebuilder.largest_pole_real`, the rebuilt vehicle assembled and broken by signal names,
:func:`robustlv.analysis.axis_margins`), and python-control on the same perturbed loops: ``feedback`` and
``poles`` for the stability, ``stability_margins`` (of the loop's ``frd`` on the margins' frequencies: the
polynomial form of a loop of this size overflows) and ``disk_margins`` (on the same frequencies) for the margins.
Target: under 20 ms a sample (judged on CPU time).

Run: ``python tests/benchmarks/bench_scale.py [--slices T280,T350] [--points 100] [--part report|montecarlo|sample]
[--mc-samples 1000] [--mc-slice T80]`` (prints; asserts nothing).
"""

import argparse
import json
import logging
import os
import pathlib
import pickle
import shutil
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))

import control  # noqa: E402
import numpy as np  # noqa: E402

from robustlv.analysis import Rebuilder, axis_margins  # noqa: E402
from robustlv.analysis.loop import control_layer_close  # noqa: E402
from robustlv.analysis.margins import MARGIN_GRID  # noqa: E402
from robustlv.data import load_case  # noqa: E402
from robustlv.montecarlo import run_montecarlo  # noqa: E402
from robustlv.montecarlo.sample import SampleEvaluator, flown_by_nominal_fcs  # noqa: E402
from robustlv.report.evaluate import REPORT_POINTS  # noqa: E402
from robustlv.report.run import run_slices, slice_runs  # noqa: E402
from robustlv.report.write import make_report  # noqa: E402
from robustlv.runner import ResultCache, Task, content_key, run_tasks  # noqa: E402
from robustlv.uncertainty import dataset_at  # noqa: E402

CASE = pathlib.Path(__file__).resolve().parents[2] / "cases" / "classic_lv"
TARGET_EDIT_FRACTION, TARGET_OVERHEAD, TARGET_SAMPLE_S = 1 / 8, 0.02, 0.020
PER_SAMPLE_REPEATS = 10


def payload(dataset, size):
    """A task that analyses nothing: it receives ``dataset`` and returns ``size`` bytes."""
    return bytes(size)


def timed(run):
    start = time.perf_counter()
    value = run()
    return time.perf_counter() - start, value


def timed_cpu(run):
    """``((wall, cpu), value)``: the CPU time of this process beside the wall time (the machine may be shared)."""
    start, cpu = time.perf_counter(), time.process_time()
    value = run()
    return (time.perf_counter() - start, time.process_time() - cpu), value


def amdahl(serial_fraction, workers):
    return 1.0 / (serial_fraction + (1.0 - serial_fraction) / workers)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--slices", default=None, help="comma-separated slice names (default all)")
    parser.add_argument("--points", type=int, default=REPORT_POINTS)
    parser.add_argument("--part", choices=("report", "montecarlo", "sample"), default=None,
                        help="one part only (default all; sample: the per-sample cost alone)")
    parser.add_argument("--mc-samples", type=int, default=1000, help="Monte Carlo samples per axis (default 1000)")
    parser.add_argument("--mc-slice", default="T80", help="slice of the Monte Carlo (default T80, max-Q)")
    parser.add_argument("--mc-points", type=int, default=10, help="frequencies of the certificate's mu sweeps")
    args = parser.parse_args()
    if args.part in (None, "report"):
        report_scaling(args)
    if args.part in (None, "montecarlo"):
        montecarlo_scaling(args)
    if args.part in (None, "montecarlo", "sample"):
        sample_cost(args.mc_slice)


def montecarlo_scaling(args):
    """Serial, 1 and 2 running workers, the cached re-run (the driver) and Amdahl, for the Monte Carlo."""
    from distributed import LocalCluster

    case, name, samples = load_case(CASE), args.mc_slice, args.mc_samples
    with tempfile.TemporaryDirectory() as folder:
        folder = pathlib.Path(folder)
        analysis, (result,) = timed(lambda: [r.value for r in slice_runs(case, [name], with_pages=False,
                                                                          points=args.mc_points, workers=1)])
        mu = folder / "summary.json"
        mu.write_text(json.dumps({"slices": {name: result.summary}}))
        print(f"Monte Carlo of {name}, {samples} samples per axis; its mu analysis beforehand ({args.mc_points} "
              f"points, not timed below): {analysis:.1f} s")

        def montecarlo(out, **options):
            return run_montecarlo(CASE, folder / out, samples=samples, slices=[name], seed=1, mu_summary=mu,
                                  **options)

        serial, reference = timed(lambda: montecarlo("serial", workers=1))
        print(f"serial run (in-process): {serial:.1f} s = {1e3 * serial / (2 * samples):.0f} ms a sample and axis")
        runs = [reference]
        for size in (1, 2):
            with LocalCluster(n_workers=size, threads_per_worker=1, dashboard_address=None,
                              silence_logs=logging.CRITICAL) as cluster:
                cache = ResultCache(folder / "cache") if size == 2 else None
                wall, run = timed(lambda: montecarlo(f"dask{size}", scheduler=cluster.scheduler_address, cache=cache))
                runs.append(run)
            print(f"running Dask cluster of {size} worker(s): {wall:.1f} s, speed-up {serial / wall:.2f}")
        same = all(json.dumps(r.summary) == json.dumps(reference.summary) for r in runs)
        print(f"montecarlo.json identical across serial, 1 and 2 workers: {'yes' if same else 'NO'}")
        driver, cached = timed(lambda: montecarlo("cached", cache=ResultCache(folder / "cache")))
        fraction = driver / serial
        batches = len(cached.from_cache)
        print(f"re-run with all {batches} sample batches from the cache (the driver's work): {driver:.2f} s; serial "
              f"fraction s = {fraction:.4f}; Amdahl: {amdahl(fraction, 64):.1f}x at 64 workers, "
              f"{amdahl(fraction, batches):.1f}x at {batches} workers (one per batch)")


def sample_cost(name):
    """One sample's cost per axis on slice ``name``: the Monte Carlo's sample (the fast path), the straightforward
    path it replaced and python-control on the same loops, wall and CPU time of each."""
    dataset = load_case(CASE).slice(name)
    names = [p.name for p in dataset.uncertainty_set.parameters]
    total, total_cpu = 0.0, 0.0
    for axis, demands in (("pitch", ["pitch"]), ("lateral", ["roll", "yaw"])):
        evaluate = SampleEvaluator(dataset, axis, names, 1, 1.0)
        evaluate(0)  # imports and first-call set-up outside the timing
        indices = range(1, PER_SAMPLE_REPEATS + 1)
        (wall, cpu), _ = timed_cpu(lambda: [evaluate(i) for i in indices])
        ours, ours_cpu = wall / PER_SAMPLE_REPEATS, cpu / PER_SAMPLE_REPEATS
        total, total_cpu = total + ours, total_cpu + ours_cpu
        draws = [evaluate.deltas(i) for i in indices]
        rebuild = Rebuilder(dataset, evaluate.parameters,
                            close=control_layer_close(dataset, loops=evaluate.loops))

        def straightforward():
            for d in draws:
                rebuild.largest_pole_real(d)
                p = dataset_at(dataset, evaluate.parameters, d)
                axis_margins(p, axis, loops=flown_by_nominal_fcs(evaluate.loops, p),
                             requirements=evaluate.requirements, rigid=False)

        (old_wall, old_cpu), _ = timed_cpu(straightforward)
        perturbed = [dataset_at(dataset, evaluate.parameters, d) for d in draws]
        loops = [flown_by_nominal_fcs(evaluate.loops, p) for p in perturbed]
        broken = [[lp.broken_loop(d) for d in demands] for lp in loops]

        def peer():
            for b in broken:
                np.max(control.feedback(b[0], 1).poles().real)
                for loop in b:
                    control.stability_margins(control.frd(loop, MARGIN_GRID))  # polynomials overflow at this size
                    control.disk_margins(loop, MARGIN_GRID)

        (peer_wall, peer_cpu), _ = timed_cpu(peer)
        n = PER_SAMPLE_REPEATS
        print(f"{name} {axis} sample ({len(names)} parameters drawn, {n} samples): robustlv {1e3 * ours:.1f} ms wall "
              f"({1e3 * ours_cpu:.1f} ms CPU); the straightforward path (rebuild and close by names, axis_margins) "
              f"{1e3 * old_wall / n:.1f} ms wall ({1e3 * old_cpu / n:.1f} ms CPU), ratio {old_cpu / cpu:.2f} (CPU); "
              f"python-control on the same loops (feedback + poles, frd + stability_margins + disk_margins) "
              f"{1e3 * peer_wall / n:.1f} ms wall ({1e3 * peer_cpu / n:.1f} ms CPU), ratio {peer_cpu / cpu:.2f} (CPU)")
    verdict = "met" if total_cpu / 2 <= TARGET_SAMPLE_S else "missed"
    print(f"mean cost of a sample on {name}: {1e3 * total / 2:.1f} ms wall, {1e3 * total_cpu / 2:.1f} ms CPU an axis "
          f"(target < {1e3 * TARGET_SAMPLE_S:.0f} ms, on CPU time: {verdict})")


def report_scaling(args):
    """The report's scaling, cached re-run and task overhead (see the module text)."""
    from distributed import LocalCluster

    with tempfile.TemporaryDirectory() as folder:
        folder = pathlib.Path(folder)
        case = folder / "case"
        shutil.copytree(CASE, case)
        names = args.slices.split(",") if args.slices else load_case(case).slice_names
        n = len(names)

        def report(out, **options):
            return make_report(case, folder / out, slices=names, points=args.points, **options)

        serial, reference = timed(lambda: report("serial", workers=1))
        print(f"{n} slices, {args.points} points, {os.cpu_count()} cores; serial run (in-process): {serial:.1f} s")
        walls, summaries = {}, [reference]
        for size in (1, 2):
            with LocalCluster(n_workers=size, threads_per_worker=1, dashboard_address=None,
                              silence_logs=logging.CRITICAL) as cluster:
                walls[size], summary = timed(lambda: report(f"dask{size}", scheduler=cluster.scheduler_address))
                summaries.append(summary)
                if size == 1:
                    loaded = load_case(case)
                    results = run_slices(loaded, names[:1], points=args.points, workers=1)
                    size_bytes = len(pickle.dumps(results[0]))
                    tasks = [Task(label=f"probe{i}", function=payload, args=(loaded.slice(names[i % n]), size_bytes),
                                 key=content_key("bench.payload", i)) for i in range(4 * n)]
                    probe, _ = timed(lambda: run_tasks(tasks, scheduler=cluster.scheduler_address))
            print(f"running Dask cluster of {size} worker(s): {walls[size]:.1f} s, speed-up {serial / walls[size]:.2f}")
        cache = ResultCache(folder / "cache")
        embedded, summary = timed(lambda: report("embedded", cache=cache))
        summaries.append(summary)
        print(f"embedded local cluster (default workers, start-up included, filling the cache): {embedded:.1f} s, "
              f"speed-up {serial / embedded:.2f}")
        same = all(s.summary["slices"] == reference.summary["slices"] for s in summaries)
        print(f"summaries identical across serial, 1, 2 and embedded workers: {'yes' if same else 'NO'}")

        driver, cached = timed(lambda: report("cached", cache=cache))
        fraction = driver / serial
        print(f"re-run with every slice from the cache (the driver's work): {driver:.2f} s; serial fraction "
              f"s = {fraction:.4f}; Amdahl: {amdahl(fraction, 64):.1f}x at 64 workers, "
              f"{amdahl(fraction, n):.1f}x at {n} workers (one per slice, the most that can be busy)")
        assert list(cached.from_cache) == names
        edited = case / "uncertainty" / f"{names[0]}.toml"
        text = edited.read_text()
        first_percent = next(line for line in text.splitlines() if line.startswith("percent = "))
        value = float(first_percent.split("=")[1].split("#")[0])
        edited.write_text(text.replace(first_percent, f"percent = {value * 1.05:g}", 1))
        one, rerun = timed(lambda: report("edited", cache=cache))
        verdict = "met" if one / serial <= TARGET_EDIT_FRACTION else "missed"
        print(f"re-run after editing {names[0]}'s uncertainty set ({len(rerun.from_cache)} of {n} from the "
              f"cache): {one:.2f} s = {one / serial:.3f} of the serial run, {one / embedded:.3f} of the embedded "
              f"run (target <= {TARGET_EDIT_FRACTION:.3f} of the serial run: {verdict})")
        analysis = (serial - driver) / n
        overhead = probe / len(tasks)
        print(f"task overhead: {overhead * 1e3:.1f} ms per task ({len(tasks)} tasks shipping a slice dataset and "
              f"returning {size_bytes / 1e3:.0f} kB) against {analysis:.2f} s of analysis per slice: "
              f"{100 * overhead / analysis:.2f} % (target < {100 * TARGET_OVERHEAD:.0f} %)")


if __name__ == "__main__":
    main()
