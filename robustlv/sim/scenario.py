"""Simulation scenarios as data: named built-ins and a small TOML file format.

A scenario file holds the fields of :class:`Scenario` at the top level, with
per-tank tables for the slosh::

    name = "t350-spin"
    title = "T350, LOX pendulum spinning at 200 deg/s"
    duration_s = 30.0
    commands_deg = [5.0, 5.0, -5.0]          # roll, pitch, yaw steps at command_time_s
    initial_attitude_deg = [-1.0, -2.0, 2.0]
    actuators = "nonlinear"                  # or "linear"
    roll = "rcs"                             # or "fcs"
    slosh = "pendulum"                       # "internal", "spring-mass", "pendulum" or "none"

    [slosh_damping]                          # damping ratio per tank, instead of the slice's
    LOX = 0.01

    [pendulum.LOX]                           # initial pendulum angles and spin rate
    theta0_deg = 10.0
    phi0_deg = 0.0
    spin_deg_s = 200.0

Unknown keys are errors with a suggestion.
"""

from __future__ import annotations

import dataclasses
import difflib
import os
import pathlib
import tomllib

from robustlv.errors import DatasetError

CHOICES = {"actuators": ("linear", "nonlinear"), "roll": ("fcs", "rcs"),
           "slosh": ("internal", "spring-mass", "pendulum", "none")}
PENDULUM_KEYS = ("theta0_deg", "phi0_deg", "theta_dot0_deg_s", "spin_deg_s")


@dataclasses.dataclass(frozen=True)
class Scenario:
    """What to simulate on a slice. Angles in deg, times in s, gusts in ft/s (names say so).

    Attributes
    ----------
    name, title : str
    duration_s, output_step_s : float
        Span and spacing of the time history.
    commands_deg : tuple
        Roll, pitch, yaw attitude-command steps, applied at ``command_time_s``.
    command_time_s : float
    initial_attitude_deg : tuple
        Initial roll, pitch, yaw attitude.
    gust_pulse_ft_s, gust_start_s, gust_length_s : float
        A (1 - cos) wind-gust pulse of that peak (0: none).
    random_gust_sigma_ft_s, random_gust_length_ft : float
        Dryden random gust RMS and scale length (RMS 0: none).
    seed : int
        Seed of the random gust and the actuator noise.
    actuators : str
        ``linear`` or ``nonlinear`` (position and rate limits, friction, noise: :mod:`robustlv.sim.gimbal`).
    friction : bool
        Coulomb friction of the slice's actuator data in the non-linear actuators.
    actuator_noise_deg, actuator_period_s : float
        Position-measurement noise and the sample period of the friction logic.
    roll : str
        ``fcs`` (the analysis roll law through the mixing) or ``rcs`` (phase-plane RCS).
    rcs_deadband_deg, rcs_hysteresis_deg, rcs_rate_gain_s, rcs_period_s : float
        The phase plane (:mod:`robustlv.sim.rcs`).
    slosh : str
        ``internal`` (the vehicle's spring-mass states), ``spring-mass`` (the same wrapped
        externally), ``pendulum`` (spherical pendulums) or ``none``.
    slosh_damping : dict
        Tank name to damping ratio, instead of the slice's.
    pendulum : dict
        Tank name to ``{theta0_deg, phi0_deg, theta_dot0_deg_s, spin_deg_s}``.
    pendulum_length_ft : dict
        Tank name to pendulum length, instead of the length matching the slosh frequency.
    flex : bool
        Include the flex modes.
    """

    name: str
    title: str = ""
    duration_s: float = 10.0
    output_step_s: float = 0.01
    commands_deg: tuple = (0.0, 0.0, 0.0)
    command_time_s: float = 0.0
    initial_attitude_deg: tuple = (0.0, 0.0, 0.0)
    gust_pulse_ft_s: float = 0.0
    gust_start_s: float = 1.0
    gust_length_s: float = 2.0
    random_gust_sigma_ft_s: float = 0.0
    random_gust_length_ft: float = 1750.0
    seed: int = 0
    actuators: str = "linear"
    friction: bool = True
    actuator_noise_deg: float = 0.0
    actuator_period_s: float = 0.005
    roll: str = "fcs"
    rcs_deadband_deg: float = 0.5
    rcs_hysteresis_deg: float = 0.1
    rcs_rate_gain_s: float = 1.0
    rcs_period_s: float = 0.01
    slosh: str = "internal"
    slosh_damping: dict = dataclasses.field(default_factory=dict)
    pendulum: dict = dataclasses.field(default_factory=dict)
    pendulum_length_ft: dict = dataclasses.field(default_factory=dict)
    flex: bool = True


BUILT_IN = {
    "step": Scenario("step", "1 deg roll, pitch and yaw command steps, linear actuators",
                     commands_deg=(1.0, 1.0, 1.0)),
    "gust": Scenario("gust", "30 ft/s (1 - cos) wind-gust pulse", gust_pulse_ft_s=30.0),
    "random-gust": Scenario("random-gust", "Dryden random gust, 10 ft/s RMS, non-linear actuators",
                            duration_s=20.0, random_gust_sigma_ft_s=10.0, actuators="nonlinear", seed=1),
    "rcs-roll": Scenario("rcs-roll", "stage 2: phase-plane RCS roll, commands [+5, +5, -5] deg from "
                         "[-1, -2, 2] deg", duration_s=20.0, commands_deg=(5.0, 5.0, -5.0),
                         initial_attitude_deg=(-1.0, -2.0, 2.0), actuators="nonlinear", roll="rcs"),
    "slosh-t350": Scenario("slosh-t350", "stage 2 at T350: spherical-pendulum slosh, zeta 0.01, LOX spinning at "
                           "200 deg/s, RCS roll, non-linear actuators", duration_s=30.0,
                           commands_deg=(5.0, 5.0, -5.0), initial_attitude_deg=(-1.0, -2.0, 2.0),
                           actuators="nonlinear", roll="rcs", slosh="pendulum",
                           slosh_damping={"LOX": 0.01, "LH2": 0.01},
                           pendulum={"LOX": {"theta0_deg": 10.0, "phi0_deg": 0.0, "spin_deg_s": 200.0},
                                     "LH2": {"theta0_deg": 5.0, "phi0_deg": 90.0}}),
}


def _suggest(key, known):
    close = difflib.get_close_matches(key, known, n=1)
    return f' (did you mean "{close[0]}"?)' if close else ""


def scenario_from_mapping(table, source, *, name=None):
    """A :class:`Scenario` from the keys of a scenario file (module docstring)."""
    fields = {f.name: f for f in dataclasses.fields(Scenario)}
    values = {}
    for key, value in table.items():
        if key not in fields:
            raise DatasetError(source, key, f'the unknown key "{key}"',
                               f"a scenario key among {sorted(fields)}{_suggest(key, fields)}")
        default = fields[key].default if fields[key].default is not dataclasses.MISSING else None
        if key in CHOICES and value not in CHOICES[key]:
            raise DatasetError(source, key, f'"{value}"', f"one of {CHOICES[key]}")
        if key in ("commands_deg", "initial_attitude_deg"):
            if not (isinstance(value, list) and len(value) == 3
                    and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
                raise DatasetError(source, key, f"{value!r}", "three numbers: roll, pitch, yaw (deg)")
            value = tuple(float(v) for v in value)
        elif key == "pendulum":
            for tank, angles in value.items():
                if not isinstance(angles, dict):
                    raise DatasetError(source, f"pendulum.{tank}", f"{angles!r}", f"a table of {PENDULUM_KEYS}")
                for k, v in angles.items():
                    if k not in PENDULUM_KEYS:
                        raise DatasetError(source, f"pendulum.{tank}.{k}", f'the unknown key "{k}"',
                                           f"one of {PENDULUM_KEYS}{_suggest(k, PENDULUM_KEYS)}")
                    if not isinstance(v, (int, float)) or isinstance(v, bool):
                        raise DatasetError(source, f"pendulum.{tank}.{k}", f"{v!r}", "a number")
        elif key in ("slosh_damping", "pendulum_length_ft"):
            if not isinstance(value, dict) or not all(isinstance(v, (int, float)) for v in value.values()):
                raise DatasetError(source, key, f"{value!r}", "a table of tank name = number")
        elif isinstance(default, bool):
            if not isinstance(value, bool):
                raise DatasetError(source, key, f"{value!r}", "true or false")
        elif isinstance(default, (int, float)):
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise DatasetError(source, key, f"{value!r}", "a number")
            if key.endswith("_s") and key not in ("command_time_s", "gust_start_s") and value <= 0:
                raise DatasetError(source, key, f"{value!r}", "a positive time")
            value = type(default)(value)
        values[key] = value
    values.setdefault("name", name or pathlib.Path(str(source)).stem)
    return Scenario(**values)


def load_scenario(name_or_path: str | os.PathLike[str]) -> Scenario:
    """A built-in scenario by name (:data:`BUILT_IN`) or a scenario TOML file.

    Raises
    ------
    robustlv.errors.DatasetError
        For an unknown name, an unreadable file or a bad key.
    """
    if name_or_path in BUILT_IN:
        return BUILT_IN[name_or_path]
    path = pathlib.Path(name_or_path)
    if path.suffix != ".toml" or not path.is_file():
        raise DatasetError(path, "", f'no built-in scenario "{name_or_path}" and no such TOML file',
                           f"one of {sorted(BUILT_IN)}{_suggest(str(name_or_path), BUILT_IN)} or a scenario .toml file")
    try:
        table = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise DatasetError(path, "", f"invalid TOML ({exc})", "a scenario file in TOML") from None
    return scenario_from_mapping(table, path)
