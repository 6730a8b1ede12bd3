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
variable of the local search for a destabilising perturbation. The exact LMI
is solved at the frequencies whose fast upper bound could hold the peak.
"""

from dataclasses import dataclass, replace

import control
import numpy as np

from robustlv.mu.bounds import as_structure, search_starts, stack_bounds
from robustlv.mu.lower_search import local_search
from robustlv.mu.errors import MuError
from robustlv.mu.frequency_response import frequency_response, response_function
from robustlv.mu.options import MuOptions
from robustlv.mu.upper_fast import osborne_scaling

_CHUNK = 64
_COARSE_STRIDE = 8
_ZOOM_POINTS = 17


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
        Largest certified upper bound over every frequency evaluated.
    peak_upper_omega : float
        Frequency of ``peak_upper``, rad/s.
    evaluated_omega, evaluated_upper, evaluated_lower : ndarray
        All frequencies evaluated (grid and refinements, sorted) and their bounds.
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


def _grid_bounds(structure, m, options, progress):
    """Bounds on the grid: a coarse pass, then the rest warm-started from it.

    The real-parameter search is left to :func:`_searched_grid` (``floor`` inf).
    """
    k = m.shape[0]
    upper, lower = np.zeros(k), np.zeros(k)
    delta = np.zeros((k,) + structure.delta_shape, dtype=complex)
    coarse = np.arange(0, k, _COARSE_STRIDE)
    rest = np.setdiff1d(np.arange(k), coarse)
    done = 0
    warm_all = None
    for part, start in ((coarse, None), (rest, "warm")):
        for lo in range(0, part.size, _CHUNK):
            idx = part[lo:lo + _CHUNK]
            warm = None
            if start == "warm" and warm_all is not None:
                nearest = np.clip(np.round(idx / _COARSE_STRIDE).astype(int), 0, coarse.size - 1)
                warm = (warm_all[0][nearest], warm_all[1][nearest])
            up, low, _, _, dl, reached = stack_bounds(structure, m[idx], options, warm=warm,
                                                      floor=np.inf)
            upper[idx], lower[idx], delta[idx] = up, low, dl
            if start is None and reached is not None:
                if warm_all is None:
                    warm_all = (np.zeros((coarse.size,) + reached[0].shape[1:]),
                                np.zeros((coarse.size,) + reached[1].shape[1:]))
                pos = lo + np.arange(idx.size)
                warm_all[0][pos], warm_all[1][pos] = reached
            done += idx.size
            if progress is not None:
                progress(done, k)
    return upper, lower, delta


def _envelope(structure, m):
    """Balanced ``sigma_max`` of each matrix: an upper bound of complex mu."""
    mp = structure.pad(m)
    t = osborne_scaling(structure, mp)
    return np.linalg.norm(t[:, :, None] * mp / t[:, None, :], ord=2, axis=(-2, -1))


def _candidates(values, count):
    """Indices of the ``count`` largest positive values."""
    order = np.argsort(-values)[:count]
    return [int(i) for i in order if values[i] > 0]


def mu_sweep(system, blocks, omega, *, options=MuOptions(), progress=None):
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
    upper, lower, delta = _grid_bounds(structure, m, fast, progress)
    searched = not structure.is_complex and len(structure.blocks) <= options.search_max_blocks
    if searched:
        _searched_grid(structure, m, upper, lower, delta, fast)

    ev_omega, ev_upper, ev_lower = [omega], [upper], [lower]
    best = (lower.max(), omega[np.argmax(lower)], delta[np.argmax(lower)])

    def consider(w, up, low, dl):
        nonlocal best
        ev_omega.append(w)
        ev_upper.append(up)
        ev_lower.append(low)
        j = int(np.argmax(low))
        if low[j] > best[0]:
            best = (low[j], w[j], dl[j])

    if matrix_at is not None:
        count = options.peak_candidates
        picks = set(_candidates(upper, count)) | set(_candidates(lower, count))
        if not structure.is_complex:
            picks |= set(_candidates(_envelope(structure, m), count))
        for i in sorted(picks):
            lo = omega[max(i - 1, 0)]
            hi = omega[min(i + 1, omega.size - 1)]
            if structure.is_real and searched:
                value, attaining, w_star = _spike(structure, matrix_at, lo, hi, omega[i], options)
                if value > best[0]:
                    up, _, _, _, _, _ = stack_bounds(structure, matrix_at(np.array([w_star])), fast,
                                                     floor=np.inf)
                    consider(np.array([w_star]), up, np.array([value]), attaining[None])
            for found in _zoom(structure, matrix_at, lo, hi, fast, options.peak_rtol):
                consider(*found)
        if searched:
            flat_omega, flat_upper = np.concatenate(ev_omega), np.concatenate(ev_upper)
            top = int(np.argmax(flat_upper))
            w_top = np.array([flat_omega[top]])
            if flat_upper[top] > best[0] * (1 + options.gap_rtol):
                up, low, _, _, dl, _ = stack_bounds(structure, matrix_at(w_top), fast, floor=best[0])
                consider(w_top, up, low, dl)
    all_omega = np.concatenate(ev_omega)
    all_upper = np.concatenate(ev_upper)
    all_lower = np.concatenate(ev_lower)
    if options.sdp != "never":
        all_upper = _exact_near_peak(structure, m if matrix_at is None else None, matrix_at, omega,
                                     all_omega, all_upper, all_lower, best[0], options)
        upper = all_upper[:omega.size]
    order = np.argsort(all_omega, kind="stable")
    top = int(np.argmax(all_upper))
    return MuSweep(omega, upper, lower, float(best[0]), float(best[1]), best[2],
                   float(all_upper[top]), float(all_omega[top]),
                   all_omega[order], all_upper[order], all_lower[order])


def _searched_grid(structure, m, upper, lower, delta, options):
    """Local search at the grid points whose upper bound could hold the peak."""
    for i in np.argsort(-upper)[:options.peak_candidates]:
        if upper[i] <= lower.max() * (1 + options.gap_rtol):
            break
        _, low, _, _, dl, _ = stack_bounds(structure, m[i:i + 1], options, floor=lower.max())
        if low[0] > lower[i]:
            lower[i], delta[i] = low[0], dl[0]


def _zoom(structure, matrix_at, lo, hi, options, rtol):
    """Nested dense grids on [lo, hi] around the largest lower (then upper) bound."""
    found = []
    while True:
        w = np.linspace(lo, hi, _ZOOM_POINTS)
        up, low, _, _, dl, _ = stack_bounds(structure, matrix_at(w), options, floor=np.inf)
        found.append((w, up, low, dl))
        score = low if low.max() > 0 else up
        centre = w[int(np.argmax(score))]
        step = (hi - lo) / (_ZOOM_POINTS - 1)
        if step <= rtol * max(centre, 1e-300):
            return found
        lo, hi = max(centre - step, lo), min(centre + step, hi)


def _spike(structure, matrix_at, lo, hi, centre, options):
    """Local search over (real parameters, frequency) on [lo, hi].

    Starts at ``||delta|| = 1 / sigma_max(M(j centre))``, the smallest norm
    that can make ``I - M Delta`` singular.
    """
    rng = np.random.default_rng(options.seed)
    sigma = max(np.linalg.norm(matrix_at(np.array([centre]))[0], 2), 1e-300)
    eye = np.eye(structure.delta_shape[0])
    starts = [eye / sigma, -eye / sigma]
    starts += search_starts(structure, np.zeros(structure.delta_shape), sigma, rng,
                            2 * len(structure.blocks))
    return local_search(structure, lambda w: matrix_at(np.array([w]))[0], starts,
                        omega_bracket=(lo, hi), omega_start=centre)


def _exact_near_peak(structure, m_grid, matrix_at, omega, all_omega, all_upper, all_lower,
                     peak_lower, options):
    """Exact LMI where the fast upper bound exceeds the peak lower bound by the gap."""
    could_hold = all_upper > peak_lower * (1 + options.gap_rtol)
    order = np.flatnonzero(could_hold)
    order = order[np.argsort(-all_upper[order])][:options.max_sdp]
    for i in order:
        matrix = m_grid[i:i + 1] if (m_grid is not None and i < omega.size) else \
            matrix_at(np.array([all_omega[i]]))
        exact = replace(options, sdp="always", max_sdp=1)
        up, _, _, _, _, _ = stack_bounds(structure, matrix, exact)
        all_upper = all_upper.copy()
        all_upper[i] = min(all_upper[i], up[0])
    return all_upper
