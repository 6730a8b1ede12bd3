"""Pitch and lateral subsystems of a vehicle model, selected by signal name."""

from __future__ import annotations

import re
from collections.abc import Sequence

import control
import numpy as np

from robustlv.errors import RobustlvError

_PITCH_STATES = re.compile(r"^(theta|q|alpha|slosh_.+_z(dot)?|eta_\d+(_dot)?)$")
_LATERAL_STATES = re.compile(r"^(phi|p|psi|r|beta|slosh_.+_y(dot)?|eta_\d+(_dot)?)$")
_PITCH_INPUTS = re.compile(r"^(d?dy_\d+|gust|fslosh_.+_z|mslosh_.+_y)$")
_PITCH_OUTPUTS = re.compile(r"^(theta|q|alpha|theta_imu|q_imu|acc_z|qalpha|aslosh_.+_z|torque_y_\d+)$")
_SHARED = re.compile(r"^(eta_\d+(_dot)?|gust)$")


def subsystem(model: control.StateSpace, *, states: Sequence[str], inputs: Sequence[str], outputs: Sequence[str],
              name: str | None = None) -> control.StateSpace:
    """The model restricted to the named states, inputs and outputs (rows and columns kept, others dropped).

    ``x_s' = A_ss x_s + B_si u_i``, ``y_o = C_os x_s + D_oi u_i``: the dropped states are held at
    zero, so coupling through them is left out.

    Raises
    ------
    robustlv.errors.RobustlvError
        If a name is not a signal of the model.
    """
    index = {}
    for kind, labels, wanted in (("state", model.state_labels, states), ("input", model.input_labels, inputs),
                                 ("output", model.output_labels, outputs)):
        missing = [w for w in wanted if w not in labels]
        if missing:
            raise RobustlvError(f"model {model.name}: found no {kind} named {missing}; expected one of {labels}.")
        index[kind] = [labels.index(w) for w in wanted]
    s, i, o = index["state"], index["input"], index["output"]
    return control.ss(model.A[np.ix_(s, s)], model.B[np.ix_(s, i)], model.C[np.ix_(o, s)], model.D[np.ix_(o, i)],
                      states=list(states), inputs=list(inputs), outputs=list(outputs),
                      name=name or f"{model.name}_sub")


def split_axes(model: control.StateSpace) -> tuple[control.StateSpace, control.StateSpace]:
    """Pitch and lateral subsystems of a vehicle model from :func:`robustlv.vehicle.build_model`.

    Pitch: ``theta``, ``q``, ``alpha``, the z-slosh states and all flex states; inputs ``dy_<i>``,
    ``ddy_<i>``, ``gust`` and the z external-slosh force and pitch couple; outputs ``theta``, ``q``,
    ``alpha``, ``theta_imu``, ``q_imu``, ``acc_z``, ``qalpha``, ``aslosh_<tank>_z``, ``torque_y_<i>``.
    Lateral: the other rigid and slosh states and all flex states (the modal data carries both
    planes), every other input, and ``gust`` when it drives a lateral state or output (a gust
    direction with a y component); the other outputs. Couplings between the two (products of
    inertia, roll/yaw cross terms) are dropped, see :func:`subsystem`.

    Returns
    -------
    pitch, lateral : control.StateSpace
    """
    states, inputs, outputs = model.state_labels, model.input_labels, model.output_labels
    pitch = subsystem(model, states=[s for s in states if _PITCH_STATES.match(s)],
                      inputs=[u for u in inputs if _PITCH_INPUTS.match(u)],
                      outputs=[y for y in outputs if _PITCH_OUTPUTS.match(y)], name=f"{model.name}_pitch")
    lat_states = [s for s in states if _LATERAL_STATES.match(s)]
    lat_outputs = [y for y in outputs if not _PITCH_OUTPUTS.match(y)]
    lat_inputs = [u for u in inputs if not _PITCH_INPUTS.match(u)]
    if "gust" in inputs:
        g = inputs.index("gust")
        rows = [states.index(s) for s in lat_states if not _SHARED.match(s)]
        ys = [outputs.index(y) for y in lat_outputs]
        if np.any(model.B[rows, g]) or np.any(model.D[ys, g]):
            lat_inputs.append("gust")
    lateral = subsystem(model, states=lat_states, inputs=lat_inputs, outputs=lat_outputs,
                        name=f"{model.name}_lateral")
    return pitch, lateral
