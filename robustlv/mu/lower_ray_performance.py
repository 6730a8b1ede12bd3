"""mu lower bound of robust performance (real blocks and one trailing full complex block) by the balance of
the real rays against the performance gain (:func:`robustlv.mu.ray_lower_bound`).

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

import numpy as np
import scipy.optimize

from robustlv.mu.errors import MuError
from robustlv.mu.lower import verified_lower
from robustlv.mu.lower_ray_stability import SIGN_ITERATIONS, RayBound, block_values, unit_direction
from robustlv.mu.lower_search import local_search

PERFORMANCE_FRACTIONS = np.array([0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999])
"""Fractions of the crossing scale ``s*`` at which the performance gain is evaluated on the grid."""

DAMPING_MAX = 0.3
"""Damping ratio below which a pole of the closed real loop adds its frequency to the performance candidates."""


class PerformanceChannel:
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


class PerformanceSearch:
    """Largest ``min(1 / s, g(s, omega))`` along rays that keep the real loop stable."""

    def __init__(self, loop, matrix_at, omega, m_grid, s_low, s_high):
        self.loop, self.matrix_at = loop, matrix_at
        self.omega, self.m_grid = omega, m_grid
        self.s_low, self.s_high = s_low, s_high
        self.channel = PerformanceChannel(loop.wires)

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


def given_stability(stability, loop):
    """``(lower, omega, delta, direction)`` of a robust-stability :class:`RayBound` of the real blocks of ``loop``."""
    n = loop.wires
    delta, direction = np.asarray(stability.delta), np.asarray(stability.direction)
    if delta.shape != (n, n) or direction.shape != (loop.sizes.size,):
        raise MuError(f"ray lower bound stability: found a perturbation of shape {delta.shape} and a direction of "
                      f"shape {direction.shape}; expected ({n}, {n}) and ({loop.sizes.size},), the bound of the "
                      "real blocks alone.")
    return float(stability.lower), float(stability.omega), delta, direction


def performance_bound(structure, loop, matrix_at, grid, m_grid, search, real, starts):
    """Best verified RP bound: robust stability (``Delta_p = 0``), nominal performance and the ray balances."""
    n = loop.wires
    channel = PerformanceChannel(n)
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
    performance = PerformanceSearch(loop, matrix_at, grid, m_grid, search.s_low, search.s_high)
    directions = [np.asarray(v_rs, float)] if lower_rs > 0 else []
    directions += [block_values(structure, np.asarray(s)) for s in starts]
    directions += [np.ones(loop.sizes.size), -np.ones(loop.sizes.size)]
    best = None
    for v in directions:
        v = unit_direction(v)
        if v is None:
            continue
        trial = performance.evaluate(v) + (v,)
        if best is None or trial[0] > best[0]:
            best = trial
    if best is not None:
        _, s, w, v = performance.sign_moves(best)
        balance = channel.delta(matrix_at(w), s * loop.wire_values(v))
        candidates.append((w, balance, v))
        candidates += polished_performance(structure, loop, matrix_at, balance, w)
    m_stack = np.stack([matrix_at(w) for w, _, _ in candidates])
    lower, attaining = verified_lower(structure, m_stack, np.stack([d for _, d, _ in candidates]), real_tol=1e-7)
    i = int(np.argmax(lower))
    return RayBound(float(lower[i]), float(candidates[i][0]), attaining[i], candidates[i][2])


def polished_performance(structure, loop, matrix_at, delta, omega):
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
    values = block_values(structure, polished)
    return [(float(w), polished, values / max(np.abs(values).max(), 1e-300))]
