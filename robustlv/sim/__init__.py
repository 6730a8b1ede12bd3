"""Time simulation: the linear closed loop with non-linear actuators, RCS phase-plane logic and slosh pendulums.

:func:`~robustlv.sim.simulator.simulate` integrates a named linear system with
blocks wrapped around it by signal names; :func:`~robustlv.sim.loop.simulation_loop`
builds the linear closed loop of a slice with the parts the blocks replace left
open; the blocks are the gimbal actuators (:mod:`~robustlv.sim.gimbal`), the RCS
(:mod:`~robustlv.sim.rcs`), the spring-mass and spherical-pendulum slosh models
(:mod:`~robustlv.sim.slosh`, :mod:`~robustlv.sim.pendulum`); gusts are in
:mod:`~robustlv.sim.gusts`, scenarios in :mod:`~robustlv.sim.scenario` and
:mod:`~robustlv.sim.run`.
"""

from robustlv.sim.errors import SimulationError
from robustlv.sim.gimbal import GimbalActuators, gimbal_actuators
from robustlv.sim.gusts import dryden_gust
from robustlv.sim.history import TimeHistory, read_csv
from robustlv.sim.loop import simulation_loop
from robustlv.sim.pendulum import SphericalPendulum, spherical_pendulums
from robustlv.sim.rcs import ReactionControl, reaction_control, select_jets
from robustlv.sim.run import run_scenario
from robustlv.sim.scenario import BUILT_IN, Scenario, load_scenario
from robustlv.sim.simulator import simulate
from robustlv.sim.slosh import SpringMassSlosh, spring_mass_slosh

__all__ = ["BUILT_IN", "GimbalActuators", "ReactionControl", "Scenario", "SimulationError", "SphericalPendulum",
           "SpringMassSlosh", "TimeHistory", "dryden_gust", "gimbal_actuators", "load_scenario", "reaction_control",
           "read_csv", "run_scenario", "select_jets", "simulate", "simulation_loop", "spherical_pendulums",
           "spring_mass_slosh"]
