"""Build time of robustlv.vehicle.build_model over every slice of a case, against two python-control peers.

Peers, measured in the same run on the same slices:

* ``control.ss`` alone: constructing the named StateSpace from the finished
  matrices (the floor any builder returning a named system pays);
* ``control.interconnect``: the same slosh model assembled the way a block
  diagram would, from the external-slosh vehicle and one spring-mass
  subsystem per tank (reference section 5.3), which gives the internal-slosh
  model to rounding.

Usage: ``PYTHONPATH=. python3 tests/benchmarks/bench_vehicle.py [case_dir]`` (default ``cases/classic_lv``).
"""

import pathlib
import sys
import time

import control
import numpy as np

import robustlv
from robustlv.vehicle import build_model

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

from test_vehicle_slosh_external import spring_mass  # noqa: E402  the independent slosh model of the tests


def best_of(fn, repeat=5, number=20):
    """Best mean time per call (s) of ``number`` calls, over ``repeat`` rounds."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        times.append((time.perf_counter() - t0) / number)
    return min(times)


def main(case_dir):
    case = robustlv.load_case(case_dir)
    slices = [case.slice(name) for name in case.slice_names]
    print(f"case {case_dir}: {len(slices)} slices")
    print(f"{'slice':>6} {'states':>6} {'build ms':>9} {'build+twd ms':>12} {'ss() ms':>8} {'interconnect ms':>16}")
    total = {"build": 0.0, "twd": 0.0, "ss": 0.0, "ic": 0.0}
    for d in slices:
        model = build_model(d)
        t_build = best_of(lambda: build_model(d))
        t_twd = best_of(lambda: build_model(d, twd=True))
        a, b, c, dd = model.A, model.B, model.C, model.D
        names = dict(states=model.state_labels, inputs=model.input_labels, outputs=model.output_labels)
        t_ss = best_of(lambda: control.ss(a, b, c, dd, **names))

        def assembled():
            external = build_model(d, external_slosh=True)
            return control.interconnect([external] + [spring_mass(t, d.flight) for t in d.slosh],
                                        inplist=model.input_labels, outlist=model.output_labels,
                                        inputs=model.input_labels, outputs=model.output_labels)

        t_ic = best_of(assembled, repeat=3, number=3) if d.slosh else float("nan")
        for key, t in (("build", t_build), ("twd", t_twd), ("ss", t_ss), ("ic", t_ic)):
            total[key] += 0.0 if np.isnan(t) else t
        print(f"{d.name:>6} {model.nstates:>6} {1e3 * t_build:9.2f} {1e3 * t_twd:12.2f} {1e3 * t_ss:8.2f} "
              f"{1e3 * t_ic:16.2f}")
    print(f"all slices: build {1e3 * total['build']:.1f} ms (target well under 1000 ms), "
          f"with twd {1e3 * total['twd']:.1f} ms")
    print(f"ratio build / control.ss construction alone: {total['build'] / total['ss']:.2f}")
    if total["ic"] > 0:
        print(f"ratio control.interconnect assembly / build: {total['ic'] / total['build']:.1f}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ROOT / "cases" / "classic_lv")
