"""Speed of robustlv's 6-DOF flight: the whole classic_lv flight, its cost per integration step against
scipy.integrate.solve_ivp on the same equations, and both simulators on the RocketPy comparison flight.

Measures, in one run on this machine (wall clock and this process's CPU time, since the machine may be shared):

* the whole flight, lift-off to cut-off, every non-linear block: the real-time factor (simulated seconds per
  second);
* the cost per step: 10 s of the stage-1 flight from its max-Q state with the inputs held, by the fixed-step RK4
  of the flight (the compiled kernel, at the flight's step) and by ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8,
  atol 1e-6, same compiled right-hand side, so the ratio is the integrators' and the call overheads'), with
  the largest position difference at the end;
* the unguided single-stage ascent of tests/sim6dof_rocketpy.py flown by robustlv and by RocketPy: real-time
  factors and apogees.

Run: ``PYTHONPATH=. python tests/benchmarks/bench_sim6dof.py`` (needs a case with [launch_site] and [orbit];
the script adds them to a temporary copy of cases/classic_lv if the bundled case has none).
"""

import pathlib
import shutil
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

from robustlv.data import load_case
from robustlv.sim6dof import flight_vehicle, fly, kernel
from robustlv.sim6dof.flight import Held, Phase, _kernel_args, kernel_inputs

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
from sim6dof_rocketpy import robustlv_ascent, rocketpy_ascent  # noqa: E402

SITE = "\n[launch_site]\nlatitude_deg = 28.5\nlongitude_deg = -80.6\nazimuth_deg = 86.8\n\n[orbit]\n" \
       "perigee_nmi = 100.0\napogee_nmi = 100.0\ninclination_deg = 28.5\n"


def case_with_orbit(folder):
    bundled = load_case(ROOT / "cases" / "classic_lv")
    if bundled.launch_site is not None and bundled.orbit is not None:
        return bundled
    target = pathlib.Path(folder) / "classic_lv"
    shutil.copytree(ROOT / "cases" / "classic_lv", target)
    (target / "case.toml").write_text((target / "case.toml").read_text() + SITE)
    return load_case(target)


def timed(function, *args, **kwargs):
    wall, cpu = time.perf_counter(), time.process_time()
    result = function(*args, **kwargs)
    return time.perf_counter() - wall, time.process_time() - cpu, result


def main():
    with tempfile.TemporaryDirectory() as folder:
        case = case_with_orbit(folder)
        vehicle = flight_vehicle(case)
        fly(vehicle, until_s=0.5)  # compile (or load the cached kernel) before timing
        wall, cpu, flight = timed(fly, vehicle)
        simulated = flight.history.time_s[-1]
        print(f"whole flight, {simulated:.1f} s simulated, {round(simulated / vehicle.parameters.step_s)} steps: "
              f"{wall:.2f} s wall ({simulated / wall:.0f}x real time), {cpu:.2f} s CPU ({simulated / cpu:.0f}x)")

        stage = vehicle.stages[0]
        phase = Phase(stage, True, True, None)
        static = kernel_inputs(vehicle, phase)
        held = Held(np.zeros(phase.n_planes), np.zeros(phase.n_planes), np.zeros(0), 0.0,
                    np.full(phase.n_tanks, 0.01), stage.actuators.initial_mode())
        x0 = fly(vehicle, until_s=80.0, record_period_s=80.0).state
        args = _kernel_args(static, phase, held)
        dt, steps = vehicle.parameters.step_s, round(10.0 / vehicle.parameters.step_s)

        def ours():
            x = x0.copy()
            for k in range(steps):
                x, _ = kernel.rk4_step(80.0 + k * dt, x, dt, *args)
            return x

        def theirs():
            return solve_ivp(lambda t, x: kernel.derivative(t, x.copy(), *args)[0], (80.0, 90.0), x0, method="RK45",
                             rtol=1e-8, atol=1e-6)

        wall_ours, _, x_ours = timed(ours)
        wall_peer, _, sol = timed(theirs)
        n_peer = len(sol.t) - 1
        print(f"10 s of stage 1 from 80 s, held inputs: fixed-step RK4 {steps} steps {1e6 * wall_ours / steps:.0f} "
              f"us/step; solve_ivp RK45 {n_peer} steps ({sol.nfev} evaluations) {1e6 * wall_peer / n_peer:.0f} "
              f"us/step; total {wall_peer / wall_ours:.1f}x ours; end positions differ by "
              f"{np.linalg.norm(x_ours[0:3] - sol.y[0:3, -1]):.3f} ft")

        wall, cpu, (apogee, apogee_time, rt_ours) = timed(robustlv_ascent, case)
        wall_r, _, (apogee_r, apogee_time_r, rt_rocketpy) = timed(rocketpy_ascent, case)
        print(f"unguided ascent: robustlv apogee {apogee:.0f} ft at {apogee_time:.2f} s, {rt_ours:.0f}x real time "
              f"({apogee_time / cpu:.0f}x in CPU time); RocketPy {apogee_r:.0f} ft at {apogee_time_r:.2f} s, "
              f"{rt_rocketpy:.0f}x real time")


if __name__ == "__main__":
    main()
