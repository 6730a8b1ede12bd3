"""mu lower bound of real-parameter structures (robust stability) by a search along rays of the state-space
model (:func:`robustlv.mu.ray_lower_bound`).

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

When it cannot find the worst perturbation: the rays find the first crossing
along the directions tried, which are vertices (``v_i = +-1``) and the
directions of given starts; an interior worst case (some ``|delta_i|`` below
the others, as real mu often has) is reached only by the polish, and the
polish is a local search at the best ray's crossing frequency (within
``POLISH_BRACKET`` of it; at exactly that frequency when it is 0 or inf). So
when the best vertex ray crosses at one frequency (e.g. a real eigenvalue
through 0 at 0 rad/s) and the worst interior perturbation makes ``I - M Delta``
singular at another (a resonance), the search returns the vertex value at the
first frequency, below mu. On an external 14-parameter problem it gave 0.14 at
0 rad/s where :func:`robustlv.mu.mu_sweep`, whose local search runs over
(parameters, frequency) around its grid candidates, found 0.184. Use this
bound as the sweep's ``known_lower`` (:func:`robustlv.mu.ray_seeded_sweep`),
not alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from robustlv.mu.blocks import BlockStructure, RealScalar
from robustlv.mu.bounds import search_starts
from robustlv.mu.errors import MuError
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

POLISH_STARTS = 4
"""Random interior perturbations (each block uniform in ``[-1, 1] / lower``) from which the
local search on ``(delta, omega)`` also starts, besides the best ray: the ray's crossing can be a
local optimum that the search from it cannot leave."""

POLISH_BRACKET = 0.05
"""Relative half-width of the frequency interval of that local search around the ray's crossing."""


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


class RealLoop:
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


def mode_vertices(loop, s, v, count):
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


def block_values(structure, delta):
    """``v_i`` of each real block of a block-diagonal perturbation (mean of its diagonal, real part)."""
    values, offset = [], 0
    for block in structure.blocks:
        if isinstance(block, RealScalar):
            values.append(float(np.real(np.trace(delta[offset:offset + block.size, offset:offset + block.size])))
                          / block.size)
        offset += block.shape[0]
    return np.array(values)


def unit_direction(v):
    top = np.abs(v).max()
    return v / top if top > 0 else None


class RealSearch:
    """Smallest crossing scale over ray directions (vertices first, then local moves)."""

    def __init__(self, loop, s_low):
        self.loop = loop
        self.s_low = s_low
        self.s_high = s_low * 10.0 ** SCAN_DECADES
        self.best = None

    def consider(self, v):
        """Crossing of ``v`` if it beats the best so far (then kept as the best)."""
        v = unit_direction(np.asarray(v, float))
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


def real_directions(structure, starts, rng, corners):
    """Ray directions in the order tried: each start's block values and their signs, the uniform vertices
    ``+-1``, and later the axes ``+-e_i`` and ``corners`` random vertices."""
    nb = int(sum(isinstance(b, RealScalar) for b in structure.blocks))
    given = []
    for start in starts:
        start = np.asarray(start)
        if start.shape != structure.delta_shape:
            raise MuError(f"ray lower bound start: found an array of shape {start.shape}; expected "
                          f"{structure.delta_shape}, a perturbation of the block structure.")
        values = block_values(structure, start)
        given += [values, np.where(values != 0, np.sign(values), 1.0)]
    later = [sign * np.eye(nb)[i] for i in range(nb) for sign in (1.0, -1.0)]
    later += list(rng.choice([-1.0, 1.0], (corners, nb)))
    return given, [np.ones(nb), -np.ones(nb)], later


def real_bound(structure, loop, matrix_at, search, rng):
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
        search.consider(block_values(real_structure, polished))
        s, v, omega = search.best
    delta = np.diag(s * loop.wire_values(v)).astype(complex)
    lower, attaining = verified_lower(real_structure, matrix_at(omega)[None], delta[None], real_tol=1e-7)
    return float(lower[0]), omega, attaining[0], v
