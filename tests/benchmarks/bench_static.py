"""Speed of the static trim along the bundled stage-1 trajectory, against cvxpy solving the same problems (the peer).

Each trajectory time is a bounded least-squares problem (:mod:`robustlv.static.trim`)
solved by SciPy's ``lsq_linear`` (BVLS); the peer solves the identical objective and
bounds with cvxpy + Clarabel, on the same effector partials. Printed: the ratio
of the times, the largest difference of the two commands as a fraction of each
command's half range (where the balance is not unique the objective is flat to
``lam^2`` and the solvers may split the redundant effectors slightly differently)
and the largest trim residual of each (scaled by the demand's authority).
Run: ``python3 tests/benchmarks/bench_static.py``.
"""

import pathlib
import sys
import time

import cvxpy as cp
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from robustlv.data import load_case  # noqa: E402
from robustlv.static import slice_at, stage_data, static_effectors, trim_slice  # noqa: E402
from robustlv.static.trim import REGULARISATION, disturbance_accelerations  # noqa: E402


def problem(dataset, torque):
    effectors = static_effectors(dataset)
    b, s = effectors.partials, effectors.half_range
    return effectors, b, s, disturbance_accelerations(dataset, torque), 1.0 / (np.abs(b) @ s)


def cvxpy_trim(dataset, torque):
    effectors, b, s, d, w = problem(dataset, torque)
    u = cp.Variable(len(s))
    objective = cp.sum_squares(cp.multiply(w, b @ u + d)) + REGULARISATION ** 2 * cp.sum_squares(cp.multiply(1 / s, u))
    cp.Problem(cp.Minimize(objective), [u >= effectors.lower, u <= effectors.upper]).solve(solver=cp.CLARABEL)
    return u.value


def scaled_residual(dataset, torque, command):
    _, b, _, d, w = problem(dataset, torque)
    return float(np.abs(w * (b @ command + d)).max())


def main(stride=5):
    case = load_case(ROOT / "cases" / "classic_lv")
    for stage in (1, 2):
        data = stage_data(case, stage)
        torque = data.trajectory.disturbance_torque_ft_lbf
        vehicles = [slice_at(data, t) for t in data.trajectory.time_s[::stride]]
        start = time.perf_counter()
        ours = [trim_slice(v, torque).command for v in vehicles]
        t_ours = time.perf_counter() - start
        start = time.perf_counter()
        peer = [cvxpy_trim(v, torque) for v in vehicles]
        t_peer = time.perf_counter() - start
        scale = [static_effectors(v).half_range for v in vehicles]
        diff = max((np.abs(a - b) / s).max() for a, b, s in zip(ours, peer, scale))
        res_ours = max(scaled_residual(v, torque, u) for v, u in zip(vehicles, ours))
        res_peer = max(scaled_residual(v, torque, u) for v, u in zip(vehicles, peer))
        print(f"stage {stage}: {len(vehicles)} trim points, robustlv {1e3 * t_ours / len(vehicles):.2f} ms each, "
              f"cvxpy {1e3 * t_peer / len(vehicles):.2f} ms each, ratio cvxpy/robustlv {t_peer / t_ours:.1f}; "
              f"max command difference {diff:.1e} of range; max scaled residual robustlv {res_ours:.1e}, "
              f"cvxpy {res_peer:.1e}")


if __name__ == "__main__":
    main()
