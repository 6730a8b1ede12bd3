"""Forces and moments of the effectors (gimbals, throttles, RCS jets) per unit command, and their partials.

Every effector is described by the force it puts on the vehicle at its
application point and the pure couple it adds, both per unit command, in body
axes. The moment about the CG is ``r x F + C`` with ``r`` from the CG to the
point.

Signs (right-hand rotations): an engine's thrust acts on the vehicle along the
unit vector ``d0`` of its nozzle axis (``+x`` for an untilted engine; the mount
tilts rotate ``+x`` by ``mount_pitch_deg`` about ``+y`` then ``mount_yaw_deg``
about ``+z``). A positive gimbal angle ``dy`` (``dz``) rotates the nozzle
about the body ``+y`` (``+z``) axis, so ``dF/ddy = T (e_y x d0)``: an untilted
engine aft of the CG gets ``-z`` force (up) and a negative (nose-down) pitch
moment per positive ``dy``, ``+y`` force and a negative (nose-left) yaw
moment per positive ``dz``.
"""

from __future__ import annotations

import dataclasses
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from robustlv.data.slice import SliceDataset

E_X, E_Y, E_Z = np.eye(3)


def cross3(a, b):
    """a x b of two 3-vectors (numpy.cross costs tens of microseconds per call at this size)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def cross_rows(a, b):
    """a_k x b_k row by row, for arrays of 3-vectors (``k x 3``) or one 3-vector broadcast against them."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1], a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


@dataclasses.dataclass(frozen=True)
class EffectorLoad:
    """Load one unit of an effector command puts on the vehicle.

    Attributes
    ----------
    name : str
        Signal name of the command (``dy_1``, ``throttle_9``, ``rcs_R1``, ``ddy_1``).
    point : str
        Location name (engine or jet name) where the force acts; the modal data uses it.
    position_ft : numpy.ndarray
        Application point in the vehicle frame (ft).
    force : numpy.ndarray
        Force on the vehicle per unit command (lbf per rad, per fraction of thrust, per lbf,
        per rad/s^2).
    couple : numpy.ndarray
        Pure couple on the vehicle per unit command (ft lbf per unit).
    """

    name: str
    point: str
    position_ft: np.ndarray
    force: np.ndarray
    couple: np.ndarray

    def moment_about(self, cg_ft: ArrayLike) -> np.ndarray:
        """Moment about ``cg_ft``: M = (p - cg) x F + C (ft lbf per unit command)."""
        return cross3(self.position_ft - np.asarray(cg_ft, float), self.force) + self.couple


def nozzle_axis(engine):
    """Unit vector d0 of the thrust on the vehicle: Rz(mount_yaw) Ry(mount_pitch) (1, 0, 0)."""
    a, b = np.radians(engine.mount_pitch_deg), np.radians(engine.mount_yaw_deg)
    return np.array([np.cos(a) * np.cos(b), np.cos(a) * np.sin(b), -np.sin(a)])


def gimbal_planes(engine):
    """``(("y", e_y), ("z", e_z))`` restricted to the axes the engine gimbals about."""
    planes = []
    if engine.gimbal_pitch:
        planes.append(("y", E_Y))
    if engine.gimbal_yaw:
        planes.append(("z", E_Z))
    return tuple(planes)


def gimbal_loads(dataset: SliceDataset):
    """Loads of the gimbal angles ``dy_<i>``, ``dz_<i>`` (i = 1.. in ``dataset.tvc_engines`` order).

    dF/d delta = T (e x d0) at the gimbal point, no couple.
    """
    loads = []
    for i, engine in enumerate(dataset.tvc_engines, start=1):
        d0 = nozzle_axis(engine)
        for plane, axis in gimbal_planes(engine):
            loads.append(EffectorLoad(f"d{plane}_{i}", engine.name, np.asarray(engine.position_ft, float),
                                      engine.thrust_lbf * cross3(axis, d0), np.zeros(3)))
    return loads


def tail_wags_dog_loads(dataset: SliceDataset):
    """Loads of the gimbal accelerations ``ddy_<i>``, ``ddz_<i>`` (per rad/s^2).

    The nozzle's CG, ``l_e`` aft of the gimbal on the nozzle axis, accelerates by
    ``-l_e (e x d0) ddelta``; its reaction on the vehicle at the gimbal is
    ``F = m_e l_e (e x d0) ddelta`` and the actuator's reaction couple is
    ``C = -I_e e ddelta`` (``I_e`` about the gimbal). With ``dy`` this gives
    the pitch moment ``-(m_e l_e l + I_e) ddy`` for an engine ``l`` aft of the CG.
    """
    loads = []
    for i, engine in enumerate(dataset.tvc_engines, start=1):
        d0 = nozzle_axis(engine)
        ml = engine.nozzle_mass_slug * engine.nozzle_cg_to_gimbal_ft
        for plane, axis in gimbal_planes(engine):
            loads.append(EffectorLoad(f"dd{plane}_{i}", engine.name, np.asarray(engine.position_ft, float),
                                      ml * cross3(axis, d0), -engine.nozzle_inertia_slug_ft2 * axis))
    return loads


def throttle_loads(dataset: SliceDataset, every_engine=False):
    """Loads of ``throttle_<i>`` (i = 1.. position in ``dataset.engines``) for engines with ``throttle``
    (or for every engine, the static-analysis set, with ``every_engine``).

    dF/d throttle = T d0: the command is the change of thrust as a fraction of the slice's thrust.
    """
    return [EffectorLoad(f"throttle_{i}", e.name, np.asarray(e.position_ft, float),
                         e.thrust_lbf * nozzle_axis(e), np.zeros(3))
            for i, e in enumerate(dataset.engines, start=1) if e.throttle or every_engine]


def rcs_loads(dataset: SliceDataset):
    """Loads of ``rcs_<name>``: one lbf along the jet's ``force_direction``."""
    return [EffectorLoad(f"rcs_{j.name}", j.name, np.asarray(j.position_ft, float),
                         np.asarray(j.force_direction, float), np.zeros(3)) for j in dataset.rcs_jets]


def effector_partials(dataset: SliceDataset, *, gimbals: bool = True, throttles: bool | Literal["all"] = False,
                      rcs: bool = True, axial: bool = False) -> tuple[np.ndarray, tuple[str, ...], tuple[str, ...]]:
    """Accelerations of the rigid vehicle about its CG per unit effector command.

    Solves ``J w_dot = sum_j (r_j x F_j + C_j) u_j`` for the angular accelerations
    (``J`` the full inertia tensor, products included) and, with ``axial``,
    ``a_x = F_x / m``.

    Parameters
    ----------
    dataset : SliceDataset
    gimbals, rcs : bool
        Whether the gimbal angles (rad) and the RCS jets (lbf) are columns.
    throttles : bool or "all"
        Throttles (fraction of thrust) of the engines with ``throttle`` set, or of every engine.
    axial : bool
        Add the axial-acceleration row (ft/s^2 per unit).

    Returns
    -------
    partials : numpy.ndarray
        Rows ``roll``, ``pitch``, ``yaw`` (rad/s^2 per unit) and ``axial`` if asked, one
        column per effector.
    rows, columns : tuple of str
        Demand names and effector command names.
    """
    loads = []
    if gimbals:
        loads += gimbal_loads(dataset)
    if throttles:
        loads += throttle_loads(dataset, every_engine=throttles == "all")
    if rcs:
        loads += rcs_loads(dataset)
    cg = dataset.mass.cg_ft
    moments = np.array([load.moment_about(cg) for load in loads]).reshape(-1, 3).T
    partials = np.linalg.solve(dataset.mass.inertia_matrix(), moments)
    rows = ("roll", "pitch", "yaw")
    if axial:
        forces = np.array([load.force for load in loads]).reshape(-1, 3).T
        partials = np.vstack([partials, forces[0] / dataset.mass.mass_slug])
        rows += ("axial",)
    return partials, rows, tuple(load.name for load in loads)
