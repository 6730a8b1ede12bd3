"""Checks of a dataset against what a vehicle model needs, beyond what the loader validates.

Records can be built or perturbed in code (``dataclasses.replace``), so the
model builder re-checks what its equations rely on and raises
:class:`robustlv.errors.DatasetError` naming the key, what was found and what
was expected.
"""

import numpy as np

from robustlv.errors import DatasetError


def _inside(position, geometry):
    x, y, z = position
    return -geometry.length_ft <= x <= 0.0 and np.hypot(y, z) <= 0.5 * geometry.diameter_ft


def check_model_inputs(dataset, *, slosh, modes):
    """Raise :class:`DatasetError` for the first problem that makes the model equations meaningless.

    Parameters
    ----------
    dataset : SliceDataset
    slosh : bool
        Slosh masses are modelled (internally or externally): their frequency needs a positive
        axial acceleration and their masses must lie inside the vehicle.
    modes : sequence of FlexMode
        The flex modes the model uses; each needs a shape and slope at every location the
        model applies a force or reads a sensor.
    """
    geometry = dataset.geometry
    where = [("sensors.imu_ft", dataset.sensors.imu_ft), ("sensors.accelerometer_ft",
                                                          dataset.sensors.accelerometer_ft)]
    if slosh:
        where += [(f"slosh[{s.name}].position_ft", s.position_ft) for s in dataset.slosh]
    for key, position in where:
        if not _inside(position, geometry):
            raise DatasetError(dataset.source, key, f"{list(position)}, outside the vehicle",
                               f"a point inside the body (x from 0 at the nose to -{geometry.length_ft:g} ft, "
                               f"radius up to {0.5 * geometry.diameter_ft:g} ft)")
    flight = dataset.flight
    if flight.velocity_ft_s <= 0:
        raise DatasetError(dataset.source, "flight.velocity_ft_s", f"{flight.velocity_ft_s:g} with qbar_psf = "
                           f"{flight.qbar_psf:g}", "a positive airspeed (alpha_dot and beta_dot divide the "
                           "normal and lateral forces by it)")
    if slosh and dataset.slosh and flight.axial_accel_ft_s2 <= 0:
        raise DatasetError(dataset.source, "flight.axial_accel_ft_s2", f"{flight.axial_accel_ft_s2:g}",
                           "a positive axial acceleration (the slosh frequency scales with its square root)")
    slosh_mass = sum(s.mass_slug for s in dataset.slosh) if slosh else 0.0
    if slosh_mass >= dataset.mass.mass_slug:
        raise DatasetError(dataset.source, "slosh", f"sloshing masses totalling {slosh_mass:g} slug",
                           f"less than the vehicle mass {dataset.mass.mass_slug:g} slug")
    needed = [e.name for e in dataset.engines] + [j.name for j in dataset.rcs_jets]
    needed += [s.name for s in dataset.slosh] if slosh else []
    needed += ["imu", "accelerometer", "gust"]
    for mode in modes:
        missing = [n for n in needed if n not in mode.points]
        if missing:
            raise DatasetError(dataset.source, "flex.modes_file", f"mode {mode.number} without the points "
                               f"{missing}", f"a shape and slope at every location the model uses "
                               f"({', '.join(needed)})")
