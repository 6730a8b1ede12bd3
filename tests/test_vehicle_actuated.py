"""The tail-wags-dog vehicle-actuator loop, closed by join_by_name, against python-control's feedback."""

import pathlib

import control
import numpy as np
import pytest

import robustlv
from robustlv.errors import RobustlvError
from robustlv.vehicle import actuator_bank, build_model
from robustlv.vehicle.actuated import actuated_vehicle, join_by_name

MINI = pathlib.Path(__file__).parent / "fixtures" / "mini_lv"


def test_algebraic_loop_solved_like_control_feedback():
    """Second implementation: append the two systems and close u = K y with a 0/1 matrix K by
    control.feedback(sign=+1), which resolves the direct feedthrough with (I - D K)^-1 itself."""
    d = robustlv.load_case(MINI).slice("T10")
    vehicle, bank = build_model(d, twd=True), actuator_bank(d)
    joined = actuated_vehicle(d)
    both = control.append(vehicle, bank)
    inputs = list(vehicle.input_labels) + list(bank.input_labels)
    outputs = list(vehicle.output_labels) + list(bank.output_labels)
    k = np.zeros((len(inputs), len(outputs)))
    for j, u in enumerate(inputs):
        if u in outputs:
            k[j, outputs.index(u)] = 1.0
    closed = control.feedback(both, k, sign=1)
    keep_in = [inputs.index(u) for u in joined.input_labels]
    assert joined.output_labels == outputs
    for w in (0.3, 3.0, 30.0, 150.0):
        ref = closed(1j * w)[:, keep_in]
        np.testing.assert_allclose(joined(1j * w), ref, rtol=1e-8, atol=1e-10 * np.abs(ref).max())


def test_clashing_names_refused():
    d = robustlv.load_case(MINI).slice("T10")
    vehicle = build_model(d)
    with pytest.raises(RobustlvError, match=r"found the input names .* in both"):
        join_by_name(vehicle, vehicle)
