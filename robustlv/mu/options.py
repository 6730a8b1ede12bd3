"""Tolerances and effort of the mu engine."""

from dataclasses import dataclass

from robustlv.mu.errors import MuError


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
        (:mod:`robustlv.mu.upper_box`) at every frequency whose bound exceeds
        the best lower bound by more than this (relative), to that level.
    box_max : int
        Most sub-boxes per frequency in that branch and bound (0: none).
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
    box_max: int = 32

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
                     "box_max", "cover_points"):
            value = getattr(self, name)
            if not isinstance(value, int) or value < 0:
                raise MuError(f"MuOptions.{name}: found {value!r}; expected a non-negative integer.")
