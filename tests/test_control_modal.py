"""Frequency responses from the modal, block-modal and Schur forms (robustlv.control.modal).

Independent references: python-control's ``frequency_response`` (slycot ``tb05ad``, a Hessenberg solve per
frequency), a dense complex solve ``C (j w I - A)^-1 B + D`` per frequency (numpy), ``numpy.linalg.cond`` and the
analytic eigenvalue condition number of a 2x2 triangular matrix.
"""

import control
import numpy as np
import pytest

from robustlv.control.modal import (
    PartialFractions,
    block_modal_form,
    decoupling_condition,
    eigen,
    eigenvalue_conditions,
    frequency_response,
    modal_form,
)

OMEGA = np.logspace(-3, 3, 400)


def dense_response(system, omega):
    """``C (j w I - A)^-1 B + D`` by one dense solve per frequency."""
    a, b, c, d = (np.asarray(m, float) for m in (system.A, system.B, system.C, system.D))
    return np.array([c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b) + d for w in omega])


def python_control_response(system, omega):
    response = np.asarray(control.frequency_response(system, omega).complex)
    return np.moveaxis(response.reshape(system.noutputs, system.ninputs, -1), -1, 0)


def jordan_system(seed):
    """A real system with a double integrator and a triple pole at -25 (two Jordan blocks: nearly parallel
    eigenvectors) coupled to 12 random well-separated states, 2 inputs and 2 outputs."""
    rng = np.random.default_rng(seed)
    rest = control.rss(12, 2, 2, strictly_proper=True)
    while np.min(np.abs(np.linalg.eigvals(rest.A) + 25.0)) < 3.0 or np.min(np.abs(np.linalg.eigvals(rest.A))) < 0.3:
        rest = control.rss(12, 2, 2, strictly_proper=True)
    a = np.zeros((17, 17))
    a[:2, :2] = [[0.0, 1.0], [0.0, 0.0]]
    a[2:5, 2:5] = [[-25.0, 1.0, 0.0], [0.0, -25.0, 1.0], [0.0, 0.0, -25.0]]
    a[5:, 5:] = rest.A
    a[:5, 5:] = 0.1 * rng.standard_normal((5, 12))
    b = np.vstack([rng.standard_normal((5, 2)), rest.B])
    c = np.hstack([rng.standard_normal((2, 5)), rest.C])
    q = np.linalg.qr(rng.standard_normal((17, 17)))[0]  # hide the structure
    return control.ss(q @ a @ q.T, q @ b, c @ q.T, rng.standard_normal((2, 2)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_partial_fractions_respond_as_python_control(seed):
    """A random MIMO system (real poles and conjugate pairs) in modal form: within 5e-8 of python-control's response
    and of the dense solve, relative to the largest gain (the two references differ by 1.5e-8 on seed 1)."""
    np.random.seed(seed)
    system = control.rss(20, 3, 2, strictly_proper=False)
    assert modal_form(system.A, system.B, system.C) is not None
    got = frequency_response(system, OMEGA)
    for reference in (python_control_response(system, OMEGA), dense_response(system, OMEGA)):
        assert np.max(np.abs(got - reference)) <= 5e-8 * np.max(np.abs(reference))


def test_sections_are_the_sum_over_single_poles():
    """The second-order sections of a pair equal ``R / (s - lambda) + conj(R) / (s - conj(lambda))`` summed pole by
    pole (the modal form before the pairing)."""
    np.random.seed(4)
    system = control.rss(9, 2, 2)
    values, left, right = modal_form(system.A, system.B, system.C)
    single = (1.0 / (1j * OMEGA[:, None] - values[None, :])) @ (left.T[:, :, None] * right[:, None, :]).reshape(
        values.size, -1)
    np.testing.assert_allclose(PartialFractions.of_modes(values, left, right).response(OMEGA), single,
                               rtol=1e-10, atol=1e-12 * np.abs(single).max())


@pytest.mark.parametrize("seed", [0, 1])
def test_block_modal_form_of_jordan_blocks_responds_as_python_control(seed):
    """Two Jordan blocks make the modal form refuse (eigenvector condition above 1e8); the block-modal form takes
    them in its cluster block and responds within 1e-8 of python-control and of the dense solve."""
    system = jordan_system(seed)
    assert modal_form(system.A, system.B, system.C) is None
    form = block_modal_form(system.A, system.B, system.C)
    assert form is not None and 5 <= form.cluster.shape[0] < 17
    got = frequency_response(system, OMEGA)
    for reference in (python_control_response(system, OMEGA), dense_response(system, OMEGA)):
        assert np.max(np.abs(got - reference)) <= 1e-8 * np.max(np.abs(reference))


def test_a_diagonalisable_system_has_no_block_modal_form():
    np.random.seed(5)
    system = control.rss(8, 1, 1)
    assert block_modal_form(system.A, system.B, system.C) is None


def test_eigenvalue_condition_of_a_triangular_2x2_is_analytic():
    """``[[a, b], [0, c]]``: both eigenvalues have condition ``sqrt(1 + b^2 / (a - c)^2)``."""
    a, b, c = -1.0, 30.0, -2.5
    values, vectors = eigen(np.array([[a, b], [0.0, c]]))
    np.testing.assert_allclose(eigenvalue_conditions(values, vectors), np.sqrt(1 + b ** 2 / (a - c) ** 2),
                               rtol=1e-10)


def test_decoupling_condition_is_numpys():
    x = np.random.default_rng(6).standard_normal((3, 5)) * 40
    s = np.block([[np.eye(3), x], [np.zeros((5, 3)), np.eye(5)]])
    assert decoupling_condition(x) == pytest.approx(np.linalg.cond(s), rel=1e-9)


def test_a_system_with_real_poles_only_responds_as_python_control():
    """Real eigenvalues only (numpy returns real eigenvectors): no second-order section, the real poles alone."""
    system = control.ss(control.tf([2.0, 1.0], [1.0, 6.0, 11.0, 6.0]))  # poles -1, -2, -3
    values, _, _ = modal_form(system.A, system.B, system.C)
    assert np.all(values.imag == 0)
    got = frequency_response(system, OMEGA)
    reference = python_control_response(system, OMEGA)
    assert np.max(np.abs(got - reference)) <= 1e-12 * np.max(np.abs(reference))
