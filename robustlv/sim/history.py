"""Time histories of a simulation: named signals sampled at common times, written as CSV."""

from __future__ import annotations

import dataclasses
import os
import pathlib

import numpy as np

from robustlv.errors import RobustlvError


@dataclasses.dataclass(frozen=True)
class TimeHistory:
    """Signals of one simulation run.

    Attributes
    ----------
    time_s : numpy.ndarray
        Sample times (s), increasing.
    names : tuple of str
        Signal names (units as the signals' own: rad, rad/s, ft/s^2, lbf, ft lbf).
    values : numpy.ndarray
        ``len(names) x len(time_s)``; row ``k`` is signal ``names[k]``.
    """

    time_s: np.ndarray
    names: tuple
    values: np.ndarray

    def __post_init__(self):
        for array in (self.time_s, self.values):
            array.setflags(write=False)

    def __getitem__(self, name):
        """The samples of signal ``name``."""
        if name not in self.names:
            raise RobustlvError(f"time history: found no signal \"{name}\"; expected one of {list(self.names)}.")
        return self.values[self.names.index(name)]

    def __contains__(self, name):
        return name in self.names

    def after(self, start_s: float) -> TimeHistory:
        """The part of the history from ``start_s`` on."""
        keep = self.time_s >= start_s
        return TimeHistory(self.time_s[keep].copy(), self.names, self.values[:, keep].copy())

    def write_csv(self, path: str | os.PathLike[str]) -> str | os.PathLike[str]:
        """Write ``time_s`` and every signal as CSV columns; returns the path."""
        path = pathlib.Path(path)
        table = np.vstack([self.time_s, self.values]).T
        np.savetxt(path, table, delimiter=",", header=",".join(("time_s",) + tuple(self.names)), comments="",
                   fmt="%.10g")
        return path


def read_csv(path: str | os.PathLike[str]) -> TimeHistory:
    """A :class:`TimeHistory` from a CSV file written by :meth:`TimeHistory.write_csv`."""
    path = pathlib.Path(path)
    with path.open() as handle:
        header = handle.readline().strip().split(",")
    table = np.atleast_2d(np.loadtxt(path, delimiter=",", skiprows=1))
    if header[0] != "time_s" or table.shape[1] != len(header):
        raise RobustlvError(f"{path}: found the columns {header[:3]}... for a table of {table.shape[1]} columns; "
                            "expected a time history written by robustlv (first column time_s).")
    return TimeHistory(table[:, 0].copy(), tuple(header[1:]), table[:, 1:].T.copy())
