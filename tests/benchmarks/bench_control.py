"""Speed of an LQR weight iteration on the bundled vehicle, against one control.lqr call (the peer).

A weight iteration (:func:`robustlv.control.iteration.iterate_weights`) solves
the Riccati equation, closes the rigid design loop and finds its margins at
every demand of the axis. Run: ``python3 tests/benchmarks/bench_control.py``.
"""

import pathlib
import sys
import time

import control

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from robustlv.control.design_model import design_model  # noqa: E402
from robustlv.control.iteration import iterate_weights  # noqa: E402
from robustlv.control.lqr import weight_matrices  # noqa: E402
from robustlv.control.plant import demand_model  # noqa: E402
from robustlv.data import load_case  # noqa: E402


def best_of(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main(repeats=20):
    case = load_case(ROOT / "cases" / "classic_lv")
    for name, axis, weights in (("T80", "pitch", {"alpha": 3.0}), ("T80", "lateral", {"beta": 3.0}),
                                ("T280", "pitch", {"theta": 2.0})):
        dataset = case.slice(name)
        rigid = demand_model(dataset)
        model = design_model(dataset, axis, rigid=rigid)
        q, r = weight_matrices(model, getattr(dataset.control_design, axis))
        lqr = best_of(lambda: control.lqr(model.A, model.B, q, r), repeats)
        iteration = best_of(lambda: iterate_weights(dataset, axis, rigid=rigid, **weights), repeats)
        print(f"{name} {axis:8s} weight iteration {1e3 * iteration:7.2f} ms   control.lqr {1e3 * lqr:6.3f} ms   "
              f"ratio {iteration / lqr:6.1f}")


if __name__ == "__main__":
    main()
