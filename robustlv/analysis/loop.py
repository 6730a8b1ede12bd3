"""The closed loop the analysis works on: the flight control system around a vehicle model with wires.

The controller is always the nominal slice's (gains, estimator coefficients,
mixing logic and actuators of the dataset as given): a perturbed vehicle is
flown by the nominal flight software.
"""

from __future__ import annotations

from collections.abc import Callable

import control
import numpy as np

from robustlv.analysis.performance import LOAD_OUTPUT
from robustlv.control.slice_analysis import SliceLoops, slice_loops
from robustlv.data.slice import SliceDataset


def control_layer_close(dataset: SliceDataset, *,
                        loops: SliceLoops | None = None) -> Callable[..., control.StateSpace]:
    """A ``close(plant, extra_inputs, extra_outputs)`` callable with the nominal FCS of ``dataset``.

    The returned loop has the inputs ``gust`` + ``extra_inputs`` (after the
    commands, which a robustness analysis leaves at zero) and the outputs
    ``qalpha``, ``qbeta`` + ``extra_outputs``; see
    :func:`robustlv.control.loops.close_loop`. ``loops`` is the slice's
    control layer (:func:`robustlv.control.slice_analysis.slice_loops`),
    built here when not given: its law, FCS, mixing and actuators serve every
    closing.
    """
    loops = slice_loops(dataset) if loops is None else loops

    def close(plant, extra_inputs=(), extra_outputs=()):
        return loops.close(plant, extra_inputs=list(extra_inputs), extra_outputs=list(extra_outputs),
                           outputs=list(LOAD_OUTPUT.values()))

    return close


def largest_pole_real(system: control.StateSpace) -> float:
    """Largest real part of the poles of ``system`` (-inf for a static system)."""
    if system.nstates == 0:
        return -np.inf
    return float(np.linalg.eigvals(np.asarray(system.A)).real.max())
