"""Cost of the exact LFT and of the region check per slice, against the rest of the slice's analysis.

Measures, in one run on this machine (CPU seconds of this process, one BLAS thread):

* ``extract_ifl`` (exact rational LFT: six fitted and up to four checked levels per parameter) against its peer,
  the first-order extraction robustlv used to make (two builds per parameter and one SVD of the secant);
* ``analyse_slice`` with ``region=False`` (extraction, NP / RS / RP sweeps of both axes on 400 frequencies plus 0,
  worst cases and the vehicle's own worst-case search), and the region checks of both axes run on its result,
  with the cost per rebuilt sample.

Run: ``python tests/benchmarks/bench_region_check.py [T30,T140]``.
"""

import os
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from robustlv.analysis import analyse_slice  # noqa: E402
from robustlv.analysis.rebuilt import Rebuilder  # noqa: E402
from robustlv.analysis.region_check import with_region_checks  # noqa: E402
from robustlv.control.plant import analysis_vehicle  # noqa: E402
from robustlv.data import load_case  # noqa: E402
from robustlv.uncertainty import dataset_at, extract_ifl, parameter_ranges, stacked  # noqa: E402
from robustlv.uncertainty.rational import realise  # noqa: E402

CASE = os.path.join(os.path.dirname(__file__), "..", "..", "cases", "classic_lv")


def cpu(fn):
    start = time.process_time()
    out = fn()
    return out, time.process_time() - start


def first_order_extraction(dataset):
    p0 = stacked(analysis_vehicle(dataset))
    for p in parameter_ranges(dataset, dataset.uncertainty_set):
        ends = [stacked(analysis_vehicle(dataset_at(dataset, [p], {p.name: d}))) - p0 for d in (1.0, -1.0)]
        secant = 0.5 * (ends[0] - ends[1])
        realise([secant, np.zeros_like(secant)], dataset.uncertainty_set.svd_tolerance, 1e-13)


def main(names):
    case = load_case(CASE)
    for name in names:
        dataset = case.slice(name)
        _, exact = cpu(lambda: extract_ifl(dataset, build=analysis_vehicle))
        _, first = cpu(lambda: first_order_extraction(dataset))
        result, analysis = cpu(lambda: analyse_slice(dataset, samples=0, region=False))
        ifl = extract_ifl(dataset, build=analysis_vehicle)
        rebuild = Rebuilder(dataset, ifl.parameters)
        axes, region = cpu(lambda: with_region_checks(dataset, ifl, result.axes, rebuild))
        samples = sum(a.region_check.vertices + a.region_check.interior for a in axes.values() if a.region_check)
        print(f"{name}: {len(ifl.parameters)} parameters, {sum(p.rank for p in ifl.parameters)} wires")
        print(f"  exact LFT extraction {exact:6.2f} s   first-order peer {first:6.2f} s   ratio {exact / first:5.2f}")
        print(f"  analysis without region check {analysis:6.2f} s   region checks {region:6.2f} s "
              f"({samples} samples, {1e3 * region / samples:.2f} ms each)   ratio {region / analysis:5.2f}")
        for axis, a in axes.items():
            print(f"    {axis}: {a.region_check.describe()}")


if __name__ == "__main__":
    main(sys.argv[1].split(",") if len(sys.argv) > 1 else ["T30", "T140"])
