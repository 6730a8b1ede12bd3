"""Robustness of the bundled vehicle against the reference document, section 4.

Sources: the "Robustness at max-Q (T80)" table of the reference figures
(nominal performance, robust stability and robust performance below 1 in
pitch and lateral, with the detailed max-Q parameter set), and the rebuilt
(non-LFT) vehicle for the worst cases, the sampling check and the
one-at-a-time check of every slice. The T80 analysis (ray search, sweeps on 60
points, worst cases, sampling) takes about 30 s and runs once for the module.
"""

import numpy as np
import pytest

from robustlv.analysis import analyse_slice
from robustlv.analysis.loop import control_layer_close
from robustlv.analysis.robustness import frequency_grid, one_at_a_time_check
from robustlv.control.plant import analysis_vehicle
from robustlv.data import load_case
from robustlv.errors import RobustlvError
from robustlv.report.evaluate import REPORT_POINTS
from robustlv.uncertainty import dataset_at, extract_ifl

from conftest import CLASSIC_CASE, MINI_CASE

OMEGA = np.logspace(-1, np.log10(200), 60)
SLICES = ["T10", "T30", "T60", "T80", "T100", "T120", "T140", "T166", "T180", "T280", "T350", "T420", "T490"]
MAX_Q_PARAMETERS = {
    "mass", "cg_x", "iyy", "izz", "qbar", "cz_alpha", "cm_alpha", "cy_beta", "cn_beta", "thrust",
    "lox_mass", "lh2_mass", "lox_frequency", "lh2_frequency", "lox_damping", "lh2_damping", "lox_x", "lh2_x",
    "bending1_frequency", "bending1_frequency_yaw", "bending1_damping", "bending1_imu_slope",
    "bending1_imu_slope_yaw", "rocking_frequency"}


@pytest.fixture(scope="module")
def max_q():
    return analyse_slice(load_case(CLASSIC_CASE).slice("T80"), omega=OMEGA, samples=8)


def test_unstable_nominal_loop_is_refused():
    """Source: robustlv error contract; the mini case's first bending mode is not stabilised by its FCS."""
    with pytest.raises(RobustlvError, match="nominal closed loop"):
        analyse_slice(load_case(MINI_CASE).slice("T10"), omega=OMEGA, samples=0)


def test_max_q_set_is_the_detailed_set():
    """Source: reference document 4.3: the max-Q analysis varies mass, CG, inertias, Q-bar, aerodynamics,
    thrust, slosh mass, frequency, damping and position, bending frequency, damping and slope, and rocking."""
    names = {p.name for p in load_case(CLASSIC_CASE).slice("T80").uncertainty_set.parameters}
    assert names == MAX_Q_PARAMETERS


# T350: the LOX mode is phase-unstable as the reference has it (section 5; robustlv.sim's T350 tests rely on it)
# and keeps 0.0175 of the slice's 0.02 (unstable at 0.002), which no single parameter end of its set removes; its
# robust stability, with all parameters together, is what the design waives.
@pytest.mark.parametrize("name", SLICES)
def test_no_parameter_alone_destabilises(name):
    """Source: reference document 4.2, step 2, on the rebuilt (non-LFT) vehicle: each parameter of the slice's
    set alone at either end of its range, closed by the nominal FCS, keeps every pole in the left half-plane
    (as the slice verdict reads it: a non-negative real part is a destabilising end)."""
    dataset = load_case(CLASSIC_CASE).slice(name)
    close = control_layer_close(dataset)
    ifl = extract_ifl(dataset, dataset.uncertainty_set)

    def rebuild(deltas):
        return close(analysis_vehicle(dataset_at(dataset, ifl.parameters, deltas)), (), ())

    check = one_at_a_time_check(ifl, rebuild)
    assert not check.destabilising, {end: check.max_pole_real[end] for end in check.destabilising}


@pytest.mark.parametrize("axis", ["pitch", "lateral"])
def test_max_q_meets_np_rs_rp(max_q, axis):
    """Source: reference figures, robustness at max-Q: NP, RS and RP below 1, pitch and lateral."""
    result = max_q.axes[axis]
    assert result.np_peak.upper < 1.0
    assert result.rs_peak.upper < 1.0
    assert result.rp_peak.upper < 1.0


@pytest.mark.parametrize("axis", ["pitch", "lateral"])
def test_max_q_peak_gap_is_under_five_percent(max_q, axis):
    """Source: the verified lower bounds (perturbations making ``I - M Delta`` singular) against the certified
    upper bounds; at the LOX slosh peak the D,G bound alone is 6 % above, the box branch and bound closes it."""
    result = max_q.axes[axis]
    for peak in (result.rs_peak, result.rp_peak):
        assert peak.lower <= peak.upper
        assert peak.upper - peak.lower < 0.05 * peak.upper, peak


@pytest.mark.parametrize("axis", ["pitch", "lateral"])
def test_max_q_worst_cases_hold_on_the_rebuilt_vehicle(max_q, axis):
    """Source: the rebuilt vehicle at the lower bounds' worst-case parameters (scaled to 1 / mu)."""
    result = max_q.axes[axis]
    for worst in (result.rs_worst_case, result.rp_worst_case):
        assert worst is not None and worst.verified, worst


def test_max_q_sampling_inside_certified_region_is_stable(max_q):
    """Source: the rebuilt vehicle closed at random parameters inside |delta| < 1 / mu_upper."""
    assert max_q.sampling.all_stable, max_q.sampling


def test_max_q_set_scaled_past_robust_stability_destabilises_rebuilt_vehicle(max_q):
    """Source: the rebuilt vehicle at the worst case of the set scaled to 1.5 / mu_upper of pitch RS."""
    factor = 1.5 / max_q.axes["pitch"].rs_peak.upper
    scaled = analyse_slice(load_case(CLASSIC_CASE).slice("T80"), omega=OMEGA, samples=0, scale_uncertainty=factor)
    pitch = scaled.axes["pitch"]
    assert pitch.rs_peak.lower > 1.0
    worst = pitch.rs_worst_case
    assert worst.verified and worst.rebuilt_pole_real > 0.0
    assert all(abs(p.delta) <= 1.0 for p in worst.parameters)


def test_max_q_nominal_performance_matches_control_gust_sensitivity():
    """Source: robustlv.control.gust.gust_sensitivity (python-control singular values of [qalpha; qbeta] / Q
    per gust), an independent implementation: per frequency, the larger axis gain <= sigma_max <= their norm."""
    from robustlv.analysis import control_layer_close, performance_scaling
    from robustlv.analysis.robustness import nominal_performance
    from robustlv.control.gust import gust_sensitivity
    from robustlv.control.plant import analysis_vehicle

    dataset = load_case(CLASSIC_CASE).slice("T80")
    loop = control_layer_close(dataset)(analysis_vehicle(dataset))
    scaling = performance_scaling(dataset)
    gains = [nominal_performance(loop, axis, scaling, OMEGA).upper for axis in ("pitch", "lateral")]
    _, sigma = gust_sensitivity(loop, dataset, OMEGA)
    assert np.all(np.maximum(*gains) <= sigma * (1 + 1e-9))
    assert np.all(sigma <= np.hypot(*gains) * (1 + 1e-9))
    # reference figures: nominal performance at max-Q below 1
    assert sigma.max() < 1.0


@pytest.mark.parametrize("points", [REPORT_POINTS, 100])
def test_interior_real_mu_peak_between_grid_points_is_found_in_both_axes(points):
    """T180: the worst perturbation of robust stability is interior and lies between grid points, near
    3.2 rad/s. For the vehicle with the deep stage-2 LOX tank, the best of all 256 vertex rays gave 0.226
    at 2.27 rad/s and a 60-start local search over the parameters near 3.0 rad/s (run once, outside the
    suite) 0.383; with the short, wide tank both axes find 0.363 at 3.24 rad/s on both grids (the vertex
    and local-search figures were not re-run for it). Both axes must find it (every lower bound is a
    verified perturbation), on the report's grid and on a coarse one (whose zoom starts cold)."""
    dataset = load_case(CLASSIC_CASE).slice("T180")
    result = analyse_slice(dataset, samples=0, omega=frequency_grid(dataset, points=points))
    for axis in ("pitch", "lateral"):
        robustness = result.axes[axis]
        assert robustness.rs_peak.lower >= 0.355, axis
        assert robustness.rs_peak.upper >= robustness.rs_peak.lower
        assert robustness.rp_peak.lower >= robustness.rs_peak.lower - 1e-9
