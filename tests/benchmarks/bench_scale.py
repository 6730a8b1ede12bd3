"""Scaling of the report on Dask workers, the driver's serial share, and the cached re-run.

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

Run: ``python tests/benchmarks/bench_scale.py [--slices T280,T350] [--points 100]`` (prints; asserts nothing).
"""

import argparse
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

from robustlv.data import load_case  # noqa: E402
from robustlv.report.evaluate import REPORT_POINTS  # noqa: E402
from robustlv.report.run import run_slices  # noqa: E402
from robustlv.report.write import make_report  # noqa: E402
from robustlv.runner import ResultCache, Task, content_key, run_tasks  # noqa: E402

CASE = pathlib.Path(__file__).resolve().parents[2] / "cases" / "classic_lv"
TARGET_EDIT_FRACTION, TARGET_OVERHEAD = 1 / 8, 0.02


def payload(dataset, size):
    """A task that analyses nothing: it receives ``dataset`` and returns ``size`` bytes."""
    return bytes(size)


def timed(run):
    start = time.perf_counter()
    value = run()
    return time.perf_counter() - start, value


def amdahl(serial_fraction, workers):
    return 1.0 / (serial_fraction + (1.0 - serial_fraction) / workers)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--slices", default=None, help="comma-separated slice names (default all)")
    parser.add_argument("--points", type=int, default=REPORT_POINTS)
    args = parser.parse_args()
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
