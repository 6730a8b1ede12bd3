"""The closed loop the analysis works on: the flight control system around a vehicle model with wires.

The controller is always the nominal slice's (gains, estimator coefficients,
mixing logic and actuators of the dataset as given): a perturbed vehicle is
flown by the nominal flight software.
"""

import numpy as np

from robustlv.control.analysis_law import analysis_law
from robustlv.control.loops import close_loop
from robustlv.analysis.performance import LOAD_OUTPUT


def control_layer_close(dataset):
    """A ``close(plant, extra_inputs, extra_outputs)`` callable with the nominal FCS of ``dataset``.

    The returned loop has the inputs ``gust`` + ``extra_inputs`` (commands are
    dropped: they are zero in a robustness analysis) and the outputs
    ``qalpha``, ``qbeta`` + ``extra_outputs``; see
    :func:`robustlv.control.loops.close_loop`.
    """
    law = analysis_law(dataset)

    def close(plant, extra_inputs=(), extra_outputs=()):
        return close_loop(plant, dataset, extra_inputs=list(extra_inputs), extra_outputs=list(extra_outputs),
                          outputs=list(LOAD_OUTPUT.values()), law=law)

    return close


def largest_pole_real(system):
    """Largest real part of the poles of ``system`` (-inf for a static system)."""
    if system.nstates == 0:
        return -np.inf
    return float(np.linalg.eigvals(np.asarray(system.A)).real.max())
