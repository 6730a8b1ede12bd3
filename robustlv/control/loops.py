"""Closed loops and broken loops of plant and flight control system, joined by signal names.

A loop is broken at an acceleration demand (``roll``, ``pitch`` or ``yaw``)
where it enters the mixing logic, the other two loops closed. The broken loop
is returned as the loop transfer ``L = -(FCS demand) / (injected demand)`` so
that closing it with unit negative feedback, ``1 / (1 + L)``, gives the
closed loop back; margins are those of L.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import control

from robustlv.control.analysis_law import analysis_law
from robustlv.control.errors import ControlError
from robustlv.control.fcs import DEMANDS, FlightControlLaw, flight_control_system
from robustlv.control.filters import gain_block
from robustlv.control.plant import actuator_system, assemble_plant, mixing_system, rigid_vehicle
from robustlv.control.signals import connect, renamed
from robustlv.data.slice import SliceDataset

COMMANDS = ("phi_cmd", "theta_cmd", "psi_cmd")
CLOSED_LOOP_OUTPUTS = ("phi", "theta", "psi", "p", "q", "r", "alpha", "beta", "qalpha", "qbeta")


def _scaled_fcs(fcs, loop_gains):
    """FCS with each demand multiplied by ``loop_gains[demand]`` (for margin checks)."""
    if not loop_gains:
        return fcs
    unknown = [d for d in loop_gains if d not in fcs.output_labels]
    if unknown:
        raise ControlError("loop gains", f"demands {unknown}", f"FCS demands {list(fcs.output_labels)}")
    raw = renamed(fcs, outputs={d: f"{d}_unscaled" for d in loop_gains})
    scale = gain_block([[loop_gains[d] if d == e else 0.0 for e in loop_gains] for d in loop_gains],
                       [f"{d}_unscaled" for d in loop_gains], list(loop_gains), "loop_gains")
    return connect([raw, scale], list(raw.input_labels), list(fcs.output_labels), name="fcs")


def _components(vehicle, dataset, law):
    law = analysis_law(dataset, rigid=rigid_vehicle(dataset)) if law is None else law
    plant = assemble_plant(vehicle, mixing_system(dataset), actuator_system(dataset))
    return plant, flight_control_system(law)


def _check_signals(names, available, what):
    missing = [n for n in names if n not in available]
    if missing:
        raise ControlError(what, f"no signals {missing}", f"signals among {sorted(available)}")


def join(plant: control.StateSpace, fcs: control.StateSpace, *, inputs: Sequence[str], outputs: Sequence[str],
         loop_gains: Mapping[str, float] | None = None, name: str = "closed_loop") -> control.StateSpace:
    """Plant and FCS connected by names: every FCS input is the plant output of that name, and back.

    Parameters
    ----------
    plant : control.StateSpace
        From :func:`robustlv.control.plant.assemble_plant`.
    fcs : control.StateSpace
        From :func:`robustlv.control.fcs.flight_control_system`.
    inputs, outputs : sequence of str
        External signals of the result: FCS commands and plant inputs; any plant, FCS or demand signal.
    loop_gains : dict, optional
        Multiplier on each named demand (1 if absent).
    """
    fcs = _scaled_fcs(fcs, loop_gains)
    _check_signals(inputs, set(plant.input_labels) | set(fcs.input_labels) - set(plant.output_labels),
                   "closed-loop inputs")
    _check_signals(outputs, set(plant.output_labels) | set(fcs.output_labels) | set(plant.input_labels),
                   "closed-loop outputs")
    missing = [u for u in fcs.input_labels if u not in plant.output_labels and u not in inputs]
    if missing:
        raise ControlError("flight control system", f"inputs {missing} that the plant does not output",
                           f"FCS inputs among the plant outputs {list(plant.output_labels)} or the commands")
    return connect([plant, fcs], list(inputs), list(outputs), name=name)


def close_loop(vehicle: control.StateSpace, dataset: SliceDataset, *, extra_inputs: Sequence[str] = (),
               extra_outputs: Sequence[str] = (), outputs: Sequence[str] | None = None,
               law: FlightControlLaw | None = None,
               loop_gains: Mapping[str, float] | None = None) -> control.StateSpace:
    """The closed loop of a vehicle model with the slice's actuators, mixing logic and FCS.

    Parameters
    ----------
    vehicle : control.StateSpace
        Vehicle model (:func:`robustlv.vehicle.build_model`), possibly with extra
        inputs and outputs such as uncertainty wires ``wp_<param>[k]``, ``zp_<param>[k]``.
    dataset : SliceDataset
        The slice: its actuators, mixing logic and control design.
    extra_inputs, extra_outputs : sequence of str
        Vehicle inputs and outputs passed through to the closed loop, after the standard ones.
    outputs : sequence of str, optional
        Outputs before the extra ones; default the rigid states, the gimbal
        angles and the demands.
    law : FlightControlLaw, optional
        Instead of :func:`robustlv.control.analysis_law.analysis_law` of ``dataset``.
    loop_gains : dict, optional
        Multiplier on the ``roll``, ``pitch``, ``yaw`` demands.

    Returns
    -------
    control.StateSpace
        Inputs ``phi_cmd``, ``theta_cmd``, ``psi_cmd``, ``gust`` then ``extra_inputs``.
    """
    plant, fcs = _components(vehicle, dataset, law)
    if outputs is None:
        gimbals = [y for y in plant.output_labels if y not in vehicle.output_labels]
        outputs = list(CLOSED_LOOP_OUTPUTS) + gimbals + [d for d in DEMANDS if d in fcs.output_labels]
    inputs = [c for c in COMMANDS if c in fcs.input_labels] + ["gust"]
    return join(plant, fcs, inputs=inputs + list(extra_inputs), outputs=list(outputs) + list(extra_outputs),
                loop_gains=loop_gains)


def break_loop(plant: control.StateSpace, fcs: control.StateSpace, demand: str, *,
               name: str | None = None) -> control.StateSpace:
    """The loop transfer L at ``demand`` (the other loops closed) from plant and FCS systems."""
    return break_loops(plant, fcs, [demand], name=name or f"{demand}_loop")


def break_loops(plant, fcs, demands, *, name="broken_loops", extra_inputs=(), extra_outputs=()):
    """The loop transfer matrix L broken at every one of ``demands`` at once (the other loops closed).

    Inputs ``demands`` (what enters the mixing logic), then ``extra_inputs`` (other inputs of the plant, such
    as uncertainty wires), outputs ``<demand>_loop`` = minus what the FCS demands, then ``extra_outputs``;
    ``(I + L)^-1`` closes it back.
    """
    wrong = [d for d in demands if d not in fcs.output_labels]
    if wrong or not demands:
        raise ControlError("broken loop", f"the demands {wrong or list(demands)}",
                           f"one or more of {list(fcs.output_labels)}")
    opened = renamed(fcs, outputs={d: f"{d}_fcs" for d in demands})
    negate = gain_block([[-1.0 if d == e else 0.0 for e in demands] for d in demands], [f"{d}_fcs" for d in demands],
                        [f"{d}_loop" for d in demands], "negate")
    return connect([plant, opened, negate], [*demands, *extra_inputs], [*(f"{d}_loop" for d in demands),
                                                                       *extra_outputs], name=name)


def open_loop(vehicle: control.StateSpace, dataset: SliceDataset, demand: str, *,
              law: FlightControlLaw | None = None) -> control.StateSpace:
    """The loop transfer of a vehicle model with the slice's FCS, broken at ``demand``.

    Returns
    -------
    control.StateSpace
        SISO: input ``<demand>``, output ``<demand>_loop`` (negative-feedback convention).
    """
    plant, fcs = _components(vehicle, dataset, law)
    return break_loop(plant, fcs, demand)
