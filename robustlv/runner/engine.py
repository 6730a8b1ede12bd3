"""Running tasks: cached values first, then the rest in this process, on a local Dask cluster or on the
workers of a running Dask scheduler.

Where a task runs never changes its value: a task is a pure function of its
arguments (seeds included), its value is what the function returns, and
values come back in the order of the tasks. A worker that dies mid-task costs
that task a new start on another worker (the Dask scheduler reassigns it, up
to ``distributed.scheduler.allowed-failures`` times), not the run.
"""

from __future__ import annotations

import asyncio
import contextlib
import dataclasses
import logging
import os
import socket
import threading
from collections.abc import Callable, Sequence

from robustlv.errors import RobustlvError
from robustlv.runner.cache import ResultCache
from robustlv.runner.progress import Progress

CONNECT_TIMEOUT_S = 5
"""How long to wait for a scheduler given with ``--scheduler`` before saying it is unreachable."""

_ONE_AT_A_TIME = threading.Lock()


@dataclasses.dataclass(frozen=True)
class Task:
    """One independent piece of work.

    Attributes
    ----------
    label : str
        What the task works on (a slice name, a sample); unique within a run, shown by the progress bar.
    function : callable
        A module-level function (workers import it by name).
    args : tuple
        Its arguments; together with ``function`` everything the value depends on (seeds included).
    key : str
        The content key of ``function`` and ``args`` (:func:`robustlv.runner.content_key`), under which the
        value is cached.
    """

    label: str
    function: Callable
    args: tuple
    key: str


@dataclasses.dataclass(frozen=True)
class Outcome:
    """The value of a task and where it came from: the cache, or a computation (``replaced_damaged`` when a
    damaged cache entry was found and replaced by it)."""

    label: str
    value: object
    from_cache: bool
    replaced_damaged: bool = False


def call(function, args):
    """``function(*args)``, one at a time per process: matplotlib and the Fortran solvers under the analysis are
    not thread-safe, so a Dask worker started with several threads still runs robustlv tasks one by one."""
    with _ONE_AT_A_TIME:
        return function(*args)


def connect(address):
    """A :class:`distributed.Client` of the scheduler at ``address``; a :class:`RobustlvError` when the address
    is malformed or no scheduler answers within :data:`CONNECT_TIMEOUT_S`."""
    from distributed import Client
    from distributed.comm.addressing import parse_address, parse_host_port

    def unreachable(found):
        return RobustlvError(
            f"--scheduler {address}: found {found}; expected the address of a running `dask scheduler`, e.g. "
            "tcp://host:8786 (or leave --scheduler out to run on a local cluster of this machine).")

    try:
        scheme, location = parse_address(address)
        host, port = parse_host_port(location)
    except ValueError as exc:
        raise unreachable(f"no address of the form scheme://host:port ({exc})") from None
    try:  # a closed port, a dead host or a server that is not Dask is told at once, without Dask's retries
        if scheme in ("tcp", "tls"):
            socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_S).close()
        asyncio.run(asyncio.wait_for(_handshake(address), CONNECT_TIMEOUT_S))
    except (OSError, asyncio.TimeoutError) as exc:
        raise unreachable(f"no Dask scheduler answering there within {CONNECT_TIMEOUT_S} s "
                          f"({getattr(exc, 'strerror', None) or exc or type(exc).__name__})") from None
    except Exception as exc:  # the handshake read garbage: something else listens there
        raise unreachable(f"a server there that does not speak Dask's protocol ({type(exc).__name__})") from None
    quiet = logging.getLogger("distributed")
    level = quiet.level
    quiet.setLevel(logging.CRITICAL)
    try:
        return Client(address, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise unreachable(f"no Dask scheduler answering there within {CONNECT_TIMEOUT_S} s ({exc})") from None
    finally:
        quiet.setLevel(level)


async def _handshake(address):
    """Open and close one Dask connection to ``address`` (the handshake checks that a Dask process answers)."""
    from distributed.comm import connect as dask_connect

    comm = await dask_connect(address, timeout=CONNECT_TIMEOUT_S)
    await comm.close()


@contextlib.contextmanager
def client_for(scheduler, workers, count):
    """A Dask client for ``count`` tasks, or None to run them in this process.

    ``scheduler`` given: its workers. Otherwise a local cluster of ``workers`` processes (default the CPU
    count, at most ``count``), one thread each; one worker or one task runs in this process.
    """
    if scheduler is not None:
        client = connect(scheduler)
        try:
            yield client
        finally:
            client.close()
        return
    size = min(count, workers or os.cpu_count() or 1)
    if size <= 1:
        yield None
        return
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=size, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=logging.CRITICAL) as cluster, Client(cluster, set_as_default=False) as client:
        yield client


def run_tasks(tasks: Sequence[Task], *, scheduler: str | None = None, workers: int | None = None,
              cache: ResultCache | None = None, unit: str = "slices") -> list[Outcome]:
    """Run ``tasks`` (:class:`Task`) and return their :class:`Outcome` in the same order; tasks of equal keys
    are computed once.

    Parameters
    ----------
    tasks : sequence of Task
        Submitted in this order (put the longest first so that the workers finish together).
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:8786``).
    workers : int, optional
        Processes of the local cluster when no ``scheduler`` is given (default the CPU count; 1: this process).
    cache : ResultCache, optional
        Where values are looked up before and stored after computing; None: no cache.
    unit : str
        What a task is, for the progress bar (``slices``, ``samples``).
    """
    labels = [task.label for task in tasks]
    if len(set(labels)) != len(labels):
        raise ValueError(f"run_tasks: task labels must be unique, found {labels}")
    if cache is not None:
        cache.prepare()
    progress = Progress(len(tasks), unit)
    outcomes, damaged, pending, twins = {}, set(), [], {}
    for task in tasks:
        lookup = cache.load(task.key) if cache is not None else None
        if lookup is not None and lookup.found:
            outcomes[task.label] = Outcome(task.label, lookup.value, from_cache=True)
            progress.finished()
        elif task.key in twins:  # the same inputs as a task already pending: computed once
            twins[task.key].append(task)
        else:
            damaged.update([task.label] if lookup is not None and lookup.damaged else [])
            pending.append(task)
            twins[task.key] = []

    def finish(task, value, working):
        if cache is not None:
            cache.store(task.key, value)
        for done in [task] + twins[task.key]:
            outcomes[done.label] = Outcome(done.label, value, from_cache=False,
                                           replaced_damaged=done.label in damaged)
            progress.finished(working)

    if pending:
        with client_for(scheduler, workers, len(pending)) as client:
            if client is None:
                for task in pending:
                    progress.show([task.label])
                    finish(task, call(task.function, task.args), [])
            else:
                _run_on(client, pending, finish, progress)
    return [outcomes[label] for label in labels]


def _run_on(client, tasks, finish, progress):
    """Submit ``tasks`` to ``client`` and ``finish`` each as it completes; a task error cancels the rest."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    futures = {client.submit(call, task.function, task.args, key=f"robustlv-{task.label}-{task.key[:24]}",
                             pure=False): task for task in tasks}
    working = {task.label for task in tasks}
    progress.show(sorted(working))
    try:
        for future in as_completed(futures, loop=client.loop):
            task = futures[future]
            try:
                value = future.result()
            except KilledWorker as exc:
                raise RobustlvError(f"{task.label}: every worker that ran it died ({exc}); expected workers that "
                                    "survive a task (is one short of memory?).") from None
            working.discard(task.label)
            finish(task, value, sorted(working))
    finally:
        client.cancel(list(futures))
