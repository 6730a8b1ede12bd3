"""Flex-mode selection from finite-element modal data (reference document section 3.3).

Read a Nastran-style ``.mod``/``.nod`` pair (:mod:`robustlv.modes.nastran_files`),
scale it to vehicle units (:mod:`robustlv.modes.scaling`), rank the modes by
their strength from chosen excitation to chosen sensing points
(:mod:`robustlv.modes.strength`), choose some (:mod:`robustlv.modes.selection`)
and write them as a slice's flex-mode set (:mod:`robustlv.modes.write_selection`).
"""

from robustlv.modes.chart import strength_chart
from robustlv.modes.modal_data import FeMode, ModalData, Node
from robustlv.modes.nastran_files import read_modal_data, read_modes, read_node_map
from robustlv.modes.scaling import ModalScaling, scale_modes
from robustlv.modes.selection import above_threshold, by_number, flex_mode_set, strongest
from robustlv.modes.selection_map import (
                                          SelectionMap,
                                          check_nodes,
                                          load_selection_map,
                                          vehicle_locations,
                                          with_locations,
)
from robustlv.modes.strength import ModalPoint, axis_direction, modal_gains, mode_strength, resonance_peak
from robustlv.modes.write_selection import default_target, write_selection

__all__ = [
    "FeMode", "ModalData", "ModalPoint", "ModalScaling", "Node", "SelectionMap", "above_threshold",
    "axis_direction", "by_number", "check_nodes", "default_target", "flex_mode_set", "load_selection_map",
    "modal_gains", "mode_strength", "read_modal_data", "read_modes", "read_node_map", "resonance_peak",
    "scale_modes", "strength_chart", "strongest", "vehicle_locations", "with_locations", "write_selection",
]
