"""Branch and bound over the real-parameter box (robustlv.mu.upper_box) against exact real mu.

The exact value is the brute-force root scan of tests/test_mu_real.py:
``1 / min max |delta_i|`` over the real roots of ``det(I - M diag(d1, d2)) = 0``.
"""

import numpy as np
import pytest
from test_mu_real import _brute_force_two_complex

from robustlv.mu import BlockStructure, ComplexFull, MuOptions, RealScalar, mu
from robustlv.mu.upper_box import BOX_REACH, box_certificate, box_tightened, partition_certified

TWO_REAL = BlockStructure.from_blocks([RealScalar(1), RealScalar(1)])


def _matrix(seed):
    rng = np.random.default_rng(seed)
    return rng.standard_normal((2, 2)) + 1j * rng.standard_normal((2, 2))


@pytest.mark.parametrize("seed", [3, 6])
def test_box_certifies_exact_real_mu_where_the_dg_bound_is_forty_percent_above(seed):
    m = _matrix(seed)
    exact = _brute_force_two_complex(m)
    assert mu(m, [RealScalar(1), RealScalar(1)]).upper > 1.4 * exact
    above = box_certificate(TWO_REAL, m, exact * 1.01, iterations=40, max_boxes=64)
    assert above.certified
    assert np.all(above.bounds < 1)
    # Sound: a level below the exact mu is not certified (64 sub-boxes tried).
    below = box_certificate(TWO_REAL, m, exact * 0.99, iterations=40, max_boxes=64)
    assert not below.certified


def test_partition_of_a_neighbouring_matrix_certifies_without_new_splits():
    m = _matrix(3)
    exact = _brute_force_two_complex(m)
    first = box_certificate(TWO_REAL, m, exact * 1.05, iterations=40, max_boxes=64)
    nearby = m * (1 + 1e-3)
    again = box_certificate(TWO_REAL, nearby, exact * 1.05, iterations=40, max_boxes=64, start=first)
    assert first.certified and again.certified
    assert len(again.bounds) == len(first.bounds)
    assert _brute_force_two_complex(nearby) < exact * 1.05


def test_mixed_structure_box_closes_the_gap_to_the_verified_lower_bound():
    # Independent: the verified lower bound of mu() (a destabilising perturbation, det(I - M Delta) = 0)
    # and the exact D,G LMI (sdp "always"), 19 % above it here.
    rng = np.random.default_rng(13)
    m = rng.standard_normal((4, 4)) + 1j * rng.standard_normal((4, 4))
    blocks = [RealScalar(1), RealScalar(1), RealScalar(1), ComplexFull(1, 1)]
    structure = BlockStructure.from_blocks(blocks)
    bounds = mu(m, blocks, options=MuOptions(sdp="always"))
    assert bounds.upper > bounds.lower * 1.15
    assert box_certificate(structure, m, bounds.lower * 1.01, iterations=60, max_boxes=128).certified
    assert not box_certificate(structure, m, bounds.lower * 0.99, iterations=60, max_boxes=64).certified


def test_tightened_upper_bounds_stop_at_the_exact_value_and_the_reach():
    m = _matrix(3)
    exact = _brute_force_two_complex(m)
    dg = mu(m, [RealScalar(1), RealScalar(1)]).upper
    options = MuOptions()
    levels = [dg / 1.1, exact * 0.99, dg / (1 + 2 * BOX_REACH)]
    tightened = [box_tightened(TWO_REAL, m[None], [dg], level, options)[0] for level in levels]
    assert levels[0] > exact and tightened[0] == levels[0]
    # Below the exact value no certificate exists; past the reach none is attempted.
    assert tightened[1] == dg
    assert levels[2] > exact and tightened[2] == dg


def test_partition_is_tried_on_a_stack_at_once_and_refuses_a_matrix_above_the_level():
    m = _matrix(3)
    exact = _brute_force_two_complex(m)
    certificate = box_certificate(TWO_REAL, m, exact * 1.05, iterations=40, max_boxes=64)
    # mu(1.2 M) = 1.2 mu(M), above the level: no partition can certify it.
    stack = np.stack([m, m * (1 + 1e-3), 1.2 * m])
    passed = partition_certified(TWO_REAL, stack, exact * 1.05, certificate, iterations=40)
    assert passed.tolist() == [True, True, False]


def test_tightening_starts_from_the_nearest_partition_and_stays_sound():
    # A partition certified at a neighbouring frequency starts the attempt; the exact value (brute force)
    # still bounds what is certified, and a partition that cannot certify falls back to the whole box.
    m = _matrix(3)
    exact = _brute_force_two_complex(m)
    dg = mu(m, [RealScalar(1), RealScalar(1)]).upper
    options = MuOptions()
    level = dg / 1.1
    partition = box_certificate(TWO_REAL, m * (1 + 1e-3), level, iterations=40, max_boxes=64)
    whole_box = box_certificate(TWO_REAL, m * 0.5, level, iterations=40, max_boxes=64)
    assert partition.certified and len(partition.bounds) > len(whole_box.bounds)
    partitions = ((1.0, whole_box), (2.0, partition))
    assert box_tightened(TWO_REAL, m[None], [dg], level, options, [1.9], partitions)[0] == level
    assert box_tightened(TWO_REAL, m[None], [dg], level, options, [1.1], partitions)[0] == level
    assert box_tightened(TWO_REAL, m[None], [dg], exact * 0.99, options, [1.9], partitions)[0] == dg
