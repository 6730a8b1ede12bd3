"""Robustness analysis per slice and axis: nominal performance, robust stability, robust performance, margins.

:func:`analyse_slice` and :func:`analyse_case` return frozen records
(:mod:`robustlv.analysis.records`) that the report layer renders; nothing
here writes files. :func:`broken_loop` is the full loop of an axis broken at
its actuator input, whose classical (:mod:`robustlv.analysis.margins`) and
disk (:mod:`robustlv.analysis.disk`) margins the report states, with its
worst-case disk margin over the uncertainty set
(:mod:`robustlv.analysis.worst_disk`).
"""

from robustlv.analysis.disk import DiskMargin, disk_margin
from robustlv.analysis.loop import control_layer_close, largest_pole_real
from robustlv.analysis.margins import (
                                       AxisMargins,
                                       FullLoopMargins,
                                       ModeMargin,
                                       NicholsEntry,
                                       axis_margins,
                                       broken_loop,
                                       full_loop_margins,
)
from robustlv.analysis.performance import LOAD_OUTPUT, PerformanceScaling, performance_scaling
from robustlv.analysis.rebuilt import Rebuilder, rebuilt_closed_loop
from robustlv.analysis.records import (
                                       AxisRobustness,
                                       Curve,
                                       OneAtATimeCheck,
                                       Peak,
                                       SamplingCheck,
                                       SliceRobustness,
                                       WorstCase,
                                       WorstCaseParameter,
)
from robustlv.analysis.region_check import RegionCheck, RegionSample, region_check
from robustlv.analysis.robustness import (
                                       analyse_axis,
                                       analyse_case,
                                       analyse_slice,
                                       frequency_grid,
                                       nominal_performance,
                                       one_at_a_time_check,
                                       sampling_check,
)
from robustlv.analysis.sensitivity import ParameterSensitivity, peak_sensitivity
from robustlv.analysis.worst_case import worst_case
from robustlv.analysis.worst_disk import WorstCaseDiskMargin, axis_worst_cases, worst_case_disk_margin

__all__ = [
    "AxisMargins", "AxisRobustness", "Curve", "DiskMargin", "FullLoopMargins", "LOAD_OUTPUT", "ModeMargin",
    "NicholsEntry", "OneAtATimeCheck", "ParameterSensitivity", "Peak", "PerformanceScaling", "Rebuilder",
    "RegionCheck", "RegionSample", "SamplingCheck", "SliceRobustness", "WorstCase", "WorstCaseDiskMargin",
    "WorstCaseParameter", "axis_worst_cases",
    "analyse_axis", "analyse_case", "analyse_slice", "axis_margins", "broken_loop", "control_layer_close",
    "disk_margin", "frequency_grid", "full_loop_margins", "largest_pole_real", "nominal_performance",
    "one_at_a_time_check", "peak_sensitivity", "performance_scaling", "rebuilt_closed_loop", "region_check",
    "sampling_check", "worst_case", "worst_case_disk_margin",
]
