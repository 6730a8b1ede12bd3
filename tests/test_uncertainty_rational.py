"""The exact rational LFT: a parameter entering as 1 / m, and the fit and realisation routines on their own.

Sources: the analytic Routh-Hurwitz stability boundary of a mass-spring-damper
flown by a PD law through a first-order actuator, the brute-force stability
radius of the rebuilt (non-LFT) toy model by bisection on its closed-loop
poles, and closed-form rational functions.
"""

import dataclasses

import numpy as np
import pytest
from scipy.optimize import brentq
from test_uncertainty_ifl import mini_t10

from robustlv.analysis import largest_pole_real
from robustlv.data import UncertainParameter, UncertaintySet
from robustlv.mu import RealScalar, mu_sweep
from robustlv.uncertainty import (
    dataset_at,
    extract_ifl,
    lower_lft,
    named_ss,
    perturbed_model,
    stacked,
    subsystem,
)
from robustlv.uncertainty.ifl import lft_change
from robustlv.uncertainty.rational import fit_rational, realise

# Mass-spring-damper m x'' = -c x' - k x + u, actuator u' = (-kp x - kd x' - u) / tau, all per nominal mass.
# The closed loop  m tau s^3 + (m + c tau) s^2 + (c + k tau + kd) s + (k + kp)  loses stability (Routh-Hurwitz:
# (m + c tau)(c + k tau + kd) = m tau (k + kp)) at m = c tau (c + k tau + kd) / (tau kp - kd - c), here 1.25 m0:
# delta = 2.5 for a 10 % mass variation.
SPRING, DAMPER, DERIVATIVE, LAG = 1.0, 0.5, 0.5, 0.1
PROPORTIONAL = (DAMPER * LAG * (DAMPER + SPRING * LAG + DERIVATIVE) / 1.25 + DERIVATIVE + DAMPER) / LAG
ROUTH_DELTA = 2.5


def toy_setup():
    dataset = mini_t10()
    m0 = dataset.mass.mass_slug

    def build(d, **_):
        m = d.mass.mass_slug
        a = [[0.0, 1.0], [-SPRING * m0 / m, -DAMPER * m0 / m]]
        b = [[0.0], [1.0 / m]]
        return named_ss(a, b, np.eye(2), np.zeros((2, 1)), states=["x", "v"], inputs=["u"], outputs=["x", "v"])

    controller = named_ss([[-1.0 / LAG]], [[-PROPORTIONAL * m0 / LAG, -DERIVATIVE * m0 / LAG]], [[1.0]], [[0.0, 0.0]],
                          states=["act"], inputs=["x", "v"], outputs=["u"])
    uset = UncertaintySet(parameters=(UncertainParameter(name="mass", field="mass.mass_slug", percent=10.0),))
    return dataclasses.replace(dataset, uncertainty_set=uset), build, controller


def test_one_over_mass_lft_mu_is_the_brute_force_stability_radius():
    """Sources: the brute-force stability radius of the rebuilt toy (bisection on its poles), the analytic
    Routh-Hurwitz boundary (delta 2.5); the exact LFT's mu peak (certified upper and attained lower bound)
    equals 1 / radius to 1e-6."""
    dataset, build, controller = toy_setup()
    ifl = extract_ifl(dataset, build=build)
    mass = ifl.parameter("mass")
    assert mass.order == 1 and mass.rank == 1 and mass.nonlinearity < 1e-12

    def rebuilt_pole(delta):
        return largest_pole_real(lower_lft(build(dataset_at(dataset, ifl.parameters, {"mass": delta})), controller))

    low, high = 0.0, 4.0
    assert rebuilt_pole(low) < 0 < rebuilt_pole(high)
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (low, mid) if rebuilt_pole(mid) >= 0 else (mid, high)
    assert high == pytest.approx(ROUTH_DELTA, rel=1e-9)
    # the negative side keeps the loop stable down to a mass of 10 % of nominal
    assert max(rebuilt_pole(-d) for d in np.linspace(0.1, 9.0, 30)) < 0

    loop = lower_lft(ifl.plant, controller, keep_outputs=list(mass.wire_outputs))
    wires = subsystem(loop, list(mass.wire_inputs), list(mass.wire_outputs))
    # mu of a 1x1 real block is |M(j w)| where M(j w) is real (else 0): its peak over the roots of Im M
    omega = np.concatenate([[0.0], np.logspace(-1, 2, 400)])

    def m_at(w):
        return complex(np.asarray(wires(1j * w)).reshape(-1)[0])

    imag = np.array([m_at(w).imag for w in omega])
    roots = [0.0] + [brentq(lambda w: m_at(w).imag, omega[k], omega[k + 1], xtol=1e-14)
                     for k in np.flatnonzero(np.sign(imag[:-1]) * np.sign(imag[1:]) < 0)]
    exact_mu = max(abs(m_at(w).real) for w in roots)
    assert exact_mu == pytest.approx(1.0 / high, rel=1e-6)
    # robustlv's sweep: its attained lower bound is the same, its certified upper bound above it
    sweep = mu_sweep(wires, [RealScalar(mass.rank)], omega)
    assert sweep.peak_lower == pytest.approx(1.0 / high, rel=1e-6)
    assert sweep.peak_upper >= exact_mu * (1 - 1e-9)

    # the first-order (secant) wires of the same change miss it by far more than that
    ends = {d: stacked(build(dataset_at(dataset, ifl.parameters, {"mass": d}))) - stacked(ifl.nominal)
            for d in (1.0, -1.0)}
    secant = 0.5 * (ends[1.0] - ends[-1.0])
    assert np.linalg.norm(lft_change(mass.columns, mass.rows, mass.feedthrough, 1.0) - ends[1.0]) < 1e-12 * \
        np.abs(ends[1.0]).max()
    assert np.linalg.norm(secant - ends[1.0]) > 1e-3 * np.linalg.norm(ends[1.0])


def test_airspeed_asymmetric_range_is_exact_at_levels_not_fitted():
    """Source: the rebuilt toy model of test_uncertainty_ifl (airspeed enters as 1 / V) with +10 % / -5 %
    airspeed, at deltas the fit did not use; the skew of the bilinear map and the 1 / V pole share the wires."""
    from test_uncertainty_ifl import toy_build, with_velocity

    dataset = mini_t10()
    ifl = extract_ifl(dataset, with_velocity(dataset), build=toy_build)
    velocity = ifl.parameter("velocity")
    assert velocity.nonlinearity < 1e-11
    for delta in (-1.0, -0.8, 0.45, 1.0, 1.3):
        lft = perturbed_model(ifl, {"velocity": delta})
        rebuilt = toy_build(dataset_at(dataset, ifl.parameters, {"velocity": delta}))
        np.testing.assert_allclose(stacked(lft), stacked(rebuilt), rtol=0,
                                   atol=1e-10 * np.abs(stacked(rebuilt)).max())


def test_fit_and_realisation_of_a_known_rational_matrix():
    """Source: closed form: H(t) = W1 t / (1 + 0.3 t) + W2 t^2 (a pole and a quadratic: N(t) / d(t) with
    d = 1 + 0.3 t and N of degree 3, so order 3; McMillan degree in 1/t rank W1 + 2 rank W2 = 1 + 2), Taylor
    coefficients M_k = W1 (-0.3)^(k-1) + W2 [k = 2]."""
    rng = np.random.default_rng(4)
    w1 = np.outer(rng.normal(size=5), rng.normal(size=4))
    w2 = np.outer(rng.normal(size=5), rng.normal(size=4))

    def h(t):
        return w1 * t / (1 + 0.3 * t) + w2 * t ** 2

    levels = [-1.0, -2 / 3, -1 / 3, 1 / 3, 2 / 3, 1.0]
    fit = fit_rational(levels, [h(t) for t in levels], 3)
    np.testing.assert_allclose(fit.denominator, [0.3, 0.0, 0.0], atol=1e-10)
    markov = fit.markov(6)
    for k, m in enumerate(markov, start=1):
        np.testing.assert_allclose(m, w1 * (-0.3) ** (k - 1) + (w2 if k == 2 else 0), atol=1e-10)
    realisation = realise(markov, 1e-9, 1e-13)
    assert len(realisation.singular_values) == 3
    for t in (-1.7, 0.4, 2.5):
        np.testing.assert_allclose(lft_change(realisation.columns, realisation.rows, realisation.feedthrough, t),
                                   h(t), atol=1e-9)
