"""The linear part of a closed-loop simulation: vehicle, mixing logic, flight control system, optionally actuators.

The vehicle is built with tail-wags-dog (its load torques drive the
actuators) and with slosh and flex as asked. Whatever a non-linear block
replaces is left open by name:

* ``actuators="linear"``: the linear gimbal actuators of
  :func:`robustlv.vehicle.actuator_bank` are inside; ``"external"``: the
  vehicle inputs ``d<a>_<i>``, ``dd<a>_<i>`` are open and the mixing commands
  ``d<a>_<i>_cmd`` and load torques ``torque_<a>_<i>`` are outputs, for
  :mod:`robustlv.sim.gimbal`;
* ``slosh="internal"`` (spring-mass states inside the vehicle), ``"external"``
  (inputs ``fslosh_*``, ``mslosh_*``, outputs ``aslosh_*`` for
  :mod:`robustlv.sim.slosh` or :mod:`robustlv.sim.pendulum`) or ``"none"``;
* ``roll="fcs"``: the roll demand drives the mixing logic (TVC in stage 1, the
  linearised RCS in stage 2); ``"rcs"``: the RCS inputs ``rcs_<jet>`` are open
  for the phase-plane logic of :mod:`robustlv.sim.rcs` and the mixing logic
  drives only the gimbals.
"""

from __future__ import annotations

import control

from robustlv.control.analysis_law import analysis_law
from robustlv.control.fcs import FlightControlLaw, flight_control_system
from robustlv.control.plant import actuator_system, mixing_system, rigid_vehicle
from robustlv.control.signals import connect, renamed, subsystem
from robustlv.data.slice import SliceDataset
from robustlv.sim.errors import SimulationError
from robustlv.vehicle import build_model
from robustlv.vehicle.effectors import gimbal_loads

COMMANDS = ("phi_cmd", "theta_cmd", "psi_cmd")
CHOICES = {"slosh": ("internal", "external", "none"), "actuators": ("linear", "external"), "roll": ("fcs", "rcs")}


def _choose(what, value):
    if value not in CHOICES[what]:
        raise SimulationError(f"simulation loop option {what}", f'"{value}"', f"one of {CHOICES[what]}")
    return value


def gimbal_names(dataset):
    """The gimbal signals ``d<a>_<i>`` of the slice's TVC engines, in the vehicle's input order."""
    return [ld.name for ld in gimbal_loads(dataset)]


def simulation_loop(dataset: SliceDataset, *, slosh: str = "internal", actuators: str = "linear", roll: str = "fcs",
                    flex: bool = True, law: FlightControlLaw | None = None) -> control.StateSpace:
    """The closed loop of a slice with the parts that non-linear blocks replace left open (module docstring).

    Parameters
    ----------
    dataset : SliceDataset
        The slice with its actuator data and control design.
    slosh, actuators, roll : str
        See the module docstring.
    flex : bool
        Include the slice's flex modes.
    law : FlightControlLaw, optional
        Instead of :func:`robustlv.control.analysis_law.analysis_law` of the slice.

    Returns
    -------
    control.StateSpace
        Inputs: the FCS commands ``phi_cmd``, ``theta_cmd``, ``psi_cmd`` (rad) it uses, ``gust``
        (ft/s), then the open block inputs. Outputs: the vehicle's outputs, the FCS demands
        ``roll``, ``pitch``, ``yaw`` (rad/s^2), the mixing commands, and with linear actuators
        their outputs.
    """
    slosh, actuators, roll = _choose("slosh", slosh), _choose("actuators", actuators), _choose("roll", roll)
    vehicle = build_model(dataset, slosh=slosh == "internal", flex=flex, twd=True,
                          external_slosh=slosh == "external")
    law = analysis_law(dataset, rigid=rigid_vehicle(dataset)) if law is None else law
    fcs = flight_control_system(law)
    gimbals = gimbal_names(dataset)
    mixing = mixing_system(dataset)
    kept = [y for y in mixing.output_labels if not (roll == "rcs" and y.startswith("rcs_"))]
    mixing = subsystem(mixing, list(mixing.input_labels), kept, "mixing logic")
    mixing = renamed(mixing, outputs={g: f"{g}_cmd" for g in gimbals}, name="mixing")
    systems = [vehicle, mixing, fcs]
    if actuators == "linear":
        systems.append(actuator_system(dataset))
    driven = {y for s in systems for y in s.output_labels}
    commands = [c for c in COMMANDS if c in fcs.input_labels]
    open_inputs = [u for u in vehicle.input_labels if u not in driven and u != "gust"]
    outputs = list(dict.fromkeys(y for s in systems for y in s.output_labels))
    return connect(systems, commands + ["gust"] + open_inputs, outputs, name=f"{dataset.name}_simulation")

