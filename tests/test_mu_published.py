"""mu against published examples."""

import control
import dkpy
import numpy as np
import pytest

from robustlv.mu import ComplexFull, RealScalar, mu_sweep


def test_skogestad_postlethwaite_distillation_robust_performance_peak():
    # Skogestad & Postlethwaite, Multivariable Feedback Control, 2nd ed. (2005), section
    # 8.12.3 and Table 8.1 (p. 325): distillation column with the inverse-based controller,
    # diagonal input uncertainty and performance block; mu for robust performance peaks
    # at 5.77. The interconnection is the one dkpy ships as example_skogestad2006_p325
    # (its docstring reports 5.77 on this 61-point grid).
    example = dkpy.example_skogestad2006_p325()
    n = control.ss(example["P"].lft(example["K"]))
    omega = np.logspace(-3, 3, 61)
    sweep = mu_sweep(n, [ComplexFull(1, 1), ComplexFull(1, 1), ComplexFull(2, 2)], omega)
    assert round(float(sweep.upper.max()), 2) == 5.77
    assert np.all(sweep.lower <= sweep.upper)
    assert sweep.peak_lower >= sweep.lower.max()
    assert sweep.peak_upper <= sweep.peak_lower * (1 + 1e-3)


def test_lightly_damped_mode_with_real_parameter_spike_found_between_grid_points():
    # Analytic: M(s) = g s / (s^2 + 2 zeta s + 1) with one real parameter. Real mu is
    # |M(j w)| where M(j w) is real, i.e. only at w = 1 where M(j) = g / (2 zeta), and 0
    # elsewhere: a spike of zero width. A plain grid sees nothing.
    g, zeta = 0.02, 0.005
    system = control.ss(control.tf([g, 0], [1, 2 * zeta, 1]))
    omega = np.logspace(-1, 1, 50)
    assert not np.any(np.isclose(omega, 1.0))
    sweep = mu_sweep(system, [RealScalar(1)], omega)
    assert sweep.lower.max() == 0.0
    assert sweep.peak_lower == pytest.approx(g / (2 * zeta), rel=1e-6)
    assert sweep.peak_omega == pytest.approx(1.0, rel=1e-5)
    assert sweep.peak_upper >= sweep.peak_lower
    m_peak = system(1j * sweep.peak_omega)
    assert abs(1 - m_peak * sweep.peak_delta[0, 0]) < 1e-6
