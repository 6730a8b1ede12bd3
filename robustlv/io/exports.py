"""What ``robustlv export`` writes: a slice's vehicle model, a broken loop, the uncertain closed loop, a mu result.

Each function returns the top-level variables of one file (see
:mod:`robustlv.io.matlab` for how they land in a ``.mat`` or JSON file).

``lft`` is the interconnection the mu analysis of an axis works on,
``M(s)`` from ``[wp_*; gust]`` to ``[zp_*; qalpha or qbeta]`` (the gust scaled
by the design gust speed, the output by the allowed incidence), closed by
``wp = Delta zp``: the perturbed loop is the upper LFT ``Fu(M, Delta)``,
``Delta = diag(delta_1 I_k1, ..., delta_r I_kr, Delta_perf)``. Its
``BlockStructure`` is MATLAB's ``mussv`` form, one row per block in the order of
the wires: ``[-k 0]`` a k-times repeated real scalar (a parameter), ``[1 1]`` the
1 x 1 complex performance block; ``mussv(freqresp(sys, w), BlockStructure)``
gives robust performance, the rows without the last robust stability (on the
wire channels). ``Parameters`` gives each block's parameter: name, the dataset
field, unit, nominal values, the range ``Low .. High`` that ``delta = -1 .. 1``
spans and the skew ``b`` of the map ``value = nominal + a delta / (1 - b delta)``.
"""

from robustlv.analysis import analyse_slice, control_layer_close, performance_scaling
from robustlv.analysis.performance import LOAD_OUTPUT
from robustlv.analysis.robustness import performance_system
from robustlv.control import slice_loops
from robustlv.control.plant import analysis_vehicle
from robustlv.errors import RobustlvError
from robustlv.io.matlab import state_space_variables
from robustlv.uncertainty import AXES, extract_ifl

WHATS = ("model", "loop", "lft", "mu")
LOOP_AXES = ("pitch", "roll", "yaw")
"""Where a loop can be broken: the flight control system's acceleration demands."""


def _broken_loop(dataset, demand):
    """The slice's loop broken at ``demand`` (the other loops closed; slosh, flex and actuators in)."""
    return slice_loops(dataset).broken_loop(demand)


def model_variables(dataset):
    """The slice's vehicle model (slosh, flex, tail-wags-dog torques on the actuators) as a state space."""
    return {"Slice": dataset.name, **state_space_variables(analysis_vehicle(dataset))}


def loop_variables(dataset, axis):
    """The loop broken at the demand ``axis`` (pitch, roll or yaw): L(s) in the negative-feedback convention."""
    if axis not in LOOP_AXES:
        raise RobustlvError(f"export loop --axis {axis}: expected one of {', '.join(LOOP_AXES)} (the demand "
                            "where the loop is broken)")
    return {"Slice": dataset.name, "Axis": axis, **state_space_variables(_broken_loop(dataset, axis))}


def _parameter(parameter):
    nominal = [value for _, value in parameter.nominal]
    return {"Name": parameter.name, "Field": parameter.field, "Unit": parameter.unit,
            "Nominal": nominal, "Low": [v - down for v, down in zip(nominal, parameter.minus)],
            "High": [v + up for v, up in zip(nominal, parameter.plus)], "Skew": float(parameter.skew)}


def lft_variables(dataset, axis):
    """The uncertain closed loop of an analysis axis (pitch or lateral) with its mussv block structure.

    Raises
    ------
    RobustlvError
        On an axis other than pitch or lateral, or a slice without an uncertainty set.
    """
    if axis not in AXES:
        raise RobustlvError(f"export lft --axis {axis}: expected one of {', '.join(AXES)} (an analysis axis)")
    if dataset.uncertainty_set is None:
        raise RobustlvError(f"slice {dataset.name}: found no uncertainty set; expected the dataset's "
                            "'uncertainty' key to name one (an LFT needs uncertain parameters)")
    ifl = extract_ifl(dataset, dataset.uncertainty_set, build=analysis_vehicle)
    wp = [w for p in ifl.parameters for w in p.wire_inputs]
    zp = [z for p in ifl.parameters for z in p.wire_outputs]
    loop = control_layer_close(dataset)(ifl.plant, wp, zp)
    blocks = ifl.delta_blocks(axis)
    scaling = performance_scaling(dataset)
    system = performance_system(loop, axis, scaling, [w for b in blocks for w in b.wire_inputs],
                                [z for b in blocks for z in b.wire_outputs])
    structure = [[-float(b.size), 0.0] for b in blocks] + [[1.0, 1.0]]
    return {"Slice": dataset.name, "Axis": axis, **state_space_variables(system),
            "BlockStructure": structure, "BlockNames": [b.parameter for b in blocks] + ["performance"],
            "Parameters": [_parameter(ifl.parameter(b.parameter)) for b in blocks],
            "GustFtS": scaling.gust_ft_s, "IncidenceMaxRad": scaling.incidence_max_rad,
            "PerformanceOutput": LOAD_OUTPUT[axis],
            "Convention": "Fu(M, Delta): wp = Delta zp, |delta| <= 1 spans each parameter's range; the gust "
                          "input is scaled by GustFtS, the output divided by the allowed incidence"}


def _curve(curve, peak):
    return {"Omega": curve.omega, "Upper": curve.upper, "Lower": curve.lower, "PeakUpper": peak.upper,
            "PeakLower": peak.lower, "PeakFrequency": peak.frequency_rad_s}


def _worst_case(case):
    if case is None:
        return None
    return {"Kind": case.kind, "Frequency": case.frequency_rad_s, "Size": case.size, "Verified": bool(case.verified),
            "Parameters": [{"Name": p.name, "Field": p.field, "Unit": p.unit, "Delta": p.delta,
                            "Nominal": list(p.nominal), "Value": list(p.value)} for p in case.parameters]}


def mu_variables(result):
    """A slice's robustness analysis (a :class:`robustlv.analysis.SliceRobustness`): per axis the NP, RS and RP
    sweeps (frequencies in rad/s, upper and lower bounds), their peaks and the worst cases in physical units."""
    out = {"Slice": result.slice_name, "Axes": list(result.axes), "ScaleUncertainty": result.scale_uncertainty}
    for name, axis in result.axes.items():
        out[name] = {"Parameters": list(axis.parameters), "BlockSizes": [float(k) for k in axis.block_sizes],
                     "NP": _curve(axis.nominal_performance, axis.np_peak),
                     "RS": _curve(axis.robust_stability, axis.rs_peak),
                     "RP": _curve(axis.robust_performance, axis.rp_peak),
                     "RSWorstCase": _worst_case(axis.rs_worst_case), "RPWorstCase": _worst_case(axis.rp_worst_case)}
    return out


def export_variables(dataset, what, axis=None):
    """The variables of ``what`` (model, loop, lft or mu) for a slice; ``axis`` for loop and lft only.

    ``mu`` runs the slice's robustness analysis (:func:`robustlv.analysis.analyse_slice`, the report's grid).
    """
    if what not in WHATS:
        raise RobustlvError(f"export --what {what}: expected one of {', '.join(WHATS)}")
    if what in ("loop", "lft") and axis is None:
        choices = LOOP_AXES if what == "loop" else AXES
        raise RobustlvError(f"export --what {what}: found no --axis; expected one of {', '.join(choices)}")
    if what in ("model", "mu") and axis is not None:
        raise RobustlvError(f"export --what {what} --axis {axis}: found an axis; expected none (the {what} "
                            "export holds the whole slice)")
    if what == "model":
        return model_variables(dataset)
    if what == "mu":
        return mu_variables(analyse_slice(dataset))
    return loop_variables(dataset, axis) if what == "loop" else lft_variables(dataset, axis)
