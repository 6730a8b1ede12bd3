"""Bad simulation requests are one-paragraph errors naming what was found and what was expected (project rule)."""

import control
import numpy as np
import pytest

from robustlv.data import load_case
from robustlv.errors import RobustlvError
from robustlv.sim import SphericalPendulum, simulate, simulation_loop

SYSTEM = control.ss([[-1.0]], [[1.0, 0.0]], [[1.0]], [[0.0, 0.0]], states=["x"], inputs=["u", "v"], outputs=["y"],
                    name="lag")
T = np.linspace(0.0, 1.0, 11)


@pytest.mark.parametrize("kwargs, message", [
    ({"inputs": {"w": 1.0}}, r"signals \['w'\]"),
    ({"initial": {"z": 1.0}}, r"states \['z'\]"),
    ({"blocks": [SphericalPendulum("LOX", 1.0, 1.0, 0.0, 10.0)]}, "not inputs of lag"),
])
def test_bad_names(kwargs, message):
    with pytest.raises(RobustlvError, match=message) as info:
        simulate(SYSTEM, T, **kwargs)
    assert "\n" not in str(info.value)


def test_bad_times_and_loop_options():
    with pytest.raises(RobustlvError, match="increasing"):
        simulate(SYSTEM, [0.0, 0.0, 1.0])
    dataset = load_case("cases/classic_lv").slice("T180")
    with pytest.raises(RobustlvError, match='found "spring"; expected one of'):
        simulation_loop(dataset, slosh="spring")


def test_pendulum_over_the_equator_is_reported():
    """Source: x = -sqrt(l^2 - y^2 - z^2) needs the mass below the pivot's equator (theta < 90 deg)."""
    block = SphericalPendulum("LOX", 1.0, 1.0, 0.0, 10.0, (np.radians(30.0), 0.0, 0.0, 0.0))
    with pytest.raises(RobustlvError, match="theta below 90 deg"):
        block.derivative(0.0, np.array([0.8, 0.7, 0.0, 0.0]), np.zeros(2), None)
