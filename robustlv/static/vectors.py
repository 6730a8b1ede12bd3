"""Vector diagrams of controllability at one flight time.

Three kinds of two-component vectors, each in the lateral (roll-yaw, yaw-side)
and the pitch (pitch-normal) planes:

- authority: the accelerations reached by a demand through the mixing at its
  limit, ``+-c_max B K e_k`` (:func:`robustlv.static.mixing.control_authority`), against the
  accelerations of the dispersions ``+-beta_max dw/dbeta`` and ``+-alpha_max dw/dalpha``;
- partials: the moment and force per unit of control, ``J B K e_k / |(K e_k)_l|`` with ``l``
  the effector the demand uses most (relative to its range: per radian of a gimbal, per
  lbf of a jet), against the moment and force per radian of beta or alpha;
- mixing: the accelerations achieved for unit demands, the columns of ``B K``; they
  equal the unit demands when the mixing decouples the axes.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.static.condition import StageData, slice_at
from robustlv.static.effectors import static_effectors
from robustlv.static.mixing import control_authority, static_mixing
from robustlv.static.performance import Dispersions
from robustlv.static.stability import incidence_partials

ROLL, PITCH, YAW = 0, 1, 2
UNITS = {"dy": "rad", "dz": "rad", "throttle": "unit throttle", "rcs": "lbf"}


@dataclasses.dataclass(frozen=True)
class Vector:
    """A named vector from the origin; ``kind`` is ``control``, ``disturbance`` or ``demand``."""

    name: str
    kind: str
    components: tuple


@dataclasses.dataclass(frozen=True)
class VectorDiagram:
    """One diagram: a title, the two axis labels (with units) and its vectors."""

    name: str
    title: str
    axes: tuple
    vectors: tuple


def _pair(vector, i, j):
    return (float(vector[i]), float(vector[j]))


def vector_diagrams(data: StageData, time_s: float,
                    dispersions: Dispersions = Dispersions()) -> tuple[VectorDiagram, ...]:
    """The controllability vector diagrams of ``data`` at ``time_s`` (see the module docstring).

    Returns
    -------
    tuple of VectorDiagram
        Named ``lateral_authority``, ``yaw_side_authority``, ``lateral_partials``,
        ``yaw_side_partials``, ``lateral_mixing``, ``pitch_authority``, ``pitch_partials``,
        ``pitch_mixing``.
    """
    dataset = slice_at(data, time_s)
    effectors = static_effectors(dataset)
    mixing = static_mixing(dataset, effectors)
    authority = control_authority(effectors, mixing)
    per_alpha, per_beta, z_alpha, y_beta = incidence_partials(dataset)
    j, m = dataset.mass.inertia_matrix(), dataset.mass.mass_slug
    beta, alpha = np.radians(dispersions.beta_max_deg), np.radians(dispersions.alpha_max_deg)
    t = dataset.flight.time_s
    gust = np.arctan2(dispersions.gust_ft_s, dataset.flight.velocity_ft_s)

    def column(k):
        return mixing[:, k], effectors.partials[:3] @ mixing[:, k], effectors.lateral @ mixing[:, k]

    def control_accel(k, name):
        _, angular, linear = column(k)
        full = np.append(angular, linear)
        per_demand = 1.0 / angular[k] if angular[k] != 0 else 0.0
        return [(f"+{name} control max", full * authority.positive[k] * per_demand),
                (f"-{name} control max", full * authority.negative[k] * per_demand)]

    def per_unit(k):
        u, angular, linear = column(k)
        lead = int(np.argmax(np.abs(u) / effectors.half_range))
        unit = UNITS[effectors.names[lead].split("_")[0]]
        # Per unit of the lead effector's deflection in the sense the positive demand drives it.
        return np.append(j @ angular, m * linear) / abs(u[lead]), f"per {unit} of {effectors.names[lead]}"

    accel_beta = np.append(per_beta, (y_beta, 0.0))
    accel_alpha = np.append(per_alpha, (0.0, z_alpha))
    load_beta = np.append(j @ per_beta, (m * y_beta, 0.0))
    load_alpha = np.append(j @ per_alpha, (0.0, m * z_alpha))
    # Component indices in these 5-vectors: roll, pitch, yaw, side (y), normal (z).
    r, p, y, side, normal = 0, 1, 2, 3, 4
    diagrams = []

    def authority_diagram(name, title, axes, demands, disturbance, amplitude, label, i, k):
        vectors = [Vector(n, "control", _pair(v, i, k)) for d, dn in demands for n, v in control_accel(d, dn)]
        vectors += [Vector(f"{s}{label} disturbance", "disturbance", _pair(sign * amplitude * disturbance, i, k))
                    for s, sign in (("+", 1.0), ("-", -1.0))]
        vectors.append(Vector(f"gust {dispersions.gust_ft_s:g} ft/s", "disturbance",
                              _pair(gust * disturbance, i, k)))
        diagrams.append(VectorDiagram(name, f"{title}, t = {t:g} s", axes, tuple(vectors)))

    def partial_diagram(name, title, axes, demands, disturbance, label, i, k):
        vectors = []
        for d, dn in demands:
            load, unit = per_unit(d)
            vectors.append(Vector(f"{dn} control {unit}", "control", _pair(load, i, k)))
        vectors.append(Vector(f"per rad of {label}", "disturbance", _pair(disturbance, i, k)))
        diagrams.append(VectorDiagram(name, f"{title}, t = {t:g} s", axes, tuple(vectors)))

    def mixing_diagram(name, title, axes, demands, i, k):
        vectors = []
        for d, dn in demands:
            unit = np.zeros(5)
            unit[d] = 1.0
            _, angular, linear = column(d)
            vectors.append(Vector(f"{dn} demanded", "demand", _pair(unit, i, k)))
            vectors.append(Vector(f"{dn} achieved", "control", _pair(np.append(angular, linear), i, k)))
        diagrams.append(VectorDiagram(name, f"{title}, t = {t:g} s", axes, tuple(vectors)))

    roll_yaw = ((ROLL, "roll"), (YAW, "yaw"))
    beta_label = f"beta {dispersions.beta_max_deg:g} deg"
    alpha_label = f"alpha {dispersions.alpha_max_deg:g} deg"
    accel_axes = ("roll acceleration (rad/s^2)", "yaw acceleration (rad/s^2)")
    authority_diagram("lateral_authority", "Roll and yaw acceleration authority", accel_axes, roll_yaw,
                      accel_beta, beta, beta_label, r, y)
    authority_diagram("yaw_side_authority", "Yaw and side acceleration authority",
                      ("yaw acceleration (rad/s^2)", "side acceleration (ft/s^2)"), ((YAW, "yaw"),),
                      accel_beta, beta, beta_label, y, side)
    partial_diagram("lateral_partials", "Roll and yaw control moment partials versus beta partials",
                    ("roll moment (ft lbf/rad)", "yaw moment (ft lbf/rad)"), roll_yaw, load_beta, "beta", r, y)
    partial_diagram("yaw_side_partials", "Yaw moment and side force partials",
                    ("yaw moment (ft lbf/rad)", "side force (lbf/rad)"), ((YAW, "yaw"),), load_beta, "beta", y,
                    side)
    mixing_diagram("lateral_mixing", "Roll and yaw accelerations per acceleration demand",
                   ("roll (rad/s^2 per rad/s^2)", "yaw (rad/s^2 per rad/s^2)"), roll_yaw, r, y)
    authority_diagram("pitch_authority", "Pitch and normal acceleration authority",
                      ("pitch acceleration (rad/s^2)", "normal acceleration (ft/s^2)"), ((PITCH, "pitch"),),
                      accel_alpha, alpha, alpha_label, p, normal)
    partial_diagram("pitch_partials", "Pitch control moment and normal force partials versus alpha partials",
                    ("pitch moment (ft lbf/rad)", "normal force (lbf/rad)"), ((PITCH, "pitch"),), load_alpha,
                    "alpha", p, normal)
    mixing_diagram("pitch_mixing", "Pitch and roll accelerations per acceleration demand",
                   ("pitch (rad/s^2 per rad/s^2)", "roll (rad/s^2 per rad/s^2)"), ((PITCH, "pitch"), (ROLL, "roll")),
                   p, r)
    return tuple(diagrams)
