"""Purely real mu against brute force over the real parameters.

Real mu is ``1 / min { max_i |delta_i| : det(I - M diag(delta)) = 0 }``
(Young & Doyle; Packard & Doyle 1993, section 9); the tests compute that
minimum independently of robustlv.
"""

import itertools

import numpy as np
import pytest
import scipy.optimize

from robustlv.mu import RealScalar, mu


def _brute_force_two_complex(m):
    """Exact real mu for two real scalars and complex M.

    det(I - M diag(d1, d2)) = 1 - m11 d1 - m22 d2 + det(M) d1 d2 = 0 gives
    d2(d1) = (1 - m11 d1) / (m22 - det(M) d1); real solutions are the roots of
    Im d2(d1), found by a fine scan of d1 and Brent's method.
    """
    det = np.linalg.det(m)

    def d2(d1):
        return (1 - m[0, 0] * d1) / (m[1, 1] - det * d1)

    best = np.inf
    grid = np.concatenate([-np.geomspace(1e3, 1e-3, 20000), np.geomspace(1e-3, 1e3, 20000)])
    values = np.imag(d2(grid))
    for i in np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:])):
        root = scipy.optimize.brentq(lambda x: np.imag(d2(x)), grid[i], grid[i + 1], xtol=1e-14)
        other = d2(root)
        if abs(other.imag) < 1e-8 * max(1.0, abs(other)):
            best = min(best, max(abs(root), abs(other.real)))
    return 0.0 if np.isinf(best) else 1.0 / best


def _brute_force_cube(m, points=121):
    """max over a grid of the cube surface ||q||_inf = 1 of the largest real |eigenvalue| of M diag(q).

    A lower estimate of real mu that tends to it as the grid is refined (real M)."""
    n = m.shape[0]
    axis = np.linspace(-1, 1, points)
    best = 0.0
    for face, sign in itertools.product(range(n), (-1.0, 1.0)):
        others = [axis] * (n - 1)
        for rest in itertools.product(*others):
            q = np.insert(np.array(rest), face, sign)
            ev = np.linalg.eigvals(m * q[None, :])
            real = ev[np.abs(ev.imag) <= 1e-12 * np.maximum(1, np.abs(ev))]
            if real.size:
                best = max(best, np.abs(real).max())
    return best


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_two_real_parameters_complex_matrix_matches_exact_root_scan(seed):
    rng = np.random.default_rng(seed)
    m = rng.standard_normal((2, 2)) + 1j * rng.standard_normal((2, 2))
    exact = _brute_force_two_complex(m)
    bounds = mu(m, [RealScalar(1), RealScalar(1)])
    assert bounds.lower == pytest.approx(exact, rel=1e-6)
    assert bounds.upper >= exact * (1 - 1e-9)


@pytest.mark.parametrize("seed", [3, 4])
def test_three_real_parameters_real_matrix_matches_cube_grid(seed):
    rng = np.random.default_rng(seed)
    m = rng.standard_normal((3, 3))
    grid = _brute_force_cube(m, points=31)
    bounds = mu(m, [RealScalar(1)] * 3)
    # The grid maximum is itself a lower bound; robustlv's local search must reach it
    # and no verified lower bound can exceed the true mu, which the grid approaches.
    assert bounds.lower >= grid * (1 - 1e-9)
    assert bounds.lower <= _brute_force_cube(m, points=61) * 1.02
    assert bounds.upper >= bounds.lower
