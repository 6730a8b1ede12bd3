"""The vehicle with its gimbal actuators, the tail-wags-dog loop closed by signal names.

With ``twd=True`` the vehicle's load torques ``torque_<a>_<i>`` depend directly on
the gimbal accelerations ``dd<a>_<i>`` (the nozzle's reaction accelerates the
vehicle), and the actuators' ``dd<a>_<i>`` depend directly on the load torques:
an algebraic loop, which ``control.interconnect`` refuses. :func:`join_by_name`
solves it exactly.
"""

from __future__ import annotations

import control
import numpy as np

from robustlv.data.slice import SliceDataset
from robustlv.errors import RobustlvError
from robustlv.vehicle.actuator import actuator_bank
from robustlv.vehicle.model import build_model


def join_by_name(first: control.StateSpace, second: control.StateSpace, *, name: str = "joined") -> control.StateSpace:
    """Two systems with every output of one fed to the input of the other that has the same name.

    With ``u = E w + S y`` (``w`` the inputs left open, ``S`` the name matching) and
    ``y = C x + D u`` for the two systems side by side, the loop gives
    ``u = (I - S D)^-1 (E w + S C x)``; then ``x' = A x + B u`` and ``y = C x + D u``.

    Returns
    -------
    control.StateSpace
        States of both; inputs the unmatched inputs of ``first`` then of ``second``; outputs all
        outputs of both (``first``'s first).

    Raises
    ------
    robustlv.errors.RobustlvError
        When the algebraic loop has no solution (``I - S D`` singular) or names collide.
    """
    systems = (first, second)
    inputs = list(first.input_labels) + list(second.input_labels)
    outputs = list(first.output_labels) + list(second.output_labels)
    states = list(first.state_labels) + list(second.state_labels)
    for kind, names in (("input", inputs), ("output", outputs), ("state", states)):
        clash = sorted({n for n in names if names.count(n) > 1})
        if clash:
            raise RobustlvError(f"joining {first.name} and {second.name}: found the {kind} names {clash} in both; "
                                f"expected each {kind} name in one system only.")
    n1, m1, p1 = first.nstates, first.ninputs, first.noutputs
    a = np.zeros((len(states), len(states)))
    b = np.zeros((len(states), len(inputs)))
    c = np.zeros((len(outputs), len(states)))
    d = np.zeros((len(outputs), len(inputs)))
    for sys, (xs, us, ys) in zip(systems, ((slice(0, n1), slice(0, m1), slice(0, p1)),
                                           (slice(n1, None), slice(m1, None), slice(p1, None)))):
        a[xs, xs], b[xs, us], c[ys, xs], d[ys, us] = sys.A, sys.B, sys.C, sys.D
    own = [set(range(m1)), set(range(m1, len(inputs)))]
    s = np.zeros((len(inputs), len(outputs)))
    for j, u in enumerate(inputs):
        side = 0 if j in own[0] else 1
        for k, y in enumerate(outputs):
            if y == u and (k >= p1) == (side == 0):
                s[j, k] = 1.0
    fed = s.any(axis=1)
    e = np.eye(len(inputs))[:, ~fed]
    loop = np.eye(len(inputs)) - s @ d
    if np.linalg.cond(loop) > 1e12:
        raise RobustlvError(f"joining {first.name} and {second.name}: found a singular algebraic loop "
                            f"(I - S D with condition {np.linalg.cond(loop):.3g}); expected a solvable loop.")
    gain_x = np.linalg.solve(loop, s @ c)
    gain_w = np.linalg.solve(loop, e)
    return control.ss(a + b @ gain_x, b @ gain_w, c + d @ gain_x, d @ gain_w, states=states,
                      inputs=[u for u, f in zip(inputs, fed) if not f], outputs=outputs, name=name)


def actuated_vehicle(dataset: SliceDataset, *, slosh: bool = True, flex: bool = True, n_modes: int | None = None,
                     external_slosh: bool = False) -> control.StateSpace:
    """The tail-wags-dog vehicle (``build_model(..., twd=True)``) joined with :func:`actuator_bank`.

    Returns
    -------
    control.StateSpace
        Inputs the vehicle's inputs other than the gimbal angles and accelerations, then the
        gimbal commands ``d<a>_<i>_cmd``; outputs the vehicle's, then the actuators'
        (``d<a>_<i>``, ``dd<a>_<i>``, ``x<a>_<i>``).
    """
    vehicle = build_model(dataset, slosh=slosh, flex=flex, twd=True, n_modes=n_modes,
                          external_slosh=external_slosh)
    return join_by_name(vehicle, actuator_bank(dataset), name=f"{dataset.name}_actuated_vehicle")
