"""Branch and bound over frequency on a sweep's D,G upper bounds.

Each bound a sweep evaluated is certified whatever effort went into it; the
peak of mu can only be where the upper bound exceeds the best lower bound,

    upper(omega) > peak_lower * (1 + gap_rtol),

so the effort goes to the largest upper bound while it does, one step at a
time (:func:`refine_upper`), each step one of four named refinements
(``_seed_from_exact``, ``_deep_fast``, ``_exact_lmi``, ``_full_fast``, chosen
by ``_next_step``), within a :class:`RefineBudget`. A bound whose cheap value
is below a refined one cannot hold the peak and is left as it is.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from robustlv.mu.bounds import exact_upper, fast_upper
from robustlv.mu.evaluated import CHEAP, EXACT, FULL, EvaluatedFrequencies
from robustlv.mu.upper_fast import warm_start_of

_REFINE_BATCH = 8
_SEED_BATCH = 32
_SEED_RTOL = 1e-2
_DEEP = 10


@dataclass(frozen=True)
class RefineBudget:
    """Effort left to :func:`refine_upper`.

    Attributes
    ----------
    refinements : int
        Full fast optimisations left (a batch of ``n`` frequencies counts ``n``).
    exact_solves : int
        Exact LMI solves left.
    exact : bool
        Whether the exact bound may run at all: the LMI, or above ``options.effort.sdp_max_size`` ``_DEEP`` times the
        fast iterations in its place. False (``RefineBudget.fast_only``) when ``options.sdp`` is
        ``"never"``, and for the zoom after a covering.
    """

    refinements: int
    exact_solves: int = 0
    exact: bool = True

    @classmethod
    def fast_only(cls, refinements: int) -> RefineBudget:
        return cls(refinements, 0, exact=False)

    def with_more_exact_solves(self, count: int) -> RefineBudget:
        """The budget with ``count`` more exact solves (unchanged when the exact bound may not run)."""
        return replace(self, exact_solves=self.exact_solves + count) if self.exact else self


@dataclass(frozen=True)
class _Frontier:
    """What a refinement step is chosen on: every record's upper bound, effort and seeding, the largest bound
    (``top``), the exact solutions and, per record, the nearest one and whether it is within ``_SEED_RTOL``."""

    upper: np.ndarray
    effort: np.ndarray
    seeded: np.ndarray
    top: int
    exact: np.ndarray
    near: np.ndarray
    nearest: np.ndarray
    floor: float


def _frontier(points: EvaluatedFrequencies, floor: float) -> _Frontier:
    upper, effort, seeded = points.upper(), points.effort(), points.seeded()
    exact = np.flatnonzero(effort == EXACT)
    near = np.zeros(effort.size, dtype=bool)
    nearest = np.zeros(effort.size, dtype=int)
    if exact.size:
        omega = points.omega()
        distance = np.abs(omega[:, None] - omega[exact][None, :])
        nearest = exact[distance.argmin(axis=1)]
        near = distance.min(axis=1) <= _SEED_RTOL * omega[nearest]
    return _Frontier(upper, effort, seeded, int(np.argmax(upper)), exact, near, nearest, floor)


def _refit(points, structure, batch, warm, iterations, lmi_rtol, effort=FULL):
    """The fast optimisation at records ``batch`` from ``warm`` (None: cold); keeps the better bounds."""
    mp = structure.pad(points.matrices(batch))
    up, d, g, reached = fast_upper(structure, mp, iterations, warm, lmi_rtol)
    for j, i in enumerate(batch):
        points.lower_upper(i, up[j], d[j], g[j], tuple(r[j] for r in reached), effort)


def _seed_from_exact(points, structure, options, f, budget, peak_lower):
    """The largest bound and the other unseeded ones near an exact solution and above every exact bound (highest
    first, at most ``_SEED_BATCH``): the full fast optimisation from that solution's scalings (the fast
    optimisation can stall at a kink the exact solve got past)."""
    batch = np.flatnonzero((f.effort < EXACT) & ~f.seeded & f.near & (f.upper > f.upper[f.exact].max()))
    batch = batch[np.argsort(-f.upper[batch])][:min(_SEED_BATCH, budget.refinements)]
    _refit(points, structure, batch, points.warm_of(f.nearest[batch]), options.effort.upper_iterations,
           options.lmi_rtol)
    for i in batch:
        points.mark_seeded(i)
    return replace(budget, refinements=budget.refinements - batch.size)


def _deep_fast(points, structure, options, f, budget, peak_lower):
    """Above ``options.effort.sdp_max_size`` (the solver's time grows too fast with the size): ``_DEEP`` times the fast
    iterations from a cold start at the largest bound in place of the exact LMI, counted as a refinement."""
    _refit(points, structure, [f.top], None, _DEEP * options.effort.upper_iterations, options.lmi_rtol, EXACT)
    return replace(budget, refinements=budget.refinements - 1)


def _exact_lmi(points, structure, options, f, budget, peak_lower):
    """The exact LMI at the largest bound (:func:`robustlv.mu.bounds.exact_upper`, to ``sweep_sdp_rtol``)."""
    record = points[f.top]
    mp = structure.pad(record.matrix[None])[0]
    up, d, g = exact_upper(structure, mp, record.d, record.g, peak_lower, f.upper[f.top],
                           options.sweep_sdp_rtol, options.lmi_rtol)
    warm = tuple(part[0] for part in warm_start_of(structure, d[None], g[None]))
    points.lower_upper(f.top, up, d, g, warm, EXACT)
    return replace(budget, exact_solves=budget.exact_solves - 1)


def _full_fast(points, structure, options, f, budget, peak_lower):
    """The largest bound, cheap, with every cheap bound above the largest refined one (highest first, at most
    ``_REFINE_BATCH``): the full fast optimisation from a cold start (a warm start from a neighbour whose worst
    direction differs can stall)."""
    settled = f.upper[f.effort > CHEAP].max(initial=f.floor)
    batch = np.flatnonzero((f.effort == CHEAP) & (f.upper > settled))
    batch = batch[np.argsort(-f.upper[batch])][:min(_REFINE_BATCH, budget.refinements)]
    _refit(points, structure, batch, None, options.effort.upper_iterations, options.lmi_rtol)
    return replace(budget, refinements=budget.refinements - batch.size)


def _next_step(f: _Frontier, budget: RefineBudget, oversized: bool):
    """The refinement the largest bound gets next, or None when it has had all the effort
    available: seeded from a nearby exact solution when there is one; then the exact bound (the first exact
    LMI to the largest bound, later ones to refined bounds, or to any once the refinements are spent); then the
    full fast optimisation of a cheap bound."""
    effort, refinements = f.effort[f.top], budget.refinements
    if effort == EXACT:
        return None
    if f.near[f.top] and not f.seeded[f.top] and refinements > 0:
        return _seed_from_exact
    if oversized and budget.exact and refinements > 0:
        return _deep_fast
    if not oversized and budget.exact_solves > 0 and (effort == FULL or f.exact.size == 0 or refinements == 0):
        return _exact_lmi
    if effort == CHEAP and refinements > 0:
        return _full_fast
    return None


def refine_upper(points: EvaluatedFrequencies, structure, options, peak_lower: float,
                 budget: RefineBudget) -> RefineBudget:
    """Branch and bound over frequency on the upper bound; returns the budget left.

    Repeatedly takes the frequency with the largest upper bound while it
    exceeds ``peak_lower`` by more than ``gap_rtol`` and gives it the next
    refinement (``_next_step``): near an exact solution (within
    ``_SEED_RTOL`` in frequency), it and the other bounds above the exact ones
    are refitted from the scalings of that solution; the first exact LMI goes
    to the largest bound, later ones to refined bounds (above
    ``options.effort.sdp_max_size``, ``_DEEP`` times the fast iterations from a cold
    start replace it, counted as a refinement); a cheap bound is refined, with
    every cheap bound above the largest refined one, by the full fast
    optimisation from a cold start. It stops when the largest bound has had all
    the effort ``budget`` allows.
    """
    floor = peak_lower * (1 + options.gap_rtol)
    oversized = structure.padded_size > options.effort.sdp_max_size
    while True:
        f = _frontier(points, floor)
        if f.upper[f.top] <= floor:
            return budget
        step = _next_step(f, budget, oversized)
        if step is None:
            return budget
        budget = step(points, structure, options, f, budget, peak_lower)
