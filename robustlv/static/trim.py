"""Trim along the trajectory: effector commands that balance the three moments and match the axial acceleration.

At each trajectory time the disturbance accelerations about the CG are

    d_rot = J^-1 (M_aero(alpha_0, beta_0) + M_thrust + M_ext)
    d_ax  = (sum_i T_i d0_x,i - Qbar S Ca) / m - A_x,trajectory

(``M_aero`` the aero moment transferred from the MRC to the CG, ``M_thrust`` the
moment of the undeflected engines ``sum_i (r_i - r_cg) x T_i d0_i``, zero for a
symmetric cluster on a CG on the axis, ``M_ext`` the trajectory's disturbance
torques) and the trim command ``u`` solves the bounded,
weighted, regularised linear least-squares problem

    min_{lower <= u <= upper}  || W (B u + d) ||^2 + lam^2 || S^-1 (u - u_0) ||^2

with ``B`` the 4-DOF effector partials (small-angle gimbal linearisation), ``W``
the inverse of each demand's full-range authority ``sum_j |B_kj| s_j``, ``S`` the
half ranges ``s_j`` and ``lam = 1e-6``: where the vehicle is trimmable the
residual ``B u + d`` is zero to ~lam^2 of the authority and ``u`` is the trim
nearest the initial guess ``u_0`` (a previously saved trim, else zero). SciPy's
:func:`scipy.optimize.lsq_linear` (bounded-variable least squares) solves it.
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import lsq_linear

from robustlv.data.slice import SliceDataset
from robustlv.errors import DatasetError
from robustlv.static.condition import StageData, slice_at
from robustlv.static.effectors import static_effectors
from robustlv.vehicle.effectors import throttle_loads

REGULARISATION = 1e-6
TRIM_TOLERANCE = 1e-6


def aero_force_moment(dataset):
    """Aerodynamic force (lbf) and moment about the CG (ft lbf) at the slice's trim incidence.

    F = Qbar S (-Ca, Cy0, Cz0);  M = Qbar S L (Cl0, Cm0, Cn0) + (r_mrc - r_cg) x F.
    """
    aero, qs = dataset.aero, dataset.flight.qbar_psf * dataset.aero.ref_area_ft2
    force = qs * np.array([-aero.ca, aero.cy0, aero.cz0])
    couple = qs * aero.ref_length_ft * np.array([aero.cl0, aero.cm0, aero.cn0])
    arm = np.asarray(aero.mrc_ft, float) - np.asarray(dataset.mass.cg_ft, float)
    return force, couple + np.cross(arm, force)


def disturbance_accelerations(dataset: SliceDataset,
                              external_torque_ft_lbf: ArrayLike = (0.0, 0.0, 0.0)) -> np.ndarray:
    """Accelerations the effectors must cancel: (roll, pitch, yaw) rad/s^2 and axial ft/s^2.

    See the module docstring for the equations; the engines are at zero deflection and
    nominal thrust.
    """
    force, moment = aero_force_moment(dataset)
    # One unit of every engine's throttle is its whole nominal thrust T d0 at its gimbal point.
    thrust = throttle_loads(dataset, every_engine=True)
    moment = moment + sum(load.moment_about(dataset.mass.cg_ft) for load in thrust)
    moment = moment + np.asarray(external_torque_ft_lbf, float)
    rotation = np.linalg.solve(dataset.mass.inertia_matrix(), moment)
    thrust_x = sum(load.force[0] for load in thrust)
    axial = (thrust_x + force[0]) / dataset.mass.mass_slug - dataset.flight.axial_accel_ft_s2
    return np.append(rotation, axial)


@dataclasses.dataclass(frozen=True)
class TrimSolution:
    """Trim of one vehicle state.

    Attributes
    ----------
    names : tuple of str
        Effector command names.
    command : numpy.ndarray
        Gimbal angles (rad), throttle changes (fraction of thrust), RCS forces (lbf).
    residual : numpy.ndarray
        ``B u + d``: roll, pitch, yaw (rad/s^2) and axial (ft/s^2) left over.
    residual_moment_ft_lbf : numpy.ndarray
        ``J`` times the angular part of the residual.
    trimmed : bool
        Every residual is within ``TRIM_TOLERANCE`` of that demand's full-range authority.
    """

    names: tuple
    command: np.ndarray
    residual: np.ndarray
    residual_moment_ft_lbf: np.ndarray
    trimmed: bool


def trim_slice(dataset: SliceDataset, external_torque_ft_lbf: ArrayLike = (0.0, 0.0, 0.0),
               initial: np.ndarray | None = None) -> TrimSolution:
    """Trim one vehicle state (see the module docstring for the problem solved).

    Parameters
    ----------
    dataset : SliceDataset
    external_torque_ft_lbf : sequence of 3 floats
        Roll, pitch, yaw disturbance torques.
    initial : numpy.ndarray, optional
        Initial guess ``u_0`` in the order of the effector names.

    Returns
    -------
    TrimSolution
    """
    effectors = static_effectors(dataset)
    d = disturbance_accelerations(dataset, external_torque_ft_lbf)
    b, s = effectors.partials, effectors.half_range
    authority = np.abs(b) @ s
    w = 1.0 / np.where(authority > 0, authority, 1.0)
    u0 = np.zeros(len(s)) if initial is None else np.clip(initial, effectors.lower, effectors.upper)
    # Unknown z = S^-1 u, so the regularisation is lam^2 ||z - z0||^2 and all columns are O(1).
    a = np.vstack([w[:, None] * b * s[None, :], REGULARISATION * np.eye(len(s))])
    rhs = np.concatenate([-w * d, REGULARISATION * u0 / s])
    z = lsq_linear(a, rhs, bounds=(effectors.lower / s, effectors.upper / s), method="bvls").x
    u = s * z
    residual = b @ u + d
    moment = dataset.mass.inertia_matrix() @ residual[:3]
    trimmed = bool(np.all(np.abs(residual) <= TRIM_TOLERANCE * np.maximum(authority, np.abs(d))))
    return TrimSolution(names=effectors.names, command=u, residual=residual, residual_moment_ft_lbf=moment,
                        trimmed=trimmed)


@dataclasses.dataclass(frozen=True)
class TrimHistory:
    """Trim along the trajectory (arrays read-only).

    Attributes
    ----------
    stage : int
    time_s : numpy.ndarray
    names : tuple of str
        Effector command names (columns of ``command``).
    command : numpy.ndarray
        (n_times, n_effectors) trim commands (rad, fraction of thrust, lbf).
    residual_moment_ft_lbf : numpy.ndarray
        (n_times, 3) roll, pitch, yaw moments left over.
    residual_axial_ft_s2 : numpy.ndarray
        (n_times,) axial acceleration left over.
    trimmed : numpy.ndarray
        (n_times,) bool.
    """

    stage: int
    time_s: np.ndarray
    names: tuple
    command: np.ndarray
    residual_moment_ft_lbf: np.ndarray
    residual_axial_ft_s2: np.ndarray
    trimmed: np.ndarray

    def __post_init__(self):
        for name in ("time_s", "command", "residual_moment_ft_lbf", "residual_axial_ft_s2", "trimmed"):
            getattr(self, name).setflags(write=False)

    def initial_at(self, time_s: float, names: Sequence[str]) -> np.ndarray:
        """Commands at ``time_s`` (linear in time) in the order ``names``; unknown names start at 0."""
        column = {n: i for i, n in enumerate(self.names)}
        return np.array([np.interp(time_s, self.time_s, self.command[:, column[n]]) if n in column else 0.0
                         for n in names])

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (angles stay in rad, as named)."""
        return {"stage": self.stage, "time_s": self.time_s.tolist(), "names": list(self.names),
                "command": self.command.tolist(), "residual_moment_ft_lbf": self.residual_moment_ft_lbf.tolist(),
                "residual_axial_ft_s2": self.residual_axial_ft_s2.tolist(), "trimmed": self.trimmed.tolist()}


def trim_history_from_json(data, source="trim file"):
    """Read a :class:`TrimHistory` back from :meth:`TrimHistory.to_json` output (a saved trim file)."""
    keys = ("stage", "time_s", "names", "command", "residual_moment_ft_lbf", "residual_axial_ft_s2", "trimmed")
    missing = [k for k in keys if not isinstance(data, dict) or k not in data]
    if missing:
        raise DatasetError(source, "", f"a file without {', '.join(missing)}",
                           f"a trim file written by robustlv static (keys {', '.join(keys)})")
    time, command = np.asarray(data["time_s"], float), np.asarray(data["command"], float)
    if command.shape != (len(time), len(data["names"])) or np.any(np.diff(time) <= 0):
        raise DatasetError(source, "command", f"a {command.shape} table over {len(time)} times",
                           f"{len(time)} rows of {len(data['names'])} commands over increasing times")
    return TrimHistory(stage=int(data["stage"]), time_s=time, names=tuple(data["names"]), command=command,
                       residual_moment_ft_lbf=np.asarray(data["residual_moment_ft_lbf"], float),
                       residual_axial_ft_s2=np.asarray(data["residual_axial_ft_s2"], float),
                       trimmed=np.asarray(data["trimmed"], bool))


def load_trim(path: str | os.PathLike[str]) -> TrimHistory:
    """Read a saved trim (JSON written from :meth:`TrimHistory.to_json`)."""
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as exc:
        raise DatasetError(path, "", f"a file that cannot be read as JSON ({exc})",
                           "a trim file written by robustlv static") from None
    return trim_history_from_json(data, source=path)


def trim_along(data: StageData, times_s: Sequence[float] | None = None,
               previous: TrimHistory | None = None) -> TrimHistory:
    """Trim at every trajectory time (or at ``times_s``), each from the previous trim if given.

    Returns
    -------
    TrimHistory
    """
    times = np.array(data.trajectory.time_s if times_s is None else times_s, float)
    torque = data.trajectory.disturbance_torque_ft_lbf
    names = static_effectors(slice_at(data, times[0])).names
    solutions = [trim_slice(slice_at(data, t), torque,
                            previous.initial_at(t, names) if previous is not None else None) for t in times]
    return TrimHistory(stage=data.stage, time_s=times, names=names,
                       command=np.array([s.command for s in solutions]),
                       residual_moment_ft_lbf=np.array([s.residual_moment_ft_lbf for s in solutions]),
                       residual_axial_ft_s2=np.array([s.residual[3] for s in solutions]),
                       trimmed=np.array([s.trimmed for s in solutions]))
