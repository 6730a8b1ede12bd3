"""Robustness of the bundled vehicle against the reference document, section 4.

Sources: the "Robustness at max-Q (T80)" table of the reference figures
(nominal performance, robust stability and robust performance below 1 in
pitch and lateral, with the detailed max-Q parameter set), and the rebuilt
(non-LFT) vehicle for the worst cases, the sampling and region checks and the
one-at-a-time check of every slice. The T80 analysis (ray search, sweeps on 60
points, worst cases, sampling, region check of 6,000 rebuilt samples) takes
about 90 s of CPU and runs once for the module.
"""

import numpy as np
import pytest
from conftest import CLASSIC_CASE, MINI_CASE

from robustlv.analysis import analyse_slice, largest_pole_real, rebuilt_closed_loop
from robustlv.analysis.loop import control_layer_close
from robustlv.analysis.performance import GUST_INPUT, LOAD_OUTPUT, performance_scaling
from robustlv.analysis.robustness import frequency_grid, one_at_a_time_check
from robustlv.control.plant import analysis_vehicle
from robustlv.data import load_case
from robustlv.errors import RobustlvError
from robustlv.report.evaluate import REPORT_POINTS
from robustlv.uncertainty import dataset_at, extract_ifl

OMEGA = np.logspace(-1, np.log10(200), 60)
SLICES = ["T10", "T30", "T60", "T80", "T100", "T120", "T140", "T166", "T180", "T280", "T350", "T420", "T490"]
MAX_Q_PARAMETERS = {
    "mass", "cg_x", "iyy", "izz", "qbar", "cz_alpha", "cm_alpha", "cy_beta", "cn_beta", "thrust",
    "lox_mass", "lh2_mass", "lox_frequency", "lh2_frequency", "lox_damping", "lh2_damping", "lox_x", "lh2_x",
    "bending1_frequency", "bending1_frequency_yaw", "bending1_damping", "bending1_imu_slope",
    "bending1_imu_slope_yaw", "bending1_gimbal_slope", "bending1_gimbal_slope_yaw", "rocking_frequency"}


@pytest.fixture(scope="module")
def max_q():
    return analyse_slice(load_case(CLASSIC_CASE).slice("T80"), omega=OMEGA, samples=8, sensitivity=False)


def test_unstable_nominal_loop_is_refused():
    """Source: robustlv error contract; the mini case's first bending mode is not stabilised by its FCS."""
    with pytest.raises(RobustlvError, match="nominal closed loop"):
        analyse_slice(load_case(MINI_CASE).slice("T10"), omega=OMEGA, samples=0)


def test_max_q_set_is_the_detailed_set():
    """Source: reference document 4.3: the max-Q analysis varies mass, CG, inertias, Q-bar, aerodynamics,
    thrust, slosh mass, frequency, damping and position, bending frequency, damping and slope (at the IMU and the
    gimbal), and rocking."""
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
def test_max_q_worst_cases_on_the_rebuilt_vehicle(max_q, axis):
    """Source: the rebuilt vehicle along the lower bounds' worst cases (scaled to 1 / mu). The LFT is exact in
    each parameter alone but not in their products (mass and slosh mass, CG and thrust), so the rebuilt vehicle
    may lose stability a little further out than the LFT's worst case; the verdict confirms a worst case only
    within 0.5 %. On the orbital classic_lv at max-Q, measured: robust stability crosses at 1.003x (confirmed),
    and its own worst case, searched from there, destabilises it. The robust-performance worst case lies next to
    a stability crossing (a mode at 4.34 rad/s with damping 3.4e-4 on the rebuilt vehicle): the rebuilt
    vehicle's scaled peak gain there is 0.76 against mu_lower 0.91, and it loses stability 1.6 % further out
    along the ray; not confirmed within 0.5 %, and said so. Since the slosh frequencies scale from standard
    gravity the lateral RP worst case lies at 4.19 rad/s, where the rebuilt vehicle's peak gain is 0.30 and it
    loses stability 8.1 % further out (measured): still not confirmed, and said so. The peak gain is checked
    against a dense grid around the mode (independent of ab13dd)."""
    result = max_q.axes[axis]
    rs, rp = result.rs_worst_case, result.rp_worst_case
    dataset = load_case(CLASSIC_CASE).slice("T80")
    assert rs is not None and rs.destabilising_scale is not None
    assert abs(rs.destabilising_scale - 1.0) < 0.05
    assert rs.verified == (abs(rs.destabilising_scale - 1.0) <= 0.005)
    vehicle = {p.name: p.delta for p in rs.vehicle_parameters}
    assert rs.vehicle_size == pytest.approx(max(abs(d) for d in vehicle.values()), rel=1e-12)
    assert rs.vehicle_size <= rs.size * rs.destabilising_scale * (1 + 1e-6)
    assert largest_pole_real(rebuilt_closed_loop(dataset, vehicle)) >= 0.0

    assert rp is not None and rp.rebuilt_pole_real < 0.0
    assert rp.destabilising_scale is not None and 1.0 < rp.destabilising_scale < 1.1
    assert rp.verified == (rp.performance_gain >= result.rp_peak.lower * (1 - 0.005)
                           or rp.destabilising_scale <= 1.005)
    rebuilt = rebuilt_closed_loop(dataset, {p.name: p.delta for p in rp.parameters})
    channel = rebuilt[LOAD_OUTPUT[axis], GUST_INPUT]
    scaling = performance_scaling(dataset)
    omega = np.concatenate([np.logspace(-2, 3, 4000), np.linspace(0.98, 1.02, 40001) * rp.frequency_rad_s])
    dense = np.abs(channel.frequency_response(omega).magnitude).max() * scaling.gust_ft_s * scaling.output_factor
    assert dense <= rp.performance_gain * (1 + 1e-6)
    assert dense == pytest.approx(rp.performance_gain, rel=0.01)


@pytest.mark.parametrize("axis", ["pitch", "lateral"])
def test_max_q_certified_region_holds_on_the_rebuilt_vehicle(max_q, axis):
    """Source: the rebuilt vehicle at 2,000 random vertices and 1,000 interior points of |delta| <= 0.999 / mu_u
    (24 parameters: too many for every vertex)."""
    region = max_q.axes[axis].region_check
    assert region.vertices == 2000 and region.interior == 1000 and not region.all_vertices
    assert region.radius == pytest.approx(0.999 / max_q.axes[axis].rs_peak.upper, rel=1e-12)
    assert region.passed and region.max_pole_real < 0.0, region.describe()


def test_max_q_sampling_inside_certified_region_is_stable(max_q):
    """Source: the rebuilt vehicle closed at random parameters inside |delta| < 1 / mu_upper."""
    assert max_q.sampling.all_stable, max_q.sampling


def test_max_q_set_scaled_past_robust_stability_destabilises_rebuilt_vehicle(max_q):
    """Source: the rebuilt vehicle at the worst case of the set scaled to 1.5 / mu_upper of pitch RS."""
    factor = 1.5 / max_q.axes["pitch"].rs_peak.upper
    scaled = analyse_slice(load_case(CLASSIC_CASE).slice("T80"), omega=OMEGA, samples=0, scale_uncertainty=factor,
                           region=False, sensitivity=False, axes=("pitch",))
    pitch = scaled.axes["pitch"]
    assert pitch.rs_peak.lower > 1.0
    worst = pitch.rs_worst_case
    assert all(abs(p.delta) <= 1.0 for p in worst.parameters)
    # the rebuilt vehicle's own worst case lies inside the scaled box and destabilises it
    assert worst.vehicle_size is not None and worst.vehicle_size < 1.0
    vehicle = {p.name: p.delta for p in worst.vehicle_parameters}
    assert largest_pole_real(rebuilt_closed_loop(load_case(CLASSIC_CASE).slice("T80"), vehicle,
                                                 scale_uncertainty=factor)) >= 0.0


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
    result = analyse_slice(dataset, samples=0, omega=frequency_grid(dataset, points=points), region=False,
                           sensitivity=False)
    for axis in ("pitch", "lateral"):
        robustness = result.axes[axis]
        assert robustness.rs_peak.lower >= 0.355, axis
        assert robustness.rs_peak.upper >= robustness.rs_peak.lower
        assert robustness.rp_peak.lower >= robustness.rs_peak.lower - 1e-9
