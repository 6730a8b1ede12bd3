"""Repeated real scalars (full D, G blocks): the fast bound and the exact LMI against an
independent bisection of the same LMI (Fan, Tits & Doyle 1991), written here with cvxpy
feasibility problems solved to tight tolerance."""

import cvxpy as cp
import numpy as np
import pytest

from robustlv.mu import BlockStructure, ComplexFull, ComplexScalar, MuOptions, RealScalar, mu
from robustlv.mu.certificate import lmi_beta, lmi_matrix, lmi_scale
from robustlv.mu.upper_fast import _block_inverse, _diagonal_cells, scaled_bound, upper_bound_fast, warm_start_of

STRUCTURES = [
    [RealScalar(2), RealScalar(1), ComplexScalar(1)],
    [RealScalar(3), RealScalar(2), ComplexFull(1, 1)],
    [RealScalar(2), RealScalar(2), RealScalar(1)],
]


def _blocks_of(structure):
    """(offset, size, kind) of each square block (these structures need no padding)."""
    out, offset = [], 0
    for block in structure.blocks:
        out.append((offset, block.shape[0], type(block)))
        offset += block.shape[0]
    return out


def _lmi_optimum(m, structure, rtol=1e-6):
    """Smallest beta with D > 0 (full Hermitian blocks on scalars, d I on full blocks) and
    Hermitian G on the real blocks such that M^H D M + j (G M - M^H G) - beta^2 D <= 0,
    by bisection on beta: beta is feasible when min s subject to the left-hand side
    <= s I, I <= D <= 1e2 I, -1e2 I <= G <= 1e2 I, has s <= 0 (M scaled to
    sigma_max(M) = 1, mu being homogeneous)."""
    n = m.shape[0]
    sigma = np.linalg.norm(m, 2)
    m = m / sigma
    d_parts, g_parts = [], []
    for offset, size, kind in _blocks_of(structure):
        select = np.zeros((n, size))
        select[offset:offset + size] = np.eye(size)
        if kind is ComplexFull:
            d_parts.append(cp.Variable(nonneg=True) * (select @ select.T))
        else:
            d_parts.append(select @ cp.Variable((size, size), hermitian=True) @ select.T)
        if kind is RealScalar:
            g_parts.append(select @ cp.Variable((size, size), hermitian=True) @ select.T)
    d = cp.sum(d_parts)
    g = cp.sum(g_parts)
    beta2 = cp.Parameter(nonneg=True)
    lhs = m.conj().T @ d @ m + 1j * (g @ m - m.conj().T @ g) - beta2 * d
    s = cp.Variable()
    eye = np.eye(n)
    problem = cp.Problem(cp.Minimize(s), [d >> eye, d << 1e2 * eye, g << 1e2 * eye, g >> -1e2 * eye,
                                          0.5 * (lhs + lhs.H) << s * eye])
    low, high = 0.0, 1.0
    while high - low > rtol * high:
        beta2.value = (0.5 * (low + high)) ** 2
        problem.solve(solver=cp.CLARABEL)
        if s.value <= 0:
            high = 0.5 * (low + high)
        else:
            low = 0.5 * (low + high)
    return high * sigma


@pytest.mark.parametrize("index", range(len(STRUCTURES)))
def test_fast_and_exact_bounds_reach_the_lmi_optimum(index):
    rng = np.random.default_rng(40 + index)
    structure = BlockStructure.from_blocks(STRUCTURES[index])
    n = structure.padded_size
    m = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    optimum = _lmi_optimum(m, structure)
    fast = mu(m, structure, options=MuOptions(sdp="never"))
    exact = mu(m, structure, options=MuOptions(sdp="always"))
    # The reference is the same bound restricted to a box of D, G (so no tighter than the
    # optimum): the fast bound reaches it to 1 %, the exact one to 1e-3; every bound is
    # certified by its own D, G.
    assert fast.upper <= optimum * 1.01
    assert exact.upper <= optimum * (1 + 1e-3)
    assert exact.lower <= optimum
    for bounds in (fast, exact):
        lhs = lmi_matrix(m, bounds.d_left, bounds.g, bounds.upper)
        assert np.linalg.eigvalsh(lhs)[-1] <= 1e-8 * lmi_scale(m, bounds.d_left, bounds.g, bounds.upper)


def test_warm_start_reproduces_the_scalings():
    # D = T^H T and G = T^H Gt T for the returned T, Gt (the identity the fast bound uses).
    rng = np.random.default_rng(5)
    structure = BlockStructure.from_blocks([RealScalar(3), ComplexScalar(2), ComplexFull(1, 1)])
    n = structure.padded_size
    a = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    d = (a.conj().T @ a + n * np.eye(n)) * structure.scalar_mask + np.diag(~structure.scalar_mask.any(1)) * 2.0
    g = 0.5 * (a + a.conj().T) * structure.real_mask
    t, gt = warm_start_of(structure, d[None], g[None])
    assert np.allclose(t[0].conj().T @ t[0], d)
    assert np.allclose(t[0].conj().T @ gt[0] @ t[0], g)
    assert np.allclose(t[0] * ~(structure.scalar_mask | np.eye(n, dtype=bool)), 0)


def test_block_inverse_matches_the_dense_inverse():
    # numpy.linalg.inv of the whole block-diagonal T is the independent answer.
    rng = np.random.default_rng(6)
    structure = BlockStructure.from_blocks([RealScalar(3), ComplexFull(2, 2), ComplexScalar(2), RealScalar(1)])
    n = structure.padded_size
    a = rng.standard_normal((4, n, n)) + 1j * rng.standard_normal((4, n, n))
    t = np.where(structure.scalar_mask | np.eye(n, dtype=bool), a, 0.0) + 3 * np.eye(n)
    np.testing.assert_allclose(_block_inverse(t, _diagonal_cells(structure)), np.linalg.inv(t), atol=1e-12)


def test_singular_cell_marks_only_its_own_matrix():
    # A line-search trial can reach a singular T; that matrix's inverse is NaN (the trial is then rejected) and
    # the others' are still numpy.linalg.inv's.
    rng = np.random.default_rng(7)
    structure = BlockStructure.from_blocks([RealScalar(2), ComplexFull(1, 1), RealScalar(1)])
    n = structure.padded_size
    a = rng.standard_normal((3, n, n)) + 1j * rng.standard_normal((3, n, n))
    t = np.where(structure.scalar_mask | np.eye(n, dtype=bool), a, 0.0) + 3 * np.eye(n)
    t[1, :2, :2] = [[1.0, 2.0], [2.0, 4.0]]
    inverse = _block_inverse(t, _diagonal_cells(structure))
    assert np.isnan(inverse[1]).any()
    np.testing.assert_allclose(inverse[[0, 2]], np.linalg.inv(t[[0, 2]]), atol=1e-12)


def test_compiled_lmi_is_resolved_for_each_matrix_of_a_stack():
    # One compiled problem per structure, new M and beta each solve: each matrix of the
    # stack reaches its own optimum by the independent bisection above.
    rng = np.random.default_rng(7)
    structure = BlockStructure.from_blocks(STRUCTURES[1])
    n = structure.padded_size
    stack = rng.standard_normal((2, n, n)) + 1j * rng.standard_normal((2, n, n))
    exact = mu(stack, structure, options=MuOptions(sdp="always"))
    for k in range(2):
        assert exact.upper[k] <= _lmi_optimum(stack[k], structure) * (1 + 1e-3)


@pytest.mark.parametrize("blocks", [[RealScalar(2), ComplexScalar(1), ComplexFull(2, 2)],
                                    [RealScalar(1), RealScalar(1), ComplexScalar(1)]])
def test_bound_at_given_scalings_is_the_generalised_eigenvalue_of_the_lmi(blocks):
    # Independent: certificate.lmi_beta, beta^2 = lambda_max of the pencil (M^H D M + j(GM - M^H G), D).
    structure = BlockStructure.from_blocks(blocks)
    rng = np.random.default_rng(5)
    n = structure.padded_size
    m = rng.standard_normal((2, n, n)) + 1j * rng.standard_normal((2, n, n))
    _, d, g, start = upper_bound_fast(structure, m, 20)
    beta, d_again, g_again = scaled_bound(structure, m, start)
    for k in range(2):
        assert np.allclose(d_again[k], d[k]) and np.allclose(g_again[k], g[k])
        assert beta[k] == pytest.approx(lmi_beta(m[k], d[k], g[k]), rel=1e-9)
