"""Linear electro-mechanical gimbal actuators (reference section 6.3).

Per engine and gimbal plane ``a`` (``y`` pitch, ``z`` yaw) of TVC engine ``i``:

* shaft: a first-order position loop drives the piston stroke ``x`` (ft) toward the
  commanded stroke, ``x' = k (R delta_cmd - x)``, with ``k`` the loop gain and ``R`` the
  moment arm;
* the stroke pushes the nozzle through the three series springs (piston, backup
  structure, nozzle), combined into ``K_T`` (ft lbf/rad at the gimbal,
  :meth:`robustlv.data.Actuator.combined_stiffness`): control torque
  ``T_c = K_T (x / R - delta)``;
* nozzle: ``I_e delta'' = T_c + c (x'/R - delta') + T_load`` with ``I_e`` the engine inertia
  about the gimbal, ``T_load`` the vehicle's ``torque_<a>_<i>`` output (tail-wags-dog model)
  and ``c = 2 zeta sqrt(K_T I_e)`` the damping across the series springs for the rocking-mode
  damping ratio ``zeta`` (``robustlv.data.Actuator.rocking_damping``); the rocking mode is
  ``s^2 + 2 zeta w s + w^2`` with ``w = sqrt(K_T / I_e)``.

Signals: input ``d<a>_<i>_cmd`` (rad) and ``torque_<a>_<i>`` (ft lbf); states
``x<a>_<i>`` (ft), ``d<a>_<i>`` (rad), ``d<a>_<i>_rate`` (rad/s); outputs
``d<a>_<i>`` (rad), ``dd<a>_<i>`` (rad/s^2, the vehicle's tail-wags-dog input) and
``x<a>_<i>`` (ft).
"""

from __future__ import annotations

from typing import Literal

import control
import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.data.vehicle import Actuator, Engine
from robustlv.errors import DatasetError
from robustlv.vehicle.effectors import gimbal_planes


def actuator_matrices(actuator, engine, rocking_damping=None):
    """(A, B, C, D) of one gimbal plane; states (x, delta, delta_rate), inputs (delta_cmd, T_load),
    outputs (delta, delta'', x); ``rocking_damping`` None takes the actuator's."""
    k, arm, kt, inertia = (actuator.loop_gain_per_s, actuator.moment_arm_ft, actuator.combined_stiffness(),
                           engine.nozzle_inertia_slug_ft2)
    zeta = actuator.rocking_damping if rocking_damping is None else rocking_damping
    c = 2.0 * zeta * np.sqrt(kt * inertia)
    # x'/R = k (u - x/R) enters through the damper
    a = np.array([[-k, 0.0, 0.0], [0.0, 0.0, 1.0],
                  [(kt - c * k) / (arm * inertia), -kt / inertia, -c / inertia]])
    b = np.array([[k * arm, 0.0], [0.0, 0.0], [c * k / inertia, 1.0 / inertia]])
    c = np.array([[0.0, 1.0, 0.0], a[2], [1.0, 0.0, 0.0]])
    d = np.array([[0.0, 0.0], b[2], [0.0, 0.0]])
    return a, b, c, d


def _require_inertia(engine, source):
    if engine.nozzle_inertia_slug_ft2 <= 0:
        raise DatasetError(source, f"engines[{engine.name}].nozzle_inertia_slug_ft2",
                           f"{engine.nozzle_inertia_slug_ft2:g}",
                           "the positive inertia of the gimballing engine about its gimbal (the actuator moves it)")


def actuator_model(actuator: Actuator, engine: Engine, index: int, plane: Literal["y", "z"], *,
                   rocking_damping: float | None = None, source: str = "") -> control.StateSpace:
    """The linear actuator of one gimbal plane of TVC engine ``index`` (1-based, ``dataset.tvc_engines`` order).

    Parameters
    ----------
    actuator : robustlv.data.Actuator
    engine : robustlv.data.Engine
        The gimballed engine (its ``nozzle_inertia_slug_ft2`` is the load inertia).
    index : int
        Engine number ``i`` in the signal names.
    plane : {"y", "z"}
        Pitch (``dy``) or yaw (``dz``) gimbal.
    rocking_damping : float, optional
        Damping ratio of the nozzle rocking mode; default ``actuator.rocking_damping``.
    source : str
        Dataset file, for error messages.

    Returns
    -------
    control.StateSpace
        Inputs ``d<plane>_<i>_cmd``, ``torque_<plane>_<i>``; outputs ``d<plane>_<i>``,
        ``dd<plane>_<i>``, ``x<plane>_<i>``; the equations are in the module docstring.
    """
    _require_inertia(engine, source)
    a, b, c, d = actuator_matrices(actuator, engine, rocking_damping)
    g = f"d{plane}_{index}"
    return control.ss(a, b, c, d, states=[f"x{plane}_{index}", g, f"{g}_rate"],
                      inputs=[f"{g}_cmd", f"torque_{plane}_{index}"], outputs=[g, f"d{g}", f"x{plane}_{index}"],
                      name=f"actuator_{g}")


def actuator_bank(dataset: SliceDataset, *, rocking_damping: float | None = None) -> control.StateSpace:
    """All gimbal actuators of the slice's TVC engines in parallel (both planes where the engine gimbals).

    Block-diagonal assembly of :func:`actuator_model` for every plane of every engine in
    ``dataset.tvc_engines`` order, using ``dataset.actuator`` (and ``rocking_damping`` instead of
    its rocking-mode damping ratio when given).

    Returns
    -------
    control.StateSpace
        Inputs all ``d<a>_<i>_cmd`` then all ``torque_<a>_<i>``; outputs all ``d<a>_<i>``, then
        ``dd<a>_<i>``, then ``x<a>_<i>``.

    Raises
    ------
    robustlv.errors.DatasetError
        Without actuator data, or for a TVC engine without a positive nozzle inertia.
    """
    if dataset.actuator is None:
        raise DatasetError(dataset.source, "actuator", "no [actuator] table",
                           "the gimbal actuator data of the TVC engines")
    blocks, names = [], []
    for i, engine in enumerate(dataset.tvc_engines, start=1):
        _require_inertia(engine, dataset.source)
        for plane, _ in gimbal_planes(engine):
            blocks.append(actuator_matrices(dataset.actuator, engine, rocking_damping))
            names.append((i, plane))
    n = len(blocks)
    a = np.zeros((3 * n, 3 * n))
    b = np.zeros((3 * n, 2 * n))
    c = np.zeros((3 * n, 3 * n))
    d = np.zeros((3 * n, 2 * n))
    for j, (aj, bj, cj, dj) in enumerate(blocks):
        s = slice(3 * j, 3 * j + 3)
        a[s, s] = aj
        rows, cols = [j, n + j, 2 * n + j], [j, n + j]
        b[s, cols] = bj
        c[rows, s] = cj
        d[np.ix_(rows, cols)] = dj
    gimbals = [f"d{p}_{i}" for i, p in names]
    states = [x for (i, p), g in zip(names, gimbals) for x in (f"x{p}_{i}", g, f"{g}_rate")]
    return control.ss(a, b, c, d, states=states,
                      inputs=[f"{g}_cmd" for g in gimbals] + [f"torque_{p}_{i}" for i, p in names],
                      outputs=gimbals + [f"d{g}" for g in gimbals] + [f"x{p}_{i}" for i, p in names],
                      name=f"{dataset.name}_actuators")
