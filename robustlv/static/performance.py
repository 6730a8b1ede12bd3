"""Static performance along the trajectory under worst-case dispersions.

At every trajectory time, with the dispersions ``alpha_max``, ``beta_max``
(added to the nominal alpha_0, beta_0) and a gust ``v_g``:

- static stability: ``M_alpha``, ``N_beta`` (:mod:`robustlv.static.stability`), the
  time to double ``T2 = ln 2 / sqrt(M_alpha)`` (pitch) and ``ln 2 / sqrt(-N_beta)``
  (yaw) and its inverse ``1 / T2`` (0 when stable);
- loading, defined plainly as dynamic pressure times incidence, psf-deg:
  ``Q-alpha = Qbar (|alpha_0| + alpha_max)``, ``Q-beta = Qbar (|beta_0| + beta_max)``,
  the combined value ``Qbar eta`` with the total incidence ``eta = arccos(cos a cos b)``
  of those two, and the combined value with the gust incidence ``atan(v_g / V)`` added to
  both planes (the reference document's 450 psf-deg at max-Q does not follow from its own
  530 psf x 4 deg, about 2,100, and is not used);
- control authority needed: the acceleration the effectors must supply to balance the
  aerodynamic and external moments at ``alpha_0 +- alpha_max`` (pitch),
  ``beta_0 +- beta_max`` (yaw) and nominal (roll), divided by the largest acceleration
  the mixing reaches in that direction (:func:`robustlv.static.mixing.control_authority`);
  for a diagonal inertia this is the TVC moment needed over the maximum TVC moment;
- the largest angular accelerations the mixing reaches, both directions;
- Cn-beta-dynamic and the normalised LCDP (:mod:`robustlv.static.stability`).
"""

from __future__ import annotations

import dataclasses
import math
import types
from collections.abc import Sequence

import numpy as np

from robustlv.errors import RobustlvError
from robustlv.static.condition import StageData, at_incidence, slice_at
from robustlv.static.effectors import static_effectors
from robustlv.static.mixing import control_authority, static_mixing
from robustlv.static.stability import cn_beta_dynamic, incidence_partials, lateral_control_departure, time_to_double
from robustlv.static.trim import disturbance_accelerations


@dataclasses.dataclass(frozen=True, kw_only=True)
class Dispersions:
    """Worst-case disturbances of the static analysis (defaults: reference document section 1.1)."""

    alpha_max_deg: float = 4.0
    beta_max_deg: float = 4.0
    gust_ft_s: float = 30.0

    def __post_init__(self):
        for name, high in (("alpha_max_deg", 30.0), ("beta_max_deg", 30.0), ("gust_ft_s", math.inf)):
            value = getattr(self, name)
            if not 0.0 <= value < high:
                raise RobustlvError(f"dispersion {name} = {value:g} is not usable; expected a value from 0 "
                                    f"to below {high:g}.")


COLUMNS = {
    "time_s": "s", "mach": "-", "qbar_psf": "psf", "alpha_deg": "deg",
    "m_alpha_per_s2": "1/s^2", "n_beta_per_s2": "1/s^2",
    "t2_pitch_s": "s", "t2_yaw_s": "s", "t2_inverse_pitch_per_s": "1/s", "t2_inverse_yaw_per_s": "1/s",
    "q_alpha_psf_deg": "psf deg", "q_beta_psf_deg": "psf deg", "q_total_psf_deg": "psf deg",
    "gust_incidence_deg": "deg", "q_total_with_gust_psf_deg": "psf deg",
    "authority_roll": "-", "authority_pitch_plus": "-", "authority_pitch_minus": "-",
    "authority_yaw_plus": "-", "authority_yaw_minus": "-",
    "max_roll_accel_rad_s2": "rad/s^2", "min_roll_accel_rad_s2": "rad/s^2",
    "max_pitch_accel_rad_s2": "rad/s^2", "min_pitch_accel_rad_s2": "rad/s^2",
    "max_yaw_accel_rad_s2": "rad/s^2", "min_yaw_accel_rad_s2": "rad/s^2",
    "cn_beta_dynamic_per_rad": "1/rad", "lcdp": "-",
}


@dataclasses.dataclass(frozen=True)
class StaticPerformance:
    """Static performance along a trajectory: one array per column of :data:`COLUMNS` (units there).

    ``columns`` is a read-only mapping of read-only arrays. ``authority_*`` are fractions of
    the maximum (1 = all of it); ``t2_*`` are infinite where the vehicle is statically stable.
    """

    stage: int
    dispersions: Dispersions
    columns: dict

    def __getitem__(self, name):
        return self.columns[name]

    def worst(self, name: str, largest: bool = True) -> tuple[float, float]:
        """(time_s, value) where column ``name`` is largest (or smallest)."""
        values = self.columns[name]
        i = int(np.nanargmax(values) if largest else np.nanargmin(values))
        return float(self.columns["time_s"][i]), float(values[i])


def _fraction(needed, positive, negative):
    """|needed| over the authority in needed's direction (0 when nothing is needed)."""
    available = positive if needed > 0 else -negative
    if needed == 0:
        return 0.0
    return abs(needed) / available if available > 0 else math.inf


def performance_at(data: StageData, time_s: float, dispersions: Dispersions = Dispersions()) -> dict[str, float]:
    """One row of :class:`StaticPerformance` columns at ``time_s`` (see the module docstring)."""
    nominal = slice_at(data, time_s)
    flight = nominal.flight
    torque = data.trajectory.disturbance_torque_ft_lbf
    effectors = static_effectors(nominal)
    mixing = static_mixing(nominal, effectors)
    authority = control_authority(effectors, mixing)
    per_alpha, per_beta, _, _ = incidence_partials(nominal)
    m_alpha, n_beta = float(per_alpha[1]), float(per_beta[2])
    a0, b0 = abs(flight.alpha_deg), abs(flight.beta_deg)
    a_max, b_max = a0 + dispersions.alpha_max_deg, b0 + dispersions.beta_max_deg
    gust = math.degrees(math.atan2(dispersions.gust_ft_s, max(flight.velocity_ft_s, 0.0)))

    def total(a_deg, b_deg):
        return math.degrees(math.acos(math.cos(math.radians(a_deg)) * math.cos(math.radians(b_deg))))

    def needed(axis, alpha_deg=flight.alpha_deg, beta_deg=flight.beta_deg):
        return -disturbance_accelerations(at_incidence(data, nominal, alpha_deg, beta_deg), torque)[axis]

    def fraction(axis, value):
        return _fraction(value, authority.positive[axis], authority.negative[axis])

    row = {"time_s": flight.time_s, "mach": flight.mach, "qbar_psf": flight.qbar_psf, "alpha_deg": flight.alpha_deg,
           "m_alpha_per_s2": m_alpha, "n_beta_per_s2": n_beta,
           "t2_pitch_s": time_to_double(m_alpha), "t2_yaw_s": time_to_double(-n_beta)}
    row["t2_inverse_pitch_per_s"] = 1.0 / row["t2_pitch_s"]
    row["t2_inverse_yaw_per_s"] = 1.0 / row["t2_yaw_s"]
    row.update({"q_alpha_psf_deg": flight.qbar_psf * a_max, "q_beta_psf_deg": flight.qbar_psf * b_max,
                "q_total_psf_deg": flight.qbar_psf * total(a_max, b_max), "gust_incidence_deg": gust,
                "q_total_with_gust_psf_deg": flight.qbar_psf * total(a_max + gust, b_max + gust)})
    alpha0, beta0 = flight.alpha_deg, flight.beta_deg
    row.update({
        "authority_roll": fraction(0, needed(0)),
        "authority_pitch_plus": fraction(1, needed(1, alpha_deg=alpha0 + dispersions.alpha_max_deg)),
        "authority_pitch_minus": fraction(1, needed(1, alpha_deg=alpha0 - dispersions.alpha_max_deg)),
        "authority_yaw_plus": fraction(2, needed(2, beta_deg=beta0 + dispersions.beta_max_deg)),
        "authority_yaw_minus": fraction(2, needed(2, beta_deg=beta0 - dispersions.beta_max_deg)),
    })
    for k, axis in enumerate(("roll", "pitch", "yaw")):
        row[f"max_{axis}_accel_rad_s2"] = float(authority.positive[k])
        row[f"min_{axis}_accel_rad_s2"] = float(authority.negative[k])
    achieved = effectors.partials @ mixing[:, 0]
    row["cn_beta_dynamic_per_rad"] = cn_beta_dynamic(nominal)
    row["lcdp"] = lateral_control_departure(nominal, achieved[2], achieved[0])
    return row


def static_performance(data: StageData, dispersions: Dispersions = Dispersions(),
                       times_s: Sequence[float] | None = None) -> StaticPerformance:
    """Static performance at every trajectory time (or at ``times_s``).

    Returns
    -------
    StaticPerformance
    """
    times = data.trajectory.time_s if times_s is None else times_s
    rows = [performance_at(data, t, dispersions) for t in times]
    columns = {}
    for name in COLUMNS:
        columns[name] = np.array([row[name] for row in rows], float)
        columns[name].setflags(write=False)
    return StaticPerformance(stage=data.stage, dispersions=dispersions, columns=types.MappingProxyType(columns))
