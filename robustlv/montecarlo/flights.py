"""The Monte Carlo's draws flown through the 6-DOF (``robustlv montecarlo --6dof``): insertion and load figures.

The slice uncertainty sets and the 6-DOF's dispersions (:mod:`robustlv.sim6dof.dispersions`) are different fields,
so a *flight map* says which fields of the uncertainty sets (dotted paths, as in ``cases/<vehicle>/uncertainty/``)
move which 6-DOF parameters (dotted paths into :class:`robustlv.sim6dof.parameters.FlightParameters`). Sample
``i`` of a slice moves each mapped flight parameter by the relative change its field takes in that sample's draw:

    flight value = nominal flight value * value(delta) / value(0),

``value`` the IFL map of the field's first value (:meth:`robustlv.uncertainty.ParameterUncertainty.values_at`),
``delta`` the draw of sample ``i`` on the first axis (pitch, then lateral) that perturbs the parameter: the very
draws of the frequency-domain samples. ``{stage}`` in a flight path is the slice's stage number. The default map
(:data:`FLIGHT_MAP`) carries the fields that are the same physical quantity in both models:

* ``aero.cz_alpha_per_rad`` to ``aero.cn_scale`` (the normal-force slope; the 6-DOF's factor on the normal and
  side force coefficients);
* ``aero.cm_alpha_per_rad`` to ``aero.cm_scale`` (the pitching-moment slope; its factor on the moments);
* ``engines[*].thrust_lbf`` to ``stage{stage}.vacuum_thrust_lbf`` (the engines' thrust).

The other fields of the sets (mass properties and the slosh and flex models at the slice's time, the dynamic
pressure, which is an outcome of the trajectory) have no 6-DOF parameter and are listed as not flown. A map file
(``--6dof MAP``) replaces the default::

    [[map]]
    field = "aero.cz_alpha_per_rad"
    flight = "aero.cn_scale"

Each flight (:func:`fly_sample`, one runner task) starts from the case's nominal flight parameters
(:func:`robustlv.sim6dof.nominal_parameters`), flies to insertion or to ``until_s``, and keeps the insertion
figures of :func:`robustlv.sim6dof.summary.flight_summary` (perigee, apogee and inclination of the osculating orbit
at the flight's end) and its loads (largest ``|q alpha|`` and gimbal angle).
"""

import dataclasses
import zlib

import numpy as np

from robustlv.data.paths import PathError, get_values, replace_values
from robustlv.data.schema import from_toml, spec
from robustlv.data.toml_io import read_toml
from robustlv.errors import DatasetError
from robustlv.montecarlo.draws import AXIS_NUMBERS
from robustlv.sim6dof import flight_vehicle, fly, nominal_parameters
from robustlv.sim6dof.summary import flight_summary

FLIGHT_FIGURES = ("perigee_nmi", "apogee_nmi", "inclination_deg", "max_qalpha_psf_deg", "max_gimbal_deg")
"""The figures of a flight, in the order of :class:`FlightFigures`'s fields."""
FLIGHT_PERCENTILES = (1, 5, 50, 95, 99)
"""Percentiles of each flight figure (the loads' upper tail, the insertion's both tails)."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class FlightMapEntry:
    field: str = spec("-", "dotted path of a slice uncertainty-set field, e.g. aero.cz_alpha_per_rad")
    flight: str = spec("-", "dotted path into the 6-DOF flight parameters, e.g. aero.cn_scale ({stage}: the "
                            "slice's stage)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class FlightMap:
    map: tuple[FlightMapEntry, ...] = spec("-", "uncertainty-set fields and the 6-DOF parameters they move")


FLIGHT_MAP = FlightMap(map=(FlightMapEntry(field="aero.cz_alpha_per_rad", flight="aero.cn_scale"),
                            FlightMapEntry(field="aero.cm_alpha_per_rad", flight="aero.cm_scale"),
                            FlightMapEntry(field="engines[*].thrust_lbf", flight="stage{stage}.vacuum_thrust_lbf")))
"""The default flight map (module text)."""


def flight_path(entry, stage):
    """The 6-DOF path of ``entry`` for a slice of stage ``stage``."""
    return entry.flight.replace("{stage}", str(stage))


def load_flight_map(path, case, datasets):
    """Read and check a flight map file (module text) against the case's flight parameters and the uncertainty
    sets of ``datasets``; an unknown field of either side is one :class:`robustlv.errors.DatasetError`."""
    flight_map = from_toml(FlightMap, read_toml(path), file=path)
    parameters = nominal_parameters(case)
    fields = sorted({p.field for d in datasets for p in d.uncertainty_set.parameters})
    for k, entry in enumerate(flight_map.map):
        if entry.field not in fields:
            raise DatasetError(path, f"map[{k}].field", f'"{entry.field}"',
                               f"a field of the selected slices' uncertainty sets: {', '.join(fields)}")
        for stage in sorted({d.stage for d in datasets}):
            try:
                values = get_values(parameters, flight_path(entry, stage))
            except PathError as exc:
                raise DatasetError(path, f"map[{k}].flight", f'"{entry.flight}" ({exc})',
                                   "a dotted path to a number of the 6-DOF flight parameters "
                                   "(robustlv.sim6dof.parameters), e.g. aero.cn_scale") from None
            if any(isinstance(v, bool) or not isinstance(v, (int, float)) for _, v in values):
                raise DatasetError(path, f"map[{k}].flight", f'"{entry.flight}", which does not end at a number',
                                   "a dotted path to a number of the 6-DOF flight parameters")
    return flight_map


@dataclasses.dataclass(frozen=True, kw_only=True)
class MappedParameter:
    """One uncertain parameter of a slice that a flight map flies: its name, the axis whose draws it takes, and
    the 6-DOF path it moves."""

    name: str
    axis: str
    field: str
    flight: str


def mapped_parameters(dataset, parameters, axis_parameters, flight_map):
    """The :class:`MappedParameter` records of a slice (``parameters`` its
    :class:`~robustlv.uncertainty.ParameterUncertainty` records, ``axis_parameters`` axis to the names its draws
    hold, pitch first) and the names of its parameters that no map entry flies."""
    by_field = {e.field: e for e in flight_map.map}
    mapped, not_flown = [], []
    for p in parameters:
        axis = next((a for a in sorted(axis_parameters, key=AXIS_NUMBERS.get) if p.name in axis_parameters[a]),
                    None)
        if p.field in by_field and axis is not None:
            mapped.append(MappedParameter(name=p.name, axis=axis, field=p.field,
                                          flight=flight_path(by_field[p.field], dataset.stage)))
        else:
            not_flown.append(p.name)
    return mapped, not_flown


def flight_parameters(nominal, mapped, ranges, deltas):
    """The flight parameters of one sample: ``nominal`` with each :class:`MappedParameter` moved by its field's
    relative change at ``deltas[name]`` (module text; ``ranges`` name to ParameterUncertainty), and the values
    set, by flight path."""
    parameters, values = nominal, {}
    for m in mapped:
        p = ranges[m.name]
        ratio = p.values_at(deltas[m.name])[0] / p.nominal[0][1]
        parameters = replace_values(parameters, m.flight, lambda v, ratio=ratio: float(v * ratio))
        values[m.flight] = [float(v) for _, v in get_values(parameters, m.flight)]
    return parameters, values


def flight_seed(seed, slice_name, index):
    """The 6-DOF seed (its gusts) of one sample flight: a function of the run's seed, the slice and the sample."""
    return int(np.random.SeedSequence([int(seed), zlib.crc32(slice_name.encode()), int(index)]).generate_state(1)[0])


@dataclasses.dataclass(frozen=True, kw_only=True)
class FlightFigures:
    """The outcome of one sample flight.

    Attributes
    ----------
    perigee_nmi, apogee_nmi, inclination_deg : float
        The osculating orbit at the flight's end (insertion, or ``until_s``).
    max_qalpha_psf_deg : float
        Largest ``|q alpha|`` (psf deg).
    max_gimbal_deg : float
        Largest gimbal angle of any engine.
    end_s : float
        Flight time at the end.
    """

    perigee_nmi: float
    apogee_nmi: float
    inclination_deg: float
    max_qalpha_psf_deg: float
    max_gimbal_deg: float
    end_s: float


def fly_sample(case, parameters, until_s, seed):
    """One sample flight (a runner task): :class:`FlightFigures` of the case's vehicle with ``parameters``."""
    vehicle = flight_vehicle(case, parameters)
    flight = fly(vehicle, until_s=until_s, seed=seed)
    summary = flight_summary(vehicle, flight)
    insertion = summary["insertion"]
    return FlightFigures(perigee_nmi=insertion["perigee_nmi"], apogee_nmi=insertion["apogee_nmi"],
                         inclination_deg=insertion["inclination_deg"],
                         max_qalpha_psf_deg=summary["max_qalpha_psf_deg"], max_gimbal_deg=summary["max_gimbal_deg"],
                         end_s=float(flight.history.time_s[-1]))
