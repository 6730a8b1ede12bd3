"""Vehicle models of one time slice: rigid body, aerodynamics, TVC, tail-wags-dog, slosh, flex and sensors.

:func:`build_model` turns a :class:`robustlv.data.SliceDataset` into a named
``control.StateSpace``; :func:`split_axes` separates its pitch and lateral
parts by signal name; :func:`actuator_model` and :func:`actuator_bank` give the
gimbal actuators and :func:`actuated_vehicle` the vehicle with them (tail-wags-dog loop
closed); :func:`mixing_matrix` the effector combination logic over
:func:`effector_partials`. Sign conventions are in :mod:`robustlv.vehicle.model`
and :mod:`robustlv.vehicle.effectors`.
"""

from robustlv.vehicle.actuated import actuated_vehicle, join_by_name
from robustlv.vehicle.actuator import actuator_bank, actuator_model
from robustlv.vehicle.axes import split_axes, subsystem
from robustlv.vehicle.effectors import EffectorLoad, effector_partials
from robustlv.vehicle.mixing import MixingLogic, mixing_loop_gains, mixing_matrix
from robustlv.vehicle.model import RIGID_STATES, build_model, model_modes, signal_names, slosh_frequency_at

__all__ = ["EffectorLoad", "MixingLogic", "RIGID_STATES", "actuated_vehicle", "actuator_bank", "actuator_model",
           "build_model", "join_by_name",
           "effector_partials", "mixing_loop_gains", "mixing_matrix", "model_modes", "signal_names",
           "slosh_frequency_at", "split_axes", "subsystem"]
