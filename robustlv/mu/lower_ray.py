"""mu lower bound of real-parameter structures by a search along rays of the state-space model.

Robust stability (real scalar blocks): the first crossing of the imaginary
axis along rays of the real parameters, :mod:`robustlv.mu.lower_ray_stability`
(its docstring says when it misses the worst perturbation). Robust
performance (one trailing full complex block besides): the balance of those
rays against the performance gain, :mod:`robustlv.mu.lower_ray_performance`.
"""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.mu.blocks import BlockStructure, ComplexFull, ComplexScalar, RealScalar
from robustlv.mu.bounds import as_structure
from robustlv.mu.errors import MuError
from robustlv.mu.frequency_response import response_function
from robustlv.mu.lower_ray_performance import given_stability, performance_bound
from robustlv.mu.lower_ray_stability import (
    MODE_SCALE,
    MODE_STARTS,
    RayBound,
    RealLoop,
    RealSearch,
    mode_vertices,
    real_bound,
    real_directions,
)
from robustlv.mu.stability import unstable_poles

__all__ = ["RayBound", "ray_lower_bound"]


def _check_structure(structure):
    blocks = structure.blocks
    real = [b for b in blocks if isinstance(b, RealScalar)]
    tail_ok = len(real) == len(blocks) or (len(real) == len(blocks) - 1 and isinstance(blocks[-1], ComplexFull))
    if not real or not tail_ok or any(isinstance(b, ComplexScalar) for b in blocks):
        raise MuError(
            f"ray lower bound: found the block structure {structure.to_mussv().tolist()}; expected real "
            "scalar blocks, optionally followed by one full complex block (robust performance)."
        )


def _check_system(system, structure):
    if not isinstance(system, control.StateSpace) or system.dt not in (0, None):
        raise MuError(f"ray lower bound: found {type(system).__name__} (dt = {getattr(system, 'dt', None)}); "
                      "expected a continuous-time control.StateSpace.")
    if (system.noutputs, system.ninputs) != structure.matrix_shape:
        raise MuError(f"ray lower bound: found a system with {system.noutputs} outputs and {system.ninputs} "
                      f"inputs; expected {structure.matrix_shape[0]} outputs and {structure.matrix_shape[1]} "
                      f"inputs for the block structure {structure.to_mussv().tolist()}.")
    bad = unstable_poles(system)
    if bad.size:
        raise MuError(f"ray lower bound: found {bad.size} pole(s) of M with non-negative real part (largest "
                      f"{bad.real.max():.6g}); expected a stable M(s), the nominal loop that the rays start from.")


def _matrix_function(system):
    """``omega -> M(j omega)`` for a scalar (one matrix, ``D`` at ``inf``) or an array of frequencies."""
    evaluate = response_function(system)
    feedthrough = np.asarray(system.D, dtype=complex)

    def matrix_at(omega):
        if np.ndim(omega) == 0:
            return feedthrough.copy() if np.isinf(omega) else evaluate(np.array([float(omega)]))[0]
        return evaluate(np.asarray(omega, dtype=float))
    return matrix_at


def _default_grid(system):
    poles = np.abs(np.linalg.eigvals(np.asarray(system.A))) if system.nstates else np.array([1.0])
    return np.concatenate([[0.0], np.geomspace(poles.min() / 10.0, poles.max() * 10.0, 200)])


def ray_lower_bound(system: control.StateSpace,
                    blocks: BlockStructure | Sequence[RealScalar | ComplexScalar | ComplexFull] | ArrayLike, *,
                    omega: ArrayLike | None = None, starts: Sequence[np.ndarray] = (), corners: int = 8,
                    seed: int = 0, stability: RayBound | None = None) -> RayBound:
    """Verified mu lower bound of a real (RS) or real + one full complex block (RP) structure.

    A lower bound only, not always near mu: an interior worst case at a
    frequency other than the best vertex ray's crossing is missed
    (:mod:`robustlv.mu.lower_ray_stability`, "When it cannot find the worst
    perturbation").

    Robust stability: the smallest ``s*`` over directions ``V = diag(v_i I)``
    (``max |v_i| = 1``) at which the loop ``A + B s V (I - D s V)^-1 C`` of
    ``M(s)`` closed by the real blocks first has an eigenvalue ``j omega*`` on
    the imaginary axis (or ``I - D s V`` is singular, ``omega* = inf``); then
    ``det(I - M(j omega*) s* V) = 0`` and ``mu >= 1 / s*``. Robust
    performance (trailing ``ComplexFull(r, c)`` on the last ``r`` inputs and
    last ``c`` outputs of ``M``): the largest ``min(1 / s, sigma_max(F(s, omega)))``
    with ``F = M22 + M21 s V (I - M11 s V)^-1 M12`` and ``s < s*``, which is at
    least the robust-stability value; the real blocks keep the loop stable.

    Parameters
    ----------
    system : control.StateSpace
        Stable continuous-time ``M(s)``, ``(sum cols) x (sum rows)`` of Delta.
    blocks : BlockStructure, sequence of blocks or mussv matrix
        ``RealScalar`` blocks, optionally followed by one ``ComplexFull``.
    omega : array_like, optional
        Frequency grid, rad/s (the sweep's); it sets the first scale of the
        scans (``1 / max sigma_max(M11)`` on it) and, for robust performance,
        the first frequencies of the performance gain. Default: 0 and 200
        log-spaced points from a tenth of the slowest to ten times the
        fastest pole of ``M``.
    starts : sequence of ndarray
        Perturbations of shape ``structure.delta_shape`` (e.g. a sweep's
        ``peak_delta``) whose real-block values and signs are tried first.
    corners : int
        Random vertices ``v_i = +-1`` tried besides ``+-e_i``, ``+-1`` and the starts.
    seed : int
        Seed of the random vertices; the result is deterministic given it.
    stability : RayBound, optional
        Robust performance only: the bound this function returned for the
        real blocks alone (``M11`` of the same system, on the same ``omega``),
        taken as the robust-stability part instead of searching the real
        directions again.

    Returns
    -------
    RayBound
        ``lower``, ``omega`` (rad/s), ``delta`` (``det(I - M(j omega) delta) = 0``,
        ``||delta|| = 1 / lower``) and the real ``direction``.

    Raises
    ------
    MuError
        If the structure is not real blocks (plus one trailing full block), the
        system is not a stable continuous StateSpace of the structure's size,
        or a start has the wrong shape.

    Examples
    --------
    A damping term ``2 zeta w (1 + 0.5 delta)`` of ``x'' + 2 zeta w x' + w^2 x = 0``
    crosses zero at ``delta = -2``, at ``omega = w``: ``mu = 0.5``.

    >>> import control
    >>> from robustlv.mu import RealScalar
    >>> w, zeta = 3.0, 0.05
    >>> m = control.ss([[0, 1], [-w**2, -2 * zeta * w]], [[0], [-zeta * w]], [[0, 1]], [[0]])
    >>> bound = ray_lower_bound(m, [RealScalar(1)])
    >>> round(bound.lower, 9), round(bound.omega, 9)
    (0.5, 3.0)
    """
    structure = as_structure(blocks)
    _check_structure(structure)
    _check_system(system, structure)
    grid = _default_grid(system) if omega is None else np.asarray(omega, dtype=float)
    if grid.ndim != 1 or grid.size == 0 or not np.all(np.isfinite(grid)) or np.any(grid < 0):
        raise MuError(f"ray lower bound omega: found {grid.size} value(s) of shape {grid.shape} with negative "
                      "or non-finite entries; expected a 1-D grid of frequencies >= 0 in rad/s.")
    loop = RealLoop(system, structure)
    matrix_at = _matrix_function(system)
    m_grid = matrix_at(grid)
    n = loop.wires
    peak = np.linalg.norm(m_grid[:, :n, :n], ord=2, axis=(-2, -1)).max()
    if not peak > 0:
        return RayBound(0.0, float(grid[0]), np.zeros(structure.delta_shape, dtype=complex), np.zeros(loop.sizes.size))
    search = RealSearch(loop, 1.0 / peak)
    rng = np.random.default_rng(seed)
    from_starts, uniform, later = real_directions(structure, starts, rng, corners)
    given = None
    if stability is not None and not structure.is_real:
        # The real directions were searched for robust stability: only the starts are tried against that bound.
        given = given_stability(stability, loop)
        if given[0] > 0:
            search.best = (1.0 / given[0], given[3], given[1])
        directions = from_starts
    else:
        directions = from_starts + uniform + mode_vertices(loop, 0.0, np.zeros(loop.sizes.size), MODE_STARTS) + later
    for v in directions:
        if search.consider(v):
            search.sign_moves()
    if search.best is not None and given is None:
        s_best, v_best, _ = search.best
        for v in mode_vertices(loop, MODE_SCALE * s_best, v_best, MODE_STARTS):
            if search.consider(v):
                search.sign_moves()
    if search.best is None:
        real = (0.0, float(grid[0]), np.zeros((n, n), dtype=complex), np.zeros(loop.sizes.size))
    elif given is not None and given[0] > 0 and search.best[0] >= 1.0 / given[0]:
        real = given
    else:
        real = real_bound(structure, loop, lambda w: matrix_at(w)[:n, :n], search, rng)
    if structure.is_real:
        return RayBound(*real)
    return performance_bound(structure, loop, matrix_at, grid, m_grid, search, real, starts)
