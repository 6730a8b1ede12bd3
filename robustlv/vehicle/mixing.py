"""Mixing logic: the matrix that turns acceleration demands into effector commands.

With effector partials ``P`` (demand-axis acceleration per unit command, about the
CG, :func:`robustlv.vehicle.effectors.effector_partials`), the mixing matrix is the
weighted minimum-norm solution of ``P u = d``:

    u = K d,   K = W P^T (P W P^T)^-1,   so that  P K = I,

with ``W = diag(u_max^2)`` by default: each command is scaled by its own limit
(gimbal deflection limit in rad, RCS thrust in lbf, throttle range as a fraction),
so the effectors share the demand in proportion to their authority.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Literal

import control
import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.errors import DatasetError
from robustlv.vehicle.effectors import effector_partials


@dataclasses.dataclass(frozen=True)
class MixingLogic:
    """A mixing matrix with its signal names.

    Attributes
    ----------
    matrix : numpy.ndarray
        ``K``, shape (n_commands, n_demands): commands per unit demand.
    demands : tuple of str
        ``roll``, ``pitch``, ``yaw`` (rad/s^2) and, in the static-analysis form, ``axial`` (ft/s^2).
    commands : tuple of str
        Effector command names (``dy_<i>``, ``dz_<i>``, ``throttle_<i>``, ``rcs_<name>``).
    """

    matrix: np.ndarray
    demands: tuple
    commands: tuple

    def as_system(self, name: str = "mixing") -> control.StateSpace:
        """The matrix as a named static-gain ``control.StateSpace`` (inputs the demands, outputs the commands)."""
        return control.ss([], [], [], self.matrix, inputs=list(self.demands), outputs=list(self.commands),
                          name=name)

    def with_loop_gains(self, gains: Mapping[str, float]) -> MixingLogic:
        """``K diag(g)``: the fixed matrix times one loop gain per demand axis (``gains`` maps demand to gain)."""
        return MixingLogic(self.matrix * np.array([gains[d] for d in self.demands]), self.demands, self.commands)


def _limits(dataset, commands):
    limits = {}
    for i, e in enumerate(dataset.tvc_engines, start=1):
        limits[f"dy_{i}"] = limits[f"dz_{i}"] = np.radians(e.max_deflection_deg)
    for i, e in enumerate(dataset.engines, start=1):
        limits[f"throttle_{i}"] = e.throttle_range[1] - e.throttle_range[0]
    for j in dataset.rcs_jets:
        limits[f"rcs_{j.name}"] = j.thrust_lbf
    return np.array([limits[c] for c in commands])


def mixing_matrix(dataset: SliceDataset, *, gimbals: bool = True, rcs: bool = True,
                  throttles: bool | Literal["all"] = False, axial: bool = False,
                  weights: Mapping[str, float] | None = None) -> MixingLogic:
    """Weighted pseudo-inverse mixing matrix ``K = W P^T (P W P^T)^-1`` of a slice's effectors.

    Parameters
    ----------
    dataset : SliceDataset
    gimbals, rcs : bool
        Mix the TVC gimbals ``dy_<i>``/``dz_<i>`` and the RCS jets. Stage 1 flight: gimbals
        (3 demands to 8 + 8 gimbals); stage 2: gimbals and RCS (3 to 2 + 4).
    throttles : bool or "all"
        Mix the throttles of the engines with ``throttle`` set, or of every engine.
    axial : bool
        Static-analysis form with the axial-acceleration demand ``axial`` (4 DOF; with
        ``throttles="all"``: stage 1 gives 25 commands x 4, stage 2 7 x 4).
    weights : mapping of str to float, optional
        ``W`` diagonal per command name (squared command scale); default the squared limits
        (a throttle's limit is the width of its ``throttle_range``).

    Returns
    -------
    MixingLogic
        ``P @ K = I`` on the demand axes.

    Raises
    ------
    robustlv.errors.DatasetError
        When the effectors cannot produce every demanded axis (``P W P^T`` singular).
    """
    partials, demands, commands = effector_partials(dataset, gimbals=gimbals, throttles=throttles, rcs=rcs,
                                                    axial=axial)
    w = (np.array([weights[c] for c in commands]) if weights is not None else _limits(dataset, commands) ** 2)
    pwp = partials * w @ partials.T
    if not commands or np.linalg.cond(pwp) > 1e12:
        idle = [c for c, wc in zip(commands, w) if wc == 0]
        raise DatasetError(dataset.source, "engines", f"effectors {list(commands)} whose weighted partials span "
                           f"{np.linalg.matrix_rank(partials * w) if commands else 0} of the {len(demands)} axes"
                           + (f" (zero weight or limit: {idle})" if idle else ""),
                           f"effectors that can accelerate every axis of {list(demands)}")
    matrix = (w[:, None] * partials.T) @ np.linalg.inv(pwp)
    return MixingLogic(matrix, demands, commands)


def mixing_loop_gains(fixed: MixingLogic, dataset: SliceDataset) -> dict[str, float]:
    """Per-axis loop gains that make a fixed mixing matrix exact at another slice.

    The simulation form replaces per-slice matrices by one fixed matrix ``K0`` times three
    time-varying gains: ``g_a = 1 / (P K0)_aa`` for each demand axis ``a``, with ``P`` the
    slice's partials, so that ``diag(P K0 diag(g)) = 1`` (cross terms stay those of ``K0``).

    Returns
    -------
    dict
        Demand name to gain (1/unit of the fixed matrix's effectiveness).
    """
    partials, demands, commands = effector_partials(dataset, gimbals=True, throttles="all", rcs=True,
                                                    axial="axial" in fixed.demands)
    missing = [c for c in fixed.commands if c not in commands]
    if missing:
        raise DatasetError(dataset.source, "engines", f"no effectors {missing}",
                           f"the effectors of the fixed mixing matrix {list(fixed.commands)}")
    columns = [commands.index(c) for c in fixed.commands]
    effectiveness = np.diag(partials[:, columns] @ fixed.matrix)
    return dict(zip(fixed.demands, 1.0 / effectiveness))
