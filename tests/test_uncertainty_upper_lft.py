"""robustlv.uncertainty.lft.UpperLft, behind upper_lft (partitioned once, push-through identity), against the
realisation with a full inverse of ``I - D11 Delta`` written out here and against the LFT formula
``P22 + P21 Delta (I - P11 Delta)^-1 P12`` on python-control's frequency response of the plant."""

import numpy as np
import pytest

from robustlv.errors import RobustlvError
from robustlv.uncertainty import upper_lft
from robustlv.uncertainty.lft import UpperLft
from robustlv.uncertainty.named import named_ss


def plant(seed, feedthrough_columns):
    """A named plant with 6 states, wires w1..w4 / z1..z4 and one signal each way; ``D11`` is not zero in
    ``feedthrough_columns`` only."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(6, 6)) - 4 * np.eye(6)
    b, c, d = rng.normal(size=(6, 5)), rng.normal(size=(5, 6)), rng.normal(size=(5, 5)) * 0.3
    keep = np.zeros(4, bool)
    keep[list(feedthrough_columns)] = True
    d[:4, :4][:, ~keep] = 0.0
    return named_ss(a, b, c, d, states=[f"x{i}" for i in range(6)], inputs=["w1", "w2", "w3", "w4", "u"],
                    outputs=["z1", "z2", "z3", "z4", "y"])


WIRES_IN, WIRES_OUT = ["w1", "w2", "w3", "w4"], ["z1", "z2", "z3", "z4"]


def full_inverse_realisation(system, delta):
    """``A + B1 E C1, B2 + B1 E D12, C2 + D21 E C1, D22 + D21 E D12`` with ``E = Delta (I - D11 Delta)^-1`` by a
    full inverse (wires first in the plant above)."""
    a, b, c, d = (np.asarray(m) for m in (system.A, system.B, system.C, system.D))
    e = delta @ np.linalg.inv(np.eye(4) - d[:4, :4] @ delta)
    return {"A": a + b[:, :4] @ e @ c[:4], "B": b[:, 4:] + b[:, :4] @ e @ d[:4, 4:],
            "C": c[4:] + d[4:, :4] @ e @ c[:4], "D": d[4:, 4:] + d[4:, :4] @ e @ d[:4, 4:]}


@pytest.mark.parametrize("columns", [(), (1,), (0, 2), (0, 1, 2, 3)])
def test_upper_lft_prepared_equals_the_full_inverse_and_python_control(columns):
    """Every matrix within 1e-12 (relative) of the full-inverse realisation, upper_lft the same, and the transfer
    function of python-control's response of the plant closed by the LFT formula."""
    system = plant(len(columns), columns)
    closing = UpperLft(system, WIRES_IN, WIRES_OUT)
    rng = np.random.default_rng(10)
    for _ in range(3):
        delta = rng.normal(size=(4, 4)) * 0.4
        reference = full_inverse_realisation(system, delta)
        for ours in (closing(delta), upper_lft(system, delta, WIRES_IN, WIRES_OUT)):
            for name in "ABCD":
                expected = reference[name]
                np.testing.assert_allclose(getattr(ours, name), expected, rtol=1e-12,
                                           atol=1e-12 * max(1.0, np.abs(expected).max()))
            assert list(ours.state_labels) == list(system.state_labels) and list(ours.input_labels) == ["u"]
        ours = closing(delta)
        for w in (0.1, 1.0, 10.0):
            p = np.asarray(system(1j * w))  # python-control's response of the plant, partitioned
            expected = p[4, 4] + p[4, :4] @ delta @ np.linalg.solve(np.eye(4) - p[:4, :4] @ delta, p[:4, 4])
            assert complex(np.squeeze(ours(1j * w))) == pytest.approx(complex(expected), rel=1e-10)


def test_an_algebraic_loop_closed_exactly_is_refused():
    """``D11 = I`` on the first wire and ``Delta = 1`` there: ``I - D11 Delta`` singular, as upper_lft says."""
    system = plant(0, (0,))
    d = np.array(system.D)
    d[:4, :4] = 0.0
    d[0, 0] = 1.0
    system = named_ss(system.A, system.B, system.C, d, states=system.state_labels, inputs=system.input_labels,
                      outputs=system.output_labels)
    delta = np.zeros((4, 4))
    delta[0, 0] = 1.0
    for close in (UpperLft(system, WIRES_IN, WIRES_OUT), lambda dl: upper_lft(system, dl, WIRES_IN, WIRES_OUT)):
        with pytest.raises(RobustlvError, match="singular"):
            close(delta)
