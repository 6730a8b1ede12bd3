"""frequency_response against python-control's, run side by side."""

import control
import numpy as np
import pytest

from robustlv.mu import MuError, frequency_response


@pytest.mark.parametrize("seed", [0, 1])
def test_matches_python_control(seed):
    rng = np.random.default_rng(seed)
    system = control.rss(20, 4, 3, strictly_proper=False)
    system = control.ss(system.A, system.B, system.C, system.D + rng.standard_normal((4, 3)))
    omega = np.logspace(-2, 3, 200)
    ours = frequency_response(system, omega)
    theirs = np.moveaxis(system.frequency_response(omega, squeeze=False).complex, -1, 0)
    scale = np.abs(theirs).max(axis=(1, 2))
    assert np.all(np.abs(ours - theirs).max(axis=(1, 2)) <= 1e-10 * scale)


def test_defective_a_falls_back_and_still_matches():
    # A Jordan block has no eigenvector basis; the modal form is refused for it.
    a = np.array([[-1.0, 1.0, 0.0], [0.0, -1.0, 1.0], [0.0, 0.0, -1.0]])
    system = control.ss(a, np.ones((3, 1)), np.ones((1, 3)), 0.0)
    omega = np.linspace(0, 5, 11)
    ours = frequency_response(system, omega)
    theirs = np.moveaxis(system.frequency_response(omega, squeeze=False).complex, -1, 0)
    assert np.allclose(ours, theirs, rtol=1e-10, atol=0)


def test_discrete_system_is_refused():
    with pytest.raises(MuError, match="discrete"):
        frequency_response(control.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]], 0.1), [1.0])
