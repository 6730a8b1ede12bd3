"""Plots of loops and responses, written to files (matplotlib figures, no display needed)."""

import pathlib

import numpy as np
from matplotlib.figure import Figure

from robustlv.control.margins import (
    NICHOLS_ZONE_DB,
    NICHOLS_ZONE_DEG,
    frequency_grid,
    loop_response,
    nichols_coordinates,
)


def _save(figure, path):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=90)
    return path


def plot_bode(loop, path, *, omega=None, title=""):
    """Bode plot (gain in dB and phase in deg against rad/s) of a broken loop, written to ``path``."""
    omega = frequency_grid(1e-2, 1e3, 3000) if omega is None else np.asarray(omega)
    phase, gain = nichols_coordinates(loop_response(loop, omega))
    phase = _conventional(phase, gain)
    figure = Figure(figsize=(7, 6))
    top, bottom = figure.subplots(2, 1, sharex=True)
    top.semilogx(omega, gain)
    top.axhline(0.0, color="k", lw=0.6)
    top.set_ylabel("gain (dB)")
    top.set_title(title or f"Bode: {loop.name}")
    bottom.semilogx(omega, phase)
    for k in range(int(np.floor((phase.min() + 180) / 360)), int(np.ceil((phase.max() + 180) / 360)) + 1):
        bottom.axhline(-180.0 + 360.0 * k, color="r", lw=0.6)
    bottom.set_ylabel("phase (deg)")
    bottom.set_xlabel("frequency (rad/s)")
    for axes in (top, bottom):
        axes.grid(True, lw=0.3)
    return _save(figure, path)


def _conventional(phase, gain):
    """The unwrapped phase shifted by whole turns so that it lies in (-360, 0] at the first 0 dB crossing."""
    crossing = np.flatnonzero(np.diff(np.sign(gain)) != 0)
    reference = phase[crossing[0]] if crossing.size else phase[0]
    return phase - 360.0 * np.ceil(reference / 360.0)


def plot_nichols(loop, path, *, omega=None, title=""):
    """Nichols chart of a broken loop with the exclusion diamonds around the critical points."""
    omega = frequency_grid(1e-2, 1e3, 3000) if omega is None else np.asarray(omega)
    phase, gain = nichols_coordinates(loop_response(loop, omega))
    phase = _conventional(phase, gain)
    figure = Figure(figsize=(7, 6))
    axes = figure.subplots()
    axes.plot(phase, gain)
    low, high = np.floor((phase.min() + 180) / 360), np.ceil((phase.max() + 180) / 360)
    for k in range(int(low) - 1, int(high) + 1):
        centre = -180.0 + 360.0 * k
        axes.plot([centre - NICHOLS_ZONE_DEG, centre, centre + NICHOLS_ZONE_DEG, centre, centre - NICHOLS_ZONE_DEG],
                  [0.0, NICHOLS_ZONE_DB, 0.0, -NICHOLS_ZONE_DB, 0.0], color="r", lw=0.8)
        axes.plot(centre, 0.0, "r+")
    axes.set_xlim(phase.min() - 30, phase.max() + 30)
    axes.set_ylim(max(gain.min(), -60) - 5, gain.max() + 5)
    axes.set_xlabel("phase (deg)")
    axes.set_ylabel("gain (dB)")
    axes.set_title(title or f"Nichols: {loop.name}")
    axes.grid(True, lw=0.3)
    return _save(figure, path)


def plot_nyquist(loop, path, *, omega=None, title="", radius=3.0):
    """Nyquist diagram of a broken loop (positive and negative frequencies), clipped to ``radius``."""
    omega = frequency_grid(1e-3, 1e3, 1500) if omega is None else np.asarray(omega)
    response = loop_response(loop, omega)
    clipped = np.where(np.abs(response) > radius, response / np.abs(response) * radius, response)
    figure = Figure(figsize=(6, 6))
    axes = figure.subplots()
    axes.plot(clipped.real, clipped.imag, "b")
    axes.plot(clipped.real, -clipped.imag, "b--", lw=0.6)
    axes.plot(-1.0, 0.0, "r+", ms=12)
    circle = np.exp(1j * np.linspace(0, 2 * np.pi, 200))
    axes.plot(circle.real, circle.imag, "k", lw=0.4)
    axes.set_aspect("equal")
    axes.set_xlabel("real")
    axes.set_ylabel("imaginary")
    axes.set_title(title or f"Nyquist: {loop.name} (clipped at |L| = {radius:g})")
    axes.grid(True, lw=0.3)
    return _save(figure, path)


def plot_gust_sensitivity(omega, sigma, path, *, title="Gust sensitivity"):
    """Singular values of the scaled gust-to-incidence transfer, with the level 1 that they must stay below."""
    figure = Figure(figsize=(7, 4.5))
    axes = figure.subplots()
    axes.loglog(omega, sigma)
    axes.axhline(1.0, color="r", lw=0.8)
    axes.set_xlabel("frequency (rad/s)")
    axes.set_ylabel("sigma max")
    axes.set_title(title)
    axes.grid(True, lw=0.3)
    return _save(figure, path)


def plot_time_response(response, path, *, signals, degrees=(), scales=None, title=""):
    """Time histories of the named ``signals`` of a :class:`control.TimeResponseData`, one panel per group.

    ``signals`` is a sequence of groups (tuples of output names); names in ``degrees`` are plotted in deg;
    ``scales`` maps a name to (factor, label) to plot ``factor * signal`` under ``label``.
    """
    scales = scales or {}
    labels = list(response.output_labels)
    figure = Figure(figsize=(8, 2.4 * len(signals)))
    axes_list = np.atleast_1d(figure.subplots(len(signals), 1, sharex=True))
    outputs = np.atleast_2d(response.outputs)
    for axes, group in zip(axes_list, signals):
        for name in group:
            factor, label = scales.get(name, (1.0, name))
            y = factor * outputs[labels.index(name)]
            axes.plot(response.time, np.degrees(y) if name in degrees else y,
                      label=f"{label} (deg)" if name in degrees else label)
        axes.legend(loc="best", fontsize=8)
        axes.grid(True, lw=0.3)
    axes_list[0].set_title(title)
    axes_list[-1].set_xlabel("time (s)")
    return _save(figure, path)
