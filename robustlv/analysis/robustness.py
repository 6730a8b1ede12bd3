"""Nominal performance, robust stability and robust performance of a slice, per axis.

Reference document sections 4.4-4.6. The closed loop ``M(s)`` from
``[wp; gust]`` to ``[zp; alpha or beta]`` is the flight control system closed
around the IFL-augmented vehicle (:mod:`robustlv.uncertainty`), with the
performance channel scaled (:mod:`robustlv.analysis.performance`). Per axis
(the axis's own and the coupled wires, section 4.5):

* nominal performance: ``sigma_max`` of the scaled gust-to-incidence response
  (``T22``), required below 1;
* robust stability: ``mu`` of the wire channels (``T11``) over one real scalar
  block per parameter, required below 1 (small-gain / main-loop theorem:
  stable for every ``|delta| <= 1``);
* robust performance: ``mu`` of ``M`` with a full complex block added on the
  performance channel, required below 1;
* and, beside the bounds, every parameter alone at each end of its range on
  the rebuilt vehicle (:func:`one_at_a_time_check`).

Sweeps are :func:`robustlv.mu.mu_sweep` (certified upper bounds, verified
lower bounds, peak refined between grid points). The worst cases are
checked on the rebuilt vehicle (:mod:`robustlv.analysis.worst_case`) and
each axis's certified region is sampled on it
(:mod:`robustlv.analysis.region_check`).

Where the curves peak, for a launch vehicle like the bundled one at max-Q:
at the slosh frequencies (3-5 rad/s, where the slosh masses and damping
move lightly damped poles near the rigid-body loop), near the crossover of
the attitude loop (about 10 rad/s, where the phase margin is set by the
actuator and filter lags, so gain and moment-arm uncertainties count most),
and in spikes at the lightly damped engine rocking (about 50 rad/s) and
bending modes, where a small change of frequency moves a sharp resonance.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Literal

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.analysis.loop import control_layer_close, largest_pole_real
from robustlv.analysis.margins import axis_margins
from robustlv.analysis.performance import GUST_INPUT, LOAD_OUTPUT, PerformanceScaling, performance_scaling
from robustlv.analysis.rebuilt import Rebuilder
from robustlv.analysis.records import AxisRobustness, Curve, OneAtATimeCheck, Peak, SamplingCheck, SliceRobustness
from robustlv.analysis.region_check import with_region_checks
from robustlv.analysis.sensitivity import peak_sensitivity
from robustlv.analysis.worst_case import performance_gain, worst_case
from robustlv.analysis.worst_disk import axis_worst_cases
from robustlv.control.plant import analysis_vehicle
from robustlv.control.slice_analysis import SliceLoops, slice_loops
from robustlv.data.case import Case
from robustlv.data.slice import SliceDataset
from robustlv.errors import RobustlvError
from robustlv.mu import (
    BlockStructure,
    ComplexFull,
    MuOptions,
    MuSweep,
    RealScalar,
    mu_sweep,
    nested_sweeps,
    padded_delta,
    ray_seeded_sweep,
    unstable_poles,
)
from robustlv.uncertainty import AXES, REPEATED, IflModel, extract_ifl, scaled_channels, subsystem

GRID_POINTS = 400
GRID_LOW_RAD_S = 0.1
GRID_HIGH_RAD_S = 200.0
"""Default grid: 400 log-spaced points from 0.1 to 200 rad/s (slosh 3-5, crossover ~10, rocking ~50 rad/s),
extended to twice the highest flex-mode frequency of the slice; every grid also gets 0 rad/s."""

ANALYSIS_MU_OPTIONS = MuOptions(sdp="never", peak_rtol=1e-3, effort="fast")
"""Accuracy and effort of the analysis sweeps (the ``"fast"`` effort of :data:`robustlv.mu.EFFORTS`): fast D,G upper
bounds (each still certified by its LMI eigenvalue check; 8 warm iterations away from the peak, where only a certified
bound below it is needed), refined by branch and bound over frequency where they could hold the peak, then by branch and
bound over the parameter box down to 2 % above the best lower bound (the default ``box_rtol``; at max-Q robust stability
0.86 against 0.843, where the D,G bound alone gave 0.91); the lower bound from the ray search of the state-space model
(:func:`robustlv.mu.ray_seeded_sweep`), then, around the grid's largest upper bound, lower bound and balanced sigma_max,
the sweep's local search over (parameters, frequency) and its zoom between grid points (peak frequency to 0.1 %). The
ray search alone misses real-mu peaks whose worst perturbation is interior (not a vertex): on the bundled T180 it gave
robust stability 0.226 where the sweep's search finds 0.383 at 3.0 rad/s, between grid points, and the grid's upper
bounds (0.37) were below it."""

SAMPLE_RADIUS_MAX = 2.0
"""Largest ``|delta|`` the sampling check draws (twice the stated variation) when mu is far below 1."""


def frequency_grid(dataset: SliceDataset, points: int = GRID_POINTS) -> np.ndarray:
    """The default analysis grid of ``dataset`` (rad/s, log-spaced; see ``GRID_*``)."""
    flex = [m.frequency_rad_s for m in dataset.used_flex_modes]
    high = max([GRID_HIGH_RAD_S] + [2.0 * f for f in flex])
    return np.logspace(np.log10(GRID_LOW_RAD_S), np.log10(high), points)


def with_zero(omega):
    """``omega`` with 0 rad/s in front: a real parameter can destabilise through a pole crossing the origin,
    which no positive frequency sees."""
    omega = np.asarray(omega, float)
    return omega if omega.size and omega[0] == 0.0 else np.concatenate([[0.0], omega])


def _curve(sweep):
    return Curve(omega=sweep.omega, upper=sweep.upper, lower=sweep.lower)


def _peak(sweep):
    return Peak(upper=float(sweep.peak_upper), lower=float(sweep.peak_lower),
                frequency_rad_s=float(sweep.peak_upper_omega), certified=sweep.certified,
                intervals=len(sweep.intervals))


def _zero_curve(omega):
    zero = np.zeros_like(omega)
    return Curve(omega=omega, upper=zero, lower=zero)


def performance_system(loop, axis, scaling, wire_inputs=(), wire_outputs=()):
    """``[wires; gust] -> [wires; qalpha or qbeta]`` of ``loop`` with the performance channel scaled."""
    output = LOAD_OUTPUT[axis]
    return scaled_channels(subsystem(loop, list(wire_inputs) + [GUST_INPUT], list(wire_outputs) + [output]),
                           {GUST_INPUT: scaling.gust_ft_s}, {output: scaling.output_factor})


def nominal_performance(loop: control.StateSpace, axis: str, scaling: PerformanceScaling, omega: ArrayLike, *,
                        options: MuOptions = ANALYSIS_MU_OPTIONS) -> MuSweep:
    """Sweep of ``|T22(j w)|``, the scaled gust-to-incidence gain of ``axis`` (a 1x1 complex mu: the gain itself)."""
    system = performance_system(loop, axis, scaling)
    return mu_sweep(system, [ComplexFull(1, 1)], omega, options=options)


def analyse_axis(axis: str, loop: control.StateSpace, ifl: IflModel, scaling: PerformanceScaling, omega: np.ndarray,
                 rebuild: Callable[[Mapping[str, float]], control.StateSpace], *,
                 options: MuOptions = ANALYSIS_MU_OPTIONS, sensitivity: bool = True) -> AxisRobustness:
    """NP, RS and RP of one axis of a closed loop with every wire.

    Parameters
    ----------
    axis : {"pitch", "lateral"}
    loop : control.StateSpace
        Closed loop, inputs ``gust`` and every ``wp_*``, outputs ``qalpha``, ``qbeta``
        and every ``zp_*`` (unscaled).
    ifl : IflModel
    scaling : PerformanceScaling
    omega : ndarray
    rebuild : callable
        ``rebuild(deltas)``: closed loop of the rebuilt vehicle at the parameter deltas.
    options : MuOptions
    sensitivity : bool
        Rank the parameters by their effect on the RS and RP peaks (:mod:`robustlv.analysis.sensitivity`);
        without it ``rs_sensitivity`` and ``rp_sensitivity`` are None.

    Returns
    -------
    AxisRobustness
    """
    output = LOAD_OUTPUT[axis]
    blocks = ifl.delta_blocks(axis)
    wp = [w for b in blocks for w in b.wire_inputs]
    zp = [z for b in blocks for z in b.wire_outputs]
    system = performance_system(loop, axis, scaling, wp, zp)
    np_sweep = nominal_performance(loop, axis, scaling, omega, options=options)
    if not blocks:
        return AxisRobustness(axis=axis, parameters=(), block_sizes=(), nominal_performance=_curve(np_sweep),
                              robust_stability=_zero_curve(omega), robust_performance=_curve(np_sweep),
                              np_peak=_peak(np_sweep),
                              rs_peak=Peak(upper=0.0, lower=0.0, frequency_rad_s=0.0, certified="axis"),
                              rp_peak=_peak(np_sweep), rs_worst_case=None, rp_worst_case=None)
    structure = [RealScalar(b.size) for b in blocks]
    rs_system = subsystem(system, wp, zp)
    rp_structure = structure + [ComplexFull(1, 1)]
    rs_sweep, rs_ray = ray_seeded_sweep(rs_system, structure, omega, options)
    # The RS worst case, with no performance perturbation, starts the RP search near the stability crossing;
    # the RS ray search is its robust-stability part.
    rs_start = padded_delta(rs_sweep.peak_delta, BlockStructure.from_blocks(rp_structure).delta_shape)
    rp_sweep, _ = ray_seeded_sweep(system, rp_structure, omega, options, starts=[rs_start], stability=rs_ray)
    rs_sweep, rp_sweep = nested_sweeps(rs_sweep, rp_sweep, rs_system, system, structure, rp_structure, options)

    def gain(rebuilt):
        return performance_gain(rebuilt, output, scaling)

    rs_sensitivity = rp_sensitivity = None
    if sensitivity:
        rs_sensitivity = peak_sensitivity(rs_system, blocks, rs_sweep.peak_omega, performance=False,
                                          options=options)
        rp_sensitivity = peak_sensitivity(system, blocks, rp_sweep.peak_omega, performance=True, options=options)
    return AxisRobustness(
        axis=axis, parameters=tuple(dict.fromkeys(b.parameter for b in blocks)),
        block_sizes=tuple(b.size for b in blocks), nominal_performance=_curve(np_sweep),
        robust_stability=_curve(rs_sweep), robust_performance=_curve(rp_sweep), np_peak=_peak(np_sweep),
        rs_peak=_peak(rs_sweep), rp_peak=_peak(rp_sweep),
        rs_worst_case=worst_case("stability", rs_sweep, ifl, blocks, loop, rebuild),
        rp_worst_case=worst_case("performance", rp_sweep, ifl, blocks, loop, rebuild, gain),
        rs_sensitivity=rs_sensitivity, rp_sensitivity=rp_sensitivity)


def sampling_check(ifl: IflModel, axes: Mapping[str, AxisRobustness],
                   rebuild: Callable[[Mapping[str, float]], control.StateSpace], *, samples: int = 16,
                   seed: int = 0) -> SamplingCheck:
    """Rebuild and close the loop at random parameter combinations inside the certified region.

    Each parameter is drawn uniformly in ``[-r, r]`` (every other sample at a
    random corner ``+-r``), ``r = 0.99 / mu_upper`` of robust stability over the
    axes that hold the parameter, capped at ``SAMPLE_RADIUS_MAX`` and inside the
    domain of an asymmetric map.
    """
    radius = {}
    for parameter in ifl.parameters:
        peaks = [a.rs_peak.upper for a in axes.values() if parameter.name in a.parameters]
        if not peaks:
            continue
        r = SAMPLE_RADIUS_MAX if max(peaks) == 0 else min(0.99 / max(peaks), SAMPLE_RADIUS_MAX)
        if parameter.skew:
            r = min(r, 0.99 / abs(parameter.skew))
        radius[parameter.name] = r
    rng = np.random.default_rng(seed)
    worst = -np.inf
    for k in range(samples):
        draw = rng.choice([-1.0, 1.0], len(radius)) if k % 2 else rng.uniform(-1.0, 1.0, len(radius))
        deltas = {name: float(d * r) for (name, r), d in zip(radius.items(), draw)}
        worst = max(worst, largest_pole_real(rebuild(deltas)))
    return SamplingCheck(samples=samples, radius=radius, max_pole_real=float(worst))


def one_at_a_time_check(ifl: IflModel,
                        rebuild: Callable[[Mapping[str, float]], control.StateSpace]) -> OneAtATimeCheck:
    """The rebuilt closed loop with each parameter alone at delta = -1 and +1 (reference section 4.2, step 2).

    A cheap vertex test beside the mu lower bound: a real-parameter lower
    bound can miss a destabilising end that one rebuild finds.
    """
    return OneAtATimeCheck(max_pole_real={(p.name, delta): largest_pole_real(rebuild({p.name: delta}))
                                          for p in ifl.parameters for delta in (-1.0, 1.0)})


def analyse_slice(dataset: SliceDataset, *, omega: ArrayLike | None = None, scale_uncertainty: float = 1.0,
                  scaling: PerformanceScaling | None = None, convention: Literal["repeated", "independent"] = REPEATED,
                  build: Callable[..., control.StateSpace] | None = None,
                  close: Callable[..., control.StateSpace] | None = None, loops: SliceLoops | None = None,
                  samples: int = 16, seed: int = 0, region: bool = True, margins: bool = False,
                  sensitivity: bool = True, worst_disk: bool = True, options: MuOptions = ANALYSIS_MU_OPTIONS,
                  axes: Sequence[str] = AXES, **build_options: object) -> SliceRobustness:
    """Robustness of one time slice: NP, RS, RP per axis, worst cases and a sampling check.

    Parameters
    ----------
    dataset : SliceDataset
        With its uncertainty set and control design loaded.
    omega : array_like, optional
        Frequency grid (rad/s); default :func:`frequency_grid`. 0 is added in front when absent.
    scale_uncertainty : float
        Factor on every variation of the uncertainty set.
    scaling : PerformanceScaling, optional
        Performance-channel scaling; default :func:`robustlv.analysis.performance.performance_scaling`
        (the FCS settings' gust speed and dispersion, 25 ft/s and 0.068 rad at max-Q).
    convention : {"repeated", "independent"}
        Delta blocks per parameter (see :class:`robustlv.uncertainty.IflModel`).
    build : callable, optional
        Vehicle model builder; default :func:`robustlv.control.plant.analysis_vehicle` (slosh, flex and
        the tail-wags-dog load torques on the actuators).
    close : callable, optional
        ``close(plant, extra_inputs, extra_outputs)``; default the nominal
        FCS of the slice (:func:`robustlv.analysis.loop.control_layer_close`) on ``loops``.
    loops : SliceLoops, optional
        The slice's control layer (:func:`robustlv.control.slice_analysis.slice_loops`), built once here
        when not given and reused by every closing and by the margins.
    samples, seed : int
        Sampling check size and seed (0 samples: no check); ``seed`` also seeds the region check.
    region : bool
        Sample each axis's certified region on the rebuilt vehicle
        (:func:`robustlv.analysis.region_check.region_check`, the axis's ``region_check``).
    margins : bool
        Add the classical and disk margins of each axis's full loops
        (:func:`robustlv.analysis.margins.axis_margins`, on the design file's requirements) and each loop's
        worst-case disk margin over the uncertainty set (:func:`robustlv.analysis.worst_disk.axis_worst_cases`,
        on ``omega``, the vehicle rebuilt by ``build``).
    sensitivity : bool
        Rank the parameters driving each RS and RP peak (:func:`analyse_axis`); a gate that does not show the
        ranking can leave it out (about a tenth of a slice's time at max-Q, a quarter on stage 2).
    worst_disk : bool
        With ``margins``, find each loop's worst-case disk margin (``AxisMargins.worst_cases``; empty without
        it), which no gate reads (about 7 s of CPU a slice at max-Q).
    options : MuOptions
        Effort of the sweeps; default ``ANALYSIS_MU_OPTIONS``.
    axes : sequence of {"pitch", "lateral"}
        The axes analysed (default both; ``SliceRobustness.axes`` holds these). Each axis's sweeps, worst cases,
        region check and margins depend on that axis alone, so an axis analysed alone gives the figures it has in
        the analysis of both; the sampling check draws the parameters of the axes analysed.
    **build_options
        Passed to ``build`` (``slosh``, ``flex``, ``twd``, ``n_modes``).

    Returns
    -------
    SliceRobustness

    Raises
    ------
    RobustlvError
        If the slice has no uncertainty set or its nominal closed loop is unstable (:func:`robustlv.mu.unstable_poles`,
        the test the mu sweeps apply).
    """
    unknown = [axis for axis in axes if axis not in AXES]
    if unknown or not axes:
        raise RobustlvError(f"slice {dataset.name}: found axes {list(axes)}; expected one or more of "
                            f"{', '.join(AXES)}.")
    build = analysis_vehicle if build is None else build
    if loops is None and (close is None or margins):
        loops = slice_loops(dataset)
    close = control_layer_close(dataset, loops=loops) if close is None else close
    scaling = performance_scaling(dataset) if scaling is None else scaling
    if dataset.uncertainty_set is None:
        raise RobustlvError(f"slice {dataset.name}: found no uncertainty set; expected the dataset's "
                            "'uncertainty' key to name one (see cases/<vehicle>/uncertainty/).")
    uncertainty_set = dataset.uncertainty_set.scaled(scale_uncertainty)
    ifl = extract_ifl(dataset, uncertainty_set, build=build, convention=convention, **build_options)
    wp = [w for p in ifl.parameters for w in p.wire_inputs]
    zp = [z for p in ifl.parameters for z in p.wire_outputs]
    loop = close(ifl.plant, wp, zp)
    nominal_pole = largest_pole_real(loop)
    if unstable_poles(loop).size:
        raise RobustlvError(f"slice {dataset.name}: found a nominal closed loop with a pole of real part "
                            f"{nominal_pole:.4g}; expected a stable nominal loop (robustness is analysed about "
                            "a stabilising design).")
    omega = with_zero(frequency_grid(dataset) if omega is None else omega)

    rebuild = Rebuilder(dataset, ifl.parameters, build=build, close=close, **build_options)
    axes = {axis: analyse_axis(axis, loop, ifl, scaling, omega, rebuild, options=options, sensitivity=sensitivity)
            for axis in axes}
    if region:
        axes = with_region_checks(dataset, ifl, axes, rebuild, seed=seed)
    if margins:
        skew = dataset.control_design.requirements.disk_skew

        def worst_cases(axis, result):
            if not worst_disk:
                return ()
            return axis_worst_cases(dataset, axis, ifl, loops, omega, result, skew=skew, build=build,
                                    **build_options)

        axes = {axis: dataclasses.replace(result, margins=dataclasses.replace(
                    axis_margins(dataset, axis, loops=loops), worst_cases=worst_cases(axis, result)))
                for axis, result in axes.items()}
    sampling = sampling_check(ifl, axes, rebuild, samples=samples, seed=seed) if samples else None
    alone = one_at_a_time_check(ifl, rebuild)
    return SliceRobustness(slice_name=dataset.name, scale_uncertainty=float(scale_uncertainty),
                           gust_ft_s=scaling.gust_ft_s, incidence_max_rad=scaling.incidence_max_rad,
                           closed_loop_poles_real=nominal_pole, parameters=ifl.parameters, axes=axes,
                           sampling=sampling, one_at_a_time=alone)


def analyse_case(case: Case, slices: Sequence[str] | None = None, *,
                 scalings: Mapping[str, PerformanceScaling] | None = None,
                 **options: object) -> dict[str, SliceRobustness]:
    """:func:`analyse_slice` of every slice of ``case`` (or of ``slices``), in flight order.

    ``scalings`` maps slice names to a :class:`PerformanceScaling` (default for
    the others); every other keyword goes to :func:`analyse_slice`.
    Returns a dict of slice name to :class:`SliceRobustness`.
    """
    names = case.slice_names if slices is None else list(slices)
    scalings = scalings or {}
    unknown = sorted(set(scalings) - set(case.slice_names))
    if unknown:
        raise RobustlvError(f"analyse_case: found performance scalings for {unknown}; expected slice names of "
                            f"case {case.name} ({', '.join(case.slice_names)}).")
    return {name: analyse_slice(case.slice(name), scaling=scalings.get(name), **options) for name in names}
