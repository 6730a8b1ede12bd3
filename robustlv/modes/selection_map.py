"""The selection map: a small TOML file saying where to excite, where to sense and which node is which location.

Example (stage 2 of the bundled vehicle, reference document section 3.3)::

    measure = "displacement"          # what the sensing points read

    [[excitation]]                    # TVC gimbal: +Y force, +Z force, +roll torque
    node = 3
    kind = "force"
    direction = "+y"
    ...

    [[sensing]]                       # IMU: Y, Z, roll
    node = 2
    kind = "translation"
    direction = "+y"
    ...

    [locations]                       # vehicle location -> node of the node map
    E1 = 3
    imu = 2
    accelerometer = 2
    gust = 1

    [scaling]                         # optional; these are the defaults
    generalized_mass_factor = 12.0
    slope_factor = 12.0
    axis_signs = [1, 1, 1]
"""

from __future__ import annotations

import dataclasses
import difflib
import os
from collections.abc import Mapping

from robustlv.data.schema import from_toml, spec
from robustlv.data.slice import SliceDataset
from robustlv.data.toml_io import read_toml
from robustlv.errors import DatasetError
from robustlv.modes.modal_data import ModalData
from robustlv.modes.scaling import ModalScaling
from robustlv.modes.strength import EXCITATION_KINDS, MEASURES, SENSING_KINDS, ModalPoint


@dataclasses.dataclass(frozen=True, kw_only=True)
class SelectionMap:
    """Excitation and sensing points for mode strength, and the node of each vehicle location."""

    excitation: tuple[ModalPoint, ...] = spec("-", "forces and torques used to compare mode strengths")
    sensing: tuple[ModalPoint, ...] = spec("-", "translations and rotations used to compare mode strengths")
    measure: str = spec("-", "what the sensing points read: displacement, rate or acceleration",
                        default="displacement")
    locations: dict[str, int] = spec("-", "node number of each vehicle location (engine, RCS and slosh "
                                     "names, imu, accelerometer, gust)", low=1)
    scaling: ModalScaling = spec("-", "finite-element units and axes to vehicle ones", default=ModalScaling())

    def _problems(self):
        for key, points, kinds in (("excitation", self.excitation, EXCITATION_KINDS),
                                   ("sensing", self.sensing, SENSING_KINDS)):
            if not points:
                yield (key, "no points", "at least one point")
            for i, point in enumerate(points):
                if point.kind not in kinds:
                    yield (f"{key}[{i}].kind", f'"{point.kind}"', f"one of {', '.join(kinds)}")
        if self.measure not in MEASURES:
            yield ("measure", f'"{self.measure}"', f"one of {', '.join(MEASURES)}")


def load_selection_map(path: str | os.PathLike[str]) -> SelectionMap:
    """Read and validate a selection map file (format in the module docstring)."""
    return from_toml(SelectionMap, read_toml(path), file=path)


def with_locations(selection_map: SelectionMap, assignments: Mapping[str, int]) -> SelectionMap:
    """The map with ``{name: node}`` assignments (from the command line) overriding its locations."""
    return dataclasses.replace(selection_map, locations={**selection_map.locations, **assignments})


def check_nodes(selection_map: SelectionMap, modal: ModalData, file: str | os.PathLike[str]) -> None:
    """Every node the map names must be a node of the modal data's node map."""
    known = [n.number for n in modal.nodes]
    named = [(f"excitation[{i}].node", p.node) for i, p in enumerate(selection_map.excitation)]
    named += [(f"sensing[{i}].node", p.node) for i, p in enumerate(selection_map.sensing)]
    named += [(f"locations.{name}", node) for name, node in selection_map.locations.items()]
    for key, node in named:
        if node not in known:
            listed = ", ".join(f"{n.number} ({n.description})" for n in modal.nodes)
            raise DatasetError(file, key, f"node {node}", f"a node of {modal.source}: {listed}")


def vehicle_locations(selection_map: SelectionMap, dataset: SliceDataset,
                     file: str | os.PathLike[str]) -> dict[str, int]:
    """``{location: node}`` for exactly the locations the slice's flex modes need, in the slice's order."""
    needed = dataset.flex_points()
    given = selection_map.locations
    missing = [name for name in needed if name not in given]
    if missing:
        raise DatasetError(file, "locations", f"no node for {', '.join(missing)}",
                           f"a node for every location slice {dataset.name} needs ({', '.join(needed)})")
    for name in given:
        if name not in needed:
            close = difflib.get_close_matches(name, needed, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise DatasetError(file, f"locations.{name}", "a location slice "
                               f"{dataset.name} does not have", f"one of {', '.join(needed)}{hint}")
    return {name: given[name] for name in needed}
