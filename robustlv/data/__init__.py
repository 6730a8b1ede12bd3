"""The dataset layer: TOML files in, validated immutable records out.

See :mod:`robustlv.data.case` for the case layout, :mod:`robustlv.data.slice`
for the time-slice dataset, :mod:`robustlv.data.schema` for how a record class
is its own schema, and :mod:`robustlv.data.paths` for dotted field paths.
"""

from robustlv.data.case import Case, StageTables, load_case, load_record, load_slice
from robustlv.data.design import AxisDesign, ControlDesign, FcsSettings
from robustlv.data.paths import PathError, get_values, replace_values
from robustlv.data.save import dumps_record, edit_file, save_record
from robustlv.data.schema import from_toml, to_toml
from robustlv.data.slice import SliceDataset
from robustlv.data.tables import AeroTable, MassTable, SloshTable, SloshTableTank, Trajectory
from robustlv.data.toml_io import edit_toml, write_atomic
from robustlv.data.uncertainty import UncertainParameter, UncertaintySet
from robustlv.data.vehicle import (
                                   Actuator,
                                   Aerodynamics,
                                   Engine,
                                   FlexMode,
                                   FlexModeSet,
                                   FlexSettings,
                                   FlightCondition,
                                   Geometry,
                                   Gust,
                                   MassProperties,
                                   ModePoint,
                                   RcsJet,
                                   Sensors,
                                   SloshMass,
)

__all__ = [
    "Actuator", "Aerodynamics", "AeroTable", "AxisDesign", "Case", "ControlDesign", "Engine", "FcsSettings",
    "FlexMode", "FlexModeSet", "FlexSettings", "FlightCondition", "Geometry", "Gust", "MassProperties",
    "MassTable", "ModePoint", "PathError", "RcsJet", "Sensors", "SliceDataset", "SloshMass", "SloshTable",
    "SloshTableTank", "StageTables", "Trajectory", "UncertainParameter", "UncertaintySet", "dumps_record",
    "edit_file", "edit_toml", "from_toml", "get_values", "load_case", "load_record", "load_slice", "replace_values",
    "save_record", "to_toml",
    "write_atomic",
]
