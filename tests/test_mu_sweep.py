"""Frequency sweeps: input checks, progress, data input, consistency with pointwise mu."""

import control
import numpy as np
import pytest

from robustlv.mu import (
    ComplexFull,
    ComplexScalar,
    Effort,
    MuError,
    MuOptions,
    RealScalar,
    frequency_response,
    mu,
    mu_sweep,
)
from robustlv.mu.sweep import BETWEEN_SPAN


def _stable_system(seed, states=6, outputs=3, inputs=3):
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((states, states))
    a -= (np.abs(np.linalg.eigvals(a).real).max() + 0.5) * np.eye(states)
    return control.ss(a, rng.standard_normal((states, inputs)), rng.standard_normal((outputs, states)),
                      rng.standard_normal((outputs, inputs)))


def test_unstable_system_is_refused_with_its_poles():
    system = control.ss([[0.5, 0.0], [0.0, -1.0]], np.eye(2), np.eye(2), np.zeros((2, 2)))
    with pytest.raises(MuError, match=r"0\.5\+0j"):
        mu_sweep(system, [ComplexScalar(1), ComplexScalar(1)], np.logspace(-1, 1, 5))


def test_bad_grid_is_refused():
    with pytest.raises(MuError, match="strictly increasing"):
        mu_sweep(_stable_system(0), [ComplexFull(3, 3)], [1.0, 0.5])


def test_sweep_matches_pointwise_bounds_and_reports_progress():
    # Independent path: mu() on python-control's own frequency response at each grid point.
    system = _stable_system(1)
    blocks = [RealScalar(1), ComplexScalar(1), ComplexScalar(1)]
    omega = np.logspace(-1, 1, 20)
    calls = []
    sweep = mu_sweep(system, blocks, omega, options=MuOptions(sdp="never"),
                     progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (20, 20)
    reference = np.moveaxis(system.frequency_response(omega).complex, -1, 0)
    pointwise = mu(reference, blocks, options=MuOptions(sdp="never"))
    assert np.allclose(sweep.upper, pointwise.upper, rtol=2e-3)
    assert np.all(sweep.lower <= sweep.upper)
    assert sweep.peak_upper >= sweep.upper.max() * (1 - 1e-12)
    assert sweep.peak_lower >= sweep.lower.max()


def test_frequency_response_data_gives_grid_peak():
    system = _stable_system(2)
    omega = np.logspace(-1, 1, 15)
    data = frequency_response(system, omega)
    sweep = mu_sweep(data, [ComplexFull(3, 3)], omega)
    sigma = np.linalg.norm(data, 2, axis=(1, 2))
    # One full block: mu = sigma_max at every frequency (Packard & Doyle 1993).
    assert np.allclose(sweep.upper, sigma, rtol=1e-6)
    assert sweep.peak_omega == omega[np.argmax(sigma)]


def test_branch_and_bound_peak_as_tight_as_full_effort_everywhere():
    # Independent path: mu() with the full effort at every frequency the sweep evaluated;
    # the sweep spends it only where the peak can be, so its peak must be as tight, and
    # every cheap bound must still lie above the lower bound found there.
    system = _stable_system(3, states=8, outputs=4, inputs=4)
    blocks = [RealScalar(2), RealScalar(1), ComplexScalar(1)]
    omega = np.logspace(-1, 1, 30)
    sweep = mu_sweep(system, blocks, omega, options=MuOptions(sdp="never"))
    reference = np.moveaxis(system.frequency_response(sweep.evaluated_omega).complex, -1, 0)
    pointwise = mu(reference, blocks, options=MuOptions(sdp="never"))
    assert sweep.evaluated_upper.max() <= pointwise.upper.max() * (1 + 1e-3)
    # The covering of the axis is at the largest bound evaluated plus cover_rtol.
    assert sweep.peak_upper <= pointwise.upper.max() * (1 + 1e-3) * (1 + MuOptions().cover_rtol)
    assert np.all(sweep.evaluated_upper >= pointwise.lower * (1 - 1e-9))
    assert sweep.peak_upper >= pointwise.lower.max() * (1 - 1e-9)


def test_known_lower_bound_is_verified_before_it_is_kept():
    """Source: analytic damping crossing of ``x'' + 2 zeta w (1 + k delta) x' + w^2 x``: mu = k at w, delta = -1/k.

    A claim at the wrong frequency (where no real perturbation makes ``I - M Delta`` singular) must not raise
    the bound.
    """
    import control

    from robustlv.mu import RealScalar
    w, zeta, k = 5.0, 0.002, 0.5
    system = control.ss([[0, 1], [-w**2, -2 * zeta * w]], [[0], [1]], [[0, -2 * zeta * w * k]], [[0]])
    omega = np.logspace(-1, 2, 30)
    options = MuOptions(sdp="never", effort=Effort(peak_candidates=0))
    plain = mu_sweep(system, [RealScalar(1)], omega, options=options)
    assert plain.peak_lower < 0.1   # the curve alone misses the zero-width spike
    right = mu_sweep(system, [RealScalar(1)], omega, options=options, known_lower=(k, w, np.array([[-1 / k]])))
    assert abs(right.peak_lower - k) < 1e-9 and right.peak_omega == w and right.peak_upper >= k
    wrong = mu_sweep(system, [RealScalar(1)], omega, options=options,
                     known_lower=(k, 1.01 * w, np.array([[-1 / k]])))
    assert wrong.peak_lower < 0.1


def test_fine_grid_points_between_neighbours_stay_close_to_full_effort():
    # Independent path: mu() with full effort on python-control's frequency response at each point.
    # On a fine grid every other point takes its neighbours' scalings as they are (sweep._between):
    # certified, so never below the pointwise lower bound, and close to the optimised bound.
    system = _stable_system(1)
    blocks = [RealScalar(1), ComplexScalar(1), ComplexScalar(1)]
    omega = np.logspace(-1, 1, 240)
    assert omega[2] / omega[0] <= BETWEEN_SPAN
    sweep = mu_sweep(system, blocks, omega, options=MuOptions(sdp="never"))
    reference = np.moveaxis(system.frequency_response(omega).complex, -1, 0)
    pointwise = mu(reference, blocks, options=MuOptions(sdp="never"))
    ratio = sweep.upper / pointwise.upper
    assert np.all(sweep.upper >= pointwise.lower * (1 - 1e-9))
    assert np.median(ratio) <= 1.0 + 1e-3
    assert ratio.max() <= 1.05
    assert sweep.peak_upper <= pointwise.upper.max() * (1 + 2e-3) or sweep.peak_lower >= pointwise.upper.max()
