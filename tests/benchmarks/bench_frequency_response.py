"""Speed of robustlv.mu.frequency_response against python-control's, same run.

Run: python tests/benchmarks/bench_frequency_response.py   (prints ratios; asserts nothing)
"""

import os

# Small dense problems: a multi-threaded BLAS only adds synchronisation (30x slower
# SLSQP steps measured on a loaded 2-core machine); every peer runs under the same setting.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")


import time

import control
import numpy as np

from robustlv.mu import frequency_response


def _best_of(func, repeat=7):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    rng = np.random.default_rng(0)
    for states, size, count in ((60, 20, 1000), (30, 16, 400), (120, 8, 2000)):
        system = control.rss(states, size, size, strictly_proper=False)
        system = control.ss(system.A, system.B, system.C, rng.standard_normal((size, size)))
        omega = np.logspace(-2, 3, count)
        ours = _best_of(lambda: frequency_response(system, omega))
        theirs = _best_of(lambda: system.frequency_response(omega, squeeze=False))
        reference = np.moveaxis(system.frequency_response(omega, squeeze=False).complex, -1, 0)
        error = np.max(np.abs(frequency_response(system, omega) - reference).max(axis=(1, 2))
                       / np.abs(reference).max(axis=(1, 2)))
        print(f"{states:4d} states, {size}x{size}, {count:5d} frequencies: robustlv {1e3 * ours:8.2f} ms, "
              f"python-control {1e3 * theirs:8.2f} ms, speed-up x{theirs / ours:6.1f} "
              f"(target >= 5 on 60 states 20x20 1000 frequencies), max relative difference {error:.1e}")


if __name__ == "__main__":
    main()
