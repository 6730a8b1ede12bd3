"""The plant the flight control system sees: vehicle, gimbal actuators and mixing logic, joined by signal names.

The mixing logic turns the acceleration demands ``roll``, ``pitch``, ``yaw``
(rad/s^2) into effector commands; the actuators turn the gimbal commands
``d<y|z>_<i>_cmd`` into the gimbal angles ``d<y|z>_<i>`` that the vehicle takes.
RCS and throttle commands go to the vehicle directly.
"""

from __future__ import annotations

import control

from robustlv import vehicle as vehicle_models
from robustlv.control.errors import ControlError
from robustlv.control.signals import connect, renamed
from robustlv.data.slice import SliceDataset
from robustlv.vehicle.actuator import actuator_bank
from robustlv.vehicle.mixing import mixing_matrix

DEMANDS = ("roll", "pitch", "yaw")


def analysis_vehicle(dataset: SliceDataset, *, slosh: bool = True, flex: bool = True) -> control.StateSpace:
    """The vehicle of the stability analysis: slosh, flex and the tail-wags-dog load torques on the actuators.

    With ``slosh=False, flex=False`` it is the rigid vehicle of the rigid-body margins.
    """
    return vehicle_models.build_model(dataset, slosh=slosh, flex=flex, twd=True)


def rigid_vehicle(dataset: SliceDataset) -> control.StateSpace:
    """The rigid vehicle of the slice (no slosh, no flex), as :func:`robustlv.vehicle.build_model` builds it."""
    return vehicle_models.build_model(dataset, slosh=False, flex=False)


def mixing_system(dataset):
    """The slice's mixing logic as a static StateSpace from the demands to the effector commands."""
    return mixing_matrix(dataset).as_system()


def actuator_system(dataset):
    """The bank of gimbal actuators of the slice.

    Inputs ``<gimbal>_cmd`` and the load torques ``torque_<a>_<i>``; outputs
    ``<gimbal>`` and the gimbal accelerations ``dd<a>_<i>`` (see
    :mod:`robustlv.vehicle.actuator`); with a vehicle built with ``twd=True``
    the two are joined by name.
    """
    return actuator_bank(dataset, rocking_damping=dataset.actuator.rocking_damping if dataset.actuator else 0.0)


def _commanding(mixing, targets, *, suffix):
    """The mixing logic with its outputs named for the inputs they drive (``dy_1`` or ``dy_1_cmd``)."""
    mapping = {}
    for name in mixing.output_labels:
        base = name[: -len("_cmd")] if name.endswith("_cmd") else name
        mapping[name] = base + suffix if base + suffix in targets else name
    return renamed(mixing, outputs=mapping, name="mixing")


def demand_model(dataset: SliceDataset, *, rigid: control.StateSpace | None = None,
                 mixing: control.StateSpace | None = None) -> control.StateSpace:
    """The rigid vehicle with the mixing logic at its input: inputs the demands, outputs the vehicle's.

    This is the plant of the LQR design (reference document section 2.1: the
    "vehicle design model with TVC"); actuator dynamics are left out.
    """
    rigid = rigid_vehicle(dataset) if rigid is None else rigid
    mixing = mixing_system(dataset) if mixing is None else mixing
    mixing = _commanding(mixing, set(rigid.input_labels), suffix="")
    demands = [d for d in DEMANDS if d in mixing.input_labels]
    return connect([rigid, mixing], demands, list(rigid.output_labels), name=f"{dataset.name}_design")


def assemble_plant(vehicle: control.StateSpace, mixing: control.StateSpace,
                   actuators: control.StateSpace) -> control.StateSpace:
    """Vehicle, actuators and mixing logic joined by names.

    Parameters
    ----------
    vehicle : control.StateSpace
        Vehicle model; its inputs not driven by the mixing logic or the
        actuators (``gust``, uncertainty wires, throttles) stay inputs.
    mixing : control.StateSpace
        Static mixing logic from ``roll``, ``pitch``, ``yaw`` to effector commands.
    actuators : control.StateSpace
        Actuator bank from ``<gimbal>_cmd`` to ``<gimbal>``.

    Returns
    -------
    control.StateSpace
        Inputs: the demands, then the vehicle's undriven inputs. Outputs: the
        vehicle's outputs, then the gimbal angles.
    """
    driven = set(actuators.output_labels)
    mixing = _commanding(mixing, set(actuators.input_labels), suffix="_cmd")
    driven |= set(mixing.output_labels)
    unknown = [name for name in mixing.output_labels
               if name not in actuators.input_labels and name not in vehicle.input_labels]
    if unknown:
        raise ControlError("plant assembly", f"mixing outputs {unknown} that drive nothing",
                           f"vehicle inputs {list(vehicle.input_labels)} or actuator inputs "
                           f"{list(actuators.input_labels)}")
    demands = [d for d in DEMANDS if d in mixing.input_labels]
    inputs = demands + [u for u in vehicle.input_labels if u not in driven]
    outputs = list(vehicle.output_labels) + [y for y in actuators.output_labels if y not in vehicle.output_labels]
    return connect([vehicle, actuators, mixing], inputs, outputs, name="plant")
