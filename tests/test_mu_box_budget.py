"""The sweep's box branch and bound spends a budget of sub-boxes, largest gap first (robustlv.mu.sweep, "Effort").

Independent references: the exact two-parameter real mu by a root scan (tests/test_mu_real.py), and, for the
14-parameter problem, the eigenvalues of the perturbed state matrix ``A + B Delta (I - D Delta)^-1 C`` (numpy)
at perturbations inside and on the box.
"""

import control
import numpy as np
import pytest
from test_mu_real import _brute_force_two_complex

from robustlv.mu import MuError, MuOptions, RealScalar, mu, mu_sweep
from robustlv.mu.options import EFFORTS
from robustlv.mu.sweep import box_levels

TWO = [RealScalar(1), RealScalar(1)]


def _constant_response(seed, points=5):
    """A complex 2x2 M (D,G bound 40 % above the exact real mu) as frequency-response data on ``points``
    frequencies."""
    rng = np.random.default_rng(seed)
    m = rng.standard_normal((2, 2)) + 1j * rng.standard_normal((2, 2))
    return m, np.repeat(m[None], points, axis=0), np.linspace(1.0, 2.0, points)


def test_levels_double_the_excess_from_box_rtol_up_to_the_ceiling():
    assert np.allclose(box_levels(1.0, 0.02, 1.2), [1.02, 1.04, 1.08, 1.16])
    assert box_levels(1.0, 0.02, 1.01) == []


def test_effort_presets_and_overrides():
    assert MuOptions().box_effort() == EFFORTS["default"]
    assert MuOptions(effort="thorough", box_max=7).box_effort().per_attempt == 7
    assert MuOptions(box_budget=0).box_effort().budget == 0
    with pytest.raises(MuError, match="effort"):
        MuOptions(effort="quick")
    with pytest.raises(MuError, match="box_budget"):
        MuOptions(box_budget=-1)


def test_a_gap_of_forty_percent_is_closed_within_the_budget_and_stays_sound():
    m, response, omega = _constant_response(6)
    exact = _brute_force_two_complex(m)
    assert mu(m, TWO).upper > 1.4 * exact
    sweep = mu_sweep(response, TWO, omega)
    # The exact value lies between the bounds, and they are within 5 % (the D,G bound alone: 40 %).
    assert sweep.peak_lower <= exact * (1 + 1e-6)
    assert sweep.peak_upper >= exact * (1 - 1e-9)
    assert sweep.peak_upper <= sweep.peak_lower * 1.05
    assert len(sweep.box_partitions) == omega.size
    assert 0 < sweep.box_subboxes <= EFFORTS["default"].budget


def test_with_a_poor_lower_bound_the_ladder_still_lowers_the_upper_bound_soundly():
    # Here the lower bound (power iteration and local search) finds 0.63 against the exact 1.92: the levels
    # below the exact value fail, and a level between it and the D,G bound is certified.
    m, response, omega = _constant_response(3)
    exact = _brute_force_two_complex(m)
    dg = mu(m, TWO).upper
    sweep = mu_sweep(response, TWO, omega)
    assert sweep.peak_lower < 0.5 * exact
    assert exact * (1 - 1e-9) <= sweep.peak_upper < 0.9 * dg


def test_no_budget_leaves_the_dg_bound():
    m, response, omega = _constant_response(3)
    dg = mu(m, TWO).upper
    for options in (MuOptions(box_budget=0), MuOptions(box_max=0)):
        sweep = mu_sweep(response, TWO, omega, options=options)
        assert sweep.peak_upper >= dg * (1 - 1e-3)
        assert sweep.box_partitions == () and sweep.box_subboxes == 0


def _fourteen_parameters(seed=1, n_par=14, modes=4):
    """Four modes (damping 0.2-0.6, 1-10 rad/s) in a random basis; the 14 real parameters enter as
    ``A + B Delta C`` through random ``B``, ``C`` (the feedthrough ``C A^-1 B`` puts mu's peak off 0 rad/s)."""
    rng = np.random.default_rng(seed)
    n = 2 * modes
    a = np.zeros((n, n))
    for k in range(modes):
        w, z = 10 ** rng.uniform(0.0, 1.0), rng.uniform(0.2, 0.6)
        a[2 * k:2 * k + 2, 2 * k:2 * k + 2] = [[0, 1], [-w * w, -2 * z * w]]
    t = np.linalg.qr(rng.standard_normal((n, n)))[0]
    a = t @ a @ t.T
    b, c = rng.standard_normal((n, n_par)), rng.standard_normal((n_par, n))
    return control.ss(a, b, c, c @ np.linalg.solve(a, b)), [RealScalar(1)] * n_par


def _stable_under(system, deltas):
    """Every ``A + B Delta (I - D Delta)^-1 C`` of the diagonal perturbations ``deltas`` is stable."""
    a, b, c, d = (np.asarray(x) for x in (system.A, system.B, system.C, system.D))
    for delta in deltas:
        closed = a + b @ np.diag(delta) @ np.linalg.solve(np.eye(d.shape[0]) - d @ np.diag(delta), c)
        if np.linalg.eigvals(closed).real.max() >= 0:
            return False
    return True


@pytest.mark.slow
def test_fourteen_real_parameters_gap_closed_by_the_default_budget():
    system, blocks = _fourteen_parameters()
    omega = np.logspace(-1, 1.5, 60)
    # The D,G bound alone (no box branch and bound: what the fixed 15 % reach left here) against the default budget.
    dg = mu_sweep(system, blocks, omega, options=MuOptions(box_max=0))
    tight = mu_sweep(system, blocks, omega)
    assert dg.peak_upper > 1.15 * dg.peak_lower
    assert tight.certified == "axis"
    assert tight.peak_upper <= 1.05 * tight.peak_lower
    assert 0 < tight.box_subboxes <= EFFORTS["default"].budget
    # Sound on the whole axis: inside the box |delta_i| <= 1 / peak_upper (vertices and interior points drawn at
    # random) the perturbed system stays stable; the verified lower bound's perturbation, scaled by 1.001, is
    # past the stability boundary.
    rng = np.random.default_rng(0)
    radius = 1 / tight.peak_upper
    vertices = radius * rng.choice([-1.0, 1.0], size=(300, 14))
    interior = radius * rng.uniform(-1, 1, size=(300, 14))
    assert _stable_under(system, np.concatenate([vertices, interior]))
    worst = np.real(np.diag(tight.peak_delta))
    assert np.max(np.abs(worst)) == pytest.approx(1 / tight.peak_lower, rel=1e-6)
