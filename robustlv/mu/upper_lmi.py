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
"""

import warnings

import cvxpy as cp
import numpy as np

from robustlv.mu.blocks import ComplexFull, RealScalar
from robustlv.mu.certificate import lmi_beta


def _structured_variables(structure, kappa):
    """``D`` and ``G`` of the padded problem as cvxpy expressions ``sum_b P_b X_b P_b^T``,
    with the constraints ``I <= D_b <= kappa I``, ``-kappa I <= G_b <= kappa I`` block by block
    (small cones, rather than cones of the size of ``M``)."""
    n = structure.padded_size
    d_terms, g_terms, bounds = [], [], []
    for block, offset, size in zip(structure.blocks, structure.padded_offsets, structure.padded_sizes):
        size = int(size)
        select = np.zeros((n, size))
        select[offset:offset + size, :] = np.eye(size)
        eye = np.eye(size)
        if isinstance(block, ComplexFull):
            scalar = cp.Variable()
            d_terms.append(scalar * (select @ select.T))
            bounds += [scalar >= 1, scalar <= kappa]
        else:
            d_block = cp.Variable((size, size), hermitian=True)
            d_terms.append(select @ d_block @ select.T)
            bounds += [d_block >> eye, d_block << kappa * eye]
        if isinstance(block, RealScalar):
            g_block = cp.Variable((size, size), hermitian=True)
            g_terms.append(select @ g_block @ select.T)
            bounds += [g_block << kappa * eye, g_block >> -kappa * eye]
    g = (cp.sum(g_terms) if len(g_terms) > 1 else g_terms[0]) if g_terms else None
    return cp.sum(d_terms) if len(d_terms) > 1 else d_terms[0], g, bounds


def upper_bound_lmi(structure, m, beta_low, beta_high, rtol, max_solves=12, kappa=1e3):
    """Smallest beta of the D,G-scaling LMI for one padded matrix, approached from above.

    Parameters
    ----------
    structure : BlockStructure
    m : ndarray (N, N)
        Padded matrix, best already scaled by a good ``D`` (then the optimum
        is near ``D = I`` and well inside ``D <= kappa I``).
    beta_low, beta_high : float
        Bracket: no trial goes below ``beta_low`` (e.g. a mu lower bound);
        ``beta_high`` is a feasible value (e.g. the fast upper bound).
    rtol : float
        Relative improvement each solve asks for; the search stops when a
        solve does not deliver it.
    max_solves : int
        Most SDP solves.
    kappa : float
        Bound of ``D`` and ``G`` that keeps the margin finite.

    Returns
    -------
    beta : float
        ``lmi_beta`` of the best scalings found (not yet eigenvalue-checked).
    d, g : ndarray (N, N) or None
        The scalings, or None when no solve improved on ``beta_high``.
    """
    n = structure.padded_size
    # mu is homogeneous in M: solving for M / sigma_max(M) keeps the margin of order one.
    scale = max(np.linalg.norm(m, 2), 1e-300)
    m = m / scale
    beta_low, beta_high = beta_low / scale, beta_high / scale
    d_var, g_var, bounded = _structured_variables(structure, kappa)
    beta2 = cp.Parameter(nonneg=True)
    margin = cp.Variable()
    mh = m.conj().T
    lhs = mh @ d_var @ m - beta2 * d_var
    if g_var is not None:
        lhs = lhs + 1j * (g_var @ m - mh @ g_var)
    lhs = 0.5 * (lhs + lhs.H)
    problem = cp.Problem(cp.Minimize(margin), bounded + [lhs << margin * np.eye(n)])
    best = (beta_high, None, None)
    for _ in range(max_solves):
        trial = best[0] * (1 - rtol)
        if trial <= beta_low:
            break
        beta2.value = trial**2
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                problem.solve(solver=cp.CLARABEL)
            except cp.SolverError:
                break
        if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or d_var.value is None \
                or margin.value > 0:
            break
        d_val = 0.5 * (d_var.value + d_var.value.conj().T)
        g_val = np.zeros((n, n), dtype=complex) if g_var is None \
            else 0.5 * (g_var.value + g_var.value.conj().T)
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
