"""The time-slice vehicle dataset: everything a linear model of one flight instant needs."""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.design import ControlDesign
from robustlv.data.schema import spec
from robustlv.data.uncertainty import UncertaintySet
from robustlv.data.vehicle import (
    Actuator,
    Aerodynamics,
    Engine,
    FlexMode,
    FlexSettings,
    FlightCondition,
    Geometry,
    Gust,
    MassProperties,
    RcsJet,
    Sensors,
    SloshMass,
    _outside,
)


@dataclasses.dataclass(frozen=True, kw_only=True)
class SliceDataset:
    """One time-slice dataset, as loaded (includes resolved, referenced files read).

    ``flex_modes``, ``uncertainty_set``, ``control_design`` and ``source`` are
    filled in by the loader from the files that ``flex.modes_file``,
    ``uncertainty`` and ``design`` name; they are not keys of the TOML file.
    """

    name: str = spec("-", "slice name, e.g. T80")
    stage: int = spec("-", "vehicle stage flying at this slice", low=1, high=2)
    title: str = spec("-", "one line on the slice", default="")
    geometry: Geometry = spec("-", "outer shape")
    flight: FlightCondition = spec("-", "flight condition")
    mass: MassProperties = spec("-", "mass properties")
    aero: Aerodynamics = spec("-", "aerodynamic coefficients")
    engines: tuple[Engine, ...] = spec("-", "rocket engines")
    rcs_jets: tuple[RcsJet, ...] = spec("-", "reaction-control thrusters", default=())
    slosh: tuple[SloshMass, ...] = spec("-", "propellant slosh modes", default=())
    sensors: Sensors = spec("-", "sensor locations")
    gust: Gust = spec("-", "wind-gust direction", default=Gust())
    actuator: Actuator | None = spec("-", "gimbal actuator of the TVC engines", default=None)
    flex: FlexSettings = spec("-", "flex-mode set used", default=FlexSettings())
    uncertainty: str = spec("-", "uncertainty-set file, relative to this dataset", default="")
    design: str = spec("-", "control-design file, relative to this dataset", default="")
    flex_modes: tuple[FlexMode, ...] = spec("-", "modes of the flex set (loaded)", default=(), toml=False)
    uncertainty_set: UncertaintySet | None = spec("-", "the uncertainty set (loaded)", default=None, toml=False)
    control_design: ControlDesign | None = spec("-", "the control design (loaded)", default=None, toml=False)
    source: str = spec("-", "file the slice was read from", default="", toml=False)

    @property
    def tvc_engines(self) -> tuple[Engine, ...]:
        """Engines that gimbal, in dataset order."""
        return tuple(e for e in self.engines if e.gimbal_pitch or e.gimbal_yaw)

    @property
    def used_flex_modes(self) -> tuple[FlexMode, ...]:
        """The first ``flex.n_modes`` modes of the set."""
        return self.flex_modes[: self.flex.n_modes]

    def flex_points(self) -> list[str]:
        """Names of the locations every used flex mode must give a shape for."""
        names = [e.name for e in self.engines] + [j.name for j in self.rcs_jets] + [s.name for s in self.slosh]
        return names + ["imu", "accelerometer", "gust"]

    def _problems(self):
        if not self.engines:
            yield ("engines", "no engines", "at least one engine")
        where = [(f"engines[{e.name}].position_ft", e.position_ft) for e in self.engines]
        where += [(f"slosh[{s.name}].position_ft", s.position_ft) for s in self.slosh]
        where += [(f"rcs_jets[{j.name}].position_ft", j.position_ft) for j in self.rcs_jets]
        where += [("sensors.imu_ft", self.sensors.imu_ft), ("sensors.accelerometer_ft",
                                                           self.sensors.accelerometer_ft),
                  ("mass.cg_ft", self.mass.cg_ft)]
        for key, position in where:
            if _outside(position, self.geometry):
                yield (key, f"{list(position)}", f"a point inside the vehicle (x from 0 at the nose to "
                       f"-{self.geometry.length_ft:g} ft at the base, radius up to "
                       f"{0.5 * self.geometry.diameter_ft:g} ft)")
        names = [e.name for e in self.engines] + [j.name for j in self.rcs_jets] + [s.name for s in self.slosh]
        for name in set(names):
            if names.count(name) > 1 or name in ("imu", "accelerometer", "gust"):
                yield ("engines", f'the location name "{name}" used twice',
                       "distinct names for engines, RCS jets and slosh masses")
        if self.flight.velocity_ft_s <= 0:
            aero = f" with qbar_psf = {self.flight.qbar_psf:g} (aerodynamics on)" if self.flight.qbar_psf > 0 else ""
            yield ("flight.velocity_ft_s", f"{self.flight.velocity_ft_s:g}{aero}",
                   "a positive airspeed (the alpha and beta states divide by it)")

def check_flex_modes(dataset):
    """Problems of the loaded flex set against the dataset: count and the named points each mode must have."""
    if dataset.flex.n_modes > len(dataset.flex_modes):
        yield ("flex.n_modes", f"{dataset.flex.n_modes}", f"at most the {len(dataset.flex_modes)} modes of "
               f"{dataset.flex.modes_file}")
    needed = dataset.flex_points()
    for mode in dataset.used_flex_modes:
        missing = [n for n in needed if n not in mode.points]
        if missing:
            yield ("flex.modes_file", f"mode {mode.number} without points {missing}",
                   f"a shape and slope at every location the dataset needs ({', '.join(needed)})")


def mode_point(mode, name):
    """(shape, slope) arrays of ``mode`` at location ``name``."""
    point = mode.points[name]
    return np.asarray(point.shape, float), np.asarray(point.slope, float)
