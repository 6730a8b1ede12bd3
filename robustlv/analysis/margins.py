"""Classical margins of the full loop (rigid body, aero, slosh, flex, actuators, sensors, FCS) per axis.

The loop is the one the mu analysis closes (the analysis vehicle of
:func:`robustlv.control.plant.analysis_vehicle` with the slice's mixing,
actuators and nominal FCS), broken where the axis's acceleration demand
enters the mixing logic, i.e. at the common input of the axis's actuators,
the other loops closed (:func:`broken_loop`).

Every 0 dB and critical-phase crossing of the loop is found
(:func:`robustlv.control.margins.loop_crossings`) and attributed:

* to the rigid body when it is the crossing of that kind nearest (within a
  factor ``RIGID_MATCH``) to a crossing of the loop without slosh and flex,
  and nearer to it than to any mode: these give the low-frequency
  (aerodynamic) gain margin, the high-frequency rigid gain margin, the phase
  margin and the crossover (a rigid crossing that a mode has moved or taken
  over counts as the mode's, so the rigid figure can be absent, +-inf);
* otherwise to the slosh or flex mode nearest in frequency; a mode's
  frequency is that of its pole pair in the broken loop
  (:func:`loop_modes`).

Each mode is then *gain-stabilised* or *phase-stabilised* (reference document
2.2.2, the first bending mode and the LOX slosh):

* with a 0 dB crossing of its own, phase-stabilised: its margin the smallest
  phase distance from a critical point at those crossings;
* else with a critical-phase crossing of its own (below 0 dB),
  gain-stabilised: its margin the attenuation there (minus the gain);
* else by its resonance peak (the largest ``|L / L_rigid|`` near its pole):
  above 0 dB phase-stabilised (the phase distance at the peak);
  below, gain-stabilised (minus the peak gain) unless that attenuation misses
  the requirement and the phase distance meets it.

The delay margin is the smallest delay that brings any 0 dB crossing, rigid
or not, onto a critical point.
"""

from __future__ import annotations

import dataclasses

import control
import numpy as np

from robustlv.analysis.disk import DiskMargin, disk_margin
from robustlv.analysis.records import WorstCaseDiskMargin
from robustlv.control.margins import (
    frequency_grid,
    loop_crossings,
    loop_margins,
    loop_response,
    nichols_coordinates,
)
from robustlv.control.modal import eigen
from robustlv.control.modes import mode_frequencies
from robustlv.control.slice_analysis import SliceLoops, slice_loops
from robustlv.data.design import MarginRequirements
from robustlv.data.slice import SliceDataset
from robustlv.errors import RobustlvError

AXIS_DEMANDS = {"pitch": ("pitch",), "lateral": ("roll", "yaw")}
"""The acceleration demands at which each analysis axis's loop is broken."""

DEMAND_SLOPE_AXIS = {"roll": 0, "pitch": 1, "yaw": 2}
"""Body axis of the rotation each demand controls: a flex mode is in a loop's plane when its IMU slope about this
axis is its largest."""

RIGID_MATCH = 1.3
MODE_BAND_MIN = 0.02
MARGIN_GRID = frequency_grid(1e-3, 1e3, 1500)
MODE_POINTS = 301


def broken_loop(slice_dataset: SliceDataset, axis: str, *, loops: SliceLoops | None = None) -> control.StateSpace:
    """The full loop of ``axis`` broken at its actuator input, the other loops closed.

    Parameters
    ----------
    slice_dataset : SliceDataset
        With its control design loaded.
    axis : {"pitch", "lateral"}
        ``pitch`` breaks the ``pitch`` demand; ``lateral`` the ``roll`` and ``yaw`` demands together.
    loops : SliceLoops, optional
        The slice's control layer (:func:`robustlv.control.slice_analysis.slice_loops`), built when not given.

    Returns
    -------
    control.StateSpace
        Inputs the demands (``pitch``, or ``roll``, ``yaw``), outputs ``<demand>_loop``: the loop transfer
        matrix L in the negative-feedback convention, ``(I + L)^-1`` closes it. Its margins are those
        :func:`loop_margins` states, e.g. ``control.stability_margins(broken_loop(d, "pitch"))``.
    """
    if axis not in AXIS_DEMANDS:
        raise RobustlvError(f"broken_loop: found axis {axis!r}; expected one of {', '.join(AXIS_DEMANDS)}.")
    loops = slice_loops(slice_dataset) if loops is None else loops
    return loops.broken_loops([d for d in AXIS_DEMANDS[axis] if d in loops.demands])


@dataclasses.dataclass(frozen=True, kw_only=True)
class ModeMargin:
    """How one slosh or flex mode is stabilised in a loop, and by how much.

    ``margin_db`` (attenuation below 0 dB) is set for a gain-stabilised mode,
    ``margin_deg`` (phase distance from the nearest critical point) for a
    phase-stabilised one; ``freq_rad_s`` is where that margin is read.
    """

    name: str
    kind: str
    stabilised: str
    freq_rad_s: float
    margin_db: float | None = None
    margin_deg: float | None = None


@dataclasses.dataclass(frozen=True, kw_only=True)
class NicholsEntry:
    """A stretch of the Nichols locus inside an exclusion zone, at its deepest point.

    ``depth`` is ``1 - (|phase offset| / zone_phase + |gain| / zone_gain)``: 0 on the zone's edge, 1 on the
    critical point.
    """

    freq_rad_s: float
    gain_db: float
    phase_deg: float
    depth: float


@dataclasses.dataclass(frozen=True, kw_only=True)
class FullLoopMargins:
    """Classical margins of one loop with slosh and flex (see the module text for the attribution).

    Attributes
    ----------
    loop : str
        The demand at which the loop is broken.
    gain_low_db : float
        Low-frequency (aerodynamic) gain margin: the gain reduction, in negative dB, that puts the rigid
        loop's critical-phase crossing below crossover on 0 dB (-inf when there is none).
    gain_high_db : float
        High-frequency rigid gain margin: the gain increase above crossover (+inf when none).
    phase_deg, crossover_rad_s : float
        Phase margin at the rigid crossover (signed) and its frequency (+inf, nan when none).
    delay_s : float
        Smallest pure delay that destabilises the loop at any of its 0 dB crossings.
    modes : tuple of ModeMargin
    nichols_entries : tuple of NicholsEntry
    """

    loop: str
    gain_low_db: float
    gain_low_rad_s: float
    gain_high_db: float
    gain_high_rad_s: float
    phase_deg: float
    crossover_rad_s: float
    delay_s: float
    modes: tuple
    nichols_entries: tuple


def _nearest(crossing, candidates):
    return min(candidates, key=lambda c: abs(np.log(c.frequency_rad_s / crossing.frequency_rad_s)), default=None)


def _distance(w1, w2):
    return abs(np.log(w1 / w2))


def _nearest_mode(w, modes):
    return min(modes, key=lambda m: _distance(m.frequency_rad_s, w))


def rigid_crossings(full, rigid, modes):
    """The crossings of the full loop that are the rigid loop's: per rigid crossing, the nearest full-loop crossing
    of the same kind, when it lies within a factor ``RIGID_MATCH`` and nearer to the rigid crossing than to any
    mode (log frequency)."""
    matched = []
    for r in rigid:
        c = _nearest(r, [c for c in full if c.kind == r.kind and c not in matched])
        if c is None or _distance(c.frequency_rad_s, r.frequency_rad_s) >= np.log(RIGID_MATCH):
            continue
        if modes and _distance(_nearest_mode(c.frequency_rad_s, modes).frequency_rad_s, c.frequency_rad_s) \
                < _distance(c.frequency_rad_s, r.frequency_rad_s):
            continue
        matched.append(c)
    return matched


@dataclasses.dataclass(frozen=True, kw_only=True)
class LoopMode:
    """A slosh or flex mode as a pole pair of the broken loop (the other loops closed)."""

    name: str
    kind: str
    frequency_rad_s: float
    damping: float

    @property
    def band(self):
        """Relative half-width of the band the mode's resonance is searched in: ``max(MODE_BAND_MIN, 10 zeta)``."""
        return max(MODE_BAND_MIN, 10.0 * self.damping)

    def grid(self, points=MODE_POINTS):
        """Points across the band."""
        return np.linspace((1 - self.band) * self.frequency_rad_s, (1 + self.band) * self.frequency_rad_s, points)


def _mode_states(name, demand):
    """State-name prefixes of a mode in a loop: the modal coordinate of a flex mode, the slosh translation
    across the loop's plane (z for pitch, y for yaw, both for roll)."""
    if name.startswith("flex_"):
        return (f"eta_{name.removeprefix('flex_')}",)
    tank = name.removeprefix("slosh_")
    return {"pitch": (f"slosh_{tank}_z",), "yaw": (f"slosh_{tank}_y",)}.get(
        demand, (f"slosh_{tank}_y", f"slosh_{tank}_z"))


def loop_modes(loop, dataset, demand):
    """The :class:`LoopMode` of each slosh tank and flex mode acting in the loop of ``demand``.

    A mode's pole is the loop pole (upper half-plane) whose eigenvector lies
    most in the mode's states; a flex mode is kept when its IMU slope is
    largest about the demand's body axis (every mode without an IMU point).
    """
    values, vectors = eigen(loop.A)
    states = list(loop.state_labels)
    upper = np.flatnonzero(values.imag > 0)
    weight = np.abs(vectors) / np.linalg.norm(vectors, axis=0)
    flex = {f"flex_{m.number}": m for m in dataset.used_flex_modes}
    out = []
    for name, _ in mode_frequencies(dataset):
        if name in flex:
            point = flex[name].points.get("imu")
            if point is not None and int(np.argmax(np.abs(point.slope))) != DEMAND_SLOPE_AXIS[demand]:
                continue
        prefixes = _mode_states(name, demand)
        rows = [i for i, s in enumerate(states) if s.startswith(prefixes)]
        if not rows or not upper.size:
            continue
        k = upper[int(np.argmax(np.linalg.norm(weight[np.ix_(rows, upper)], axis=0)))]
        out.append(LoopMode(name=name, kind="flex" if name in flex else "slosh",
                            frequency_rad_s=float(abs(values[k])), damping=float(-values[k].real / abs(values[k]))))
    return out


def _mode_peak(loop, rigid_loop, mode):
    """Frequency, gain (dB) and critical offset (deg) at a mode's resonance: the largest |L / L_rigid| in its band."""
    omega = mode.grid()
    full, rigid = loop_response(loop, omega), loop_response(rigid_loop, omega)
    i = int(np.argmax(np.abs(full / rigid)))
    offset = abs((np.degrees(np.angle(full[i])) + 360.0) % 360.0 - 180.0)
    return float(omega[i]), float(20 * np.log10(np.abs(full[i]))), float(offset)


def mode_margin(mode, own, peak, requirements):
    """The :class:`ModeMargin` of one :class:`LoopMode` from its own crossings ``own`` and its resonance ``peak``
    ``(frequency, gain_db, critical offset)``."""
    peak_w, peak_db, peak_offset = peak
    zero_db = [c for c in own if c.kind == "gain"]
    critical = [c for c in own if c.kind == "phase" and c.gain_db < 0]

    def phase(offset, w):
        return ModeMargin(name=mode.name, kind=mode.kind, stabilised="phase", freq_rad_s=w, margin_deg=offset)

    def gain(attenuation, w):
        return ModeMargin(name=mode.name, kind=mode.kind, stabilised="gain", freq_rad_s=w, margin_db=attenuation)

    if zero_db:
        c = min(zero_db, key=lambda c: abs(c.critical_offset_deg))
        return phase(abs(c.critical_offset_deg), c.frequency_rad_s)
    if critical:
        c = max(critical, key=lambda c: c.gain_db)
        return gain(-c.gain_db, c.frequency_rad_s)
    if peak_db >= 0 or (-peak_db < requirements.mode_attenuation_db and peak_offset >= requirements.mode_phase_deg):
        return phase(peak_offset, peak_w)
    return gain(-peak_db, peak_w)


def nichols_entries(loop, omega, *, zone_gain_db, zone_phase_deg):
    """Each run of ``omega`` where the locus is inside a zone ``|offset| / phase + |gain| / gain < 1``, at its
    deepest point."""
    response = loop_response(loop, omega)
    phase, gain = nichols_coordinates(response)
    offset = (phase + 360.0) % 360.0 - 180.0
    depth = 1.0 - (np.abs(offset) / zone_phase_deg + np.abs(gain) / zone_gain_db)
    inside = depth > 0
    entries = []
    edges = np.flatnonzero(np.diff(np.concatenate([[0], inside.astype(int), [0]])))
    for start, stop in zip(edges[::2], edges[1::2]):
        i = start + int(np.argmax(depth[start:stop]))
        entries.append(NicholsEntry(freq_rad_s=float(omega[i]), gain_db=float(gain[i]),
                                    phase_deg=float(-((-np.degrees(np.angle(response[i]))) % 360.0)),
                                    depth=float(depth[i])))
    return tuple(entries)


def delay_margin(crossings):
    """Smallest delay (s) that rotates a 0 dB crossing onto a critical point: ``min ((phase + 180) mod 360) / w``
    over the 0 dB crossings (the phase in radians; +inf when there are none)."""
    delays = [np.radians((c.phase_deg + 180.0) % 360.0) / c.frequency_rad_s for c in crossings if c.kind == "gain"]
    return float(min(delays, default=np.inf))


@dataclasses.dataclass(frozen=True, kw_only=True)
class RigidFigures:
    """The rigid-body figures of a loop with slosh and flex, and what they were read from.

    Attributes
    ----------
    modes : list of LoopMode
    omega : numpy.ndarray
        ``MARGIN_GRID`` with every mode's band (:meth:`LoopMode.grid`): the grid of the loop's crossings.
    full, rigid : tuple of Crossing
        Every crossing of the loop on ``omega``, and those of them that are the rigid loop's
        (:func:`rigid_crossings`).
    gain_low_db, gain_low_rad_s, gain_high_db, gain_high_rad_s, phase_deg, crossover_rad_s : float
        As :class:`FullLoopMargins`.
    """

    modes: list
    omega: np.ndarray
    full: tuple
    rigid: tuple
    gain_low_db: float
    gain_low_rad_s: float
    gain_high_db: float
    gain_high_rad_s: float
    phase_deg: float
    crossover_rad_s: float


def mode_grid(modes):
    """``MARGIN_GRID`` with the band of every :class:`LoopMode` of ``modes``."""
    return np.unique(np.concatenate([MARGIN_GRID, *(m.grid() for m in modes)]))


def rigid_figures(loop: control.StateSpace, rigid_loop: control.StateSpace, dataset: SliceDataset,
                  demand: str) -> RigidFigures:
    """The :class:`RigidFigures` of a SISO loop ``loop`` with slosh and flex, given its rigid counterpart: the
    low-frequency and high-frequency gain margins and the phase margin of the module text."""
    modes = loop_modes(loop, dataset, demand)
    omega = mode_grid(modes)
    full = loop_crossings(loop, omega)
    rigid = rigid_crossings(full, loop_crossings(rigid_loop, MARGIN_GRID), modes)
    gain_crossings = [c for c in rigid if c.kind == "gain"]
    phase = min(gain_crossings, key=lambda c: abs(c.critical_offset_deg), default=None)
    below = [c for c in rigid if c.kind == "phase" and c.gain_db > 0]
    above = [c for c in rigid if c.kind == "phase" and c.gain_db < 0]
    low = min(below, key=lambda c: c.gain_db, default=None)
    high = max(above, key=lambda c: c.gain_db, default=None)
    return RigidFigures(
        modes=modes, omega=omega, full=full, rigid=tuple(rigid),
        gain_low_db=-low.gain_db if low else -np.inf, gain_low_rad_s=low.frequency_rad_s if low else np.nan,
        gain_high_db=-high.gain_db if high else np.inf, gain_high_rad_s=high.frequency_rad_s if high else np.nan,
        phase_deg=phase.critical_offset_deg if phase else np.inf,
        crossover_rad_s=phase.frequency_rad_s if phase else np.nan)


def full_loop_margins(loop: control.StateSpace, rigid_loop: control.StateSpace, dataset: SliceDataset, demand: str,
                      requirements: MarginRequirements) -> FullLoopMargins:
    """:class:`FullLoopMargins` of a SISO loop ``loop`` with slosh and flex, given its rigid counterpart.

    ``requirements`` (:class:`robustlv.data.design.MarginRequirements`) sets the Nichols zones and decides
    between the two stabilisations of a mode that meets one requirement only.
    """
    figures = rigid_figures(loop, rigid_loop, dataset, demand)
    modes = figures.modes
    own = {m.name: [] for m in modes}
    for c in figures.full:
        if c not in figures.rigid and modes:
            own[_nearest_mode(c.frequency_rad_s, modes).name].append(c)
    mode_margins = tuple(mode_margin(m, own[m.name], _mode_peak(loop, rigid_loop, m), requirements) for m in modes)
    return FullLoopMargins(
        loop=demand,
        gain_low_db=figures.gain_low_db, gain_low_rad_s=figures.gain_low_rad_s,
        gain_high_db=figures.gain_high_db, gain_high_rad_s=figures.gain_high_rad_s,
        phase_deg=figures.phase_deg, crossover_rad_s=figures.crossover_rad_s,
        delay_s=delay_margin(figures.full), modes=mode_margins,
        nichols_entries=nichols_entries(loop, figures.omega, zone_gain_db=requirements.zone_gain_db,
                                        zone_phase_deg=requirements.zone_phase_deg))


@dataclasses.dataclass(frozen=True, kw_only=True)
class AxisMargins:
    """Classical and disk margins of the full loops of one axis.

    Attributes
    ----------
    axis : str
    loops : tuple of FullLoopMargins
        One per demand of the axis (``pitch``; ``roll`` and ``yaw``), each broken alone.
    rigid : dict
        Demand to :class:`robustlv.control.margins.LoopMargins` of the loop without slosh and flex.
    loop_at_a_time : tuple of DiskMargin
        Disk margin of each loop broken alone.
    multiloop : DiskMargin
        Disk margin of the axis's loops broken together (the single loop for pitch).
    worst_cases : tuple of WorstCaseDiskMargin
        The worst-case disk margin of each loop over the uncertainty set
        (:mod:`robustlv.analysis.worst_disk`), when the analysis computed it (empty otherwise).
    """

    axis: str
    loops: tuple
    rigid: dict
    loop_at_a_time: tuple
    multiloop: DiskMargin
    worst_cases: tuple = ()

    @property
    def weakest_disk(self) -> DiskMargin:
        """The loop-at-a-time disk margin of the loop with the smallest alpha."""
        return min(self.loop_at_a_time, key=lambda d: d.alpha)

    @property
    def worst_case(self) -> WorstCaseDiskMargin | None:
        """The :class:`robustlv.analysis.WorstCaseDiskMargin` of the loop with the smallest attained
        alpha; None when none was computed."""
        return min(self.worst_cases, key=lambda d: d.alpha, default=None)


def axis_margins(dataset: SliceDataset, axis: str, *, loops: SliceLoops | None = None,
                 requirements: MarginRequirements | None = None, rigid: bool = True) -> AxisMargins:
    """:class:`AxisMargins` of ``axis`` on the slice's control layer ``loops`` (built when not given).

    ``requirements`` (default: the design file's) sets the Nichols zones, the disk skew and the stabilisation
    of a mode that meets one requirement only. ``rigid=False`` leaves ``rigid`` empty (the rigid loops'
    python-control margins, about half the cost, which a Monte Carlo sample does not need).
    """
    loops = slice_loops(dataset) if loops is None else loops
    requirements = dataset.control_design.requirements if requirements is None else requirements
    demands = [d for d in AXIS_DEMANDS[axis] if d in loops.demands]
    full, grids, disks = [], [MARGIN_GRID], []
    for demand in demands:
        loop, rigid_loop = loops.broken_loop(demand), loops.broken_loop(demand, rigid=True)
        full.append(full_loop_margins(loop, rigid_loop, dataset, demand, requirements))
        omega = mode_grid(loop_modes(loop, dataset, demand))
        grids.append(omega)
        disks.append(disk_margin(loop, omega, skew=requirements.disk_skew, name=demand))
    if len(demands) == 1:
        multiloop = disks[0]
    else:
        multiloop = disk_margin(broken_loop(dataset, axis, loops=loops), np.unique(np.concatenate(grids)),
                                skew=requirements.disk_skew)
    return AxisMargins(axis=axis, loops=tuple(full),
                       rigid={d: loop_margins(loops.broken_loop(d, rigid=True)) for d in demands} if rigid else {},
                       loop_at_a_time=tuple(disks), multiloop=multiloop)
