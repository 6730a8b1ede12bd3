"""Block structures: the MATLAB mussv convention and input checks."""

import numpy as np
import pytest

from robustlv.mu import BlockStructure, ComplexFull, ComplexScalar, MuError, RealScalar, mu


def test_mussv_rows_map_to_blocks_and_back():
    # MATLAB mussv documentation: [-n 0] real delta*I_n, [n 0] complex delta*I_n, [r c] full r x c.
    blk = [[-2, 0], [3, 0], [2, 1], [1, 1]]
    structure = BlockStructure.from_mussv(blk)
    assert structure.blocks == (RealScalar(2), ComplexScalar(3), ComplexFull(2, 1), ComplexFull(1, 1))
    assert structure.to_mussv().tolist() == blk
    # Delta is (sum r) x (sum c) = 8 x 7, so M must be 7 x 8 (mussv: M is sum(c) x sum(r)).
    assert structure.delta_shape == (8, 7)
    assert structure.matrix_shape == (7, 8)


def test_padding_keeps_det_of_i_minus_m_delta():
    # det(I - M Delta) computed on the original and on the padded problem must agree.
    rng = np.random.default_rng(3)
    structure = BlockStructure.from_blocks([ComplexFull(2, 3), RealScalar(1), ComplexFull(3, 1)])
    m = rng.standard_normal(structure.matrix_shape) + 1j * rng.standard_normal(structure.matrix_shape)
    n = structure.padded_size
    delta_p = np.zeros((n, n), dtype=complex)
    for block, o, s in zip(structure.blocks, structure.padded_offsets, structure.padded_sizes):
        delta_p[o:o + s, o:o + s] = rng.standard_normal((s, s)) if isinstance(block, ComplexFull) \
            else 0.7 * np.eye(s)
    delta = structure.unpad_delta(delta_p)
    assert delta.shape == structure.delta_shape
    original = np.linalg.det(np.eye(m.shape[0]) - m @ delta)
    padded = np.linalg.det(np.eye(n) - structure.pad(m) @ delta_p)
    assert abs(original - padded) <= 1e-12 * max(1.0, abs(original))


@pytest.mark.parametrize("blk", [[[0, 0]], [[-1, 2]], [[1.5, 0]], []])
def test_bad_mussv_rows_are_refused(blk):
    with pytest.raises(MuError):
        BlockStructure.from_mussv(blk)


def test_wrong_matrix_shape_names_the_expected_shape():
    with pytest.raises(MuError, match=r"expected \(3, 2\)"):
        mu(np.ones((2, 2)), [ComplexFull(2, 3)])
