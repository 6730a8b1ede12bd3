"""The beam finite elements of robustlv.casegen against the analytic free-free Euler-Bernoulli beam."""

import numpy as np
import pytest

from robustlv.casegen.beam import GimballedEngine, free_free_modes

# Free-free uniform beam: w_n = (beta_n L)^2 sqrt(EI / (mu L^4)) with beta_n L the roots of
# cos(x) cosh(x) = 1 (Blevins, "Formulas for Natural Frequency and Mode Shape", Table 8-1).
BETA_L = (4.73004074, 7.85320462, 10.9956078)


def _uniform(n_nodes=41, length=100.0, ei=1.0e9, mu=10.0, **kwargs):
    x = np.linspace(-length, 0.0, n_nodes)
    return free_free_modes(x, np.full(n_nodes - 1, ei), np.full(n_nodes - 1, mu), **kwargs)


def test_uniform_beam_frequencies_match_beta_l():
    modes = _uniform(n_modes=3)
    analytic = np.array(BETA_L) ** 2 * np.sqrt(1.0e9 / (10.0 * 100.0 ** 4))
    np.testing.assert_allclose(modes.frequencies_rad_s, analytic, rtol=1e-4)


def test_uniform_beam_generalized_mass_is_quarter_of_mass():
    # Free-free uniform beam modes scaled to 1 at the free end have integral(phi^2) = L/4 (Blevins, Table 8-1).
    modes = _uniform(n_modes=2)
    np.testing.assert_allclose(modes.generalized_mass_slug, 10.0 * 100.0 / 4.0, rtol=1e-4)
    assert abs(modes.at(0.0)[0][0]) == pytest.approx(1.0, rel=1e-9)


def test_engine_on_a_rigid_beam_rocks_at_the_two_body_frequency():
    # A rigid body (mass M, inertia I about its CG at distance a ahead of the pin) and an engine
    # (mass m, CG d aft of the pin, inertia J about the pin) joined by a rotational spring K: with
    # the reduced system solved by hand (brute-force eigenvalues of the 4-dof rigid model), the
    # beam model must find the same elastic frequency when EI is very large.
    length, mu = 40.0, 5.0
    engine = GimballedEngine(x_ft=-length, mass_slug=20.0, cg_aft_ft=2.0, inertia_gimbal_slug_ft2=100.0,
                             stiffness_ft_lbf_rad=2.0e5)
    modes = _uniform(n_nodes=11, length=length, ei=1.0e13, mu=mu, engine=engine, n_modes=1)
    m_body, i_body, a = mu * length, mu * length ** 3 / 12.0, length / 2.0
    # generalized coordinates: body CG translation y, body rotation t, engine rotation e
    # pin translation = y - a t (pin aft of the body CG), engine CG = pin - d e
    d, m, j = engine.cg_aft_ft, engine.mass_slug, engine.inertia_gimbal_slug_ft2
    mass = np.array([[m_body + m, -m * a, -m * d],
                     [-m * a, i_body + m * a ** 2, m * a * d],
                     [-m * d, m * a * d, j]])
    k = engine.stiffness_ft_lbf_rad
    stiffness = np.array([[0, 0, 0], [0, k, -k], [0, -k, k]])
    omega = np.sqrt(np.max(np.linalg.eigvals(np.linalg.solve(mass, stiffness)).real))
    assert modes.frequencies_rad_s[0] == pytest.approx(omega, rel=2e-5)


def test_uniform_shaft_torsion_frequencies():
    # Free-free uniform shaft: w_n = n pi / L sqrt(GJ / I_p) (Blevins, Table 8-19); linear elements
    # converge from above as (n pi h / L)^2 / 24, so 200 elements are within 1e-4 for n = 1, 2.
    from robustlv.casegen.beam import free_free_torsion

    length, gj, polar = 80.0, 3.0e9, 400.0
    x = np.linspace(-length, 0.0, 201)
    modes = free_free_torsion(x, np.full(200, gj), np.full(200, polar), n_modes=2)
    analytic = np.array([1.0, 2.0]) * np.pi / length * np.sqrt(gj / polar)
    np.testing.assert_allclose(modes.frequencies_rad_s, analytic, rtol=1e-4)
    # cos(n pi s / L) shapes scaled to 1 at an end: generalized inertia I_p L / 2
    np.testing.assert_allclose(modes.generalized_inertia_slug_ft2, polar * length / 2.0, rtol=5e-4)
