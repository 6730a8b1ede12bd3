"""Uncertainty sets: named one-at-a-time variations of slice-dataset fields."""

from __future__ import annotations

import dataclasses
import re
from typing import Self

from robustlv.data.schema import spec

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
UNIFORM, NORMAL = "uniform", "normal"
DISTRIBUTIONS = (UNIFORM, NORMAL)
"""How ``robustlv montecarlo`` draws a parameter inside its range (:mod:`robustlv.montecarlo.draws`)."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class UncertainParameter:
    """One dataset field and how far it may vary.

    The variation is either ``percent`` of the nominal value or ``absolute`` in
    the field's own unit; ``percent_minus`` / ``absolute_minus`` make it
    asymmetric (default: the same size downward). The uncertain value is
    ``nominal + delta * plus`` for delta in [0, 1] and ``nominal + delta * minus``
    for delta in [-1, 0].

    ``distribution`` says how a Monte Carlo run draws the value inside that
    range: ``uniform`` (the default: every value of the range equally likely)
    or ``normal`` with standard deviation ``sigma`` in units of the stated
    variation (``sigma = 1/3``: the range is three sigma), truncated to the
    range.
    """

    name: str = spec("-", "parameter name, used in signal names wp_<name>[k], zp_<name>[k]")
    field: str = spec("-", "dotted path of the perturbed field, e.g. aero.cm_alpha_per_rad, "
                      "engines[*].thrust_lbf, slosh[LOX].mass_slug, flex_modes[1].frequency_rad_s")
    percent: float | None = spec("%", "variation in percent of the nominal value", default=None, low=0,
                                 low_open=True, high=1000)
    absolute: float | None = spec("field unit", "variation in the field's unit", default=None, low=0,
                                  low_open=True)
    percent_minus: float | None = spec("%", "downward variation when asymmetric", default=None, low=0,
                                       low_open=True, high=1000)
    absolute_minus: float | None = spec("field unit", "downward variation when asymmetric", default=None,
                                        low=0, low_open=True)
    note: str = spec("-", "where the variation comes from", default="")
    distribution: str | None = spec("-", "how a Monte Carlo run draws the value inside its range: uniform (the "
                                    "default) or normal", default=None)
    sigma: float | None = spec("variation", "standard deviation of a normal distribution, in units of the stated "
                               "variation (1/3: the range is three sigma)", default=None, low=0, low_open=True)

    def _problems(self):
        if not _NAME.match(self.name):
            yield ("name", f'"{self.name}"', "a name of letters, digits and underscores starting with a letter")
        if (self.percent is None) == (self.absolute is None):
            yield ("percent", "both or neither of percent and absolute", "exactly one of them")
        if self.percent is None and self.percent_minus is not None:
            yield ("percent_minus", "percent_minus with an absolute variation", "absolute_minus")
        if self.absolute is None and self.absolute_minus is not None:
            yield ("absolute_minus", "absolute_minus with a percent variation", "percent_minus")
        if self.distribution is not None and self.distribution not in DISTRIBUTIONS:
            yield ("distribution", f'"{self.distribution}"', " or ".join(f'"{d}"' for d in DISTRIBUTIONS))
        if self.distribution == NORMAL and self.sigma is None:
            yield ("sigma", 'nothing with distribution = "normal"',
                   "sigma, the standard deviation in units of the stated variation (e.g. 0.333 for a 3-sigma range)")
        if self.distribution != NORMAL and self.sigma is not None:
            yield ("sigma", f"sigma = {self.sigma:g} without a normal distribution", 'distribution = "normal" with it')

    def plus_minus(self, nominal: float) -> tuple[float, float]:
        """Sizes (up, down) of the variation about ``nominal``, both non-negative, in the field's unit."""
        if self.percent is not None:
            down = self.percent if self.percent_minus is None else self.percent_minus
            return abs(nominal) * self.percent / 100.0, abs(nominal) * down / 100.0
        down = self.absolute if self.absolute_minus is None else self.absolute_minus
        return self.absolute, down

    def value_at(self, nominal: float, delta: float) -> float:
        """Physical value for a normalised delta in [-1, 1]."""
        up, down = self.plus_minus(nominal)
        return nominal + delta * (up if delta >= 0 else down)

    def scaled(self, factor: float) -> Self:
        """The same parameter with every variation multiplied by ``factor``."""
        def mul(v):
            return None if v is None else v * factor
        return dataclasses.replace(self, percent=mul(self.percent), absolute=mul(self.absolute),
                                   percent_minus=mul(self.percent_minus),
                                   absolute_minus=mul(self.absolute_minus))


@dataclasses.dataclass(frozen=True, kw_only=True)
class UncertaintySet:
    """The uncertain parameters of one slice."""

    title: str = spec("-", "what the set covers", default="")
    svd_tolerance: float = spec("-", "singular values below this fraction of the largest are dropped",
                                default=1e-6, low=0, high=1)
    parameters: tuple[UncertainParameter, ...] = spec("-", "the uncertain parameters", default=())

    def scaled(self, factor: float) -> Self:
        """The set with every variation multiplied by ``factor``."""
        return dataclasses.replace(self, parameters=tuple(p.scaled(factor) for p in self.parameters))
