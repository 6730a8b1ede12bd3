"""mu against analytic values (Packard & Doyle 1993, "The complex structured
singular value", Automatica 29(1), section 3 and 6: the bounds
rho(M) <= mu(M) <= sigma_max(M), equality at the extreme structures, and the
rank-one formula)."""

import numpy as np
import pytest

from robustlv.mu import BlockStructure, ComplexFull, ComplexScalar, RealScalar, mu
from robustlv.mu.certificate import lmi_matrix, lmi_scale

RNG = np.random.default_rng(11)


def _complex(shape):
    return RNG.standard_normal(shape) + 1j * RNG.standard_normal(shape)


def _assert_certified(m, bounds):
    """The returned D, G satisfy the LMI at the returned upper bound, and delta attains lower."""
    structure = bounds.structure
    mp = structure.pad(m)
    n = mp.shape[0]
    d = np.zeros((n, n), dtype=complex)
    g = np.zeros((n, n), dtype=complex)
    rows, cols = structure.matrix_row_index, structure.matrix_col_index
    d[np.ix_(rows, rows)] = bounds.d_left
    d[np.ix_(cols, cols)] = bounds.d_right
    g[np.ix_(cols, rows)] = bounds.g
    padded_only = np.setdiff1d(np.arange(n), cols)
    d[padded_only, padded_only] = np.diag(bounds.d_right).real.max()
    lhs = lmi_matrix(mp, d, g, bounds.upper)
    assert np.linalg.eigvalsh(lhs)[-1] <= 1e-8 * lmi_scale(mp, d, g, bounds.upper)
    if bounds.lower > 0:
        assert np.linalg.svd(np.eye(m.shape[0]) - m @ bounds.delta, compute_uv=False)[-1] < 1e-8
        assert structure.block_norm(bounds.delta) == pytest.approx(1 / bounds.lower, rel=1e-9)
    assert bounds.lower <= bounds.upper


def test_one_full_block_is_sigma_max():
    # Packard & Doyle 1993: for Delta a full block, mu(M) = sigma_max(M).
    m = _complex((3, 4))
    bounds = mu(m, [ComplexFull(4, 3)])
    sigma = np.linalg.norm(m, 2)
    assert bounds.upper == pytest.approx(sigma, rel=1e-6)
    assert bounds.lower == pytest.approx(sigma, rel=1e-6)
    _assert_certified(m, bounds)


def test_repeated_complex_scalar_is_spectral_radius():
    # Packard & Doyle 1993: for Delta = delta I, mu(M) = rho(M).
    m = _complex((4, 4))
    bounds = mu(m, [ComplexScalar(4)])
    rho = np.abs(np.linalg.eigvals(m)).max()
    assert bounds.lower == pytest.approx(rho, rel=1e-9)
    assert bounds.upper == pytest.approx(rho, rel=1e-4)
    _assert_certified(m, bounds)


@pytest.mark.parametrize("kind", [ComplexScalar, RealScalar])
def test_diagonal_matrix_with_scalar_blocks_is_max_abs_diagonal(kind):
    # A diagonal M decouples the loops: det(I - M Delta) = prod(1 - m_ii delta_i), so
    # mu = max |m_ii| (complex), and for real blocks max |m_ii| over the real m_ii.
    diag = np.array([0.5 - 2.0j, 3.0, -1.5, 2.5j])
    m = np.diag(diag)
    bounds = mu(m, [kind(1)] * 4)
    expected = np.abs(diag).max() if kind is ComplexScalar else 3.0
    assert bounds.upper == pytest.approx(expected, rel=1e-6)
    assert bounds.lower == pytest.approx(expected, rel=1e-9)
    _assert_certified(m, bounds)


def test_rank_one_complex_scalars_is_sum_of_products():
    # Packard & Doyle 1993, section 6 (rank-one M = a b^H): mu = sum_i |a_i| |b_i|
    # for scalar complex blocks.
    a, b = _complex(5), _complex(5)
    m = np.outer(a, b.conj())
    bounds = mu(m, [ComplexScalar(1)] * 5)
    expected = np.sum(np.abs(a) * np.abs(b))
    assert bounds.lower == pytest.approx(expected, rel=1e-6)
    assert bounds.upper == pytest.approx(expected, rel=1e-4)
    _assert_certified(m, bounds)


def test_mixed_structure_certificates_hold():
    # Mixed structure with repeated and non-square blocks: every bound returned carries
    # its LMI certificate and its perturbation (robustlv's contract), and
    # rho_R-type lower <= upper <= sigma_max.
    structure = BlockStructure.from_mussv([[-2, 0], [2, 0], [2, 1]])
    m = _complex(structure.matrix_shape)
    bounds = mu(m, structure)
    _assert_certified(m, bounds)
    assert bounds.upper <= np.linalg.norm(m, 2) * (1 + 1e-9)
