"""Tolerances and effort of the mu engine."""

from dataclasses import dataclass

from robustlv.mu.errors import MuError


@dataclass(frozen=True)
class BoxEffort:
    """What a sweep may spend on the branch and bound over the real-parameter box (:mod:`robustlv.mu.upper_box`).

    Attributes
    ----------
    budget : int
        Most sub-boxes the branch and bound makes in one sweep, over all its frequencies and levels
        (the rule that spends them: :func:`robustlv.mu.sweep.mu_sweep`, "Effort").
    per_attempt : int
        Most sub-boxes of one attempt (one frequency at one level); 0: no branch and bound.
    """

    budget: int
    per_attempt: int


EFFORTS = {
    "fast": BoxEffort(budget=64, per_attempt=32),
    "default": BoxEffort(budget=512, per_attempt=64),
    "thorough": BoxEffort(budget=4096, per_attempt=256),
}
"""The ``effort`` presets of :class:`MuOptions`. ``"fast"`` keeps the attempt size the sweep had before the budget
rule (32 sub-boxes) with 64 in all: on the seeded 14-parameter problem of ``tests/test_mu_box_budget.py``, where
the D,G bound is 23 % above the lower bound, it leaves 8 %; ``"default"`` closes it to ``box_rtol`` (2.1 %; an
external 14-parameter problem needed about 30 sub-boxes per frequency). A sub-box of a 14-parameter problem costs
about 0.05 s at 150 fast iterations."""


@dataclass(frozen=True)
class MuOptions:
    """Tolerances and effort for the mu bounds and sweeps.

    Attributes
    ----------
    gap_rtol : float
        Relative gap ``(upper - lower) / upper`` under which the fast upper
        bound is accepted without the exact LMI (SDP) solve.
    sdp : str
        Where the exact D,G-scaling LMI is solved with cvxpy + Clarabel:
        ``"gap"`` wherever the fast bound is not within ``gap_rtol`` of the
        lower bound (and, in a sweep, only where it could hold the peak),
        ``"never"`` (fast bound only), ``"always"``.
    sdp_rtol : float
        Relative tolerance of the search on beta in the exact solve.
    sweep_sdp_rtol : float
        The same in a sweep (its exact solves only settle the peak).
    max_sdp : int
        Most exact solves a sweep does.
    sdp_max_size : int
        Largest padded size of ``M`` for which a sweep solves the exact LMI
        (the interior-point time grows with the sixth power of it: about 0.2 s
        a solve at 13-16, 10 s at 33); above it a sweep spends ten times
        ``upper_iterations`` of the fast optimisation instead.
    upper_iterations : int
        Iterations of the fast D,G optimisation (BFGS).
    grid_effort : float
        Fraction of ``upper_iterations`` a sweep spends at a frequency warm
        started from a neighbour, before refinement.
    max_refine : int
        Most frequencies of a sweep refined with the full
        ``upper_iterations`` (those whose upper bound could hold the peak,
        highest first).
    lmi_rtol : float
        Scale-aware tolerance of the eigenvalue check of the LMI certificate.
    lower_restarts : int
        Random restarts of the power iteration (besides the deterministic start).
    lower_iterations : int
        Iterations of each power iteration.
    search_max_blocks : int
        Largest number of blocks for which a structure with real blocks gets
        the local search over the block parameters (SLSQP) after the power
        iteration.
    search_starts : int
        Random starts of that search (besides the power-iteration perturbation).
    seed : int
        Seed of the restarts; results are deterministic given the seed.
    peak_rtol : float
        Relative tolerance on the peak frequency of a sweep.
    box_rtol : float
        A sweep over a structure with real blocks tightens its D,G upper
        bounds by branch and bound over the real-parameter box
        (:mod:`robustlv.mu.upper_box`) where they exceed the best lower bound
        by more than this (relative): to this level, or to the lowest of the
        levels ``1 + box_rtol 2^j`` times it certified within the budget
        (:mod:`robustlv.mu.sweep`, "Effort").
    effort : str
        ``"fast"``, ``"default"`` or ``"thorough"``: the budget of that branch
        and bound (:data:`EFFORTS`, :meth:`box_effort`).
    box_max : int or None
        Most sub-boxes of one attempt of that branch and bound (one frequency at
        one level; 0: none); None takes the ``effort`` preset's.
    box_budget : int or None
        Most sub-boxes of that branch and bound in one sweep; None takes the
        ``effort`` preset's.
    cover_rtol : float
        The covering of the frequency axis (:mod:`robustlv.mu.covering`) is
        at the largest bound evaluated times ``1 + cover_rtol``.
    cover_points : int
        Most frequencies a sweep of a model adds to close that covering (past
        it the sweep is certified on its grid only).
    peak_candidates : int
        Number of grid intervals a sweep refines when searching for the peak
        (0: no search between grid points and no local search for the lower
        bound at the largest upper bound, only the branch and bound of the
        upper bound over the frequencies evaluated).
    """

    gap_rtol: float = 1e-3
    sdp: str = "gap"
    sdp_rtol: float = 1e-4
    sweep_sdp_rtol: float = 1e-3
    max_sdp: int = 4
    sdp_max_size: int = 24
    upper_iterations: int = 150
    grid_effort: float = 0.4
    max_refine: int = 128
    lmi_rtol: float = 1e-9
    lower_restarts: int = 4
    lower_iterations: int = 40
    search_max_blocks: int = 16
    search_starts: int = 2
    seed: int = 0
    peak_rtol: float = 1e-5
    peak_candidates: int = 3
    cover_rtol: float = 5e-4
    cover_points: int = 200
    box_rtol: float = 0.02
    effort: str = "default"
    box_max: int | None = None
    box_budget: int | None = None

    def __post_init__(self):
        if self.sdp not in ("gap", "never", "always"):
            raise MuError(f"MuOptions.sdp: found {self.sdp!r}; expected 'gap', 'never' or 'always'.")
        if isinstance(self.grid_effort, bool) or not isinstance(self.grid_effort, (int, float)) \
                or not 0 < self.grid_effort <= 1:
            raise MuError(f"MuOptions.grid_effort: found {self.grid_effort!r}; expected a number in (0, 1].")
        for name in ("gap_rtol", "sdp_rtol", "sweep_sdp_rtol", "lmi_rtol", "peak_rtol", "box_rtol", "cover_rtol"):
            value = getattr(self, name)
            if not 0 < value < 1:
                raise MuError(f"MuOptions.{name}: found {value!r}; expected a number in (0, 1).")
        for name in ("max_sdp", "upper_iterations", "lower_restarts", "lower_iterations",
                     "search_max_blocks", "search_starts", "peak_candidates", "max_refine", "sdp_max_size",
                     "box_max", "box_budget", "cover_points"):
            value = getattr(self, name)
            if value is None and name in ("box_max", "box_budget"):
                continue
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise MuError(f"MuOptions.{name}: found {value!r}; expected a non-negative integer.")
        if self.effort not in EFFORTS:
            raise MuError(f"MuOptions.effort: found {self.effort!r}; expected one of "
                          f"{', '.join(repr(name) for name in EFFORTS)}.")

    def box_effort(self) -> BoxEffort:
        """The box branch and bound's budget: the ``effort`` preset with ``box_max`` and ``box_budget`` where set."""
        preset = EFFORTS[self.effort]
        return BoxEffort(budget=preset.budget if self.box_budget is None else self.box_budget,
                         per_attempt=preset.per_attempt if self.box_max is None else self.box_max)
