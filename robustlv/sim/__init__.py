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
from robustlv.sim.history import TimeHistory, read_csv
from robustlv.sim.loop import simulation_loop
from robustlv.sim.simulator import simulate

__all__ = ["GimbalActuators", "SimulationError", "TimeHistory", "gimbal_actuators", "read_csv", "simulate",
           "simulation_loop"]
