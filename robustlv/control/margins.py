"""Stability margins of a broken loop: gain and phase margins, crossover, and the Nichols exclusion zones."""

from __future__ import annotations

import dataclasses

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.control.errors import ControlError
from robustlv.control.modal import frequency_response

NICHOLS_ZONE_DEG = 40.0
NICHOLS_ZONE_DB = 8.0


POLYNOMIAL_STATES = 12
# crossings below this frequency are the static gain of integrating loops, not margins
STATIC_BELOW_RAD_S = 1e-4
REFINE_POINTS = 81


def frequency_grid(low_rad_s=1e-3, high_rad_s=1e3, points=600):
    """Logarithmic frequency grid (rad/s) used for margins and plots."""
    return np.logspace(np.log10(low_rad_s), np.log10(high_rad_s), points)


@dataclasses.dataclass(frozen=True)
class LoopMargins:
    """Margins of a loop transfer L(s), closed as 1 / (1 + L) (negative feedback).

    Attributes
    ----------
    gain_margin_db : float
        Smallest gain increase that makes ``|L| = 1`` where the phase crosses -180 deg (+inf if none).
    gain_reduction_margin_db : float
        Smallest gain decrease (negative dB) at a -180 deg crossing below 0 dB gain, the
        low-frequency margin of an aerodynamically unstable vehicle (-inf if none).
    phase_margin_deg : float
        180 deg + phase of L at the gain crossover with the smallest absolute margin (+inf if none).
    crossover_rad_s : float
        That gain crossover frequency: the control bandwidth.
    gain_margin_rad_s, gain_reduction_margin_rad_s : float
        Phase-crossover frequencies of the two gain margins (nan if none).
    """

    gain_margin_db: float
    gain_reduction_margin_db: float
    phase_margin_deg: float
    crossover_rad_s: float
    gain_margin_rad_s: float
    gain_reduction_margin_rad_s: float

    def meets(self, gain_db: float, phase_deg: float) -> bool:
        """Whether both gain margins exceed ``gain_db`` and the phase margin ``phase_deg``."""
        return (self.gain_margin_db >= gain_db and self.gain_reduction_margin_db <= -gain_db
                and abs(self.phase_margin_deg) >= phase_deg and self.phase_margin_deg > 0)


def loop_response(loop, omega):
    """Complex frequency response L(j w) of a SISO StateSpace on the grid ``omega``
    (:func:`robustlv.control.modal.frequency_response`)."""
    if loop.ninputs != 1 or loop.noutputs != 1:
        raise ControlError(f"loop {loop.name}", f"{loop.noutputs} outputs and {loop.ninputs} inputs",
                           "a single-input single-output broken loop")
    return frequency_response(loop, omega)[:, 0, 0]


def _response_data(loop, omega):
    response = loop_response(loop, omega)
    return np.abs(response), np.degrees(np.angle(response)), omega


def _margins(data):
    gm, pm, _, wpc, wgc, _ = control.stability_margins(data, returnall=True, epsw=STATIC_BELOW_RAD_S)
    return tuple(np.atleast_1d(np.asarray(v, float)) for v in (gm, pm, wpc, wgc))


def loop_margins(loop: control.StateSpace, omega: ArrayLike | None = None) -> LoopMargins:
    """Gain and phase margins of the broken loop ``loop`` by :func:`control.stability_margins`.

    A loop of at most ``POLYNOMIAL_STATES`` states goes to python-control as
    it is (exact polynomial crossings); a larger one as its frequency
    response (mag, phase, omega), evaluated from the state-space form on
    ``omega`` (default :func:`frequency_grid`), whose crossings python-control
    interpolates, because the transfer-function form of a loop with many
    lightly damped modes is numerically unreliable; the response is then
    evaluated again densely (``REFINE_POINTS`` over +-2 %) around every
    crossing found and the margins taken from that.
    Every -180 deg crossing is a gain margin: above 0 dB gain it is a
    gain-reduction margin (conditionally stable loop), below it the usual one.

    Parameters
    ----------
    loop : control.StateSpace
        SISO loop transfer L(s), negative-feedback convention.
    omega : array_like, optional
        Frequencies (rad/s).

    Returns
    -------
    LoopMargins
    """
    if loop.nstates <= POLYNOMIAL_STATES and omega is None:
        loop_response(loop, [1.0])
        gm, pm, wpc, wgc = _margins(loop)
    else:
        omega = frequency_grid() if omega is None else np.asarray(omega, float)
        gm, pm, wpc, wgc = _margins(_response_data(loop, omega))
        # crossings near lightly damped modes need a finer grid than the sweep: refine around each
        near = [np.linspace(0.98 * w, 1.02 * w, REFINE_POINTS) for w in np.concatenate([wpc, wgc]) if w > 0]
        if near:
            gm, pm, wpc, wgc = _margins(_response_data(loop, np.unique(np.concatenate([omega, *near]))))
    gm_db = 20.0 * np.log10(gm)
    up, down = gm_db > 0, gm_db < 0
    gain_margin = (gm_db[up].min(), wpc[up][np.argmin(gm_db[up])]) if up.any() else (np.inf, np.nan)
    reduction = (gm_db[down].max(), wpc[down][np.argmax(gm_db[down])]) if down.any() else (-np.inf, np.nan)
    pm = (pm + 180.0) % 360.0 - 180.0
    if pm.size:
        i = int(np.argmin(np.abs(pm)))
        phase = (float(pm[i]), float(wgc[i]))
    else:
        phase = (np.inf, np.nan)
    return LoopMargins(gain_margin_db=float(gain_margin[0]), gain_reduction_margin_db=float(reduction[0]),
                       phase_margin_deg=phase[0], crossover_rad_s=phase[1],
                       gain_margin_rad_s=float(gain_margin[1]), gain_reduction_margin_rad_s=float(reduction[1]))


def nichols_coordinates(response):
    """Nichols-chart coordinates of L(j w): phase in degrees, unwrapped and continuous, and gain in dB."""
    phase = np.degrees(np.unwrap(np.angle(response)))
    return phase, 20.0 * np.log10(np.abs(response))


def exclusion_zone_violations(response: ArrayLike, omega: ArrayLike, *, phase_deg: float = NICHOLS_ZONE_DEG,
                              gain_db: float = NICHOLS_ZONE_DB) -> np.ndarray:
    """Frequencies where the Nichols locus enters a critical-point diamond.

    The diamond around each critical point (-180 + k 360 deg, 0 dB) is
    ``|phase - critical| / phase_deg + |gain| / gain_db < 1``.

    Returns
    -------
    numpy.ndarray
        The frequencies (rad/s) of ``omega`` inside a diamond (empty: the locus keeps clear).
    """
    phase, gain = nichols_coordinates(response)
    offset = (phase + 180.0 + 180.0) % 360.0 - 180.0
    inside = np.abs(offset) / phase_deg + np.abs(gain) / gain_db < 1.0
    return np.asarray(omega)[inside]


@dataclasses.dataclass(frozen=True)
class Crossing:
    """A point where the loop transfer L(j w) crosses 0 dB or a critical phase -180 + k 360 deg.

    Attributes
    ----------
    kind : str
        ``"gain"`` (``|L| = 1``: a phase margin is read here) or ``"phase"`` (a critical phase: a gain margin).
    frequency_rad_s : float
    gain_db : float
        ``20 log10 |L|`` there (0 for a gain crossing).
    phase_deg : float
        Phase of L there, in (-360, 0].
    """

    kind: str
    frequency_rad_s: float
    gain_db: float
    phase_deg: float

    @property
    def critical_offset_deg(self):
        """Signed phase distance from the nearest critical point, in [-180, 180): the phase margin at a gain
        crossing (positive: the phase lies above -180 + k 360)."""
        return (self.phase_deg + 180.0 + 180.0) % 360.0 - 180.0


CROSSING_REFINE_POINTS = 41


def _levels(kind, gain_db, phase_deg):
    """What changes at a crossing: the sign of the gain in dB, or the number of critical phases passed."""
    return np.sign(gain_db) if kind == "gain" else np.floor((phase_deg + 180.0) / 360.0)


def _resampled(loop, brackets, phase_left):
    """Frequencies, gain (dB) and phase (deg) at ``CROSSING_REFINE_POINTS`` points across each bracket, the phase
    unwrapped continuously from its value ``phase_left`` at the bracket's left end."""
    grid = np.linspace(brackets[:, 0], brackets[:, 1], CROSSING_REFINE_POINTS, axis=1)
    response = loop_response(loop, grid.reshape(-1)).reshape(grid.shape)
    phase = np.degrees(np.unwrap(np.angle(response), axis=1))
    phase += 360.0 * np.round((phase_left[:, None] - phase[:, :1]) / 360.0)
    return grid, 20.0 * np.log10(np.abs(response)), phase


def _first_change(levels):
    """Per row, the first index i where ``levels[i] != levels[i + 1]`` (0 when none)."""
    change = np.diff(levels, axis=1) != 0
    return np.where(change.any(axis=1), change.argmax(axis=1), 0)


def loop_crossings(loop, omega, *, passes=2):
    """Every 0 dB and critical-phase crossing of a SISO loop transfer on ``omega``, refined between grid points.

    A crossing is found where the gain changes sign in dB, or the unwrapped
    phase passes -180 + k 360 deg, between neighbouring points of ``omega``;
    each such interval is resampled ``passes`` times on
    ``CROSSING_REFINE_POINTS`` points (it shrinks 40 times each pass) and the
    crossing interpolated linearly in the last. The grid must resolve the
    lightly damped modes (points within their half-power bands): two
    crossings within one grid step can be missed.

    Returns
    -------
    tuple of Crossing
        Ordered by frequency.
    """
    omega = np.unique(np.asarray(omega, float))
    omega = omega[omega > 0]
    response = loop_response(loop, omega)
    gain = 20.0 * np.log10(np.abs(response))
    phase = np.degrees(np.unwrap(np.angle(response)))
    # the brackets of both kinds, gain crossings first, refined together (each row on its own grid)
    starts = [np.flatnonzero(np.diff(_levels(kind, gain, phase)) != 0) for kind in ("gain", "phase")]
    index = np.concatenate(starts)
    if not index.size:
        return ()
    is_gain, rows = np.arange(index.size) < starts[0].size, np.arange(index.size)
    brackets, left = np.stack([omega[index], omega[index + 1]], axis=1), phase[index]
    for _ in range(passes + 1):
        grid, g, p = _resampled(loop, brackets, left)
        levels = np.where(is_gain[:, None], _levels("gain", g, p), _levels("phase", g, p))
        i = _first_change(levels)
        brackets, left = np.stack([grid[rows, i], grid[rows, i + 1]], axis=1), p[rows, i]
    values = np.where(is_gain[:, None], g, p)
    target = np.where(is_gain, 0.0, -180.0 + 360.0 * np.maximum(levels[rows, i], levels[rows, i + 1]))
    low, high = values[rows, i], values[rows, i + 1]
    t = np.clip(np.divide(target - low, high - low, out=np.full(index.size, 0.5), where=high != low), 0.0, 1.0)
    w = grid[rows, i] + t * (grid[rows, i + 1] - grid[rows, i])
    at_gain = g[rows, i] + t * (g[rows, i + 1] - g[rows, i])
    at_phase = p[rows, i] + t * (p[rows, i + 1] - p[rows, i])
    found = [Crossing("gain", float(w[k]), 0.0, float(-((-at_phase[k]) % 360.0))) if is_gain[k] else
             Crossing("phase", float(w[k]), float(at_gain[k]), -180.0) for k in rows]
    return tuple(sorted(found, key=lambda c: c.frequency_rad_s))
