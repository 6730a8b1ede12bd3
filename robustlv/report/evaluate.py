"""Everything a report shows about one slice, computed once: robustness, loop margins, plots and the checks.

The numbers come from :mod:`robustlv.analysis` (NP, RS, RP, worst cases) and
:mod:`robustlv.control` (mode peaks, slosh damping, loop plots), on one
control layer of the slice built once; the checks are made once, here, and
every page, summary and gate reads them from the outcome; this module only
gathers them. A slice that cannot be analysed (no design, an unstable nominal
loop) becomes an outcome with an ``error`` instead of stopping the report.
"""

import dataclasses
import pathlib
import tempfile

from robustlv.analysis import analyse_slice, frequency_grid
from robustlv.analysis.robustness import ANALYSIS_MU_OPTIONS, GRID_POINTS
from robustlv.control.slice_analysis import (
    analyse_loops,
    slice_loops,
    write_slice_plots,
)
from robustlv.data.design import AXES
from robustlv.errors import RobustlvError
from robustlv.mu.errors import MuError
from robustlv.report.verdict import axis_verdict, checks_of, robust

REPORT_POINTS = GRID_POINTS
"""Frequency points of a report's mu sweeps: the analysis grid (400 points from 0.1 to 200 rad/s). On a grid this
fine each point starts from its neighbours' scalings, so a slice costs about what it did on 100 points (measured
with its page: the bundled T120 12.3 s against 11.9 s, T350 6.3 s against 7.7 s) and the curves are four times
finer."""


@dataclasses.dataclass(frozen=True, eq=False)
class SliceOutcome:
    """Results of one slice for the report.

    Attributes
    ----------
    dataset : SliceDataset
    robustness : SliceRobustness or None
    loops : SliceAnalysis or None
        Margins, mode peaks, closed-loop stability and gust sensitivity of the design.
    loop_plots : dict
        Plot name (``pitch_nichols``, ``gust_sensitivity``, ...) to PNG bytes.
    model_size : dict
        States, inputs and outputs of the analysis vehicle model.
    error : str or None
        Why the slice could not be analysed.
    checks : tuple
        Every check of the slice (:func:`robustlv.report.verdict.checks_of`), computed once; empty when the
        slice could not be analysed.
    """

    dataset: object
    robustness: object
    loops: object
    loop_plots: dict
    model_size: dict
    error: str | None
    checks: tuple = ()

    def axis_checks(self, axis):
        """The checks of one axis."""
        return [c for c in self.checks if c.axis == axis]

    def axis_verdict(self, axis):
        """PASS, WAIVED or FAIL of one axis (:func:`robustlv.report.verdict.axis_verdict`)."""
        return axis_verdict(self.axis_checks(axis))

    @property
    def robust(self):
        """Analysed, and every check passes on its figures (waivers aside)."""
        return self.error is None and robust(self.checks)


def evaluate_slice(dataset, *, scale_uncertainty=1.0, plots=True, points=REPORT_POINTS, options=ANALYSIS_MU_OPTIONS,
                   axes=AXES):
    """Analyse the ``axes`` of one slice for the report (see :class:`SliceOutcome`) on ``points`` frequencies; with
    ``plots`` (the slice page), also the loop plots, the parameters' ranking by their effect on the peaks and the
    worst-case disk margins, which ``robustlv check`` neither shows nor gates."""
    loops, loop_plots, size = None, {}, {}
    try:
        built = slice_loops(dataset)
        vehicle = built.vehicle
        size = {"states": vehicle.nstates, "inputs": vehicle.ninputs, "outputs": vehicle.noutputs}
        loops = analyse_loops(dataset, loops=built)
        if plots:
            with tempfile.TemporaryDirectory() as folder:
                for path in write_slice_plots(dataset, folder, loops=built):
                    path = pathlib.Path(path)
                    loop_plots[path.stem.removeprefix(f"{dataset.name}_")] = path.read_bytes()
        omega = frequency_grid(dataset, points=points)
        robustness = analyse_slice(dataset, scale_uncertainty=scale_uncertainty, omega=omega, options=options,
                                   loops=built, margins=True, sensitivity=plots,
                                   worst_disk=plots, axes=axes)
    except (RobustlvError, MuError) as exc:
        return SliceOutcome(dataset=dataset, robustness=None, loops=loops, loop_plots=loop_plots,
                            model_size=size, error=str(exc))
    return SliceOutcome(dataset=dataset, robustness=robustness, loops=loops, loop_plots=loop_plots,
                        model_size=size, error=None,
                        checks=tuple(checks_of(dataset.name, robustness, design=dataset.control_design)))
