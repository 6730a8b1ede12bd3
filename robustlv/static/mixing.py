"""Full-participation effector combination for static analysis, and what it can achieve.

Replace :func:`full_participation_mixing` by the 4-DOF static variant of
``robustlv.vehicle.mixing_matrix`` when the vehicle layer provides it; the
rest of this module only needs a mixing matrix ``K`` with ``B K = I``.
"""

import dataclasses

import numpy as np

from robustlv.static.effectors import DEMANDS, StaticEffectors


def full_participation_mixing(effectors: StaticEffectors):
    """Weighted minimum-effort mixing matrix K (n x 4): u = K a_demanded.

    Solves, for every demand vector a, ``min ||S^-1 u||`` subject to ``B u = a``,
    with ``S = diag(half range)``: ``K = S pinv(B S)``. Every effector takes part
    in proportion to its full-range authority, so ``B K = I`` on the demands the
    effectors span.
    """
    scale = effectors.half_range
    return scale[:, None] * np.linalg.pinv(effectors.partials * scale[None, :])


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


def control_authority(effectors: StaticEffectors, mixing):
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
        up = np.where(column > 0, effectors.upper, effectors.lower)[used] / column[used]
        down = np.where(column > 0, -effectors.lower, -effectors.upper)[used] / column[used]
        positive.append(achieved[k] * up.min() if used.any() else 0.0)
        negative.append(-achieved[k] * down.min() if used.any() else 0.0)
    return ControlAuthority(positive=np.array(positive), negative=np.array(negative))
