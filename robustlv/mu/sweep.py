"""mu bounds over a frequency grid and a search for the peak between grid points.

With real parameters, mu can jump between grid points (a lightly damped mode
with a real parameter gives a spike narrower than any grid), so the peak is
searched around the candidates of the grid: the largest upper bounds, the
largest lower bounds and the largest values of the balanced ``sigma_max``
(an upper bound of complex mu, which is continuous in frequency and so
flags the intervals where a spike of real mu can hide). Each candidate
interval between its grid neighbours is zoomed in on by nested dense grids
(every point with certified bounds) until it is narrower than
``peak_rtol * omega``; for purely real structures the frequency is also a
variable of the local search for a destabilising perturbation.

Effort goes where the peak can be (branch and bound over frequency): every
frequency gets a cheap certified upper bound, warm started from the scalings
of the nearest frequency already evaluated; then, highest first, the
frequencies whose upper bound exceeds both the best lower bound (by
``gap_rtol``) and every bound already refined get the full fast
optimisation, and finally the exact LMI, whose solution then warm-starts the
frequencies next to it. This runs on the grid first (so the zoom starts from
good scalings) and again over every frequency evaluated. A frequency whose
cheap bound is below a refined one cannot hold the peak, so its bound is
left as it is (certified, looser). Last, with real blocks, the frequencies
whose D,G bound still exceeds the best lower bound by more than
``box_rtol`` are certified at that level by branch and bound over the
real-parameter box (:mod:`robustlv.mu.upper_box`), which goes below the D,G
bound where that is conservative.

For a model, the certificates of every frequency evaluated then cover the
whole axis ``[0, inf]`` (:mod:`robustlv.mu.covering`): each holds on an
interval computed from the state-space realisation. Where the covering finds
a bound above every one known (a peak the grid and the search missed) the
peak is zoomed in on there and the covering runs again (at most
``COVER_ROUNDS`` times). 0 rad/s is evaluated with the grid, as the covering
starts there.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.mu.axis_intervals import Realisation
from robustlv.mu.blocks import BlockStructure, ComplexFull, ComplexScalar, RealScalar
from robustlv.mu.bounds import StackBounds, as_structure, exact_upper, fast_upper, search_starts, stack_bounds
from robustlv.mu.certificate import certify
from robustlv.mu.covering import ScaledPoint, cover_axis
from robustlv.mu.errors import MuError
from robustlv.mu.frequency_response import frequency_response, response_function
from robustlv.mu.lower import lower_bound, verified_lower
from robustlv.mu.lower_search import local_search
from robustlv.mu.options import MuOptions
from robustlv.mu.upper_box import certificate_near, partition_certified, within_reach
from robustlv.mu.upper_fast import osborne_scaling, scaled_bound, warm_start_of

_CHUNK = 64
_COLD_STRIDE_FINE = 32
_COLD_STRIDE_COARSE = 8
_ZOOM_POINTS_COLD = 17
_ZOOM_POINTS_WARM = 9
_REFINE_BATCH = 8
_SEED_BATCH = 32
_SEED_RTOL = 1e-2
_DEEP = 10
BETWEEN_SPAN = 1.05
"""Largest ratio of the two neighbours' frequencies for which a grid point takes their scalings as they are
(``_between``; the analysis grid's is 1.04)."""
BETWEEN_RTOL = 1e-2
"""Largest excess of such a point's bound over its larger neighbour's that is kept without optimisation."""
COVER_ROUNDS = 4
"""Most coverings of the axis a sweep tries: after each that stops at a peak its frequencies missed, the peak is
zoomed in on (as a grid candidate is) and the covering starts again at the new level."""
SPIKE_STARTS = 4
"""Random structured starts of the local search over (real parameters, frequency) in an interval."""


@dataclass(frozen=True)
class MuSweep:
    """Bounds of mu over frequency and the peak.

    Attributes
    ----------
    omega : ndarray (k,)
        The grid, rad/s.
    upper, lower : ndarray (k,)
        Certified bounds at the grid frequencies.
    peak_lower : float
        Largest verified lower bound found (grid and refinements).
    peak_omega : float
        Frequency of ``peak_lower``, rad/s, located to ``peak_rtol`` relative
        (when the system is a model; on the grid for frequency-response data).
    peak_delta : ndarray
        Perturbation attaining ``peak_lower``: ``det(I - M(j peak_omega)
        peak_delta) = 0``, ``||peak_delta|| = 1 / peak_lower``.
    peak_upper : float
        For a model whose covering closed (``certified == "axis"``): the largest
        ``upper`` of ``intervals``, a bound of mu at every frequency of
        ``[0, inf]``. Otherwise the largest certified upper bound over every
        frequency evaluated.
    peak_upper_omega : float
        Frequency of the largest upper bound evaluated, rad/s.
    evaluated_omega, evaluated_upper, evaluated_lower : ndarray
        All frequencies evaluated (grid and refinements, sorted) and their bounds.
    box_partitions : tuple of (float, BoxCertificate)
        Each frequency whose upper bound the box branch and bound certified, with
        its certificate (sorted by frequency): a start for a frequency next to it.
    intervals : tuple of FrequencyInterval
        For a model: closed intervals ``(omega_low, omega_high, upper)`` in order,
        each with the scalings that certify ``mu <= upper`` on all of it
        (:mod:`robustlv.mu.covering`); empty for frequency-response data.
    certified : str
        ``"axis"`` when ``intervals`` cover ``[0, inf]``: then ``peak_upper``
        is their largest ``upper``, a bound of mu at every frequency.
        ``"grid"`` for frequency-response data or a covering that did not close
        within ``options.cover_points`` added frequencies: then ``peak_upper``
        bounds mu at the frequencies evaluated only.
    """

    omega: np.ndarray
    upper: np.ndarray
    lower: np.ndarray
    peak_lower: float
    peak_omega: float
    peak_delta: np.ndarray
    peak_upper: float
    peak_upper_omega: float
    evaluated_omega: np.ndarray
    evaluated_upper: np.ndarray
    evaluated_lower: np.ndarray
    box_partitions: tuple = ()
    intervals: tuple = ()
    certified: str = "grid"


def _check_stable(system):
    poles = np.linalg.eigvals(np.asarray(system.A)) if system.nstates else np.array([])
    bad = poles[poles.real >= -1e-12 * np.maximum(1.0, np.abs(poles))]
    if bad.size:
        listed = ", ".join(f"{p.real:.6g}{p.imag:+.6g}j" for p in bad[:8])
        more = f" (and {bad.size - 8} more)" if bad.size > 8 else ""
        raise MuError(
            f"system: found {bad.size} pole(s) with non-negative real part: {listed}{more}; "
            "expected a nominally stable system (mu-analysis of robust stability assumes the "
            "nominal loop is stable)."
        )


def _check_omega(omega):
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if omega.ndim != 1 or omega.size == 0 or not np.all(np.isfinite(omega)) or np.any(omega < 0) \
            or np.any(np.diff(omega) <= 0):
        raise MuError(
            f"omega: found {omega.size} value(s) that are not a strictly increasing list of "
            "finite frequencies >= 0; expected e.g. numpy.logspace(-2, 2, 400) in rad/s."
        )
    return omega


class _Points:
    """Every frequency a sweep evaluated: matrix, bounds, scalings, warm start, effort.

    ``level`` is the effort spent on the upper bound: 0 cheap, 1 the full fast
    optimisation (cold, or from a nearby exact solution: then ``seeded``), 2
    the exact LMI (or, above ``sdp_max_size``, ten times the fast iterations).
    """

    def __init__(self):
        self.omega, self.matrix, self.upper, self.lower, self.delta = [], [], [], [], []
        self.d, self.g, self.warm, self.level, self.seeded = [], [], [], [], []
        self.state = []

    def add(self, omega, matrix, bounds: StackBounds, level):
        for i, w in enumerate(omega):
            self.omega.append(float(w))
            self.matrix.append(matrix[i])
            self.upper.append(float(bounds.upper[i]))
            self.lower.append(float(bounds.lower[i]))
            self.delta.append(bounds.delta[i])
            self.d.append(bounds.d[i])
            self.g.append(bounds.g[i])
            self.warm.append(tuple(part[i] for part in bounds.reached))
            self.state.append(tuple(part[i] for part in bounds.state))
            self.level.append(level)
            self.seeded.append(False)

    def warm_near(self, omega):
        """Warm starts (upper bound, power iteration) of each frequency from the nearest one evaluated."""
        known = np.array(self.omega)
        nearest = np.abs(known[None, :] - np.asarray(omega)[:, None]).argmin(axis=1)
        return self.warm_of(nearest), _stacked(self.state, nearest)

    def warm_of(self, index):
        return _stacked(self.warm, index)

    def improve(self, i, upper, d, g, warm, level):
        """Keep the smaller of two certified bounds at point ``i``."""
        if upper < self.upper[i]:
            self.upper[i], self.d[i], self.g[i], self.warm[i] = float(upper), d, g, warm
        self.level[i] = max(self.level[i], level)


def _stacked(per_point, index):
    return tuple(np.stack([per_point[i][j] for i in index]) for j in range(len(per_point[0])))


def _cheap_iterations(options):
    return max(1, round(options.grid_effort * options.upper_iterations))


def _evaluate(points, structure, omega, matrix, options, floor=np.inf, cold=False):
    """Bounds at new frequencies: cheap, warm started from their nearest neighbours
    (``cold``: the full fast optimisation from Osborne balancing)."""
    warm, state = (None, None) if cold or not points.omega else points.warm_near(omega)
    iterations = options.upper_iterations if warm is None else _cheap_iterations(options)
    bounds = stack_bounds(structure, matrix, options, warm=warm, floor=floor, iterations=iterations,
                          lower_warm=state)
    points.add(omega, matrix, bounds, 0)
    return bounds


def _grid_bounds(points, structure, omega, m, options, progress):
    """Bounds on the grid: a coarse pass (cold; every ``_COLD_STRIDE_FINE``-th frequency on a fine grid, see
    ``BETWEEN_SPAN``, every ``_COLD_STRIDE_COARSE``-th on a coarser one), then passes that halve the stride.

    Each later pass takes the frequencies halfway between those already
    evaluated, warm started from their nearest neighbour, so a warm start is
    never more than the current stride away; the last pass (every other
    frequency) takes the better of its two neighbours' scalings as they are
    (``_between``). Returns the index in ``points`` of each grid
    frequency. The real-parameter search is left to :func:`_searched_grid`
    (``floor`` inf).
    """
    k = m.shape[0]
    position = np.full(k, -1)
    positive = omega[omega > 0]
    fine_grid = positive.size > 2 and np.median(positive[2:] / positive[:-2]) <= BETWEEN_SPAN
    stride = _COLD_STRIDE_FINE if fine_grid else _COLD_STRIDE_COARSE
    first = stride
    while (position < 0).any():
        part = np.flatnonzero((position < 0) & (np.arange(k) % stride == 0))
        for lo in range(0, part.size, _CHUNK):
            idx = part[lo:lo + _CHUNK]
            fine = np.zeros(idx.size, dtype=bool)
            if stride == 1 and first > 1:
                inside = idx + 1 < k
                fine[inside] = omega[idx[inside] + 1] <= BETWEEN_SPAN * omega[idx[inside] - 1]
            between, rest = idx[fine], idx[~fine]
            if between.size:
                _between(points, structure, omega[between], m[between], options, position[between - 1],
                         position[between + 1])
                position[between] = len(points.omega) - between.size + np.arange(between.size)
            if rest.size:
                _evaluate(points, structure, omega[rest], m[rest], options, cold=stride == first)
                position[rest] = len(points.omega) - rest.size + np.arange(rest.size)
            if progress is not None:
                progress(int((position >= 0).sum()), k)
        stride = max(stride // 2, 1)
    return position


def _between(points, structure, omega, matrix, options, left, right):
    """Bounds between evaluated frequencies ``left`` and ``right`` (indices in ``points``).

    The upper bound is first the LMI's at the better of the two neighbours'
    scalings, with no optimisation: over one step of a fine grid the optimal
    scalings barely move (on the bundled max-Q slice's 400-point grid the bound
    is within 2.3 % of the optimised one at 90 % of the frequencies). It is
    kept where it exceeds the larger neighbour's bound by at most
    ``BETWEEN_RTOL``; above that (a peak between the neighbours, or scalings
    that moved) the warm-started optimisation runs from there. Either way the
    bound is certified, and :func:`_refine` refits it where it could hold the
    peak. The power iteration starts from the left neighbour's state.
    """
    mp = structure.pad(matrix)
    (b_left, d_left, g_left), (b_right, d_right, g_right) = (
        scaled_bound(structure, mp, points.warm_of(side)) for side in (left, right))
    take = b_right < b_left
    beta = np.where(take, b_right, b_left)
    d = np.where(take[:, None, None], d_right, d_left)
    g = np.where(take[:, None, None], g_right, g_left)
    reached = [np.where(take.reshape((-1,) + (1,) * (a.ndim - 1)), b, a)
               for a, b in zip(points.warm_of(left), points.warm_of(right))]
    upper = certify(mp, d, g, beta, options.lmi_rtol)
    known = np.array(points.upper)
    redo = np.flatnonzero(upper > np.maximum(known[left], known[right]) * (1 + BETWEEN_RTOL))
    if redo.size:
        up, d_redo, g_redo, r_redo = fast_upper(structure, mp[redo], _cheap_iterations(options),
                                                tuple(r[redo] for r in reached), options.lmi_rtol)
        better = up < upper[redo]
        chosen = redo[better]
        upper[chosen], d[chosen], g[chosen] = up[better], d_redo[better], g_redo[better]
        for part, new in zip(reached, r_redo):
            part[chosen] = new[better]
    lower, delta, state = lower_bound(structure, matrix, upper, options, _stacked(points.state, left))
    points.add(omega, matrix, StackBounds(upper, lower, d, g, delta, tuple(reached), state), 0)


def _envelope(structure, m):
    """Balanced ``sigma_max`` of each matrix: an upper bound of complex mu."""
    mp = structure.pad(m)
    t = osborne_scaling(structure, mp)
    return np.linalg.norm(t[:, :, None] * mp / t[:, None, :], ord=2, axis=(-2, -1))


def _candidates(values, count):
    """Indices of the ``count`` largest positive values."""
    order = np.argsort(-values)[:count]
    return [int(i) for i in order if values[i] > 0]


def mu_sweep(system: control.StateSpace | ArrayLike,
             blocks: BlockStructure | Sequence[RealScalar | ComplexScalar | ComplexFull] | ArrayLike,
             omega: ArrayLike, *, options: MuOptions = MuOptions(),
             progress: Callable[[int, int], object] | None = None,
             known_lower: tuple[float, float, np.ndarray] | None = None) -> MuSweep:
    """Bounds of mu at every frequency of a grid, and the peak between grid points.

    Parameters
    ----------
    system : control.StateSpace or array_like (len(omega), n, m)
        Continuous-time, nominally stable system, or its frequency response
        (then the peak is searched on the grid only).
    blocks : BlockStructure, sequence of blocks, or mussv matrix
        Structure of Delta; ``M(j w)`` is ``(sum cols) x (sum rows)`` of it.
    omega : array_like (k,)
        Strictly increasing frequencies >= 0, rad/s.
    options : MuOptions
    progress : callable(done, total), optional
        Called as the grid is processed.
    known_lower : tuple (lower, omega, delta), optional
        A perturbation found elsewhere (e.g. by
        :func:`robustlv.mu.ray_lower_bound`): it is verified at ``omega``
        (``det(I - M(j omega) delta) = 0``), and its bound, if larger than the
        sweep's own, is the peak lower bound and prunes the peak search from the
        start. Models only (not frequency-response data).

    Returns
    -------
    MuSweep

    Raises
    ------
    MuError
        If the system is unstable (the unstable poles are named), not
        continuous, or its shape does not match the structure or the grid.
    """
    structure = as_structure(blocks)
    omega = _check_omega(omega)
    if isinstance(system, control.StateSpace):
        _check_stable(system)
        m = frequency_response(system, omega)
        matrix_at = response_function(system)
    else:
        m = np.asarray(system)
        if m.ndim != 3 or m.shape[0] != omega.size:
            raise MuError(f"frequency response: found an array of shape {m.shape}; expected "
                          f"({omega.size}, n, m), one matrix per frequency of omega.")
        matrix_at = None
    m = structure.check_matrix(m, "frequency response")
    fast = replace(options, sdp="never")
    points = _Points()
    grid = _grid_bounds(points, structure, omega, m, fast, progress)
    if matrix_at is not None and omega[0] > 0:
        # The covering starts at 0 rad/s: the peak search sees that frequency too.
        _evaluate(points, structure, np.zeros(1), matrix_at(np.zeros(1)), fast)
    if known_lower is not None and matrix_at is not None and np.isfinite(known_lower[1]):
        _add_known(points, structure, matrix_at, known_lower, fast)
    searched = not structure.is_complex and len(structure.blocks) <= options.search_max_blocks
    if searched:
        _searched_grid(points, structure, fast)

    # The grid's peak first (half the exact solves): its solutions warm-start the zoom.
    exacts = options.max_sdp if options.sdp != "never" else None
    budget = _refine(points, structure, options, max(points.lower),
                     (options.max_refine, None if exacts is None else exacts // 2))
    budget = (budget[0], None if exacts is None else budget[1] + exacts - exacts // 2)
    if matrix_at is not None:
        upper, lower = np.array(points.upper)[grid], np.array(points.lower)[grid]
        count = options.peak_candidates
        picks = set(_candidates(upper, count)) | set(_candidates(lower, count))
        if not structure.is_complex:
            picks |= set(_candidates(_envelope(structure, m), count))
        for i in sorted(picks):
            lo = omega[max(i - 1, 0)]
            hi = omega[min(i + 1, omega.size - 1)]
            if structure.is_real and searched:
                value, attaining, w_star = _spike(structure, matrix_at, lo, hi, omega[i], options)
                if value > max(points.lower):
                    w = np.array([w_star])
                    _evaluate(points, structure, w, matrix_at(w), fast)
                    if value > points.lower[-1]:
                        points.lower[-1], points.delta[-1] = value, attaining
            _zoom(points, structure, matrix_at, lo, hi, fast, options.peak_rtol)
        budget = _refine(points, structure, options, max(points.lower), budget)
        if searched and count > 0:
            top = int(np.argmax(points.upper))
            if points.upper[top] > max(points.lower) * (1 + options.gap_rtol):
                _search_lower(points, structure, top, fast)
        _refine(points, structure, options, max(points.lower), budget)
    certificates = {}
    if not structure.is_complex and options.box_max:
        certificates = _box_refine(points, structure, options)
    partitions = tuple(sorted(((points.omega[i], c) for i, c in certificates.items()), key=lambda pair: pair[0]))
    covering = None
    if matrix_at is not None:
        added = ()
        for round_ in range(COVER_ROUNDS):
            covering = _covering(points, structure, system, certificates, partitions, options, added,
                                 final=round_ == COVER_ROUNDS - 1)
            added += covering.added
            if covering.rise is None:
                break
            low, high = covering.rise
            _zoom(points, structure, matrix_at, low, min(high, 2 * low + 1.0), fast, options.peak_rtol)
            _refine(points, structure, options, max(points.lower), (options.max_refine, None))
    all_omega, all_upper, all_lower = (np.array(x) for x in (points.omega, points.upper, points.lower))
    best = int(np.argmax(all_lower))
    top = int(np.argmax(all_upper))
    order = np.argsort(all_omega, kind="stable")
    peak_upper, peak_upper_omega = float(all_upper[top]), float(all_omega[top])
    if covering is not None and covering.complete:
        peak_upper = covering.upper
    return MuSweep(omega, all_upper[grid], all_lower[grid], float(all_lower[best]), float(all_omega[best]),
                   points.delta[best], peak_upper, peak_upper_omega,
                   all_omega[order], all_upper[order], all_lower[order], partitions,
                   () if covering is None else covering.intervals,
                   "axis" if covering is not None and covering.complete else "grid")


def _covering(points, structure, system, certificates, partitions, options, added, final):
    """:func:`robustlv.mu.covering.cover_axis` from every frequency evaluated (its D,G scalings, or its box
    partition where the box branch and bound certified it) and those an earlier covering ``added``."""
    realisation = Realisation.padded(structure, system.A, system.B, system.C, system.D)
    scaled = []
    for i, w in enumerate(points.omega):
        mp = structure.pad(points.matrix[i][None])[0]
        scaled.append(ScaledPoint(w, mp, points.upper[i], points.d[i], points.g[i], points.warm[i],
                                  certificates.get(i)))
    box_level = None
    if certificates:
        box_level = max(points.upper[i] for i in certificates)
    return cover_axis(structure, realisation, scaled + list(added), options, options.cover_points, box_level,
                      partitions, final)


def _add_known(points, structure, matrix_at, known, options):
    """Bounds at the known perturbation's frequency, with its verified lower bound where that is larger."""
    _, w_known, delta = known
    w = np.array([float(w_known)])
    matrix = matrix_at(w)
    _evaluate(points, structure, w, matrix, options)
    value, attaining = verified_lower(structure, matrix, np.asarray(delta, dtype=complex)[None])
    if value[0] > points.lower[-1]:
        points.lower[-1], points.delta[-1] = float(value[0]), attaining[0]


def _search_lower(points, structure, i, options):
    """Power iteration and local search for a perturbation at point ``i`` (its upper bound kept)."""
    floor = max(points.lower)
    found = stack_bounds(structure, points.matrix[i][None], options, floor=floor, warm=points.warm_of([i]),
                         iterations=1)
    if found.lower[0] > points.lower[i]:
        points.lower[i], points.delta[i] = float(found.lower[0]), found.delta[0]


def _searched_grid(points, structure, options):
    """Local search at the grid points whose upper bound could hold the peak."""
    upper, lower = np.array(points.upper), np.array(points.lower)
    for i in np.argsort(-upper)[:options.peak_candidates]:
        if upper[i] <= lower.max() * (1 + options.gap_rtol):
            break
        _search_lower(points, structure, i, options)


def _zoom(points, structure, matrix_at, lo, hi, options, rtol):
    """Nested dense grids on [lo, hi] around the largest lower (then upper) bound.

    Each point starts from its nearest neighbour already evaluated (cheap;
    :func:`_refine` then refits those that could hold the peak), on
    ``_ZOOM_POINTS_WARM`` points a level; but the first grid starts cold, on
    ``_ZOOM_POINTS_COLD`` points, when the interval is wider than
    ``BETWEEN_SPAN`` (the scalings of a coarse grid's neighbours are too far
    off to start from; and with 9 points there instead of 17 the lateral axis
    of the bundled T180 on the report grid missed its interior peak, 0.225
    against 0.381). A level whose upper bounds are all at or below the best
    lower bound known when the zoom began ends it: no point of it can raise
    the peak.
    """
    cold = hi > BETWEEN_SPAN * lo
    known = max(points.lower)
    scale = hi
    while True:
        count = _ZOOM_POINTS_COLD if cold else _ZOOM_POINTS_WARM
        w = np.linspace(lo, hi, count)
        found = _evaluate(points, structure, w, matrix_at(w), options, cold=cold)
        up, low = found.upper, found.lower
        cold = False
        if up.max() <= known:
            return
        score = low if low.max() > 0 else up
        centre = w[int(np.argmax(score))]
        step = (hi - lo) / (count - 1)
        if step <= rtol * max(centre, scale):
            return
        lo, hi = max(centre - step, lo), min(centre + step, hi)


def _complexified_start(structure, m, options):
    """Real parts of the worst perturbation of ``m`` with every real block taken as a complex scalar.

    The power iteration converges on the complex problem where it stalls on the real one; where
    the real worst case is interior (not a vertex), the real parts of the complex one start the
    local search near it (measured on the bundled T180: robust stability 0.383 from this start,
    0.07 or less from each of 20 random ones).
    """
    complex_structure = BlockStructure.from_blocks([ComplexScalar(b.size) for b in structure.blocks])
    sigma = max(np.linalg.norm(m, 2), 1e-300)
    _, delta, _ = lower_bound(complex_structure, m[None], np.array([sigma]), options)
    return np.diag(np.real(np.diag(delta[0]))).astype(complex)


def _spike(structure, matrix_at, lo, hi, centre, options):
    """Local search over (real parameters, frequency) on [lo, hi].

    Starts at ``||delta|| = 1 / sigma_max(M(j centre))``, the smallest norm
    that can make ``I - M Delta`` singular (``+-I`` and ``SPIKE_STARTS``
    random structured directions), and at :func:`_complexified_start`.
    """
    rng = np.random.default_rng(options.seed)
    m = matrix_at(np.array([centre]))[0]
    sigma = max(np.linalg.norm(m, 2), 1e-300)
    eye = np.eye(structure.delta_shape[0])
    starts = [eye / sigma, -eye / sigma, _complexified_start(structure, m, options)]
    starts += search_starts(structure, np.zeros(structure.delta_shape), sigma, rng, SPIKE_STARTS)
    return local_search(structure, lambda w: matrix_at(np.array([w]))[0], starts,
                        omega_bracket=(lo, hi), omega_start=centre)


def _refine(points, structure, options, peak_lower, budget):
    """Branch and bound over frequency on the upper bound.

    Repeatedly takes the frequency with the largest upper bound while it
    exceeds the best lower bound by more than ``gap_rtol``. Near an exact
    solution (within ``_SEED_RTOL`` in frequency) it and the other bounds
    above the exact ones are refined from the scalings of that solution (the
    fast optimisation can stall at a kink the exact solve got past). The
    first exact LMI goes to the largest bound, later ones to refined bounds. A
    cheap bound is refined, with every cheap bound above the largest refined
    one (highest first, in batches), by the full fast optimisation from a
    cold start (a warm start from a neighbour whose worst direction differs
    can stall). Above ``options.sdp_max_size`` the exact LMI is replaced by
    ``_DEEP`` times the iterations from a cold start
    (the solver's time grows too fast with the size), counted as a
    refinement. It stops when the largest bound has had all the effort
    available: ``budget`` ``(refinements, exact solves)``, of which the rest
    is returned; ``exact solves`` None is the fast bound only.
    """
    full = options.upper_iterations
    refines, exacts = budget
    floor = peak_lower * (1 + options.gap_rtol)
    while True:
        upper, level = np.array(points.upper), np.array(points.level)
        seeded = np.array(points.seeded)
        top = int(np.argmax(upper))
        if upper[top] <= floor:
            return refines, exacts
        exact = np.flatnonzero(level == 2)
        omega = np.array(points.omega)
        near = np.zeros(level.size, dtype=bool)
        nearest = np.zeros(level.size, dtype=int)
        if exact.size:
            distance = np.abs(omega[:, None] - omega[exact][None, :])
            nearest = exact[distance.argmin(axis=1)]
            near = distance.min(axis=1) <= _SEED_RTOL * omega[nearest]
        if near[top] and not seeded[top] and level[top] < 2 and refines > 0:
            batch = np.flatnonzero((level < 2) & ~seeded & near & (upper > upper[exact].max()))
            batch = batch[np.argsort(-upper[batch])][:min(_SEED_BATCH, refines)]
            refines -= batch.size
            _refit(points, structure, batch, points.warm_of(nearest[batch]), full, options.lmi_rtol)
            for i in batch:
                points.seeded[i] = True
        elif level[top] < 2 and structure.padded_size > options.sdp_max_size and refines > 0 \
                and exacts is not None:
            refines -= 1
            _refit(points, structure, [top], None, _DEEP * full, options.lmi_rtol, 2)
        elif level[top] < 2 and exacts and structure.padded_size <= options.sdp_max_size \
                and (level[top] == 1 or exact.size == 0 or refines == 0):
            exacts -= 1
            mp = structure.pad(points.matrix[top][None])[0]
            up, d, g = exact_upper(structure, mp, points.d[top], points.g[top], peak_lower, upper[top],
                                   options.sweep_sdp_rtol, options.lmi_rtol)
            warm = tuple(part[0] for part in warm_start_of(structure, d[None], g[None]))
            points.improve(top, up, d, g, warm, 2)
        elif level[top] == 0 and refines > 0:
            settled = upper[level > 0].max(initial=floor)
            batch = np.flatnonzero((level == 0) & (upper > settled))
            batch = batch[np.argsort(-upper[batch])][:min(_REFINE_BATCH, refines)]
            refines -= batch.size
            _refit(points, structure, batch, None, full, options.lmi_rtol)
        else:
            return refines, exacts


def _box_refine(points, structure, options):
    """Branch and bound over the real-parameter box where the D,G bound exceeds the best lower bound.

    While the largest upper bound exceeds ``(1 + box_rtol)`` times the best
    lower bound, that frequency is certified at this level by
    :func:`robustlv.mu.upper_box.certificate_near`, starting from the
    partition of the nearest frequency already certified (the same parameters
    split there), then, if that fails, from the whole box; each new partition
    is then tried as it is on every other frequency above the level at once
    (:func:`robustlv.mu.upper_box.partition_certified`). It stops at the
    first frequency not certified within ``box_max`` sub-boxes or whose bound
    is not :func:`robustlv.mu.upper_box.within_reach` of the target, whose
    D,G bound then stands as the peak upper bound. Returns the certificate of
    each point certified (by index).
    """
    target = max(points.lower) * (1 + options.box_rtol)
    certificates = {}
    if not target > 0:
        return certificates
    while True:
        upper = np.array(points.upper)
        top = int(np.argmax(upper))
        if not within_reach(upper[top], target):
            return certificates
        mp = structure.pad(points.matrix[top][None])[0]
        certificate = certificate_near(structure, mp, target, options, points.omega[top],
                                       [(points.omega[i], c) for i, c in certificates.items()])
        if not certificate.certified:
            return certificates
        certificates[top] = certificate
        points.upper[top] = float(target)
        upper = np.array(points.upper)
        rest = np.flatnonzero(within_reach(upper, target))
        if rest.size:
            passed = partition_certified(structure, structure.pad(np.stack([points.matrix[i] for i in rest])),
                                         target, certificate, iterations=options.upper_iterations,
                                         lmi_rtol=options.lmi_rtol)
            for i in rest[passed]:
                certificates[int(i)] = certificate
                points.upper[i] = float(target)


def _refit(points, structure, batch, warm, iterations, lmi_rtol, level=1):
    """The fast optimisation at points ``batch`` from ``warm`` (None: cold); keeps the better bounds."""
    mp = structure.pad(np.stack([points.matrix[i] for i in batch]))
    up, d, g, reached = fast_upper(structure, mp, iterations, warm, lmi_rtol)
    for j, i in enumerate(batch):
        points.improve(i, up[j], d[j], g[j], tuple(r[j] for r in reached), level)
