"""Weight iteration: new LQR weights in, gains, closed-loop poles and rigid margins of the design loop out."""

from __future__ import annotations

import dataclasses

import control
import numpy as np

from robustlv.control.design_model import axis_design_of, design_model
from robustlv.control.filters import gain_block, low_pass
from robustlv.control.loops import break_loop, join
from robustlv.control.lqr import lqr_gains, with_weights
from robustlv.control.margins import loop_margins
from robustlv.control.plant import demand_model
from robustlv.control.signals import connect
from robustlv.data.slice import SliceDataset


@dataclasses.dataclass(frozen=True)
class WeightIteration:
    """One step of LQR weight tuning.

    Attributes
    ----------
    design : AxisDesign
        The weights tried and the gains they make.
    poles : numpy.ndarray
        Closed-loop poles of the rigid design loop (design model, state feedback, low-pass filters).
    margins : dict
        :class:`~robustlv.control.margins.LoopMargins` of that loop broken at each demand of the axis.
    """

    design: object
    poles: np.ndarray
    margins: dict


def design_loop_parts(model, gains, fcs):
    """Plant and controller of the rigid design loop: ``demand = lowpass(-K x)`` around the design model."""
    states, demands = list(model.state_labels), list(model.input_labels)
    plant = control.ss(model.A, model.B, model.C, model.D, states=states, inputs=demands,
                       outputs=[f"{s}_fb" for s in states], name="design_model")
    blocks = [gain_block(-np.asarray(gains), [f"{s}_fb" for s in states], [f"{d}_raw" for d in demands], "gain")]
    blocks += [low_pass(fcs.lowpass_bandwidth_rad_s, damping=fcs.lowpass_damping, input=f"{d}_raw", output=d,
                        name=f"{d}_lowpass") for d in demands]
    return plant, connect(blocks, [f"{s}_fb" for s in states], demands, name="controller")


def iterate_weights(dataset: SliceDataset, axis: str, *, rigid: control.StateSpace | None = None,
                    **weights: float) -> WeightIteration:
    """LQR gains for changed weights and how the rigid design loop behaves with them.

    The weights are given by state or input name (``alpha=3.0, pitch=1.0``);
    the others stay as in the slice's design file. The loop is the design
    model of ``axis`` (:func:`robustlv.control.design_model.design_model`) under
    ``u = -K x`` with the slice's low-pass filter on every demand: the
    reference document's rigid-body "Open_RB" analysis.

    Parameters
    ----------
    dataset : SliceDataset
    axis : str
        ``"pitch"`` or ``"lateral"``.
    rigid : control.StateSpace, optional
        :func:`robustlv.control.plant.demand_model` of the slice, to skip rebuilding it between iterations.
    **weights : float
        Q weights by state name, R weights by input name.

    Returns
    -------
    WeightIteration
    """
    rigid = demand_model(dataset) if rigid is None else rigid
    axis_design = with_weights(axis_design_of(dataset, axis), **weights)
    model = design_model(dataclasses.replace(
        dataset, control_design=dataclasses.replace(dataset.control_design, **{axis: axis_design})), axis,
        rigid=rigid)
    gains = lqr_gains(model, axis_design)
    plant, controller = design_loop_parts(model, gains, dataset.control_design.fcs)
    closed = join(plant, controller, inputs=[], outputs=list(plant.output_labels))
    margins = {d: loop_margins(break_loop(plant, controller, d)) for d in model.input_labels}
    design = dataclasses.replace(axis_design, gains=tuple(tuple(float(g) for g in row) for row in gains))
    return WeightIteration(design=design, poles=np.linalg.eigvals(closed.A), margins=margins)
