"""Disk margins (robustlv.analysis.disk) against closed forms and python-control.

Sources: the closed-form disk margin of a first-order loop L = k / (s - a)
(an unstable pole under proportional feedback, k > a > 0): with skew 0,
S - 1/2 = (s - a - k) / (2 (s - a + k)) is largest at w = 0, so
alpha = 2 (k - a) / (k + a) and the disk's gain range is exactly the true one,
[a / k, k / a]; with skew 1 (gain increases only) alpha = 1 / ||S||_inf = 1
(S -> 1 as w -> inf). The symmetric 6 dB disk: alpha = 2 / 3 guarantees
+-6.02 dB and +-36.87 deg (Seiler, Packard and Gahinet 2020, table 1).
python-control's ``disk_margins`` on the same loops, SISO and MIMO (ab13md).
"""

import control
import numpy as np
import pytest

from robustlv.analysis.disk import disk_margin, disk_range

OMEGA = np.logspace(-3, 3, 600)


def _first_order(k, a):
    loop = control.ss(control.tf([k], [1, -a]))
    loop.input_labels, loop.output_labels = ["u"], ["y"]
    return loop


def test_first_order_loop_closed_form():
    k, a = 4.0, 1.0
    d = disk_margin(_first_order(k, a), OMEGA)
    assert d.alpha == pytest.approx(2 * (k - a) / (k + a), rel=1e-6)
    assert d.gain_db[0] == pytest.approx(20 * np.log10(a / k), abs=1e-4)
    assert d.gain_db[1] == pytest.approx(20 * np.log10(k / a), abs=1e-4)
    assert d.freq_rad_s == pytest.approx(OMEGA[0])


def test_skewed_disk_of_a_first_order_loop():
    """Skew 1: alpha = 1 / max|S| = 1, gain range [1/2, inf) (the disk |f - 1| < ... meets the real axis at 1/2)."""
    d = disk_margin(_first_order(4.0, 1.0), np.logspace(-3, 5, 800), skew=1.0)
    assert d.alpha == pytest.approx(1.0, rel=1e-4)
    assert d.gain_db[0] == pytest.approx(20 * np.log10(0.5), abs=1e-3) and d.gain_db[1] == np.inf


def test_symmetric_six_db_disk():
    low, high, phase = disk_range(2.0 / 3.0)
    assert (low, high) == (pytest.approx(-6.0206, abs=1e-4), pytest.approx(6.0206, abs=1e-4))
    assert phase == pytest.approx(36.8699, abs=1e-4)


@pytest.mark.parametrize("skew", [0.0, 0.5, -0.5])
def test_siso_and_mimo_against_python_control(skew):
    """Our alpha and the gain range python-control reports (min(1/gamma_min, gamma_max) in dB) agree."""
    siso = control.ss(control.tf([2.0, 3.0], [1.0, 0.4, 4.0, 0.0]))
    plant = control.ss([[0, 10], [-10, 0]], np.eye(2), [[1, 10], [-10, 1]], 0)
    mimo = plant * control.ss([], [], [], [[1, -2], [0, 1]])
    for loop in (siso, mimo):
        d = disk_margin(loop, OMEGA, skew=skew)
        alpha, gain, phase = control.disk_margins(loop, np.unique(np.concatenate([OMEGA, [d.freq_rad_s]])),
                                                  skew=skew)
        assert d.alpha == pytest.approx(alpha, rel=1e-3)
        assert min(-d.gain_db[0], d.gain_db[1]) == pytest.approx(gain, rel=2e-3)
        assert d.phase_deg == pytest.approx(phase, rel=2e-3)


def test_mimo_maximum_over_a_grid_matches_ab13md_everywhere():
    """The sigma_max screening returns the largest ab13md mu of the grid (ab13md at every point, side by side)."""
    from slycot import ab13md

    from robustlv.analysis.disk import _largest_mu
    rng = np.random.default_rng(3)
    matrices = rng.normal(size=(60, 3, 3)) + 1j * rng.normal(size=(60, 3, 3))
    full = np.array([ab13md(m, np.ones(3, dtype=int), np.full(3, 2, dtype=int))[0] for m in matrices])
    screened = _largest_mu(matrices)
    assert screened.max() == pytest.approx(full.max(), rel=1e-9)
    assert np.all(screened <= np.linalg.norm(matrices, ord=2, axis=(1, 2)) * (1 + 1e-12))


def test_no_disk_guarantees_nothing():
    """alpha 0 (a loop that an arbitrarily small change destabilises): the gain range is [0, 0] dB and the phase 0."""
    assert disk_range(0.0) == (0.0, 0.0, 0.0)


def test_two_loop_mu_in_closed_form_matches_ab13md_and_brute_force():
    """The closed-form mu of 2x2 matrices over two complex scalars: within 1e-6 of slycot ab13md's upper bound
    (never above it, which is an upper bound), triangular and nearly triangular matrices included, and within 1e-6 of
    a brute-force minimum of sigma_max(D M D^-1) over a dense grid of D = diag(d, 1)."""
    from slycot import ab13md

    from robustlv.analysis.disk import two_scalar_mu
    rng = np.random.default_rng(7)
    matrices = rng.normal(size=(80, 2, 2)) + 1j * rng.normal(size=(80, 2, 2))
    matrices[:10, 0, 1] = 0.0
    matrices[10:20, 1, 0] *= 1e-6
    ours = two_scalar_mu(matrices)
    reference = np.array([ab13md(m, np.ones(2, dtype=int), np.full(2, 2, dtype=int))[0] for m in matrices])
    assert np.all(ours <= reference * (1 + 1e-12))
    np.testing.assert_allclose(ours, reference, rtol=1e-6)
    scales = np.logspace(-4, 4, 40001)
    for m in matrices[20:30]:
        scaled = np.array([[m[0, 0] + 0 * scales, m[0, 1] * scales], [m[1, 0] / scales, m[1, 1] + 0 * scales]])
        brute = np.linalg.norm(np.moveaxis(scaled, -1, 0), ord=2, axis=(1, 2)).min()
        assert two_scalar_mu(m) == pytest.approx(brute, rel=1e-6)
