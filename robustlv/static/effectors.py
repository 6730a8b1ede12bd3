"""The static-analysis effector set: every gimbal, throttle and RCS jet against four demands.

For trim and static performance all effectors participate: the gimbal angles
``dy_<i>``, ``dz_<i>`` (rad), a throttle ``throttle_<i>`` for every engine
whose ``throttle_range`` is wider than a point (the trim may use the range
even where the dynamic models ignore the throttle) and the RCS jets ``rcs_<name>`` (lbf). The demands are the roll,
pitch and yaw angular accelerations and the axial acceleration: 25 x 4 for a
9-engine stage with 8 TVC engines, 7 x 4 for one TVC engine and 4 jets.
The partials are those of :func:`robustlv.vehicle.effectors.effector_partials`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.vehicle.effectors import effector_partials, gimbal_loads, rcs_loads, throttle_loads

DEMANDS = ("roll", "pitch", "yaw", "axial")


@dataclasses.dataclass(frozen=True)
class StaticEffectors:
    """Effector partials and limits of one vehicle state.

    Attributes
    ----------
    names : tuple of str
        Effector command names, the columns.
    partials : numpy.ndarray
        4 x n: roll, pitch, yaw angular accelerations (rad/s^2) and axial acceleration
        (ft/s^2) per unit command about the CG.
    lateral : numpy.ndarray
        2 x n: side (y) and normal (z) accelerations (ft/s^2) per unit command.
    lower, upper : numpy.ndarray
        Command limits: +-max deflection (rad), throttle range minus 1, jet thrust (lbf).
    """

    names: tuple
    partials: np.ndarray
    lateral: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    @property
    def half_range(self) -> np.ndarray:
        """Half the span of each command's limits (the scale of one unit of effort)."""
        return 0.5 * (self.upper - self.lower)


def with_trim_throttles(dataset: SliceDataset) -> SliceDataset:
    """``dataset`` with ``throttle`` set exactly on the engines whose ``throttle_range`` is wider than a point."""
    engines = tuple(dataclasses.replace(e, throttle=e.throttle_range[1] > e.throttle_range[0])
                    for e in dataset.engines)
    return dataclasses.replace(dataset, engines=engines)


def static_effectors(dataset: SliceDataset) -> StaticEffectors:
    """All effectors of ``dataset`` with their 4-DOF partials and limits (see the module docstring)."""
    full = with_trim_throttles(dataset)
    partials, _, names = effector_partials(full, gimbals=True, throttles=True, rcs=True, axial=True)
    force = {load.name: load.force for load in gimbal_loads(full) + throttle_loads(full) + rcs_loads(full)}
    lateral = np.array([force[name][1:] for name in names], float).reshape(-1, 2).T / dataset.mass.mass_slug
    limits = {}
    for i, engine in enumerate(full.tvc_engines, start=1):
        limit = np.radians(engine.max_deflection_deg)
        limits.update({f"dy_{i}": (-limit, limit), f"dz_{i}": (-limit, limit)})
    for i, engine in enumerate(full.engines, start=1):
        limits[f"throttle_{i}"] = (engine.throttle_range[0] - 1.0, engine.throttle_range[1] - 1.0)
    for jet in full.rcs_jets:
        limits[f"rcs_{jet.name}"] = (-jet.thrust_lbf if jet.bidirectional else 0.0, jet.thrust_lbf)
    lower, upper = np.array([limits[name] for name in names], float).reshape(-1, 2).T
    return StaticEffectors(names=names, partials=partials, lateral=lateral, lower=lower, upper=upper)
