"""Run a :class:`~robustlv.sim.scenario.Scenario` on a slice: build the loop and blocks, the inputs, simulate."""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.sim.errors import SimulationError
from robustlv.sim.gimbal import gimbal_actuators
from robustlv.sim.gusts import dryden_gust, gust_pulse
from robustlv.sim.history import TimeHistory
from robustlv.sim.loop import simulation_loop
from robustlv.sim.pendulum import pendulum_angles, spherical_pendulums
from robustlv.sim.rcs import reaction_control
from robustlv.sim.scenario import Scenario
from robustlv.sim.simulator import simulate
from robustlv.sim.slosh import spring_mass_slosh

ATTITUDES = ("phi", "theta", "psi")
RTOL, ATOL = 1e-6, 1e-9


def scenario_dataset(dataset, scenario):
    """The slice with the scenario's slosh damping ratios."""
    names = [t.name for t in dataset.slosh]
    unknown = sorted(set(scenario.slosh_damping) | set(scenario.pendulum) | set(scenario.pendulum_length_ft))
    unknown = [n for n in unknown if n not in names]
    if unknown:
        raise SimulationError(f"scenario {scenario.name} on {dataset.name}", f"the tanks {unknown}",
                              f"tanks among {names}")
    tanks = tuple(dataclasses.replace(t, damping=float(scenario.slosh_damping.get(t.name, t.damping)))
                  for t in dataset.slosh)
    return dataclasses.replace(dataset, slosh=tanks)


def scenario_blocks(dataset, scenario):
    """The non-linear blocks the scenario wraps around the loop."""
    blocks = []
    if scenario.actuators == "nonlinear":
        blocks.append(gimbal_actuators(dataset, friction=scenario.friction, noise_deg=scenario.actuator_noise_deg,
                                       seed=scenario.seed, period_s=scenario.actuator_period_s))
    if scenario.roll == "rcs":
        blocks.append(reaction_control(dataset, deadband_deg=scenario.rcs_deadband_deg,
                                       hysteresis_deg=scenario.rcs_hysteresis_deg,
                                       rate_gain_s=scenario.rcs_rate_gain_s, period_s=scenario.rcs_period_s))
    if scenario.slosh == "spring-mass":
        blocks += spring_mass_slosh(dataset)
    elif scenario.slosh == "pendulum":
        initial = {tank: (np.radians(a.get("theta0_deg", 0.0)), np.radians(a.get("phi0_deg", 0.0)),
                          np.radians(a.get("theta_dot0_deg_s", 0.0)), np.radians(a.get("spin_deg_s", 0.0)))
                   for tank, a in scenario.pendulum.items()}
        blocks += spherical_pendulums(dataset, length_ft=scenario.pendulum_length_ft, initial=initial)
    return tuple(blocks)


def scenario_inputs(dataset, scenario, time_s):
    """Commands (rad) and gust (ft/s) over ``time_s``."""
    inputs = {}
    for name, value in zip(("phi_cmd", "theta_cmd", "psi_cmd"), scenario.commands_deg):
        if value:
            inputs[name] = np.where(time_s >= scenario.command_time_s, np.radians(value), 0.0)
    gust = np.zeros_like(time_s)
    if scenario.gust_pulse_ft_s:
        gust += gust_pulse(time_s, velocity_ft_s=scenario.gust_pulse_ft_s, start_s=scenario.gust_start_s,
                           length_s=scenario.gust_length_s)
    if scenario.random_gust_sigma_ft_s:
        gust += dryden_gust(time_s, sigma_ft_s=scenario.random_gust_sigma_ft_s,
                            length_ft=scenario.random_gust_length_ft,
                            velocity_ft_s=dataset.flight.velocity_ft_s, seed=scenario.seed)
    if np.any(gust):
        inputs["gust"] = gust
    return inputs


def run_scenario(dataset: SliceDataset, scenario: Scenario, *, duration_s: float | None = None) -> TimeHistory:
    """Simulate ``scenario`` on the slice.

    Returns
    -------
    TimeHistory
        The loop's outputs, the block signals and states, the given inputs, and for pendulums
        ``pendulum_<tank>_theta``, ``pendulum_<tank>_phi_dot`` (rad, rad/s).
    """
    duration = scenario.duration_s if duration_s is None else duration_s
    if duration <= 0:
        raise SimulationError(f"scenario {scenario.name}", f"a duration of {duration:g} s", "a positive duration")
    dataset = scenario_dataset(dataset, scenario)
    slosh = {"internal": "internal", "spring-mass": "external", "pendulum": "external", "none": "none"}
    loop = simulation_loop(dataset, slosh=slosh[scenario.slosh],
                           actuators="external" if scenario.actuators == "nonlinear" else "linear",
                           roll=scenario.roll, flex=scenario.flex)
    time_s = np.linspace(0.0, duration, int(round(duration / scenario.output_step_s)) + 1)
    initial = {a: np.radians(v) for a, v in zip(ATTITUDES, scenario.initial_attitude_deg) if v}
    blocks = scenario_blocks(dataset, scenario)
    history = simulate(loop, time_s, inputs=scenario_inputs(dataset, scenario, time_s), blocks=blocks,
                       initial=initial, rtol=RTOL, atol=ATOL)
    extra_names, extra = [], []
    for blk in blocks:
        if blk.name.startswith("pendulum_"):
            theta, _, _, phi_dot = pendulum_angles(blk.length_ft, *(history[s] for s in blk.states))
            extra_names += [f"pendulum_{blk.tank}_theta", f"pendulum_{blk.tank}_phi_dot"]
            extra += [theta, phi_dot]
    if not extra:
        return history
    return TimeHistory(history.time_s.copy(), history.names + tuple(extra_names),
                       np.vstack([history.values] + extra))
