"""RS and RP sweeps made consistent (robustlv.mu.nested).

Source of the expected values: a lightly damped mode ``x'' + 2 zeta w0 (1 + w delta) x' + w0^2 x``
loses stability exactly when its damping vanishes, at ``delta = -1/w`` and ``omega = w0``
(analytic: real mu of the damping wire is ``w`` at ``w0`` and 0 elsewhere), and the principal
sub-problem inequality ``mu_RS <= mu_RP`` at every frequency.
"""

import dataclasses

import control
import numpy as np

from robustlv.mu import (
    ComplexFull,
    Effort,
    MuOptions,
    RealScalar,
    frequency_response,
    mu_sweep,
    nested_sweeps,
    ray_seeded_sweep,
)

W0, ZETA, WEIGHT, EPS = 5.0, 0.002, 0.5, 1e-3
OPTIONS = MuOptions(sdp="never", peak_rtol=1e-3, effort=Effort(upper_iterations=30, peak_candidates=1))
RS_BLOCKS = [RealScalar(1)]
RP_BLOCKS = [RealScalar(1), ComplexFull(1, 1)]


def _systems():
    a = np.array([[0.0, 1.0], [-W0**2, -2 * ZETA * W0]])
    b = np.array([[0.0, 0.0], [1.0, 1.0]])
    c = np.array([[0.0, -2 * ZETA * W0 * WEIGHT], [EPS, 0.0]])
    rp = control.ss(a, b, c, np.zeros((2, 2)))
    return control.ss(a, b[:, :1], c[:1], np.zeros((1, 1))), rp


def test_rp_sweep_that_missed_the_spike_gets_the_rs_peak():
    rs_system, rp_system = _systems()
    omega = np.logspace(-1, 2, 30)
    rs = mu_sweep(rs_system, RS_BLOCKS, omega, options=OPTIONS)
    # Frequency-response data: the RP sweep stays on a grid that does not hold w0.
    rp = mu_sweep(frequency_response(rp_system, omega), RP_BLOCKS, omega, options=OPTIONS)
    assert abs(rs.peak_lower - WEIGHT) < 1e-6 and abs(rs.peak_omega - W0) < 1e-2 * W0
    assert rp.peak_upper < rs.peak_lower   # the inconsistency nested_sweeps removes
    rs2, rp2 = nested_sweeps(rs, rp, rs_system, rp_system, RS_BLOCKS, RP_BLOCKS, OPTIONS)
    assert rp2.peak_lower >= rs2.peak_lower and rp2.peak_upper >= rp2.peak_lower
    assert abs(rp2.peak_omega - W0) < 1e-2 * W0
    # The perturbation at w0 is the padded analytic one (delta = -1/w on the damping wire, none on
    # performance) or an RP perturbation found there that is at least as large; either way it is singular.
    assert rp2.peak_lower >= WEIGHT - 1e-9
    m = frequency_response(rp_system, [rp2.peak_omega])[0]
    assert abs(np.linalg.det(np.eye(2) - m @ rp2.peak_delta)) < 1e-8
    norm = max(abs(rp2.peak_delta[0, 0]), abs(rp2.peak_delta[1, 1]))
    assert abs(norm * rp2.peak_lower - 1) < 1e-9
    assert rp2.evaluated_omega.size == rp.evaluated_omega.size + 1
    assert np.all(np.diff(rp2.evaluated_omega) > 0)


def test_nested_rp_peak_holds_the_analytic_rs_peak_on_state_space_sweeps():
    """Whatever the RP sweep of the model found, its nested peak bounds bracket mu_RP(j w0) >= w."""
    rs_system, rp_system = _systems()
    omega = np.logspace(-1, 2, 30)
    rs = mu_sweep(rs_system, RS_BLOCKS, omega, options=OPTIONS)
    rp = mu_sweep(rp_system, RP_BLOCKS, omega, options=OPTIONS)
    rs2, rp2 = nested_sweeps(rs, rp, rs_system, rp_system, RS_BLOCKS, RP_BLOCKS, OPTIONS)
    assert rp2.peak_lower >= WEIGHT - 1e-6 and rp2.peak_upper >= rp2.peak_lower
    assert rs2.peak_lower == rs.peak_lower and rs2.peak_upper >= rs2.peak_lower


def test_rs_upper_bound_is_lowered_to_rp_where_both_evaluated():
    """mu_RS <= mu_RP at every frequency: where RP's certified bound is below RS's (here RS's bounds are
    raised by half, still upper bounds), RS takes it, never below its own lower bound."""
    rs_system, rp_system = _systems()
    omega = np.logspace(-1, 2, 30)
    rs = mu_sweep(rs_system, RS_BLOCKS, omega, options=OPTIONS)
    rp = mu_sweep(rp_system, RP_BLOCKS, omega, options=OPTIONS)
    loose = dataclasses.replace(rs, upper=rs.upper * 1.5, evaluated_upper=rs.evaluated_upper * 1.5,
                                peak_upper=rs.peak_upper * 1.5)
    rs2, rp2 = nested_sweeps(loose, rp, rs_system, rp_system, RS_BLOCKS, RP_BLOCKS, OPTIONS)
    rp_at = dict(zip(rp2.evaluated_omega.tolist(), rp2.evaluated_upper.tolist()))
    for w, up, low in zip(rs2.evaluated_omega.tolist(), rs2.evaluated_upper.tolist(), rs2.evaluated_lower.tolist()):
        assert up >= low
        if w in rp_at:
            assert up <= max(rp_at[w], low)
    assert np.all(rs2.upper <= np.maximum(rp2.upper, rs2.lower))
    assert rs2.peak_upper < loose.peak_upper
    if rs2.certified == "axis" and rp2.certified == "axis":
        # An RP covering bounds mu_RS at every frequency: the RS peak is the smaller of the two coverings' bounds.
        assert rs2.peak_upper == min(loose.peak_upper, rp2.peak_upper)
    else:
        assert rs2.peak_upper == rs2.evaluated_upper.max()
    assert rs2.peak_upper >= rs2.peak_lower


def test_rs_sweep_that_missed_the_spike_is_searched_from_the_rp_worst_case():
    """The RS sweep on frequency-response data misses w0; the ray-seeded RP sweep of the model finds the
    crossing, and the search from its real block reaches the analytic RS value w at w0."""
    rs_system, rp_system = _systems()
    omega = np.logspace(-1, 2, 30)
    rs = mu_sweep(frequency_response(rs_system, omega), RS_BLOCKS, omega, options=OPTIONS)
    rp, _ = ray_seeded_sweep(rp_system, RP_BLOCKS, omega, OPTIONS)
    assert rs.peak_lower < 0.9 * WEIGHT and rp.peak_lower >= WEIGHT - 1e-6
    rs2, _ = nested_sweeps(rs, rp, rs_system, rp_system, RS_BLOCKS, RP_BLOCKS, OPTIONS)
    assert abs(rs2.peak_lower - WEIGHT) < 1e-6 and abs(rs2.peak_omega - W0) < 1e-3 * W0
    np.testing.assert_allclose(rs2.peak_delta, [[-1 / WEIGHT]], atol=1e-6)
    assert rs2.peak_upper >= rs2.peak_lower
