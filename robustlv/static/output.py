"""Run the whole static analysis of a stage and write its tables and plots to a folder.

Files written in ``out_dir`` (``<n>`` the stage number):

- ``static_stage<n>.csv`` and ``static_stage<n>.json``: the along-trajectory static
  performance, one column per :data:`robustlv.static.performance.COLUMNS` entry (units in
  the JSON's ``units``; infinite T2 is empty in the CSV and null in the JSON);
- ``trim_stage<n>.json``: the trim history, reusable as the initial trim of a later run;
- ``aero_coefficients.png``, ``aero_derivatives.png``, ``trajectory.png``,
  ``trim_residuals.png``, ``trim_commands.png``, ``static_performance.png`` and one
  ``vectors_<name>.png`` per vector diagram at the chosen time.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
import os
import pathlib

import numpy as np

from robustlv.data.toml_io import write_atomic
from robustlv.static import plots
from robustlv.static.condition import StageData, slice_at
from robustlv.static.performance import COLUMNS, Dispersions, StaticPerformance, static_performance
from robustlv.static.trim import TrimHistory, trim_along
from robustlv.static.vectors import vector_diagrams


@dataclasses.dataclass(frozen=True)
class StaticAnalysis:
    """Everything one run produced: results and the files written."""

    trim: TrimHistory
    performance: StaticPerformance
    diagrams: tuple
    diagram_time_s: float
    files: tuple


def _finite_or_none(value):
    return float(value) if math.isfinite(value) else None


def performance_json(performance: StaticPerformance):
    """JSON-ready dict of the performance table (non-finite values as null)."""
    return {"stage": performance.stage, "dispersions": dataclasses.asdict(performance.dispersions),
            "units": COLUMNS,
            "columns": {k: [_finite_or_none(v) for v in performance.columns[k]] for k in COLUMNS}}


def performance_csv(performance: StaticPerformance):
    """CSV text of the performance table, one row per trajectory time."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([f"{k} [{u}]" for k, u in COLUMNS.items()])
    for i in range(len(performance.columns["time_s"])):
        writer.writerow(["" if not math.isfinite(performance.columns[k][i]) else f"{performance.columns[k][i]:.8g}"
                         for k in COLUMNS])
    return buffer.getvalue()


def _write(path, text):
    write_atomic(path, text)
    return path


def max_q_time(data: StageData) -> float:
    """Trajectory time of the largest dynamic pressure."""
    return float(data.trajectory.time_s[int(np.argmax(data.trajectory.qbar_psf))])


def write_static_analysis(data: StageData, out_dir: str | os.PathLike[str], *, time_s: float | None = None,
                          dispersions: Dispersions = Dispersions(),
                          initial_trim: TrimHistory | None = None) -> StaticAnalysis:
    """Trim, static performance and vector diagrams of ``data``, written to ``out_dir``.

    Parameters
    ----------
    data : StageData
    out_dir : str or os.PathLike
        Created if missing.
    time_s : float, optional
        Time of the vector diagrams and of the aero plots' Mach; default the time of max-Q.
    dispersions : Dispersions
    initial_trim : TrimHistory, optional
        A previously saved trim to start each trim point from.

    Returns
    -------
    StaticAnalysis
    """
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    when = max_q_time(data) if time_s is None else float(time_s)
    n = data.stage
    trim = trim_along(data, previous=initial_trim)
    performance = static_performance(data, dispersions)
    diagrams = vector_diagrams(data, when, dispersions)
    mach = slice_at(data, when).flight.mach
    files = [
        _write(out / f"static_stage{n}.csv", performance_csv(performance)),
        _write(out / f"static_stage{n}.json", json.dumps(performance_json(performance), indent=1) + "\n"),
        _write(out / f"trim_stage{n}.json", json.dumps(trim.to_json()) + "\n"),
        plots.plot_aero_coefficients(data.aero_table, mach, out / "aero_coefficients.png"),
        plots.plot_aero_coefficients(data.aero_table, mach, out / "aero_derivatives.png", derivatives=True),
        plots.plot_trajectory(data, out / "trajectory.png"),
        plots.plot_trim_residuals(trim, out / "trim_residuals.png"),
        plots.plot_trim_commands(trim, out / "trim_commands.png"),
        plots.plot_performance(performance, out / "static_performance.png"),
    ]
    files += [plots.plot_vector_diagram(d, out / f"vectors_{d.name}.png") for d in diagrams]
    return StaticAnalysis(trim=trim, performance=performance, diagrams=diagrams, diagram_time_s=when,
                          files=tuple(pathlib.Path(f) for f in files))
