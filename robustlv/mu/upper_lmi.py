"""Exact mixed-mu upper bound: the D,G-scaling LMI solved with cvxpy + Clarabel.

For a fixed ``beta`` the condition

    M^H D M + j (G M - M^H G) - beta^2 D <= 0,   D >= I

is a linear matrix inequality in ``D`` (Hermitian, commuting with Delta) and
``G`` (Hermitian, non-zero on the real blocks only); ``D >= I`` fixes the
scale of the homogeneous condition. The smallest feasible ``beta`` (a
generalised-eigenvalue problem) is approached from above: each solve asks
for ``beta`` a relative ``rtol`` below the best so far and maximises the
margin of the LMI there,

    minimise s  subject to  M^H D M + j (G M - M^H G) - beta^2 D <= s I,
                            I <= D <= kappa I,  -kappa I <= G <= kappa I,

and the ``D, G`` it returns are re-evaluated exactly by
:func:`robustlv.mu.certificate.lmi_beta`, which lands below the trial by an
amount that grows with the margin (a Dinkelbach-type step; usually two or
three solves reach the optimum). It stops when a solve cannot improve the
best bound by ``rtol`` (``s > 0`` or no gain) or the trial reaches the lower
end of the bracket.

``D`` and ``G`` are written on a real basis of Hermitian block matrices,
``D = sum_k x_k E_k``, ``G = sum_j y_j F_j``, so the LMI is
``sum_k x_k (M^H E_k M - beta^2 E_k) + sum_j y_j j (F_j M - M^H F_j) <= s I``
with the matrices in brackets as cvxpy parameters: the problem is
disciplined parametrised (DPP), compiled once per block structure and
re-solved for each ``M`` and ``beta`` without compiling again.
"""

import functools
import warnings

import cvxpy as cp
import numpy as np

from robustlv.mu.blocks import ComplexFull, RealScalar
from robustlv.mu.certificate import lmi_beta

KAPPA = 1e3
"""Bound of ``D`` and ``G`` that keeps the margin finite (``M`` is pre-scaled so the optimum is near ``D = I``)."""


def _hermitian_basis(offset, size, n):
    """Real basis (a list of (n, n) matrices) of the Hermitian matrices supported on one diagonal block."""
    basis = []
    for i in range(size):
        for j in range(i, size):
            e = np.zeros((n, n), dtype=complex)
            e[offset + i, offset + j] = e[offset + j, offset + i] = 1.0
            basis.append(e)
            if j > i:
                e = np.zeros((n, n), dtype=complex)
                e[offset + i, offset + j], e[offset + j, offset + i] = 1j, -1j
                basis.append(e)
    return basis


class _Lmi:
    """The compiled margin problem of one block structure."""

    def __init__(self, structure):
        n = structure.padded_size
        d_basis, g_basis, d_blocks, g_blocks = [], [], [], []
        for block, offset, size in zip(structure.blocks, structure.padded_offsets, structure.padded_sizes):
            offset, size = int(offset), int(size)
            if isinstance(block, ComplexFull):
                e = np.zeros((n, n), dtype=complex)
                e[offset:offset + size, offset:offset + size] = np.eye(size)
                d_blocks.append((len(d_basis), [np.ones((1, 1))]))
                d_basis.append(e)
            else:
                local, placed = _hermitian_basis(0, size, size), _hermitian_basis(offset, size, n)
                d_blocks.append((len(d_basis), local))
                d_basis += placed
                if isinstance(block, RealScalar):
                    g_blocks.append((len(g_basis), local))
                    g_basis += placed
        self.d_basis, self.g_basis = np.array(d_basis), np.array(g_basis).reshape(-1, n, n)
        self.x = cp.Variable(len(d_basis))
        self.y = cp.Variable(len(g_basis)) if g_basis else None
        self.margin = cp.Variable()
        self.terms = [cp.Parameter((n, n), hermitian=True) for _ in range(len(d_basis) + len(g_basis))]
        lhs = sum(self.x[k] * self.terms[k] for k in range(len(d_basis)))
        if g_basis:
            lhs = lhs + sum(self.y[j] * self.terms[len(d_basis) + j] for j in range(len(g_basis)))
        constraints = [lhs << self.margin * np.eye(n)]
        for variable, blocks, lower in ((self.x, d_blocks, 1.0), (self.y, g_blocks, -KAPPA)):
            for start, local in blocks:
                size = local[0].shape[0]
                value = sum(variable[start + k] * local[k] for k in range(len(local)))
                constraints += [value >> lower * np.eye(size), value << KAPPA * np.eye(size)]
        self.problem = cp.Problem(cp.Minimize(self.margin), constraints)

    def solve(self, m, beta):
        """``(margin, D, G)`` at ``beta`` for the padded ``m``, or None when the solver fails."""
        mh = m.conj().T
        for k, e in enumerate(self.d_basis):
            self.terms[k].value = mh @ e @ m - beta**2 * e
        for j, f in enumerate(self.g_basis):
            gm = f @ m
            self.terms[len(self.d_basis) + j].value = 1j * (gm - gm.conj().T)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                self.problem.solve(solver=cp.CLARABEL)
            except cp.SolverError:
                return None
        if self.problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or self.x.value is None:
            return None
        d = np.tensordot(self.x.value, self.d_basis, axes=1)
        g = np.zeros_like(d) if self.y is None else np.tensordot(self.y.value, self.g_basis, axes=1)
        return float(self.margin.value), 0.5 * (d + d.conj().T), 0.5 * (g + g.conj().T)


@functools.lru_cache(maxsize=16)
def _compiled(structure):
    return _Lmi(structure)


def upper_bound_lmi(structure, m, beta_low, beta_high, rtol, max_solves=12):
    """Smallest beta of the D,G-scaling LMI for one padded matrix, approached from above.

    Parameters
    ----------
    structure : BlockStructure
    m : ndarray (N, N)
        Padded matrix, best already scaled by a good ``D`` (then the optimum
        is near ``D = I`` and well inside ``D <= KAPPA I``).
    beta_low, beta_high : float
        Bracket: no trial goes below ``beta_low`` (e.g. a mu lower bound);
        ``beta_high`` is a feasible value (e.g. the fast upper bound).
    rtol : float
        Relative improvement each solve asks for; the search stops when a
        solve does not deliver it.
    max_solves : int
        Most SDP solves.

    Returns
    -------
    beta : float
        ``lmi_beta`` of the best scalings found (not yet eigenvalue-checked).
    d, g : ndarray (N, N) or None
        The scalings, or None when no solve improved on ``beta_high``.
    """
    # mu is homogeneous in M: solving for M / sigma_max(M) keeps the margin of order one.
    scale = max(np.linalg.norm(m, 2), 1e-300)
    m = m / scale
    beta_low, beta_high = beta_low / scale, beta_high / scale
    lmi = _compiled(structure)
    best = (beta_high, None, None)
    for _ in range(max_solves):
        trial = best[0] * (1 - rtol)
        if trial <= beta_low:
            break
        solved = lmi.solve(m, trial)
        if solved is None or solved[0] > 0:
            break
        _, d_val, g_val = solved
        if np.linalg.eigvalsh(d_val)[0] <= 0:
            break
        exact = lmi_beta(m, d_val, g_val)
        if exact > trial:
            if exact < best[0]:
                best = (exact, d_val, g_val)
            break
        best = (exact, d_val, g_val)
    beta, d_best, g_best = best
    return beta * scale, d_best, None if g_best is None else g_best * scale
