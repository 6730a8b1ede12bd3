"""Reaction control: phase-plane logic and jet selection (reference section 6.7), as a simulation block.

Phase plane, per controlled axis, on the attitude error ``e = angle - command``
and the body rate ``w``: the switching function ``s = e + tau w`` (``tau`` the
rate gain) is compared with a deadband ``d`` and a hysteresis ``h``. Outside
the switching lines (``s > d`` or ``s < -d``) the axis asks for a torque
against ``s``; it keeps asking until ``s`` is back within ``d - h`` of zero on
its side, then coasts. The requests of the axes form the rotation direction
``e_u`` (unit vector).

Jet selection (dot-product method): each jet, each way it can fire, gives the
torque ``t_j = (r_j - r_cg) x f_j`` about the CG. The best contributor is the
jet with the largest ``t_j . e_u``; every jet giving at least 72 % of that
contribution fires with it, at full thrust (on-off), up to ``max_jets``
jets; the others are off.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from robustlv.data.slice import SliceDataset
from robustlv.sim.errors import SimulationError

AXES = {"roll": ("phi", "p"), "pitch": ("theta", "q"), "yaw": ("psi", "r")}
SELECTION_FRACTION = 0.72


@dataclasses.dataclass(frozen=True)
class PhasePlane:
    """Switching lines of one axis: deadband (rad), hysteresis (rad) and rate gain ``tau`` (s)."""

    deadband_rad: float
    hysteresis_rad: float
    rate_gain_s: float

    def __post_init__(self):
        if not (self.deadband_rad > 0 and 0 <= self.hysteresis_rad < self.deadband_rad and self.rate_gain_s >= 0):
            raise SimulationError("phase plane", f"deadband {self.deadband_rad:g} rad, hysteresis "
                                  f"{self.hysteresis_rad:g} rad, rate gain {self.rate_gain_s:g} s",
                                  "a positive deadband, a hysteresis from 0 to below the deadband and a rate gain >= 0")


def phase_plane_request(plane, error_rad, rate_rad_s, request):
    """The torque request of an axis (-1, 0 or +1) after one sample, from its previous ``request``.

    Switching lines of the module docstring on ``s = e + tau w``.
    """
    s = error_rad + plane.rate_gain_s * rate_rad_s
    if s > plane.deadband_rad:
        return -1
    if s < -plane.deadband_rad:
        return 1
    if request < 0 and s < plane.deadband_rad - plane.hysteresis_rad:
        return 0
    if request > 0 and s > -(plane.deadband_rad - plane.hysteresis_rad):
        return 0
    return request


def select_jets(torques: ArrayLike, direction: ArrayLike, *, fraction: float = SELECTION_FRACTION,
                max_jets: int | None = None) -> np.ndarray:
    """Jets to fire for a rotation ``direction``: the best contributor and all giving ``fraction`` of its torque.

    Parameters
    ----------
    torques : array_like
        ``n x 3``: torque (ft lbf) of each jet firing one way (a bidirectional jet gives two rows).
    direction : array_like
        Rotation direction ``e_u`` (any length; only its direction counts).
    fraction : float
        Share of the best contribution ``max_j t_j . e_u`` a jet must give to fire.
    max_jets : int, optional
        Fire at most this many (the largest contributions).

    Returns
    -------
    numpy.ndarray of bool
        Which rows fire; none when no jet contributes positively.
    """
    torques = np.atleast_2d(np.asarray(torques, float))
    direction = np.asarray(direction, float)
    norm = np.linalg.norm(direction)
    fire = np.zeros(len(torques), bool)
    if norm == 0 or not len(torques):
        return fire
    contribution = torques @ (direction / norm)
    best = contribution.max()
    if best <= 0:
        return fire
    fire = contribution >= fraction * best
    if max_jets is not None and fire.sum() > max_jets:
        chosen = np.argsort(-np.where(fire, contribution, -np.inf), kind="stable")[:max_jets]
        fire = np.zeros(len(torques), bool)
        fire[chosen] = True
    return fire


@dataclasses.dataclass(frozen=True)
class ReactionControl:
    """Phase-plane RCS of some axes as a simulation block (:mod:`robustlv.sim.simulator`).

    Attributes
    ----------
    axes : tuple of str
        Controlled axes among ``roll``, ``pitch``, ``yaw``.
    planes : tuple of PhasePlane
        One per axis.
    jets : tuple of str
        Jet names; the block drives ``rcs_<jet>`` (lbf).
    torques : numpy.ndarray
        ``2 n x 3``: torque of jet ``j`` firing ``+`` (row ``2 j``) and ``-`` (row ``2 j + 1``).
    thrusts_lbf : numpy.ndarray
        On-thrust of each jet.
    bidirectional : numpy.ndarray of bool
    period_s : float
        Sample period of the logic (s).
    max_jets : int, optional
    """

    axes: tuple
    planes: tuple
    jets: tuple
    torques: np.ndarray
    thrusts_lbf: np.ndarray
    bidirectional: np.ndarray
    period_s: float = 0.01
    max_jets: int | None = None

    name = "rcs"
    states = ()

    @property
    def sample_s(self) -> float:
        return self.period_s

    @property
    def inputs(self) -> tuple[str, ...]:
        return tuple(s for a in self.axes for s in (f"{AXES[a][0]}_imu", f"{AXES[a][0]}_cmd", f"{AXES[a][1]}_imu"))

    @property
    def outputs(self) -> tuple[str, ...]:
        return tuple(f"rcs_{j}" for j in self.jets)

    def initial_state(self) -> np.ndarray:
        return np.zeros(0)

    def initial_mode(self) -> tuple[tuple[int, ...], np.ndarray]:
        """(torque requests per axis, jet forces)."""
        return ((0,) * len(self.axes), np.zeros(len(self.jets)))

    def derivative(self, t: float, x: np.ndarray, u: np.ndarray,
                   mode: tuple[tuple[int, ...], np.ndarray]) -> np.ndarray:
        return np.zeros(0)

    def output(self, t: float, x: np.ndarray, u: np.ndarray, mode: tuple[tuple[int, ...], np.ndarray]) -> np.ndarray:
        return mode[1]

    def update(self, k: int, t: float, x: np.ndarray, u: np.ndarray, mode: tuple[tuple[int, ...], np.ndarray]
           ) -> tuple[np.ndarray, tuple[tuple[int, ...], np.ndarray]]:
        """New requests from the phase plane, then the jets that fire for them."""
        requests = tuple(phase_plane_request(plane, u[3 * i] - u[3 * i + 1], u[3 * i + 2], mode[0][i])
                         for i, plane in enumerate(self.planes))
        direction = np.zeros(3)
        for axis, request in zip(self.axes, requests):
            direction[list(AXES).index(axis)] = request
        usable = np.repeat(np.ones(len(self.jets), bool), 2)
        usable[1::2] = self.bidirectional
        fire = select_jets(np.where(usable[:, None], self.torques, 0.0), direction, max_jets=self.max_jets)
        forces = self.thrusts_lbf * (fire[0::2].astype(float) - fire[1::2].astype(float))
        return x, (requests, forces)


def jet_torques(dataset):
    """Torques ``(r_j - r_cg) x f_j`` (ft lbf) of the slice's RCS jets firing ``+`` and ``-``.

    Returns an array ``2 n x 3``: jet ``j`` firing ``+`` in row ``2 j``, ``-`` in row ``2 j + 1``.
    """
    cg = np.asarray(dataset.mass.cg_ft, float)
    rows = []
    for jet in dataset.rcs_jets:
        torque = np.cross(np.asarray(jet.position_ft, float) - cg, jet.thrust_lbf * np.asarray(jet.force_direction))
        rows += [torque, -torque]
    return np.array(rows).reshape(-1, 3)


def reaction_control(dataset: SliceDataset, *, axes: Sequence[str] = ("roll",), deadband_deg: float = 0.5,
                     hysteresis_deg: float = 0.1, rate_gain_s: float = 1.0, period_s: float = 0.01,
                     max_jets: int | None = None) -> ReactionControl:
    """The slice's RCS jets under phase-plane control of ``axes`` (stage 2: roll).

    Parameters
    ----------
    dataset : SliceDataset
        Its ``rcs_jets`` and CG.
    axes : sequence of str
    deadband_deg, hysteresis_deg, rate_gain_s : float
        The switching lines of every axis (:class:`PhasePlane`, deg and s).
    period_s : float
        Sample period of the logic.
    max_jets : int, optional
        Most jets fired at once.
    """
    if not dataset.rcs_jets:
        raise SimulationError(f"RCS of {dataset.name}", "no rcs_jets", "a slice with reaction-control jets")
    unknown = [a for a in axes if a not in AXES]
    if unknown or not axes:
        raise SimulationError("RCS axes", f"{list(axes)}", f"some of {list(AXES)}")
    if period_s <= 0:
        raise SimulationError("RCS sample period", f"{period_s:g} s", "a positive period")
    plane = PhasePlane(np.radians(deadband_deg), np.radians(hysteresis_deg), rate_gain_s)
    return ReactionControl(tuple(axes), (plane,) * len(axes), tuple(j.name for j in dataset.rcs_jets),
                           jet_torques(dataset), np.array([j.thrust_lbf for j in dataset.rcs_jets]),
                           np.array([j.bidirectional for j in dataset.rcs_jets]), period_s, max_jets)
