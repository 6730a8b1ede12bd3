"""LQR state-feedback gains from the weights of a slice's design file, and writing them back."""

from __future__ import annotations

import dataclasses
import os
import pathlib
import tomllib

import control
import numpy as np
import tomlkit

from robustlv.control.design_model import axis_design_of, design_model
from robustlv.control.errors import ControlError
from robustlv.control.plant import demand_model
from robustlv.data.design import AxisDesign, ControlDesign
from robustlv.data.save import edit_file
from robustlv.data.schema import from_toml
from robustlv.data.slice import SliceDataset


def weight_matrices(model, axis_design):
    """Q = diag(q_weights) over the model's states and R = diag(r_weights) over its inputs (missing: 0)."""
    q = np.diag([float(axis_design.q_weights.get(s, 0.0)) for s in model.state_labels])
    r = np.diag([float(axis_design.r_weights.get(u, 0.0)) for u in model.input_labels])
    return q, r


def lqr_gains(model: control.StateSpace, axis_design: AxisDesign) -> np.ndarray:
    """State-feedback gain K of the LQR problem of one axis group.

    Minimises ``J = integral(x' Q x + u' R u) dt`` subject to ``x' = A x + B u``
    with the feedback ``u = -K x``, ``K = R^-1 B' P`` and P the stabilising
    solution of ``A' P + P A - P B R^-1 B' P + Q = 0`` (:func:`control.lqr`).

    Parameters
    ----------
    model : control.StateSpace
        Design model with states named as ``axis_design.states`` and inputs as ``axis_design.inputs``.
    axis_design : AxisDesign
        The weights.

    Returns
    -------
    numpy.ndarray
        K, one row per input in ``model.input_labels`` order, one column per state.
    """
    if list(model.state_labels) != list(axis_design.states) or list(model.input_labels) != list(axis_design.inputs):
        raise ControlError(f"LQR of {model.name}", f"states {model.state_labels} and inputs {model.input_labels}",
                           f"states {list(axis_design.states)} and inputs {list(axis_design.inputs)} as designed")
    q, r = weight_matrices(model, axis_design)
    try:
        gains, _, _ = control.lqr(model.A, model.B, q, r)
    except (ValueError, np.linalg.LinAlgError, control.ControlArgument) as exc:
        raise ControlError(f"LQR of {model.name}", f"no stabilising Riccati solution ({exc})",
                           "weights that make (A, B) stabilisable and (Q, A) detectable: a positive weight "
                           "on every integral state and on the states that the vehicle drifts in") from None
    return np.asarray(gains)


def with_weights(axis_design, **weights):
    """The axis design with some Q or R weights changed (by state or input name), gains cleared."""
    q, r = dict(axis_design.q_weights), dict(axis_design.r_weights)
    for name, value in weights.items():
        if name in axis_design.states:
            q[name] = float(value)
        elif name in axis_design.inputs:
            r[name] = float(value)
        else:
            raise ControlError("weight iteration", f'a weight on "{name}"',
                               f"a state {list(axis_design.states)} or input {list(axis_design.inputs)} name")
        if value < 0 or (name in axis_design.inputs and value <= 0):
            raise ControlError("weight iteration", f"the weight {name} = {value}",
                               "a non-negative state weight and a positive input weight")
    return dataclasses.replace(axis_design, q_weights=q, r_weights=r, gains=())


def design_axis(dataset: SliceDataset, axis: str, *, axis_design: AxisDesign | None = None,
                rigid: control.StateSpace | None = None) -> AxisDesign:
    """The axis design of a slice with the LQR gains its weights make.

    Parameters
    ----------
    dataset : SliceDataset
    axis : str
        ``"pitch"`` or ``"lateral"``.
    axis_design : AxisDesign, optional
        Weights to use instead of the dataset's.
    rigid : control.StateSpace, optional
        Rigid vehicle with mixing (:func:`robustlv.control.plant.demand_model`), to avoid rebuilding it.

    Returns
    -------
    AxisDesign
        ``axis_design`` (or the dataset's) with ``gains`` filled in.
    """
    axis_design = axis_design or axis_design_of(dataset, axis)
    model = design_model(dataclasses.replace(
        dataset, control_design=dataclasses.replace(dataset.control_design, **{axis: axis_design})), axis,
        rigid=rigid)
    gains = lqr_gains(model, axis_design)
    return dataclasses.replace(axis_design, gains=tuple(tuple(float(g) for g in row) for row in gains))


def design_control(dataset: SliceDataset, *, rigid: control.StateSpace | None = None) -> ControlDesign:
    """The slice's :class:`~robustlv.data.ControlDesign` with the LQR gains of both axis groups computed from its
    weights."""
    rigid = demand_model(dataset) if rigid is None else rigid
    return dataclasses.replace(dataset.control_design, pitch=design_axis(dataset, "pitch", rigid=rigid),
                               lateral=design_axis(dataset, "lateral", rigid=rigid))


def design_file(dataset: SliceDataset) -> pathlib.Path:
    """Path of the design file that the slice dataset names."""
    if not dataset.design or not dataset.source:
        raise ControlError(f"slice {dataset.name}", "no design file",
                           'a dataset loaded from a file with design = "<file>"')
    return (pathlib.Path(dataset.source).parent / dataset.design).resolve()


def _set_changed(table, key, value):
    # assigning an unchanged value would drop the item's trailing comment
    old = table.get(key)
    plain = old.unwrap() if hasattr(old, "unwrap") else old
    if plain != value:
        table[key] = value


def write_design(path: str | os.PathLike[str], design: ControlDesign, *, dry_run: bool = False) -> str:
    """Write the title, weights, gains and FCS settings of ``design`` into the design file at ``path``.

    Only the values change: comments, key order and layout of the file
    survive (:func:`robustlv.data.edit_file`), and the file is replaced
    atomically after the new text validates as a :class:`ControlDesign`.

    Returns
    -------
    str
        Unified diff of the change.
    """
    def change(document):
        _set_changed(document, "title", design.title)
        for axis in ("pitch", "lateral"):
            axis_design = getattr(design, axis)
            table = document[axis]
            for weights in ("q_weights", "r_weights"):
                for key, value in getattr(axis_design, weights).items():
                    _set_changed(table[weights], key, value)
            _set_changed(table, "gains", [list(row) for row in axis_design.gains])
        if "fcs" not in document:
            document["fcs"] = tomlkit.table()
        fcs = document["fcs"]
        for field in dataclasses.fields(design.fcs):
            value = getattr(design.fcs, field.name)
            value = list(value) if isinstance(value, tuple) else value
            if field.name in fcs or value != (list(field.default) if isinstance(field.default, tuple)
                                              else field.default):
                _set_changed(fcs, field.name, value)

    def check(file, text):
        from_toml(ControlDesign, tomllib.loads(text), file=file)

    return edit_file(path, change, check, dry_run=dry_run)
