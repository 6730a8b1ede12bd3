"""Non-linear electro-mechanical gimbal actuator: limits, Coulomb friction, position-measurement noise (reference 6.3).

Per gimbal plane ``a`` of TVC engine ``i``, the linear actuator of
:mod:`robustlv.vehicle.actuator` with its non-linearities:

* command ``u = clip(delta_cmd + n, -delta_max, +delta_max)`` with ``n`` the
  position-measurement noise (seeded, held over each sample period) and
  ``delta_max`` the engine's ``max_deflection_deg``;
* shaft ``x' = clip(k (R u - x), -R rate_max, +R rate_max)``, the rate limit
  ``Actuator.rate_limit_deg_s`` on the shaft stroke rate;
* input torque on the nozzle ``T_in = K_T (x / R - delta) + c (x'/R - delta') + T_load``;
* Coulomb friction at the gimbal (reference 6.3, "gimbal" function): stuck,
  the nozzle stays (``delta'' = 0``) until ``|T_in|`` exceeds the static
  friction ``T_st``; sliding, ``I_e delta'' = T_in - T_dyn sign(delta')`` with the
  dynamic friction ``T_dyn``; when the rate reverses within a sample period and
  ``|T_in| <= T_st`` the rate is reset to zero and the nozzle sticks.

With the limits off, no friction and no noise this is the linear actuator
exactly. Signals: input ``d<a>_<i>_cmd`` (rad) and ``torque_<a>_<i>`` (ft lbf);
states ``x<a>_<i>`` (ft), ``d<a>_<i>`` (rad), ``d<a>_<i>_rate`` (rad/s); outputs
``d<a>_<i>`` (rad) and ``dd<a>_<i>`` (rad/s^2) for the vehicle's tail-wags-dog inputs.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.errors import DatasetError
from robustlv.sim.errors import SimulationError
from robustlv.vehicle.effectors import gimbal_planes


@dataclasses.dataclass(frozen=True)
class GimbalActuators:
    """The gimbal planes of a slice's TVC engines as one simulation block (:mod:`robustlv.sim.simulator`).

    Every attribute but ``seed`` and ``period_s`` is an array over the planes, in the order of ``gimbals``.

    Attributes
    ----------
    gimbals : tuple of str
        ``d<a>_<i>`` of each plane.
    loop_gain_per_s, moment_arm_ft, stiffness_ft_lbf_rad, inertia_slug_ft2, damping_ft_lbf_s_rad : numpy.ndarray
        ``k``, ``R``, ``K_T``, ``I_e`` and ``c`` of the module docstring.
    max_deflection_rad, rate_limit_rad_s : numpy.ndarray
        Limits; ``inf`` for none.
    static_friction_ft_lbf, dynamic_friction_ft_lbf : numpy.ndarray
        ``T_st`` and ``T_dyn``.
    noise_rad : numpy.ndarray
        Standard deviation of the position-measurement noise.
    seed : int
        Seed of the noise; the samples at ``t = k period_s`` are drawn from ``(seed, k)``.
    period_s : float
        Sample period of the friction logic and the noise (s).
    """

    gimbals: tuple
    loop_gain_per_s: np.ndarray
    moment_arm_ft: np.ndarray
    stiffness_ft_lbf_rad: np.ndarray
    inertia_slug_ft2: np.ndarray
    damping_ft_lbf_s_rad: np.ndarray
    max_deflection_rad: np.ndarray
    rate_limit_rad_s: np.ndarray
    static_friction_ft_lbf: np.ndarray
    dynamic_friction_ft_lbf: np.ndarray
    noise_rad: np.ndarray
    seed: int = 0
    period_s: float = 0.005

    name = "gimbal_actuators"

    @property
    def states(self) -> tuple[str, ...]:
        return tuple(x for g in self.gimbals for x in (f"x{g[1:]}", g, f"{g}_rate"))

    @property
    def inputs(self) -> tuple[str, ...]:
        return tuple(f"{g}_cmd" for g in self.gimbals) + tuple(f"torque_{g[1:]}" for g in self.gimbals)

    @property
    def outputs(self) -> tuple[str, ...]:
        return tuple(self.gimbals) + tuple(f"d{g}" for g in self.gimbals)

    @property
    def friction(self) -> bool:
        return bool(np.any(self.static_friction_ft_lbf > 0) or np.any(self.dynamic_friction_ft_lbf > 0))

    @property
    def sample_s(self) -> float | None:
        return self.period_s if (self.friction or np.any(self.noise_rad > 0)) else None

    def initial_state(self) -> np.ndarray:
        return np.zeros(3 * len(self.gimbals))

    def initial_mode(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(stuck, sliding direction, noise sample) per plane; a gimbal with friction starts stuck."""
        n = len(self.gimbals)
        stuck = (self.static_friction_ft_lbf > 0) | (self.dynamic_friction_ft_lbf > 0)
        return (stuck, np.zeros(n), np.zeros(n))

    def _torque_and_stroke_rate(self, x, u, noise):
        n = len(self.gimbals)
        stroke, delta, rate = x[0::3], x[1::3], x[2::3]
        command = np.clip(u[:n] + noise, -self.max_deflection_rad, self.max_deflection_rad)
        limit = self.moment_arm_ft * self.rate_limit_rad_s
        stroke_rate = np.clip(self.loop_gain_per_s * (self.moment_arm_ft * command - stroke), -limit, limit)
        torque = (self.stiffness_ft_lbf_rad * (stroke / self.moment_arm_ft - delta)
                  + self.damping_ft_lbf_s_rad * (stroke_rate / self.moment_arm_ft - rate) + u[n:])
        return torque, stroke_rate

    def _acceleration(self, torque, mode):
        stuck, direction, _ = mode
        return np.where(stuck, 0.0, (torque - self.dynamic_friction_ft_lbf * direction) / self.inertia_slug_ft2)

    def derivative(self, t: float, x: np.ndarray, u: np.ndarray,
               mode: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
        torque, stroke_rate = self._torque_and_stroke_rate(x, u, mode[2])
        xdot = np.empty_like(x)
        xdot[0::3], xdot[1::3], xdot[2::3] = stroke_rate, np.where(mode[0], 0.0, x[2::3]), \
            self._acceleration(torque, mode)
        return xdot

    def output(self, t: float, x: np.ndarray, u: np.ndarray,
           mode: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
        torque, _ = self._torque_and_stroke_rate(x, u, mode[2])
        return np.concatenate([x[1::3], self._acceleration(torque, mode)])

    def feedthrough(self, mode: tuple[np.ndarray, np.ndarray, np.ndarray]) -> np.ndarray:
        """d(outputs)/d(inputs): ``delta''`` per load torque ``1 / I_e`` while sliding (the command enters through
        the shaft state and the damper; its direct part ``c k / I_e`` holds inside the limits)."""
        n = len(self.gimbals)
        sliding = ~np.asarray(mode[0], bool)
        h = np.zeros((2 * n, 2 * n))
        idx = np.arange(n)
        h[n + idx, n + idx] = np.where(sliding, 1.0 / self.inertia_slug_ft2, 0.0)
        h[n + idx, idx] = np.where(sliding, self.damping_ft_lbf_s_rad * self.loop_gain_per_s / self.inertia_slug_ft2,
                                   0.0)
        return h

    def update(self, k: int, t: float, x: np.ndarray, u: np.ndarray, mode: tuple[np.ndarray, np.ndarray, np.ndarray]
           ) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Friction logic (module docstring) and new noise samples at ``t = k period_s``."""
        n = len(self.gimbals)
        noise = self.noise_rad * np.random.default_rng([self.seed, k]).standard_normal(n)
        torque, _ = self._torque_and_stroke_rate(x, u, noise)
        stuck, direction, _ = mode
        rate = x[2::3]
        has_friction = (self.static_friction_ft_lbf > 0) | (self.dynamic_friction_ft_lbf > 0)
        breaks = stuck & (np.abs(torque) > self.static_friction_ft_lbf)
        stopped = ~stuck & (rate * direction <= 0)
        holds = np.abs(torque) <= self.static_friction_ft_lbf
        sticks = has_friction & stopped & holds
        new_stuck = has_friction & ((stuck & ~breaks) | sticks)
        turning = np.where(rate != 0, np.sign(rate), np.sign(torque))
        new_direction = np.where(breaks, np.sign(torque), np.where(stopped & ~holds, turning, direction))
        new_direction = np.where(new_stuck, 0.0, new_direction)
        x = x.copy()
        x[2::3] = np.where(new_stuck, 0.0, rate)
        return x, (new_stuck, new_direction, noise)


def gimbal_actuators(dataset: SliceDataset, *, limits: bool = True, friction: bool = True, noise_deg: float = 0.0,
                     seed: int = 0, period_s: float = 0.005) -> GimbalActuators:
    """The non-linear actuators of every gimbal plane of the slice's TVC engines, in the vehicle's order.

    Parameters
    ----------
    dataset : SliceDataset
        Its ``actuator`` (loop gain, stiffnesses, moment arm, rocking damping, rate limit,
        friction) and its engines (``max_deflection_deg``, ``nozzle_inertia_slug_ft2``).
    limits, friction : bool
        Apply the position and rate limits, the Coulomb friction.
    noise_deg : float
        Standard deviation of the position-measurement noise (deg).
    seed : int
        Seed of the noise.
    period_s : float
        Sample period of the friction logic and the noise (s).

    Returns
    -------
    GimbalActuators
    """
    actuator = dataset.actuator
    if actuator is None:
        raise DatasetError(dataset.source, "actuator", "no [actuator] table", "the gimbal actuator data")
    if noise_deg < 0 or period_s <= 0:
        raise SimulationError("gimbal actuators", f"noise {noise_deg:g} deg and sample period {period_s:g} s",
                              "a non-negative noise and a positive period")
    stiffness = actuator.combined_stiffness()
    rows = []
    for i, engine in enumerate(dataset.tvc_engines, start=1):
        if engine.nozzle_inertia_slug_ft2 <= 0:
            raise DatasetError(dataset.source, f"engines[{engine.name}].nozzle_inertia_slug_ft2",
                               f"{engine.nozzle_inertia_slug_ft2:g}", "the positive inertia of the gimballing engine")
        damping = 2.0 * actuator.rocking_damping * np.sqrt(stiffness * engine.nozzle_inertia_slug_ft2)
        for plane, _ in gimbal_planes(engine):
            rows.append((f"d{plane}_{i}", actuator.loop_gain_per_s, actuator.moment_arm_ft, stiffness,
                         engine.nozzle_inertia_slug_ft2, damping,
                         np.radians(engine.max_deflection_deg) if limits else np.inf,
                         np.radians(actuator.rate_limit_deg_s) if limits else np.inf,
                         actuator.static_friction_ft_lbf if friction else 0.0,
                         actuator.dynamic_friction_ft_lbf if friction else 0.0, np.radians(noise_deg)))
    columns = list(zip(*rows))
    return GimbalActuators(tuple(columns[0]), *(np.array(c, float) for c in columns[1:]), seed=seed,
                           period_s=period_s)
