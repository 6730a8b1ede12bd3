"""Slices on Dask give the serial results to the last digit: on a local cluster, on a real ``dask scheduler``
with two ``dask worker`` processes on 127.0.0.1, and when one of those workers is killed mid-run.

Two stage-2 slices of the bundled case (T280 and T420) with their uncertainty sets cut to five parameters
(mass, pitch and yaw inertia, cm_alpha, LOX slosh frequency), on 10 frequency points: the whole pipeline (mu
sweeps with whole-axis coverings, worst cases, region checks, margins) in about ten seconds a slice. Results
are compared by ``repr``, which writes every float to its last digit: the runs are on this machine, so any
difference is a difference in what was computed, not in a floating-point library.
"""

import contextlib
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest
from conftest import CLASSIC_CASE, ROOT

from robustlv.cli.main import main
from robustlv.data import load_case
from robustlv.report.run import run_slices
from robustlv.report.write import write_report

NAMES, POINTS = ["T280", "T420"], 10
KEPT = {"mass", "iyy", "izz", "cm_alpha", "lox_frequency"}


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    """A copy of the bundled case whose T280 and T420 uncertainty sets keep only ``KEPT``, edited with
    ``robustlv uncertainty remove``."""
    target = tmp_path_factory.mktemp("dask") / "classic_lv"
    shutil.copytree(CLASSIC_CASE, target)
    for name in NAMES:
        for parameter in load_case(target).slice(name).uncertainty_set.parameters:
            if parameter.name not in KEPT:
                assert main(["uncertainty", "remove", str(target), name, parameter.name]) == 0
    return target


@pytest.fixture(scope="module")
def case(folder):
    loaded = load_case(folder)
    assert all({p.name for p in loaded.slice(n).uncertainty_set.parameters} == KEPT for n in NAMES)
    return loaded


@pytest.fixture(scope="module")
def serial(case):
    return run_slices(case, NAMES, with_pages=False, points=POINTS, workers=1)


@contextlib.contextmanager
def dask_processes(folder, workers):
    """A ``dask scheduler`` and ``workers`` single-thread ``dask worker`` processes on 127.0.0.1, stopped (with
    everything they started) on exit; yields the scheduler address and the worker processes."""
    from distributed import Client

    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    address_file = folder / "scheduler.json"
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    started = [subprocess.Popen(dask + ["--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                        "--scheduler-file", str(address_file)],
                                env=env, start_new_session=True, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not address_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        address = json.loads(address_file.read_text())["address"]
        worker = [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                  "--no-dashboard", "--host", "127.0.0.1"]
        started += [subprocess.Popen(worker, env=env, start_new_session=True, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL) for _ in range(workers)]
        with Client(address, set_as_default=False) as client:
            client.wait_for_workers(workers, timeout=60)
        yield address, started[1:]
    finally:
        for process in reversed(started):
            with contextlib.suppress(ProcessLookupError):
                os.killpg(process.pid, signal.SIGKILL)
            process.wait()


def test_local_cluster_equals_serial(case, serial):
    assert repr(run_slices(case, NAMES, with_pages=False, points=POINTS, workers=2)) == repr(serial)


def test_running_scheduler_gives_the_serial_summary(case, folder, tmp_path):
    with dask_processes(tmp_path, 2) as (address, _):
        summary = write_report(folder, tmp_path / "report", slices=NAMES, points=POINTS, scheduler=address)
    written = json.loads((tmp_path / "report" / "summary.json").read_text())
    assert written == summary and list(written["slices"]) == NAMES
    serial = run_slices(case, NAMES, points=POINTS, workers=1)  # with pages, as the report's
    assert written["slices"] == json.loads(json.dumps({r.name: r.summary for r in serial}))


def test_a_worker_killed_mid_run_costs_a_retry_not_the_run(case, serial, tmp_path):
    from distributed import Client

    results = {}
    with dask_processes(tmp_path, 2) as (address, _), Client(address, set_as_default=False) as watcher:
        # watching before the run starts: a slice takes seconds, the watch polls every 50 ms
        run = threading.Thread(target=lambda: results.update(value=run_slices(
            case, NAMES, with_pages=False, points=POINTS, scheduler=address)))
        run.start()
        busy, deadline = {}, time.monotonic() + 120
        while len(busy) < 2 and run.is_alive() and time.monotonic() < deadline:
            busy = {worker: keys for worker, keys in watcher.processing().items() if keys}
            time.sleep(0.05)
        assert len(busy) == 2, "both workers should hold a slice before one is killed"
        victim = sorted(busy)[0]
        pid = watcher.run(os.getpid, workers=[victim])[victim]
        os.killpg(os.getpgid(pid), signal.SIGKILL)  # the worker and its nanny: the machine is gone
        run.join()
    assert repr(results["value"]) == repr(serial)


def test_an_unreachable_scheduler_is_one_paragraph(capsys):
    for address in ("tcp://127.0.0.1:1", "no-port-here"):
        assert main(["check", str(CLASSIC_CASE), "--slices", "T350", "--scheduler", address, "--no-cache"]) == 2
        err = capsys.readouterr().err.strip()
        assert f"--scheduler {address}: found" in err and "dask scheduler" in err and "\n" not in err
