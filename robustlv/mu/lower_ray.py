"""mu lower bound of real-parameter structures by a search along rays of the state-space model.

For ``M(s) = C (s I - A)^-1 B + D`` and a real structure
``Delta = diag(delta_i I_{r_i})``, the loop closed by ``w = Delta z`` has

    A(Delta) = A + B Delta (I - D Delta)^-1 C.

Along a ray ``Delta = s V``, ``V = diag(v_i I_{r_i})``, ``max |v_i| = 1``,
the loop is stable at ``s = 0`` (``M`` is stable) and first loses stability
at the smallest ``s*`` where an eigenvalue of ``A(s V)`` reaches the
imaginary axis at ``j omega*`` (then ``det(I - M(j omega*) s* V) = 0``) or
where ``I - D s V`` becomes singular (the crossing at ``omega = inf``,
``M(j inf) = D``). So ``mu >= 1 / s*`` at ``omega*``: the eigenvalues of the
state-space model see every frequency at once, and no grid can miss a spike
of real mu. ``s*`` is found by a scan of ``s`` and a root of the largest real
part of the eigenvalues; the direction ``V`` by the vertices (signs
``+-1``), improved by the first-order change of the crossing eigenvalue,

    d lambda / d delta_i = y^H B (I - Delta D)^-1 E_i (I - D Delta)^-1 C x / (y^H x),

whose signs are the vertex that moves it furthest to the right (the
minimiser of ``||delta||_inf`` on the linearised stability boundary), and
polished by :func:`robustlv.mu.lower_search.local_search` (from the best ray and a few random
interior perturbations).

With one trailing full complex block (robust performance), closing the real
blocks at ``s V`` (loop still stable) gives the performance channel
``F(s, omega) = M22 + M21 s V (I - M11 s V)^-1 M12``; its largest singular
value ``g`` gives a complex ``Delta_p`` of norm ``1 / g`` with
``det(I - M diag(s V, Delta_p)) = 0``, so

    mu_RP >= max over s, omega, V of min(1 / s, g(s, omega)),

searched on the frequency grid, at the lightly damped poles of ``A(s V)``
(where the narrow peaks are), then refined locally; the direction is
improved by the signs of ``d g / d delta_i``. Every value returned is
verified by :func:`robustlv.mu.lower.verified_lower`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg
import scipy.optimize
from numpy.typing import ArrayLike

from robustlv.mu.blocks import BlockStructure, ComplexFull, ComplexScalar, RealScalar
from robustlv.mu.bounds import as_structure, search_starts
from robustlv.mu.errors import MuError
from robustlv.mu.frequency_response import response_function
from robustlv.mu.lower import verified_lower
from robustlv.mu.lower_search import local_search

SCAN_RATIO = 1.3
"""Ratio between the scales of the scan along a ray (then a root of the largest real part)."""

SCAN_DECADES = 3.0
"""Decades of scale scanned above the small-gain scale before a ray counts as never destabilising."""

PROBES = 2
"""Scales (the best crossing scale and below, by ``SCAN_RATIO``) at which a new ray must be unstable to be
scanned: a ray stable there is taken not to beat the best one."""

SIGN_ITERATIONS = 8
"""Most vertex updates by the signs of the first-order derivative, per start."""

MODE_STARTS = 8
"""Modes whose first-order worst vertex is tried, nominally and near the best crossing."""

MODE_SCALE = 0.9
"""Fraction of the best crossing scale at which the modes are ranked again."""

PERFORMANCE_FRACTIONS = np.array([0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999])
"""Fractions of the crossing scale ``s*`` at which the performance gain is evaluated on the grid."""

POLISH_STARTS = 4
"""Random interior perturbations (each block uniform in ``[-1, 1] / lower``) from which the
local search on ``(delta, omega)`` also starts, besides the best ray: the ray's crossing can be a
local optimum that the search from it cannot leave."""

POLISH_BRACKET = 0.05
"""Relative half-width of the frequency interval of that local search around the ray's crossing."""

DAMPING_MAX = 0.3
"""Damping ratio below which a pole of the closed real loop adds its frequency to the performance candidates."""


@dataclass(frozen=True)
class RayBound:
    """A verified mu lower bound from the ray search.

    Attributes
    ----------
    lower : float
        ``mu(M(j omega)) >= lower``; 0 when no ray destabilises.
    omega : float
        Frequency of the bound, rad/s (``inf`` for the crossing of ``I - D Delta``).
    delta : ndarray (sum rows, sum cols)
        Block-structured perturbation (the convention of ``MuSweep.peak_delta``):
        ``det(I - M(j omega) delta) = 0`` to rounding, ``||delta|| = 1 / lower``;
        zero when ``lower`` is 0.
    direction : ndarray (n_real,)
        ``v_i`` of the real blocks, ``max |v_i| = 1``: ``delta`` is ``diag(v_i I) / lower``
        on the real blocks (robust stability), or ``s diag(v_i I)`` with ``s <= 1 / lower``
        and the loop closed by it stable (robust performance); zero when ``lower`` is 0 or
        is the nominal performance (real blocks at 0).
    """

    lower: float
    omega: float
    delta: np.ndarray
    direction: np.ndarray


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
    poles = np.linalg.eigvals(np.asarray(system.A)) if system.nstates else np.array([])
    if np.any(poles.real >= 0):
        raise MuError(f"ray lower bound: found {int(np.sum(poles.real >= 0))} pole(s) of M with non-negative "
                      f"real part (largest {poles.real.max():.6g}); expected a stable M(s), the nominal loop "
                      "that the rays start from.")


class _RealLoop:
    """The loop of ``M(s)`` closed by the real blocks: eigenvalues along rays and their derivatives."""

    def __init__(self, system, structure):
        self.sizes = np.array([b.size for b in structure.blocks if isinstance(b, RealScalar)])
        n = int(self.sizes.sum())
        self.wires = n
        self.expand = np.repeat(np.arange(self.sizes.size), self.sizes)
        a, b, c, d = (np.asarray(x, dtype=float) for x in (system.A, system.B, system.C, system.D))
        self.a, self.b, self.c, self.d = a, b[:, :n], c[:n], d[:n, :n]

    def wire_values(self, v):
        return np.asarray(v, float)[self.expand]

    def closed(self, wire_delta):
        """``A + B Delta (I - D Delta)^-1 C`` for ``Delta = diag(wire_delta)``."""
        x = np.linalg.solve(np.eye(self.wires) - self.d * wire_delta[None, :], self.c)
        return self.a + self.b @ (wire_delta[:, None] * x)

    def abscissa(self, s, v):
        return float(np.linalg.eigvals(self.closed(s * self.wire_values(v))).real.max())

    def singular_scale(self, v):
        """Smallest ``s > 0`` with ``I - D s V`` singular (``inf`` if none)."""
        ev = np.linalg.eigvals(self.d * self.wire_values(v)[None, :])
        real = ev[(np.abs(ev.imag) <= 1e-12 * np.maximum(np.abs(ev), 1e-300)) & (ev.real > 0)].real
        return 1.0 / real.max() if real.size else np.inf

    def crossing(self, v, s_low, s_high):
        """Smallest ``s`` in ``(0, s_high)`` where the loop along ``s V`` loses stability.

        Returns ``(s, omega)``, ``omega`` the crossing frequency (``inf`` for
        ``I - D s V`` singular), or None when the loop stays stable.
        """
        s_singular = self.singular_scale(v)
        top = min(s_high, s_singular)
        count = max(int(np.ceil(np.log(top / s_low) / np.log(SCAN_RATIO))), 1) if top > s_low else 0
        scan = np.append(s_low * SCAN_RATIO ** np.arange(count), top) if count else np.array([top])
        previous = 0.0
        for s in scan[scan <= top]:
            if s >= s_singular:
                return s_singular, np.inf
            if self.abscissa(s, v) >= 0.0:
                root = scipy.optimize.brentq(self.abscissa, previous, s, args=(v,), xtol=1e-14 * s, rtol=1e-13)
                ev = np.linalg.eigvals(self.closed(root * self.wire_values(v)))
                return root, float(abs(ev[np.argmax(ev.real)].imag))
            previous = s
        return None

    def mode_gradients(self, s, v):
        """Eigenvalues ``lambda_k`` of the loop at ``s V`` and ``Re d lambda_k / d delta_i`` per block (row k)."""
        wire_delta = s * self.wire_values(v)
        ev, left, right = scipy.linalg.eig(self.closed(wire_delta), left=True, right=True)
        eye = np.eye(self.wires)
        rows = np.linalg.solve((eye - wire_delta[:, None] * self.d).T, (np.conj(left).T @ self.b).T).T
        columns = np.linalg.solve(eye - self.d * wire_delta[None, :], self.c @ right)
        per_wire = np.real(rows * columns.T / np.sum(np.conj(left) * right, axis=0)[:, None])
        return ev, np.stack([np.bincount(self.expand, weights=g, minlength=self.sizes.size) for g in per_wire])


def _mode_vertices(loop, s, v, count):
    """Vertices ``sign(d Re lambda_k / d delta)`` of the ``count`` modes nearest the axis to first order.

    For each mode of the loop at ``s V`` (one of each conjugate pair), the
    linearised ``Re lambda_k + g_k . d delta = 0`` is reached first at the
    vertex ``sign(g_k)``, after ``-Re lambda_k / ||g_k||_1``; the modes are
    ranked by that distance.
    """
    ev, gradients = loop.mode_gradients(s, v)
    norm = np.abs(gradients).sum(axis=1)
    usable = (ev.imag >= 0) & (norm > 0)
    distance = np.where(usable, -ev.real / np.where(norm > 0, norm, 1.0), np.inf)
    order = np.argsort(distance)[:count]
    return [np.where(gradients[k] != 0, np.sign(gradients[k]), 1.0) for k in order if np.isfinite(distance[k])]


def _block_values(structure, delta):
    """``v_i`` of each real block of a block-diagonal perturbation (mean of its diagonal, real part)."""
    values, offset = [], 0
    for block in structure.blocks:
        if isinstance(block, RealScalar):
            values.append(float(np.real(np.trace(delta[offset:offset + block.size, offset:offset + block.size])))
                          / block.size)
        offset += block.shape[0]
    return np.array(values)


def _unit_direction(v):
    top = np.abs(v).max()
    return v / top if top > 0 else None


class _RealSearch:
    """Smallest crossing scale over ray directions (vertices first, then local moves)."""

    def __init__(self, loop, s_low):
        self.loop = loop
        self.s_low = s_low
        self.s_high = s_low * 10.0 ** SCAN_DECADES
        self.best = None

    def consider(self, v):
        """Crossing of ``v`` if it beats the best so far (then kept as the best)."""
        v = _unit_direction(np.asarray(v, float))
        if v is None:
            return False
        if self.best is None:
            limit = self.s_high
        else:
            # A full scan only for a ray already unstable below the best scale (checked at a few scales).
            limit = self.best[0] * (1.0 - 1e-9)
            probes = limit * SCAN_RATIO ** -np.arange(PROBES)
            if all(self.loop.abscissa(s, v) < 0.0 for s in probes):
                return False
        found = self.loop.crossing(v, self.s_low, limit)
        if found is None:
            return False
        self.best = (found[0], v, found[1])
        return True

    def sign_moves(self):
        """Vertex updates ``v = sign(d Re lambda / d delta)`` while they lower the crossing scale."""
        for _ in range(SIGN_ITERATIONS):
            s, v, omega = self.best
            if not np.isfinite(omega):
                return
            ev, gradients = self.loop.mode_gradients(s, v)
            gradient = gradients[int(np.argmax(ev.real))]
            vertex = np.where(gradient != 0, np.sign(gradient), v)
            if np.array_equal(vertex, v) or not self.consider(vertex):
                return


def _real_directions(structure, starts, rng, corners):
    """Ray directions in the order tried: each start's block values and their signs, the uniform vertices
    ``+-1``, and later the axes ``+-e_i`` and ``corners`` random vertices."""
    nb = int(sum(isinstance(b, RealScalar) for b in structure.blocks))
    given = []
    for start in starts:
        start = np.asarray(start)
        if start.shape != structure.delta_shape:
            raise MuError(f"ray lower bound start: found an array of shape {start.shape}; expected "
                          f"{structure.delta_shape}, a perturbation of the block structure.")
        values = _block_values(structure, start)
        given += [values, np.where(values != 0, np.sign(values), 1.0)]
    later = [sign * np.eye(nb)[i] for i in range(nb) for sign in (1.0, -1.0)]
    later += list(rng.choice([-1.0, 1.0], (corners, nb)))
    return given, [np.ones(nb), -np.ones(nb)], later


def _real_bound(structure, loop, matrix_at, search, rng):
    """Verified RS bound of the best ray, polished by the local search on ``(delta, omega)``
    from it and from ``POLISH_STARTS`` random interior perturbations."""
    s, v, omega = search.best
    real_structure = BlockStructure.from_blocks([RealScalar(int(r)) for r in loop.sizes])
    start = np.diag(s * loop.wire_values(v)).astype(complex)
    starts = [start] + search_starts(real_structure, np.zeros(real_structure.delta_shape), 1.0 / s, rng,
                                     POLISH_STARTS)
    if 0 < omega < np.inf:
        _, polished, _ = local_search(real_structure, matrix_at, starts,
                                      omega_bracket=((1 - POLISH_BRACKET) * omega, (1 + POLISH_BRACKET) * omega),
                                      omega_start=omega)
    else:
        _, polished, _ = local_search(real_structure, lambda _omega: matrix_at(omega), starts)
    if polished is not None:
        search.consider(_block_values(real_structure, polished))
        s, v, omega = search.best
    delta = np.diag(s * loop.wire_values(v)).astype(complex)
    lower, attaining = verified_lower(real_structure, matrix_at(omega)[None], delta[None], real_tol=1e-7)
    return float(lower[0]), omega, attaining[0], v


class _PerformanceChannel:
    """``F(s, omega) = M22 + M21 Delta (I - M11 Delta)^-1 M12`` with the real blocks closed at ``Delta``."""

    def __init__(self, wires):
        self.wires = wires

    def parts(self, m):
        n = self.wires
        return m[..., :n, :n], m[..., :n, n:], m[..., n:, :n], m[..., n:, n:]

    def channel(self, m, wire_delta):
        m11, m12, m21, m22 = self.parts(m)
        x = np.linalg.solve(np.eye(self.wires) - m11 * wire_delta, m12)
        return m22 + m21 @ (wire_delta[:, None] * x)

    def gain(self, m, wire_delta):
        return np.linalg.norm(self.channel(m, wire_delta), ord=2, axis=(-2, -1))

    def gain_gradient(self, m, wire_delta, expand, blocks):
        """``d sigma_max(F) / d delta_i`` per real block, for one matrix ``m``."""
        m11, m12, m21, _ = self.parts(m)
        u, _, vh = np.linalg.svd(self.channel(m, wire_delta))
        eye = np.eye(self.wires)
        row = np.linalg.solve((eye - wire_delta[:, None] * m11).T, np.conj(u[:, 0]) @ m21)
        column = np.linalg.solve(eye - m11 * wire_delta, m12 @ np.conj(vh[0]))
        return np.bincount(expand, weights=np.real(row * column), minlength=blocks)

    def delta(self, m, wire_delta):
        """Block-diagonal ``diag(Delta, Delta_p)`` with ``Delta_p = v_1 u_1^H / sigma_1`` of ``F``:
        ``det(I - F Delta_p) = 0`` and ``||Delta_p|| = 1 / sigma_1``."""
        u, sigma, vh = np.linalg.svd(self.channel(m, wire_delta))
        cols, rows = u.shape[0], vh.shape[0]
        delta = np.zeros((self.wires + rows, self.wires + cols), dtype=complex)
        delta[np.arange(self.wires), np.arange(self.wires)] = wire_delta
        if sigma[0] > 0:
            delta[self.wires:, self.wires:] = np.outer(np.conj(vh[0]), np.conj(u[:, 0])) / sigma[0]
        return delta


class _PerformanceSearch:
    """Largest ``min(1 / s, g(s, omega))`` along rays that keep the real loop stable."""

    def __init__(self, loop, matrix_at, omega, m_grid, s_low, s_high):
        self.loop, self.matrix_at = loop, matrix_at
        self.omega, self.m_grid = omega, m_grid
        self.s_low, self.s_high = s_low, s_high
        self.channel = _PerformanceChannel(loop.wires)

    def _candidates(self, s, v):
        """Frequencies of the lightly damped poles of the real loop closed at ``s V``."""
        poles = np.linalg.eigvals(self.loop.closed(s * self.loop.wire_values(v)))
        damping = -poles.real / np.maximum(np.abs(poles), 1e-300)
        return np.unique(np.abs(poles.imag[(damping < DAMPING_MAX) & (poles.imag != 0)]))

    def _refine(self, s, omega, v, scales, frequencies):
        """Alternate ``omega = argmax g(s, .)`` and ``s`` = first root of ``s g(s, omega) = 1`` on ``scales``.

        The frequency is searched among ``frequencies`` and the lightly damped
        poles of the loop at ``s V``, then between the neighbours of the best.
        """
        wire_v = self.loop.wire_values(v)

        def gain(s_value, w):
            return self.channel.gain(self.matrix_at(w), s_value * wire_v)

        for _ in range(3):
            near = np.union1d(frequencies, self._candidates(s, v))
            gains = gain(s, near)
            k = int(np.argmax(gains))
            if gains[k] > gain(s, omega):
                omega = float(near[k])
            position = int(np.searchsorted(near, omega))
            bracket = (float(near[max(position - 1, 0)]), float(near[min(position + 1, near.size - 1)]))
            if bracket[1] > bracket[0]:
                result = scipy.optimize.minimize_scalar(lambda w: -float(gain(s, w)), bounds=bracket,
                                                        method="bounded",
                                                        options={"xatol": 1e-9 * max(omega, 1e-3)})
                if -result.fun > gain(s, omega):
                    omega = float(result.x)
            balance = scales * np.array([gain(x, omega) for x in scales]) - 1.0
            above = np.flatnonzero(balance >= 0)
            if above.size == 0:
                break
            i = int(above[0])
            low = scales[i - 1] if i > 0 else 0.0
            s = scipy.optimize.brentq(lambda x: x * float(gain(x, omega)) - 1.0, low, scales[i],
                                      xtol=1e-14 * scales[i])
        return s, omega

    def evaluate(self, v):
        """``(value, s, omega)`` of the best balance along ``v`` (``s`` below its crossing scale)."""
        found = self.loop.crossing(v, self.s_low, self.s_high)
        s_star = found[0] if found is not None else self.s_high
        scales = s_star * PERFORMANCE_FRACTIONS
        wire_v = self.loop.wire_values(v)
        frequencies = [self.omega, self._candidates(scales[len(scales) // 2], v), self._candidates(scales[-1], v)]
        if found is not None and np.isfinite(found[1]):
            frequencies.append([found[1]])
        frequencies = np.unique(np.concatenate(frequencies))
        m = self.matrix_at(frequencies)
        gains = np.array([self.channel.gain(m, s * wire_v) for s in scales])
        values = np.minimum(1.0 / scales[:, None], gains)
        j, k = np.unravel_index(np.argmax(values), values.shape)
        s, w = self._refine(float(scales[j]), float(frequencies[k]), v, scales, frequencies)
        value = min(1.0 / s, float(self.channel.gain(self.matrix_at(w), s * wire_v)))
        return value, s, w

    def sign_moves(self, best):
        """Vertex updates ``v = sign(d g / d delta)`` at the balance while they raise the bound."""
        value, s, w, v = best
        for _ in range(SIGN_ITERATIONS):
            gradient = self.channel.gain_gradient(self.matrix_at(w), s * self.loop.wire_values(v),
                                                  self.loop.expand, self.loop.sizes.size)
            vertex = np.where(gradient != 0, np.sign(gradient), v)
            if np.array_equal(vertex, v):
                break
            trial = self.evaluate(vertex)
            if trial[0] <= value:
                break
            value, s, w, v = trial + (vertex,)
        return value, s, w, v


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
    loop = _RealLoop(system, structure)
    matrix_at = _matrix_function(system)
    m_grid = matrix_at(grid)
    n = loop.wires
    peak = np.linalg.norm(m_grid[:, :n, :n], ord=2, axis=(-2, -1)).max()
    if not peak > 0:
        return RayBound(0.0, float(grid[0]), np.zeros(structure.delta_shape, dtype=complex), np.zeros(loop.sizes.size))
    search = _RealSearch(loop, 1.0 / peak)
    rng = np.random.default_rng(seed)
    from_starts, uniform, later = _real_directions(structure, starts, rng, corners)
    given = None
    if stability is not None and not structure.is_real:
        # The real directions were searched for robust stability: only the starts are tried against that bound.
        given = _given_stability(stability, loop)
        if given[0] > 0:
            search.best = (1.0 / given[0], given[3], given[1])
        directions = from_starts
    else:
        directions = from_starts + uniform + _mode_vertices(loop, 0.0, np.zeros(loop.sizes.size), MODE_STARTS) + later
    for v in directions:
        if search.consider(v):
            search.sign_moves()
    if search.best is not None and given is None:
        s_best, v_best, _ = search.best
        for v in _mode_vertices(loop, MODE_SCALE * s_best, v_best, MODE_STARTS):
            if search.consider(v):
                search.sign_moves()
    if search.best is None:
        real = (0.0, float(grid[0]), np.zeros((n, n), dtype=complex), np.zeros(loop.sizes.size))
    elif given is not None and given[0] > 0 and search.best[0] >= 1.0 / given[0]:
        real = given
    else:
        real = _real_bound(structure, loop, lambda w: matrix_at(w)[:n, :n], search, rng)
    if structure.is_real:
        return RayBound(*real)
    return _performance_bound(structure, loop, matrix_at, grid, m_grid, search, real, starts)


def _given_stability(stability, loop):
    """``(lower, omega, delta, direction)`` of a robust-stability :class:`RayBound` of the real blocks of ``loop``."""
    n = loop.wires
    delta, direction = np.asarray(stability.delta), np.asarray(stability.direction)
    if delta.shape != (n, n) or direction.shape != (loop.sizes.size,):
        raise MuError(f"ray lower bound stability: found a perturbation of shape {delta.shape} and a direction of "
                      f"shape {direction.shape}; expected ({n}, {n}) and ({loop.sizes.size},), the bound of the "
                      "real blocks alone.")
    return float(stability.lower), float(stability.omega), delta, direction


def _performance_bound(structure, loop, matrix_at, grid, m_grid, search, real, starts):
    """Best verified RP bound: robust stability (``Delta_p = 0``), nominal performance and the ray balances."""
    n = loop.wires
    channel = _PerformanceChannel(n)
    candidates = []
    lower_rs, omega_rs, delta_rs, v_rs = real
    if lower_rs > 0:
        padded = np.zeros(structure.delta_shape, dtype=complex)
        padded[:n, :n] = delta_rs
        candidates.append((omega_rs, padded, v_rs))
    nominal = channel.gain(m_grid, np.zeros(n))
    k = int(np.argmax(nominal))
    bracket = (float(grid[max(k - 1, 0)]), float(grid[min(k + 1, grid.size - 1)]))
    w_np = float(grid[k])
    if bracket[1] > bracket[0]:
        result = scipy.optimize.minimize_scalar(lambda w: -float(channel.gain(matrix_at(w), np.zeros(n))),
                                                bounds=bracket, method="bounded")
        w_np = float(result.x) if -result.fun > nominal[k] else w_np
    candidates.append((w_np, channel.delta(matrix_at(w_np), np.zeros(n)), np.zeros(loop.sizes.size)))
    performance = _PerformanceSearch(loop, matrix_at, grid, m_grid, search.s_low, search.s_high)
    directions = [np.asarray(v_rs, float)] if lower_rs > 0 else []
    directions += [_block_values(structure, np.asarray(s)) for s in starts]
    directions += [np.ones(loop.sizes.size), -np.ones(loop.sizes.size)]
    best = None
    for v in directions:
        v = _unit_direction(v)
        if v is None:
            continue
        trial = performance.evaluate(v) + (v,)
        if best is None or trial[0] > best[0]:
            best = trial
    if best is not None:
        _, s, w, v = performance.sign_moves(best)
        balance = channel.delta(matrix_at(w), s * loop.wire_values(v))
        candidates.append((w, balance, v))
        candidates += _polished_performance(structure, loop, matrix_at, balance, w)
    m_stack = np.stack([matrix_at(w) for w, _, _ in candidates])
    lower, attaining = verified_lower(structure, m_stack, np.stack([d for _, d, _ in candidates]), real_tol=1e-7)
    i = int(np.argmax(lower))
    return RayBound(float(lower[i]), float(candidates[i][0]), attaining[i], candidates[i][2])


def _polished_performance(structure, loop, matrix_at, delta, omega):
    """The local search on ``(delta, omega)`` from a balance; kept when its real blocks leave the loop stable."""
    if 0 < omega < np.inf:
        _, polished, w = local_search(structure, matrix_at, [delta], omega_bracket=(0.98 * omega, 1.02 * omega),
                                      omega_start=omega)
    else:
        _, polished, w = local_search(structure, lambda _omega: matrix_at(omega), [delta])
        w = omega
    if polished is None:
        return []
    n = loop.wires
    wire_delta = np.real(np.diag(polished)[:n])
    if np.linalg.eigvals(loop.closed(wire_delta)).real.max() >= 0.0:
        return []
    values = _block_values(structure, polished)
    return [(float(w), polished, values / max(np.abs(values).max(), 1e-300))]
