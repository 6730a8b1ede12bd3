"""The certified region sampled on the rebuilt vehicle: a robust-stability certificate the vehicle must not contradict.

A robust-stability bound ``mu_u`` of an axis claims that every combination of
the axis's parameters with ``|delta_i| <= 1 / mu_u`` keeps the closed loop
stable. :func:`region_check` tries the claim on the rebuilt (non-LFT) vehicle
(:class:`robustlv.analysis.rebuilt.Rebuilder`), the axis's parameters moved
together and the others at nominal, at radius ``r = REGION_FACTOR / mu_u``:

* every vertex ``delta_i = +-r`` when the axis has at most
  ``MAX_VERTEX_PARAMETERS`` parameters, else ``RANDOM_VERTICES`` random ones
  (real-parameter worst cases sit mostly at vertices);
* ``INTERIOR_POINTS`` points drawn uniformly in the box ``[-r, r]^n``;

from NumPy's ``default_rng(seed)``, a generator independent of the mu
searches. A parameter whose map or field cannot reach ``r`` (an asymmetric
map's pole at ``delta = 1 / b``, a mass through zero) is sampled only up to
``REGION_FACTOR`` of where it can, and the record lists it in ``capped``.
One sample with a closed-loop pole of real part ``>= 0`` contradicts the
certificate, and the axis fails with that sample's parameters named.
"""

import dataclasses
import itertools

import numpy as np

from robustlv.data.paths import value_ranges
from robustlv.data.schema import out_of_range

REGION_FACTOR = 0.999
MAX_VERTEX_PARAMETERS = 12
RANDOM_VERTICES = 2000
INTERIOR_POINTS = 1000
REPORTED_UNSTABLE = 10
"""Unstable samples kept in the record (the worst first); ``unstable_count`` counts them all."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class RegionSample:
    """One parameter combination (name to normalised delta) and its rebuilt loop's largest pole real part (1/s)."""

    deltas: dict
    max_pole_real: float


@dataclasses.dataclass(frozen=True, kw_only=True)
class RegionCheck:
    """The rebuilt vehicle sampled inside the certified region of one axis.

    Attributes
    ----------
    radius : float
        ``REGION_FACTOR / mu_u``: the largest ``|delta|`` sampled.
    vertices, interior : int
        Number of vertices (all of them when ``all_vertices``) and of interior points sampled.
    all_vertices : bool
        Every vertex of the box was sampled.
    unstable_count : int
        Samples whose rebuilt closed loop has a pole with real part ``>= 0``.
    unstable : tuple of RegionSample
        The worst ``REPORTED_UNSTABLE`` of them, largest pole real part first.
    max_pole_real : float
        Largest pole real part over every sample (1/s).
    worst : RegionSample
        The sample where it is reached.
    capped : dict
        Parameters sampled below ``radius`` (name to the largest ``|delta|`` sampled).
    """

    radius: float
    vertices: int
    interior: int
    all_vertices: bool
    unstable_count: int
    unstable: tuple
    max_pole_real: float
    worst: RegionSample
    capped: dict

    @property
    def passed(self):
        """No sample inside the certified region is unstable."""
        return self.unstable_count == 0

    def describe(self):
        """One line naming the worst unstable sample's parameters, or saying none was found."""
        if self.passed:
            return (f"{self.vertices + self.interior} rebuilt samples at radius {self.radius:.4g} stable "
                    f"(largest pole real part {self.max_pole_real:.3g})")
        worst = self.unstable[0]
        named = ", ".join(f"{name} {delta:+.4g}" for name, delta in worst.deltas.items())
        return (f"{self.unstable_count} of {self.vertices + self.interior} rebuilt samples inside radius "
                f"{self.radius:.4g} unstable; worst pole real part {worst.max_pole_real:.3g} at {named}")


def reachable_radius(dataset, parameter, radius):
    """The largest ``|delta| <= radius`` at which ``parameter``'s map exists and its values stay in range, times
    ``REGION_FACTOR`` when it is below ``radius`` (bisection on the field's valid range)."""

    def valid(delta):
        if parameter.skew * delta >= 1.0:
            return False
        ranges = value_ranges(dataset, parameter.field)
        return not any(out_of_range(v, meta) for (_, meta), v in zip(ranges, parameter.values_at(delta)))

    reach = radius
    for sign in (-1.0, 1.0):
        if valid(sign * reach):
            continue
        low, high = 0.0, reach
        for _ in range(40):
            mid = 0.5 * (low + high)
            low, high = (mid, high) if valid(sign * mid) else (low, mid)
        reach = REGION_FACTOR * low
    return reach


def region_check(dataset, parameters, mu_upper, largest_pole_real, *, seed=0):
    """Sample the certified region ``|delta_i| <= REGION_FACTOR / mu_upper`` on the rebuilt vehicle.

    Parameters
    ----------
    dataset : SliceDataset
        For the fields' valid ranges.
    parameters : sequence of ParameterUncertainty
        The axis's parameters.
    mu_upper : float
        Certified robust-stability peak of the axis (> 0).
    largest_pole_real : callable
        ``largest_pole_real(deltas) -> float`` of the rebuilt closed loop
        (:meth:`robustlv.analysis.rebuilt.Rebuilder.largest_pole_real`).
    seed : int
        Seed of the sampling generator.

    Returns
    -------
    RegionCheck
    """
    radius = REGION_FACTOR / mu_upper
    names = [p.name for p in parameters]
    reach = np.array([reachable_radius(dataset, p, radius) for p in parameters])
    rng = np.random.default_rng(seed)
    n = len(names)
    if n <= MAX_VERTEX_PARAMETERS:
        signs = np.array(list(itertools.product((-1.0, 1.0), repeat=n))).reshape(-1, n)
    else:
        signs = rng.choice((-1.0, 1.0), size=(RANDOM_VERTICES, n))
    interior = rng.uniform(-1.0, 1.0, size=(INTERIOR_POINTS, n))
    samples = []
    for point in np.vstack([signs, interior]) * reach:
        deltas = {name: float(d) for name, d in zip(names, point)}
        samples.append(RegionSample(deltas=deltas, max_pole_real=largest_pole_real(deltas)))
    unstable = sorted((s for s in samples if s.max_pole_real >= 0.0), key=lambda s: -s.max_pole_real)
    worst = max(samples, key=lambda s: s.max_pole_real)
    return RegionCheck(radius=float(radius), vertices=len(signs), interior=len(interior),
                       all_vertices=n <= MAX_VERTEX_PARAMETERS, unstable_count=len(unstable),
                       unstable=tuple(unstable[:REPORTED_UNSTABLE]), max_pole_real=worst.max_pole_real, worst=worst,
                       capped={name: float(r) for name, r in zip(names, reach) if r < radius})


def with_region_checks(dataset, ifl, axes, rebuild, *, seed=0):
    """``axes`` (axis name to AxisRobustness) with each axis's ``region_check`` set from its robust-stability peak
    (none for an axis without parameters or with ``mu_u = 0``)."""
    out = {}
    for name, result in axes.items():
        mu_upper = result.rs_peak.upper
        if not result.parameters or not mu_upper > 0:
            out[name] = result
            continue
        parameters = [ifl.parameter(p) for p in result.parameters]
        check = region_check(dataset, parameters, mu_upper, rebuild.largest_pole_real, seed=seed)
        out[name] = dataclasses.replace(result, region_check=check)
    return out
