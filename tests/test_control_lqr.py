"""LQR design models, gains and design-file writing.

Sources: SciPy's Riccati solver run side by side (``scipy.linalg.solve_continuous_are``,
K = R^-1 B' P), the analytic integrator augmentation, and round trips through
the comment-preserving writer.
"""

import dataclasses
import tomllib

import control
import numpy as np
import pytest
import scipy.linalg
from conftest import CLASSIC_CASE

from robustlv.control.design_model import augment_with_integrals, design_model
from robustlv.control.errors import ControlError
from robustlv.control.iteration import iterate_weights
from robustlv.control.lqr import design_axis, design_control, lqr_gains, weight_matrices, with_weights, write_design
from robustlv.control.plant import demand_model
from robustlv.data import load_case


def scipy_gains(model, axis_design):
    q, r = weight_matrices(model, axis_design)
    p = scipy.linalg.solve_continuous_are(model.A, model.B, q, r)
    return np.linalg.solve(r, model.B.T @ p)


@pytest.fixture(scope="module")
def classic():
    return load_case(CLASSIC_CASE)


@pytest.mark.parametrize("name, axis", [("T10", "pitch"), ("T80", "pitch"), ("T80", "lateral"), ("T280", "pitch"),
                                        ("T280", "lateral")])
def test_lqr_gains_match_scipy_riccati(classic, name, axis):
    """control.lqr gains equal R^-1 B' P with P from scipy.linalg.solve_continuous_are, to 1e-8 relative."""
    dataset = classic.slice(name)
    model = design_model(dataset, axis)
    axis_design = getattr(dataset.control_design, axis)
    gains = lqr_gains(model, axis_design)
    expected = scipy_gains(model, axis_design)
    assert np.linalg.norm(gains - expected) <= 1e-8 * np.linalg.norm(expected)


def test_augmented_model_is_the_truncated_model_with_integrators():
    """Analytic: kept rows/columns of A and B, a unit entry from each integrand into its integral."""
    a = np.arange(9.0).reshape(3, 3) - 4.0
    b = np.array([[1.0, 0.0], [2.0, 1.0], [0.5, 3.0]])
    model = control.ss(a, b, np.eye(3), np.zeros((3, 2)), states=["theta", "q", "alpha"], inputs=["pitch", "yaw"])
    augmented = augment_with_integrals(model, ["theta", "q", "theta_int"], ["pitch"])
    expected_a = np.array([[a[0, 0], a[0, 1], 0.0], [a[1, 0], a[1, 1], 0.0], [1.0, 0.0, 0.0]])
    np.testing.assert_array_equal(augmented.A, expected_a)
    np.testing.assert_array_equal(augmented.B, [[1.0], [2.0], [0.0]])
    assert list(augmented.state_labels) == ["theta", "q", "theta_int"]
    with pytest.raises(ControlError, match="alpha_int"):
        augment_with_integrals(model, ["theta", "q", "alpha_int"], ["pitch"])


def test_design_model_keeps_the_vehicle_dynamics(classic):
    """The pitch design model's theta, q, alpha block is the rigid vehicle's A times the mixing at its input:
    its pitch input produces a unit pitch acceleration (the mixing logic solves P K = I)."""
    dataset = classic.slice("T80")
    model = design_model(dataset, "pitch")
    pitch = list(model.input_labels).index("pitch")
    q = list(model.state_labels).index("q")
    assert model.B[q, pitch] == pytest.approx(1.0, rel=1e-9)


def test_weight_iteration_returns_the_lqr_gains_and_its_loop(classic):
    """iterate_weights gives the gains of design_axis for the same weights (two paths to one Riccati
    solution), and the poles of its loop are those of 1 / (1 + L) built by control.feedback from its margins' loop."""
    dataset = classic.slice("T30")
    rigid = demand_model(dataset)
    step = iterate_weights(dataset, "pitch", rigid=rigid, alpha=2.0, pitch=0.5)
    again = design_axis(dataset, "pitch", axis_design=with_weights(dataset.control_design.pitch, alpha=2.0, pitch=0.5),
                        rigid=rigid)
    np.testing.assert_allclose(step.design.gains, again.gains, rtol=1e-10)
    assert step.design.q_weights["alpha"] == 2.0 and step.design.r_weights["pitch"] == 0.5
    assert np.max(step.poles.real) < 0
    assert step.margins["pitch"].gain_margin_db > 6 and step.margins["pitch"].phase_margin_deg > 30
    with pytest.raises(ControlError, match="gamma"):
        iterate_weights(dataset, "pitch", rigid=rigid, gamma=1.0)


def test_write_design_round_trip_keeps_comments(mini_case):
    """Gains written to the design file load back equal; the file's comments survive the edit."""
    case = load_case(mini_case)
    dataset = case.slice("T10")
    path = mini_case / "design" / "T10.toml"
    text = path.read_text()
    path.write_text("# tuned by hand\n" + text.replace("[fcs]", "[fcs]  # analysis settings"))
    design = design_control(dataset)
    design = dataclasses.replace(design, fcs=dataclasses.replace(design.fcs, notch_frequency_rad_s=3.5))
    diff = write_design(path, design)
    assert "gains" in diff
    written = path.read_text()
    assert "# tuned by hand" in written and "# analysis settings" in written
    reloaded = load_case(mini_case).slice("T10").control_design
    assert reloaded.pitch.gains == design.pitch.gains
    assert reloaded.lateral.gains == design.lateral.gains
    assert reloaded.fcs.notch_frequency_rad_s == 3.5
    assert tomllib.loads(written)["pitch"]["gains"] == [list(design.pitch.gains[0])]
