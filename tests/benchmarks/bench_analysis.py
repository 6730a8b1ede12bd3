"""Time of the full robustness analysis of the bundled vehicle, against slycot's ab13md on the same matrices.

Measures, in one run on this machine:

* ``analyse_slice`` of T80 (IFL extraction with its model builds, loop
  closure, NP / RS / RP sweeps of both axes on 400 frequencies plus 0,
  worst cases rebuilt and verified, sampling check), and of all 13 slices;
* the peer: slycot ``ab13md`` (SLICOT's mixed-mu upper bound, no lower bound,
  no peak search, no certificate) on the same RS and RP frequency responses
  of T80, one call per frequency, warm-started along the grid (on every
  STRIDE-th frequency, its time scaled to the grid: seconds per matrix). ab13md takes real blocks of
  size 1 only, so each wire is its own real scalar there (the reference
  tool's convention, a looser bound than robustlv's repeated blocks).

Run: ``python tests/benchmarks/bench_analysis.py`` (add ``--all`` for every slice, on all cores as the report
runs them: wall time per slice, and each slice's CPU time).
"""

import concurrent.futures
import os
import sys
import time

# One BLAS thread for both contenders: on the shared 2-core machine a threaded eigh of a stack of small
# matrices oversubscribes the cores (measured 5x slower than one thread under load).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import slycot  # noqa: E402

from robustlv.analysis import analyse_slice, control_layer_close, performance_scaling
from robustlv.analysis.performance import GUST_INPUT, LOAD_OUTPUT
from robustlv.analysis.robustness import frequency_grid, with_zero
from robustlv.control.plant import analysis_vehicle
from robustlv.data import load_case
from robustlv.errors import RobustlvError
from robustlv.mu import frequency_response
from robustlv.report.run import longest_first
from robustlv.uncertainty import AXES, extract_ifl, scaled_channels, subsystem

CASE = "cases/classic_lv"
STRIDE = 100
"""ab13md takes seconds per matrix at the max-Q size, so it runs on every STRIDE-th frequency, its time scaled."""


def ab13md_sweep(response, sizes, kinds):
    """Upper bounds by slycot.ab13md at every frequency of a response stack (k, n, n), warm-started."""
    nblock = np.asarray(sizes, dtype=np.int64)
    itype = np.asarray(kinds, dtype=np.int64)
    bounds, x = [], None
    for m in response:
        bound, _, _, x = slycot.ab13md(np.asarray(m, complex, order="F"), nblock, itype, x)
        bounds.append(bound)
    return np.array(bounds)


def peer_time(dataset, omega=None):
    """Seconds for ab13md over the RS and RP responses of both axes on ``omega`` (default: the analysis grid),
    responses computed outside the timing."""
    ifl = extract_ifl(dataset, build=analysis_vehicle)
    wp = [w for p in ifl.parameters for w in p.wire_inputs]
    zp = [z for p in ifl.parameters for z in p.wire_outputs]
    loop = control_layer_close(dataset)(ifl.plant, wp, zp)
    scaling = performance_scaling(dataset)
    omega = with_zero(frequency_grid(dataset) if omega is None else omega)
    problems = []
    for axis in AXES:
        blocks = ifl.delta_blocks(axis)
        bwp = [w for b in blocks for w in b.wire_inputs]
        bzp = [z for b in blocks for z in b.wire_outputs]
        out = LOAD_OUTPUT[axis]
        system = scaled_channels(subsystem(loop, bwp + [GUST_INPUT], bzp + [out]), {GUST_INPUT: scaling.gust_ft_s},
                                 {out: scaling.output_factor})
        g = frequency_response(system, omega)
        wires = len(bwp)
        problems.append((g[:, :-1, :-1], [1] * wires, [1] * wires))
        problems.append((g, [1] * (wires + 1), [1] * wires + [2]))
    start = time.perf_counter()
    peaks = [ab13md_sweep(*p).max() for p in problems]
    return time.perf_counter() - start, peaks


def main():
    case = load_case(CASE)
    t80 = case.slice("T80")
    start = time.perf_counter()
    result = analyse_slice(t80)
    ours = time.perf_counter() - start
    grid = frequency_grid(t80)
    sub, peer_peaks = peer_time(t80, grid[::STRIDE])
    peer = sub * (grid.size + 1) / (grid[::STRIDE].size + 1)
    print(f"T80 analyse_slice (400 + 1 frequencies, both axes, NP/RS/RP, worst cases, sampling): {ours:.2f} s")
    print(f"T80 slycot ab13md upper bounds only, same RS and RP responses:                      {peer:.2f} s "
          f"(measured {sub:.1f} s on every {STRIDE}th frequency)")
    print(f"ratio robustlv / ab13md: {ours / peer:.4f}")
    for axis, a in result.axes.items():
        print(f"  {axis}: RS upper {a.rs_peak.upper:.4f} (ab13md sub-grid max {peer_peaks[2 * AXES.index(axis)]:.4f}), "
              f"RP upper {a.rp_peak.upper:.4f} (ab13md {peer_peaks[2 * AXES.index(axis) + 1]:.4f})")
    if "--all" in sys.argv:
        all_slices(case)


def _timed_slice(name):
    """CPU seconds of ``analyse_slice`` of one slice of the bundled case (in a worker process)."""
    start = time.process_time()
    try:
        analyse_slice(load_case(CASE).slice(name))
    except RobustlvError as exc:  # a slice the analysis refuses is reported, not timed
        return f"{name} refused ({exc})"
    return f"{name} {time.process_time() - start:.1f} s"


def all_slices(case):
    """Every slice on the machine's cores (as ``robustlv report`` runs them), longest first."""
    workers = os.cpu_count() or 1
    names = longest_first(case, case.slice_names)
    start = time.perf_counter()
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
        done = list(pool.map(_timed_slice, names))
    wall = time.perf_counter() - start
    print(f"all {len(names)} slices on {workers} processes: {wall:.1f} s wall, {wall / len(names):.2f} s per slice "
          f"(target 5 s); CPU per slice: " + ", ".join(done))


if __name__ == "__main__":
    main()
