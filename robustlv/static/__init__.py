"""Static analysis along the trajectory: trim, static stability and controllability, vector diagrams.

:func:`stage_data` collects a stage's trajectory, mass and aero tables and a
template slice; :func:`slice_at` builds the vehicle at any trajectory time;
:func:`trim_along` trims the effectors along the trajectory;
:func:`static_performance` gives time to double, Q-alpha loading, control
authority, maximum accelerations, Cn-beta-dynamic and LCDP under
:class:`Dispersions`; :func:`vector_diagrams` the controllability vectors at one
time. :func:`write_static_analysis` writes the tables and PNG plots.
"""

from robustlv.static.aero_table import AeroPoint, aero_point, nearby_machs
from robustlv.static.condition import StageData, aerodynamics_at, at_incidence, mass_at, slice_at, stage_data
from robustlv.static.effectors import DEMANDS, StaticEffectors, static_effectors, with_trim_throttles
from robustlv.static.mixing import ControlAuthority, control_authority, static_mixing
from robustlv.static.output import StaticAnalysis, max_q_time, write_static_analysis
from robustlv.static.performance import COLUMNS, Dispersions, StaticPerformance, performance_at, static_performance
from robustlv.static.stability import (
                                       cn_beta_about_cg,
                                       cn_beta_dynamic,
                                       incidence_partials,
                                       lateral_control_departure,
                                       time_to_double,
)
from robustlv.static.trim import TrimHistory, TrimSolution, disturbance_accelerations, load_trim, trim_along, trim_slice
from robustlv.static.vectors import Vector, VectorDiagram, vector_diagrams

__all__ = [
    "AeroPoint", "COLUMNS", "ControlAuthority", "DEMANDS", "Dispersions", "StageData", "StaticAnalysis",
    "StaticEffectors", "StaticPerformance", "TrimHistory", "TrimSolution", "Vector", "VectorDiagram",
    "aero_point", "aerodynamics_at", "at_incidence", "cn_beta_about_cg", "cn_beta_dynamic", "control_authority",
    "disturbance_accelerations", "incidence_partials", "lateral_control_departure", "load_trim", "mass_at",
    "max_q_time", "nearby_machs", "performance_at", "slice_at", "stage_data", "static_effectors",
    "static_mixing", "static_performance", "time_to_double", "trim_along", "trim_slice", "vector_diagrams",
    "with_trim_throttles", "write_static_analysis",
]
