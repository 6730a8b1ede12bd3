"""Flight control design and loop analysis.

Design models (:mod:`~robustlv.control.design_model`) and LQR gains
(:mod:`~robustlv.control.lqr`, :mod:`~robustlv.control.iteration`); the
analysis-phase flight control system (:mod:`~robustlv.control.fcs`,
:mod:`~robustlv.control.analysis_law`, :mod:`~robustlv.control.estimators`,
:mod:`~robustlv.control.filters`); plant and loop assembly by signal names
(:mod:`~robustlv.control.plant`, :mod:`~robustlv.control.loops`); margins
(:mod:`~robustlv.control.margins`) on frequency responses from a decomposition
made once per system (:mod:`~robustlv.control.modal`,
:mod:`~robustlv.control.sections`), slosh and flex modes in the loop
(:mod:`~robustlv.control.modes`), gust sensitivity, time responses, plots and
the whole-slice analysis (:mod:`~robustlv.control.slice_analysis`).
"""

from robustlv.control.analysis_law import analysis_law
from robustlv.control.design_model import augment_with_integrals, design_model
from robustlv.control.errors import ControlError
from robustlv.control.fcs import AxisLaw, FlightControlLaw, flight_control_system
from robustlv.control.gust import gust_sensitivity
from robustlv.control.iteration import WeightIteration, iterate_weights
from robustlv.control.loops import break_loop, close_loop, join, open_loop
from robustlv.control.lqr import design_axis, design_control, design_file, lqr_gains, write_design
from robustlv.control.margins import LoopMargins, exclusion_zone_violations, loop_margins
from robustlv.control.modes import ModePeak, SloshDamping, mode_peaks, slosh_damping
from robustlv.control.plant import analysis_vehicle, assemble_plant, demand_model, rigid_vehicle
from robustlv.control.responses import attitude_step_response, gust_response
from robustlv.control.slice_analysis import SliceAnalysis, SliceLoops, analyse_loops, slice_loops, write_slice_plots

__all__ = [
    "AxisLaw", "ControlError", "FlightControlLaw", "LoopMargins", "ModePeak", "SliceAnalysis", "SliceLoops",
    "SloshDamping", "WeightIteration", "analysis_law", "analysis_vehicle", "analyse_loops", "assemble_plant",
    "attitude_step_response", "augment_with_integrals", "break_loop", "close_loop", "demand_model", "design_axis",
    "design_control", "design_file", "design_model", "exclusion_zone_violations", "flight_control_system",
    "gust_response", "gust_sensitivity", "iterate_weights", "join", "loop_margins", "lqr_gains", "mode_peaks",
    "open_loop", "rigid_vehicle", "slice_loops", "slosh_damping", "write_design", "write_slice_plots",
]
