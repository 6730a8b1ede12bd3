"""Time of robustlv.sim runs against python-control's forced_response on the same closed loops.

Measures, in one run on this machine:

* the linear closed loop of T80 (slosh, flex, linear actuators), 10 s of 1 deg commands:
  ``robustlv.sim.simulate`` (SciPy DOP853, rtol 1e-9) against ``control.forced_response``
  (exact discretisation) on the same system and time grid, with the largest difference;
* T350 with external spring-mass slosh blocks against the internal-slosh loop through
  ``control.forced_response``: the cost of wrapping blocks around the vehicle;
* T350 non-linear gimbal actuators (limits, no friction) against the linear-actuator loop
  through ``control.forced_response``.

Run: ``PYTHONPATH=. python tests/benchmarks/bench_sim.py``
"""

import time

import control
import numpy as np

from robustlv.data import load_case
from robustlv.sim import gimbal_actuators, simulate, simulation_loop
from robustlv.sim.slosh import spring_mass_slosh


def forced(loop, t, inputs):
    u = np.zeros((loop.ninputs, t.size))
    for name, value in inputs.items():
        u[list(loop.input_labels).index(name)] = value
    start = time.perf_counter()
    response = control.forced_response(loop, t, u)
    return time.perf_counter() - start, response


def timed(function, *args, **kwargs):
    start = time.perf_counter()
    result = function(*args, **kwargs)
    return time.perf_counter() - start, result


def main():
    case = load_case("cases/classic_lv")
    t = np.linspace(0.0, 10.0, 1001)
    inputs = {"theta_cmd": np.radians(1.0), "psi_cmd": np.radians(1.0)}
    rows = []

    t80 = case.slice("T80")
    loop = simulation_loop(t80)
    peer, reference = forced(loop, t, inputs)
    ours, history = timed(simulate, loop, t, inputs=inputs)
    diff = np.max(np.abs(history["theta"] - reference.outputs[list(loop.output_labels).index("theta")]))
    rows.append(("T80 linear loop, simulate vs forced_response", ours, peer, diff))

    t350 = case.slice("T350")
    internal = simulation_loop(t350)
    theta = list(internal.output_labels).index("theta")
    peer, reference = forced(internal, t, inputs)
    external = simulation_loop(t350, slosh="external")
    ours, history = timed(simulate, external, t, inputs=inputs, blocks=spring_mass_slosh(t350))
    diff = np.max(np.abs(history["theta"] - reference.outputs[theta]))
    rows.append(("T350 external spring-mass blocks vs internal forced_response", ours, peer, diff))

    loop = simulation_loop(t350, actuators="external")
    peer, reference = forced(internal, t, inputs)
    ours, history = timed(simulate, loop, t, inputs=inputs, blocks=[gimbal_actuators(t350, friction=False)],
                          rtol=1e-6, atol=1e-9)
    diff = np.max(np.abs(history["theta"] - reference.outputs[theta]))
    rows.append(("T350 non-linear gimbals (rtol 1e-6) vs linear forced_response", ours, peer, diff))

    print(f"{'run':<64}{'robustlv s':>11}{'peer s':>9}{'ratio':>8}{'max |dtheta| rad':>18}")
    for name, ours, peer, diff in rows:
        print(f"{name:<64}{ours:>11.3f}{peer:>9.3f}{ours / peer:>8.1f}{diff:>18.2e}")


if __name__ == "__main__":
    main()
