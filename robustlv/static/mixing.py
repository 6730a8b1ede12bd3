"""The static-analysis mixing logic (full participation of every effector) and what it can achieve."""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.static.effectors import DEMANDS, StaticEffectors, with_trim_throttles
from robustlv.vehicle.mixing import mixing_matrix


def static_mixing(dataset: SliceDataset, effectors: StaticEffectors) -> np.ndarray:
    """Mixing matrix K (n_effectors x 4, columns roll, pitch, yaw, axial): u = K a_demanded.

    The 4-DOF static-analysis form of :func:`robustlv.vehicle.mixing.mixing_matrix` over
    every gimbal, throttle and RCS jet (weighted minimum-norm ``P K = I``). When no engine
    may throttle the axial acceleration is not controlled: K is the 3-DOF matrix with a
    zero axial column.
    """
    throttling = any(n.startswith("throttle_") for n in effectors.names)
    logic = mixing_matrix(with_trim_throttles(dataset), gimbals=True, rcs=True, throttles=throttling,
                          axial=throttling)
    rows = {name: i for i, name in enumerate(logic.commands)}
    columns = {name: k for k, name in enumerate(logic.demands)}
    matrix = np.zeros((len(effectors.names), len(DEMANDS)))
    for i, name in enumerate(effectors.names):
        for k, demand in enumerate(DEMANDS):
            if demand in columns:
                matrix[i, k] = logic.matrix[rows[name], columns[demand]]
    return matrix


@dataclasses.dataclass(frozen=True)
class ControlAuthority:
    """Largest accelerations the mixing reaches before an effector hits a limit.

    Attributes
    ----------
    positive, negative : numpy.ndarray
        Per demand (roll, pitch, yaw in rad/s^2; axial in ft/s^2): the largest achievable
        acceleration along +demand, and the most negative along -demand.
    demands : tuple of str
    """

    positive: np.ndarray
    negative: np.ndarray
    demands: tuple = DEMANDS


def control_authority(effectors: StaticEffectors, mixing: np.ndarray) -> ControlAuthority:
    """Maximum accelerations along each demand through ``mixing`` from zero command.

    For demand k the command is ``u = c K e_k``; the largest c > 0 keeping
    ``lower <= u <= upper`` is ``min_j (upper_j / K_jk if K_jk > 0 else lower_j / K_jk)``,
    and the achieved acceleration is ``c (B K e_k)_k``. The negative direction uses -c.
    """
    achieved = np.diag(effectors.partials @ mixing)
    positive, negative = [], []
    for k in range(mixing.shape[1]):
        column = mixing[:, k]
        used = np.abs(column) > 1e-12 * max(np.abs(column).max(), 1e-300)
        if not used.any():
            positive.append(0.0)
            negative.append(0.0)
            continue
        up = np.where(column > 0, effectors.upper, effectors.lower)[used] / column[used]
        down = np.where(column > 0, -effectors.lower, -effectors.upper)[used] / column[used]
        positive.append(achieved[k] * up.min())
        negative.append(-achieved[k] * down.min())
    return ControlAuthority(positive=np.array(positive), negative=np.array(negative))
