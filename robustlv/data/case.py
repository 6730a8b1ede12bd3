"""A case: a vehicle's slices, stage tables, uncertainty sets and designs, in one folder.

Layout (``case.toml`` at the top)::

    [case]
    name = "classic_lv"
    title = "..."

    [[stages]]                       # stage-level tables (optional)
    number = 1
    trajectory = "stage1/trajectory.toml"
    mass_table = "stage1/mass.toml"
    slosh_table = "stage1/slosh.toml"
    aero_table = "stage1/aero.toml"

    [[slices]]
    name = "T80"
    file = "slices/T80.toml"

    [launch_site]                    # optional: the pad and the launch azimuth
    latitude_deg = 28.5
    longitude_deg = -80.6
    azimuth_deg = 90.0

    [orbit]                          # optional: the orbit stage 2 inserts into
    perigee_nmi = 100.0
    apogee_nmi = 100.0
    inclination_deg = 28.5
"""

from __future__ import annotations

import dataclasses
import difflib
import os
import pathlib
from typing import Any

from robustlv.data.design import ControlDesign, check_waivers
from robustlv.data.orbit import LaunchSite, OrbitTarget
from robustlv.data.schema import from_toml, spec
from robustlv.data.slice import SliceDataset, check_flex_modes
from robustlv.data.tables import AeroTable, MassTable, SloshTable, Trajectory
from robustlv.data.toml_io import read_toml, read_with_includes, referenced_file
from robustlv.data.uncertainty import UncertaintySet
from robustlv.data.vehicle import FlexModeSet
from robustlv.errors import DatasetError

CASE_FILE = "case.toml"


@dataclasses.dataclass(frozen=True, kw_only=True)
class CaseInfo:
    name: str = spec("-", "case name")
    title: str = spec("-", "one line on the vehicle", default="")


@dataclasses.dataclass(frozen=True, kw_only=True)
class StageFiles:
    number: int = spec("-", "stage number", low=1, high=2)
    trajectory: str = spec("-", "trajectory table file", default="")
    mass_table: str = spec("-", "mass-properties table file", default="")
    slosh_table: str = spec("-", "slosh table file", default="")
    aero_table: str = spec("-", "aerodynamic table file", default="")


@dataclasses.dataclass(frozen=True, kw_only=True)
class SliceFile:
    name: str = spec("-", "slice name")
    file: str = spec("-", "slice dataset file, relative to case.toml")


@dataclasses.dataclass(frozen=True, kw_only=True)
class CaseFile:
    case: CaseInfo = spec("-", "the case")
    stages: tuple[StageFiles, ...] = spec("-", "stage-level tables", default=())
    slices: tuple[SliceFile, ...] = spec("-", "time slices in flight order")
    launch_site: LaunchSite | None = spec("-", "the pad and the launch azimuth", default=None)
    orbit: OrbitTarget | None = spec("-", "the orbit stage 2 inserts into", default=None)


@dataclasses.dataclass(frozen=True, kw_only=True)
class StageTables:
    """Stage-level tables; any of them may be absent (``None``)."""

    number: int
    trajectory: Trajectory | None
    mass_table: MassTable | None
    slosh_table: SloshTable | None
    aero_table: AeroTable | None


@dataclasses.dataclass(frozen=True, kw_only=True)
class Case:
    """A loaded case. ``slices`` maps slice names to datasets in flight order."""

    name: str
    title: str
    root: pathlib.Path
    slices: dict
    stages: dict
    slice_files: dict
    launch_site: LaunchSite | None = None
    orbit: OrbitTarget | None = None

    @property
    def slice_names(self) -> list[str]:
        """Slice names in flight order."""
        return list(self.slices)

    def slice(self, name: str) -> SliceDataset:
        """The dataset of slice ``name``; an unknown name is a :class:`DatasetError` with a did-you-mean."""
        if name not in self.slices:
            close = difflib.get_close_matches(name, self.slice_names, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise DatasetError(self.root / CASE_FILE, "slices", f'no slice "{name}"',
                               f"one of {', '.join(self.slice_names)}{hint}")
        return self.slices[name]

    def stage(self, number: int) -> StageTables:
        """Stage-level tables of stage ``number``."""
        if number not in self.stages:
            raise DatasetError(self.root / CASE_FILE, "stages", f"no stage {number}",
                               f"one of {sorted(self.stages)}")
        return self.stages[number]


def load_record(cls: type[Any], path: str | os.PathLike[str], root: str | os.PathLike[str]) -> Any:
    """Read ``path`` (includes resolved) as record ``cls``."""
    return from_toml(cls, read_with_includes(path, root), file=path)


def load_slice(path: str | os.PathLike[str], root: str | os.PathLike[str]) -> SliceDataset:
    """Load one slice dataset and the flex set, uncertainty set and design it names."""
    path = pathlib.Path(path).resolve()
    dataset = load_record(SliceDataset, path, root)
    extra = {"source": str(path)}
    if dataset.flex.modes_file:
        modes_path = referenced_file(path, "flex.modes_file", dataset.flex.modes_file, root)
        extra["flex_modes"] = load_record(FlexModeSet, modes_path, root).modes
    elif dataset.flex.n_modes:
        raise DatasetError(path, "flex.n_modes", f"{dataset.flex.n_modes} modes with no flex.modes_file",
                           "a modes_file when n_modes > 0")
    if dataset.uncertainty:
        unc_path = referenced_file(path, "uncertainty", dataset.uncertainty, root)
        extra["uncertainty_set"] = load_record(UncertaintySet, unc_path, root)
    if dataset.design:
        design_path = referenced_file(path, "design", dataset.design, root)
        extra["control_design"] = load_record(ControlDesign, design_path, root)
        wrong = check_waivers(extra["control_design"])
        if wrong:
            raise DatasetError(design_path, *wrong)
    dataset = dataclasses.replace(dataset, **extra)
    for key, found, expected in check_flex_modes(dataset):
        raise DatasetError(path, key, found, expected)
    if dataset.uncertainty_set is not None:
        from robustlv.data.paths import check_uncertainty_fields

        check_uncertainty_fields(dataset, dataset.uncertainty_set, referenced_file(
            path, "uncertainty", dataset.uncertainty, root))
    return dataset


def load_case(path: str | os.PathLike[str]) -> Case:
    """Load the case in folder ``path`` (or its ``case.toml``), validating every file it names."""
    path = pathlib.Path(path)
    root = path.parent if path.name == CASE_FILE else path
    if not (root / CASE_FILE).is_file():
        what = "no such folder" if not root.exists() else f"no {CASE_FILE} in it"
        raise DatasetError(root, "", what, f"a case folder holding a {CASE_FILE} (see the README's case layout)")
    case_file = from_toml(CaseFile, read_toml(root / CASE_FILE), file=root / CASE_FILE)
    orbit = case_file.orbit
    if orbit is not None and orbit.apogee_nmi < orbit.perigee_nmi:
        raise DatasetError(root / CASE_FILE, "orbit.apogee_nmi", f"{orbit.apogee_nmi}, below perigee_nmi "
                           f"{orbit.perigee_nmi}", "an apogee at or above the perigee")
    tables = {"trajectory": Trajectory, "mass_table": MassTable, "slosh_table": SloshTable,
              "aero_table": AeroTable}
    stages = {}
    for stage in case_file.stages:
        loaded = {}
        for key, cls in tables.items():
            name = getattr(stage, key)
            loaded[key] = (load_record(cls, referenced_file(root / CASE_FILE, f"stages[{stage.number}].{key}",
                                                            name, root), root) if name else None)
        stages[stage.number] = StageTables(number=stage.number, **loaded)
    slices, files = {}, {}
    for entry in case_file.slices:
        file = referenced_file(root / CASE_FILE, f"slices[{entry.name}].file", entry.file, root)
        dataset = load_slice(file, root)
        if dataset.name != entry.name:
            raise DatasetError(file, "name", f'"{dataset.name}"', f'"{entry.name}", as case.toml lists it')
        slices[entry.name] = dataset
        files[entry.name] = file
    return Case(name=case_file.case.name, title=case_file.case.title, root=root.resolve(), slices=slices,
                stages=stages, slice_files=files, launch_site=case_file.launch_site, orbit=orbit)
