"""Dryden random gusts against the analytic Dryden autocorrelation, seeded reproducibility and sample statistics."""

import numpy as np
import pytest
from scipy.linalg import expm, solve_continuous_lyapunov

from robustlv.errors import RobustlvError
from robustlv.sim.gusts import dryden_filter, dryden_gust

LENGTH, SPEED, SIGMA = 1750.0, 1000.0, 10.0


def test_shaping_filter_has_the_dryden_autocorrelation():
    """Source: MIL-F-8785C Dryden lateral autocorrelation R(xi) = sigma^2 exp(-xi/tau)(1 - xi/(2 tau)) (analytic),
    against C exp(A xi) P C^T of the realised filter scaled to sigma."""
    a, b, c = dryden_filter(LENGTH, SPEED)
    p = solve_continuous_lyapunov(a, -b @ b.T)
    scale = SIGMA ** 2 / (c @ p @ c.T).item()
    tau = LENGTH / SPEED
    for lag in (0.0, 0.3, 1.0, 2.0, 5.0):
        model = scale * (c @ expm(a * lag) @ p @ c.T).item()
        assert model == pytest.approx(SIGMA ** 2 * np.exp(-lag / tau) * (1 - lag / (2 * tau)), rel=1e-9, abs=1e-9)


def test_samples_have_the_dryden_variance_and_correlation():
    """Source: the same analytic autocorrelation, estimated from 200,000 samples (10,000 s, about 5,700 correlation
    times: a few per cent of statistical scatter)."""
    t = np.arange(200_000) * 0.05
    gust = dryden_gust(t, sigma_ft_s=SIGMA, length_ft=LENGTH, velocity_ft_s=SPEED, seed=3)
    tau = LENGTH / SPEED
    assert np.var(gust) == pytest.approx(SIGMA ** 2, rel=0.08)
    lag = 20
    r = np.mean(gust[:-lag] * gust[lag:])
    xi = lag * 0.05
    assert r == pytest.approx(SIGMA ** 2 * np.exp(-xi / tau) * (1 - xi / (2 * tau)), rel=0.12)


def test_seed_gives_the_same_gust_and_bad_times_are_refused():
    """Source: the seeded generator (numpy default_rng): equal seeds, equal samples; uneven times are an error."""
    t = np.linspace(0.0, 10.0, 1001)
    one = dryden_gust(t, sigma_ft_s=SIGMA, length_ft=LENGTH, velocity_ft_s=SPEED, seed=11)
    assert np.array_equal(one, dryden_gust(t, sigma_ft_s=SIGMA, length_ft=LENGTH, velocity_ft_s=SPEED, seed=11))
    assert not np.array_equal(one, dryden_gust(t, sigma_ft_s=SIGMA, length_ft=LENGTH, velocity_ft_s=SPEED, seed=12))
    with pytest.raises(RobustlvError, match="evenly spaced"):
        dryden_gust(np.array([0.0, 0.1, 0.3]), sigma_ft_s=SIGMA, length_ft=LENGTH, velocity_ft_s=SPEED)
