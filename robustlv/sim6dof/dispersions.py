"""Dispersion files: the flight parameters to vary and their ranges, one random draw per seed.

A TOML file in the uncertainty sets' form (:mod:`robustlv.data.uncertainty`), the fields dotted
paths into :class:`robustlv.sim6dof.parameters.FlightParameters`::

    title = "stage-1 performance"
    [[parameters]]
    name = "thrust1"
    field = "stage1.vacuum_thrust_lbf"
    percent = 1.0            # or absolute = 300.0 (in the field's unit)

Each value is drawn uniformly in ``[nominal - d, nominal + d]`` by
``numpy.random.default_rng(seed)``, in the file's order. A field the parameters do not have,
a parameter with neither or both of ``percent`` and ``absolute``, or a range that leaves the
field's valid range (its ``spec``) is refused before anything flies.
"""

import dataclasses

import numpy as np

from robustlv.data.paths import PathError, get_values, replace_values, value_ranges
from robustlv.data.schema import from_toml, spec
from robustlv.data.toml_io import read_toml
from robustlv.errors import DatasetError


@dataclasses.dataclass(frozen=True, kw_only=True)
class Dispersion:
    name: str = spec("-", "parameter name")
    field: str = spec("-", "dotted path into the flight parameters, e.g. stage1.vacuum_thrust_lbf")
    percent: float | None = spec("%", "half-range in percent of the nominal value", default=None, low=0)
    absolute: float | None = spec("-", "half-range in the field's unit", default=None, low=0)
    note: str = spec("-", "where the number comes from", default="")


@dataclasses.dataclass(frozen=True, kw_only=True)
class DispersionSet:
    title: str = spec("-", "what the dispersions are", default="")
    parameters: tuple[Dispersion, ...] = spec("-", "the dispersed parameters")


def _half_range(dispersion, value):
    return abs(value) * dispersion.percent / 100.0 if dispersion.percent is not None else dispersion.absolute


def load_dispersions(path, parameters):
    """Read and check a dispersion file against ``parameters`` (module docstring); returns the set."""
    dispersions = from_toml(DispersionSet, read_toml(path), file=path)
    for d in dispersions.parameters:
        key = f"parameters[{d.name}]"
        if (d.percent is None) == (d.absolute is None):
            raise DatasetError(path, key, "both or neither of percent and absolute", "exactly one of them")
        try:
            values = get_values(parameters, d.field)
            ranges = value_ranges(parameters, d.field)
        except PathError as exc:
            raise DatasetError(path, f"{key}.field", f'"{d.field}" ({exc})',
                               "a dotted path to a number of the flight parameters (robustlv.sim6dof.parameters)"
                               ) from None
        for (where, value), (_, meta) in zip(values, ranges):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise DatasetError(path, f"{key}.field", f'"{d.field}", which reaches {where} = {value!r}',
                                   "a path that ends at a number")
            half = _half_range(d, value)
            low, high = value - half, value + half
            lo, hi = meta.get("low"), meta.get("high")
            if (lo is not None and (low < lo or (low == lo and meta.get("low_open")))) or \
                    (hi is not None and (high > hi or (high == hi and meta.get("high_open")))):
                unit = meta.get("unit", "")
                raise DatasetError(path, key, f"a range {low:g} to {high:g} {unit} for {where}",
                                   f"a range inside the field's valid range {lo if lo is not None else '-inf'} to "
                                   f"{hi if hi is not None else 'inf'} {unit}")
    return dispersions


def draw(dispersions, parameters, seed):
    """The parameters with each dispersed value drawn (module docstring) and the drawn values by name."""
    rng = np.random.default_rng(seed)
    drawn = {}
    for d in dispersions.parameters:
        u = rng.uniform(-1.0, 1.0)
        parameters = replace_values(parameters, d.field, lambda v, d=d, u=u: float(v + u * _half_range(d, v)))
        drawn[d.name] = [float(v) for _, v in get_values(parameters, d.field)]
    return parameters, drawn
