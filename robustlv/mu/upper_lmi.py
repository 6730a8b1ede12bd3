"""Exact mixed-mu upper bound: the D,G-scaling LMI solved with cvxpy + Clarabel.

For a fixed ``beta`` the condition

    M^H D M + j (G M - M^H G) - beta^2 D <= 0,   D >= I

is a linear matrix inequality in ``D`` (Hermitian, commuting with Delta) and
``G`` (Hermitian, non-zero on the real blocks only); ``D >= I`` fixes the
scale of the homogeneous condition. The smallest feasible ``beta`` (a
generalised-eigenvalue problem) is found by a descending search from the
feasible top of the bracket, then bisection on ``beta``; each feasible
``D, G`` returned by the solver is re-evaluated exactly by
:func:`robustlv.mu.certificate.lmi_beta`, which usually lands below the trial
``beta`` and shortens the search.
"""

import warnings

import cvxpy as cp
import numpy as np

from robustlv.mu.blocks import ComplexFull, RealScalar
from robustlv.mu.certificate import lmi_beta


def _structured_variables(structure):
    """``D`` and ``G`` of the padded problem as cvxpy expressions ``sum_b P_b X_b P_b^T``."""
    n = structure.padded_size
    d_terms, g_terms = [], []
    for block, offset, size in zip(structure.blocks, structure.padded_offsets, structure.padded_sizes):
        select = np.zeros((n, int(size)))
        select[offset:offset + size, :] = np.eye(int(size))
        if isinstance(block, ComplexFull):
            d_terms.append(cp.Variable(nonneg=True) * (select @ select.T))
        else:
            d_terms.append(select @ cp.Variable((int(size), int(size)), hermitian=True) @ select.T)
        if isinstance(block, RealScalar):
            g_terms.append(select @ cp.Variable((int(size), int(size)), hermitian=True) @ select.T)
    g = cp.sum(g_terms) if g_terms else None
    return cp.sum(d_terms) if len(d_terms) > 1 else d_terms[0], \
        (g if len(g_terms) != 1 else g_terms[0])


def upper_bound_lmi(structure, m, beta_low, beta_high, rtol, max_solves=30):
    """Smallest beta of the D,G-scaling LMI for one padded matrix, by a search on beta.

    Parameters
    ----------
    structure : BlockStructure
    m : ndarray (N, N)
        Padded matrix.
    beta_low, beta_high : float
        Bracket: ``beta_low`` is a lower bound of the optimum (e.g. the mu lower
        bound), ``beta_high`` a feasible value (e.g. the fast upper bound).
    rtol : float
        Stop when the bracket ``[low, high]`` of the optimum (``high`` the best
        feasible beta so far) satisfies ``high - low <= rtol * high``.
    max_solves : int
        Most SDP solves.

    Returns
    -------
    beta : float
        ``lmi_beta`` of the best scalings found (not yet eigenvalue-checked).
    d, g : ndarray (N, N) or None
        The scalings, or None when no solve was feasible below ``beta_high``.
    """
    n = structure.padded_size
    d_var, g_var = _structured_variables(structure)
    beta2 = cp.Parameter(nonneg=True)
    mh = m.conj().T
    lhs = mh @ d_var @ m - beta2 * d_var
    if g_var is not None:
        lhs = lhs + 1j * (g_var @ m - mh @ g_var)
    lhs = 0.5 * (lhs + lhs.H)
    problem = cp.Problem(cp.Minimize(cp.real(cp.trace(d_var))),
                         [d_var >> np.eye(n), lhs << 0])
    best = (beta_high, None, None)
    low, high = max(beta_low, 0.0), beta_high
    # A descending search from the feasible top: the first trial, just below it,
    # settles a fast bound that is already optimal to rtol in one solve; the step
    # grows while trials stay feasible, and bisection takes over once one fails.
    step = rtol
    for _ in range(max_solves):
        if high - low <= rtol * high * (1 + 1e-9):
            break
        trial = max(high * (1 - step), 0.5 * (low + high))
        beta2.value = trial**2
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                problem.solve(solver=cp.CLARABEL)
            except cp.SolverError:
                low = trial
                continue
        if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE) or d_var.value is None:
            low = trial
            continue
        d_val = 0.5 * (d_var.value + d_var.value.conj().T)
        g_val = np.zeros((n, n), dtype=complex) if g_var is None \
            else 0.5 * (g_var.value + g_var.value.conj().T)
        if np.linalg.eigvalsh(d_val)[0] <= 0:
            low = trial
            continue
        exact = lmi_beta(m, d_val, g_val)
        if exact < best[0]:
            best = (exact, d_val, g_val)
        if exact > trial * (1 + 10 * rtol):
            # The solver called an inaccurate point feasible; treat the trial as infeasible.
            low = trial
            continue
        high = min(high, exact)
        step *= 4
    return best
