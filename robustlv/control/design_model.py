"""LQR design models: the rigid vehicle driven by acceleration demands, one axis group, plus integrators."""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np

from robustlv.control.errors import ControlError
from robustlv.control.plant import demand_model
from robustlv.control.signals import indices
from robustlv.data.slice import SliceDataset

INTEGRAL_SUFFIX = "_int"


def integrand(state):
    """Name of the state that ``state`` integrates (``theta_int`` -> ``theta``), or None."""
    return state[: -len(INTEGRAL_SUFFIX)] if state.endswith(INTEGRAL_SUFFIX) else None


def augment_with_integrals(model: control.StateSpace, states: Sequence[str], inputs: Sequence[str],
                           what: str = "design model") -> control.StateSpace:
    """Design model over the named ``states``, driven by the named ``inputs``.

    States of ``model`` that are named in ``states`` are kept and the others
    truncated (their coupling into the kept states is dropped, as the
    reference document does with alpha in stage 2). Each ``<x>_int`` state
    integrates state ``<x>``::

        d/dt [x_k; x_int] = [[A_kk, 0], [E, 0]] [x_k; x_int] + [[B_k], [0]] u

    Parameters
    ----------
    model : control.StateSpace
        Rigid vehicle with named states and the demand inputs.
    states : sequence of str
        Design-model states in order (kept states and integrals, mixed).
    inputs : sequence of str
        Inputs of ``model`` that the design drives.
    what : str
        Name of the design model in error messages.

    Returns
    -------
    control.StateSpace
        ``A``, ``B`` over ``states`` and ``inputs``; the outputs are the states (C = I, D = 0).
    """
    states = list(states)
    kept = [s for s in states if integrand(s) is None]
    k = indices(model.state_labels, kept, what, "state")
    u = indices(model.input_labels, inputs, what, "input")
    for s in states:
        if integrand(s) is not None and integrand(s) not in kept:
            raise ControlError(what, f'the integral state "{s}" without its integrand "{integrand(s)}"',
                               f"every <x>_int state next to state <x> in {states}")
    n = len(states)
    pos = {s: i for i, s in enumerate(states)}
    a = np.zeros((n, n))
    b = np.zeros((n, len(inputs)))
    a_model, b_model = np.asarray(model.A), np.asarray(model.B)
    for s, i in zip(kept, k):
        a[pos[s], [pos[t] for t in kept]] = a_model[i, k]
        b[pos[s]] = b_model[i, u]
    for s in states:
        if integrand(s) is not None:
            a[pos[s], pos[integrand(s)]] = 1.0
    return control.ss(a, b, np.eye(n), np.zeros((n, len(inputs))), states=states, outputs=states,
                      inputs=list(inputs), name=what.replace(" ", "_"))


def design_model(dataset: SliceDataset, axis: str, *, rigid: control.StateSpace | None = None) -> control.StateSpace:
    """The augmented LQR design model of ``axis`` (``"pitch"`` or ``"lateral"``) of a slice.

    Parameters
    ----------
    dataset : SliceDataset
        With its ``control_design`` loaded; the axis design names states and inputs.
    axis : str
        ``"pitch"`` or ``"lateral"``.
    rigid : control.StateSpace, optional
        The rigid vehicle with the mixing logic at its input (:func:`robustlv.control.plant.demand_model`);
        built from ``dataset`` when not given.
    """
    axis_design = axis_design_of(dataset, axis)
    rigid = demand_model(dataset) if rigid is None else rigid
    return augment_with_integrals(rigid, axis_design.states, axis_design.inputs,
                                  what=f"{axis} design model of {dataset.name}")


def axis_design_of(dataset, axis):
    """The :class:`AxisDesign` of ``axis`` in the slice's control design."""
    if dataset.control_design is None:
        raise ControlError(f"slice {dataset.name}", "no control design (the dataset names no design file)",
                           'a design = "<file>" entry in the slice dataset')
    if axis not in ("pitch", "lateral"):
        raise ControlError(f"control design of {dataset.name}", f'the axis "{axis}"', '"pitch" or "lateral"')
    return getattr(dataset.control_design, axis)
