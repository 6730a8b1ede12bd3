"""The inverse-Hessian models of the fast upper bound's BFGS (robustlv.mu.quasi_newton).

Source of the expected values: with ``H_0 = I`` and every pair kept, the
compact limited-memory form (Byrd, Nocedal & Schnabel 1994) applies exactly
the matrix of the dense BFGS update (Nocedal & Wright 2006, eq. 6.17), and every BFGS
update satisfies the secant equation ``H+ y = s`` (Nocedal & Wright, eq. 6.6).
"""

import numpy as np

from robustlv.mu.quasi_newton import DenseInverse, LimitedInverse


def _pairs(rng, p, count):
    a = rng.standard_normal((p, p))
    hessian = a @ a.T + p * np.eye(p)
    s = rng.standard_normal((count, p))
    return s, s @ hessian.T, hessian


def test_compact_limited_memory_form_applies_the_dense_bfgs_matrix():
    rng = np.random.default_rng(3)
    p, count, stack = 7, 5, 3
    free = np.ones(p)
    dense, limited = DenseInverse(stack, free), LimitedInverse(stack, free, memory=count)
    idx = np.arange(stack)
    for s, y in zip(*[np.stack([x] * stack, axis=1) for x in _pairs(rng, p, count)[:2]]):
        dense.update(idx, s, y, np.ones(stack, dtype=bool))
        limited.update(idx, s, y, np.ones(stack, dtype=bool))
    grad = rng.standard_normal((stack, p))
    np.testing.assert_allclose(limited.direction(idx, grad), dense.direction(idx, grad), rtol=1e-10)


def test_limited_memory_keeps_the_newest_pairs_only():
    rng = np.random.default_rng(4)
    p, memory = 6, 3
    free = np.ones(p)
    s_all, y_all, _ = _pairs(rng, p, 5)
    idx = np.arange(1)
    limited, fresh = LimitedInverse(1, free, memory), LimitedInverse(1, free, memory)
    for j in range(5):
        limited.update(idx, s_all[j:j + 1], y_all[j:j + 1], np.ones(1, dtype=bool))
    for j in range(2, 5):
        fresh.update(idx, s_all[j:j + 1], y_all[j:j + 1], np.ones(1, dtype=bool))
    grad = rng.standard_normal((1, p))
    np.testing.assert_allclose(limited.direction(idx, grad), fresh.direction(idx, grad), rtol=1e-12)


def test_each_update_satisfies_the_secant_equation():
    rng = np.random.default_rng(5)
    p = 5
    s_all, y_all, _ = _pairs(rng, p, p)
    limited = LimitedInverse(1, np.ones(p), memory=p)
    idx = np.arange(1)
    for j in range(p):
        limited.update(idx, s_all[j:j + 1], y_all[j:j + 1], np.ones(1, dtype=bool))
        np.testing.assert_allclose(-limited.direction(idx, y_all[j:j + 1]), s_all[j:j + 1], rtol=1e-9)


def test_skipped_updates_and_reset_leave_the_identity_on_the_free_variables():
    p = 4
    free = np.array([1.0, 1.0, 0.0, 1.0])
    for model in (DenseInverse(2, free), LimitedInverse(2, free, memory=3)):
        idx = np.arange(2)
        s = np.ones((2, p))
        model.update(idx, s, 2 * s, np.array([True, False]))
        model.reset(idx[:1])
        grad = np.arange(1.0, 9.0).reshape(2, p)
        np.testing.assert_allclose(model.direction(idx, grad), -grad * free, atol=1e-15)
