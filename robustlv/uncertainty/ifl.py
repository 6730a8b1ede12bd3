"""IFL extraction: one-at-a-time perturbations of a slice dataset pulled out into normalised wires, exactly.

Reference document, sections 4.1-4.2, made exact. For each uncertain
parameter the vehicle model is rebuilt at several levels of its normalised
delta, ``dP(delta) = P(delta) - P0`` with ``P = [A B; C D]``. The parameter
enters the model through the normalised delta ``|delta| <= 1`` by the
bilinear map

    value(delta) = nominal + a t,   t = delta / (1 - b delta),
    a = 2 up down / (up + down),  b = (up - down) / (up + down),

which gives the nominal value at 0, ``nominal + up`` at +1 and
``nominal - down`` at -1 (``up``, ``down`` the stated variation sizes; for a
symmetric variation ``a = up``, ``b = 0``, a straight line).

The LFT is an exact realisation of the parameter dependence, not a
first-order cover: ``dP`` is fitted as a rational function of ``t`` from the
levels ``FIT_LEVELS`` (:func:`robustlv.uncertainty.rational.fit_rational`,
denominator degree 1 to ``MAX_ORDER``, the smallest that reproduces the
rebuilt model to ``EXACT`` at the levels ``CHECK_LEVELS`` not used in the
fit), split into pitch, lateral and coupled entries
(:mod:`robustlv.uncertainty.axes`), and each part realised by Ho-Kalman
(:func:`robustlv.uncertainty.rational.realise`): SVD of its Hankel matrix,
Hankel singular values below ``svd_tolerance`` times the largest dropped,
every kept singular value a wire pair (column into the state derivatives and
outputs, row from the states and inputs, both scaled by its square root).
Closing ``wp = delta zp`` with the wire feedthrough ``zp = rows [x; u] + F wp``,
``F = Q + b I``, gives

    dP(delta) = columns delta (I - F delta)^-1 rows = columns t (I - Q t)^-1 rows,

the parameter repeated as often as its dependence needs (its McMillan degree
in ``1/t``): once per wire for an affine parameter (``Q = 0``, the reference
document's wires), the same count for ``1 / m`` (rank of the change, ``Q``
the pole of ``1 / m``), twice the rank for a quadratic. This is how MATLAB's
``ureal``-based LFTs represent rational dependence exactly; the minimal LFR
construction follows Magni's LFR toolbox (ONERA TR 1/10101 DCSD, 2006).

The reported non-linearity is the residual after the fit,
``max ||dP_LFT(delta) - dP(delta)||_2 / max(||dP(+1)||_2, ||dP(-1)||_2)`` over
every level built (the check levels included): rounding level for the
rational dependence of mass, inertias, CG, slosh mass and frequency.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Literal

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.data.paths import get_values, parse, replace_values, value_ranges
from robustlv.data.schema import out_of_range
from robustlv.data.slice import SliceDataset
from robustlv.data.uncertainty import UncertaintySet
from robustlv.errors import RobustlvError
from robustlv.uncertainty.axes import COUPLED, LATERAL, PITCH, entry_axes, signal_axes
from robustlv.uncertainty.lft import upper_lft
from robustlv.uncertainty.named import named_ss, same_signals, stacked
from robustlv.uncertainty.rational import fit_rational, realise

REPEATED = "repeated"
INDEPENDENT = "independent"
_ROUNDING = 1e-13
"""Singular values below this fraction of the largest are rounding, not dropped information."""

FIT_LEVELS = (-1.0, -2.0 / 3.0, -1.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0, 1.0)
"""Normalised deltas the rational fit uses (six levels: enough for a denominator of degree up to 3)."""
CHECK_LEVELS = (-1.5, -0.5, 0.5, 1.5)
"""Deltas not used in the fit where the LFT is compared with the rebuilt model; +-1.5 (the certified region
reaches beyond the stated range when mu < 1) only where the map and the field's valid range allow it."""
MAX_ORDER = 3
EXACT = 1e-9
"""Residual (relative to the change at +-1) at which a fit's order is taken as exact."""


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class ParameterUncertainty:
    """One uncertain parameter as IFL wires.

    Attributes
    ----------
    name, field, unit : str
        Parameter name, dotted dataset path, unit of the field.
    nominal : tuple of (str, float)
        Every value the path reaches (several with ``[*]``) and its nominal value.
    plus, minus : tuple of float
        Upward and downward variation sizes of each value, in ``unit``.
    skew : float
        ``b`` of the bilinear map (0 for a symmetric variation).
    order : int
        Degree of the rational fit's common denominator in ``t`` (1: affine or a single ``1 / m``).
    singular_values : tuple of float
        Kept Hankel singular values, one per wire, in wire order.
    dropped : tuple of float
        Singular values dropped by the tolerance (largest first; rounding-level ones omitted).
    wire_axes : tuple of str
        ``"pitch"``, ``"lateral"`` or ``"coupled"`` for each wire.
    nonlinearity : float
        Residual of the LFT after the fit, relative to ``change_norm`` (see the module docstring).
    change_norm : float
        ``max(||dP+||_2, ||dP-||_2)``.
    columns : ndarray, shape (n + p, rank)
        ``[Mx; My]``: wire columns into the state derivatives and outputs.
    rows : ndarray, shape (rank, n + m)
        ``[Nx Nu]``: wire rows from the states and inputs.
    feedthrough : ndarray, shape (rank, rank)
        ``F = Q + b I``: the wires' own feedthrough ``zp = ... + F wp``.
    """

    name: str
    field: str
    unit: str
    nominal: tuple
    plus: tuple
    minus: tuple
    skew: float
    order: int
    singular_values: tuple
    dropped: tuple
    wire_axes: tuple
    nonlinearity: float
    change_norm: float
    columns: np.ndarray
    rows: np.ndarray
    feedthrough: np.ndarray

    @property
    def rank(self) -> int:
        """Number of wires."""
        return len(self.singular_values)

    @property
    def wire_inputs(self) -> tuple[str, ...]:
        """Input names ``wp_<name>[k]``, k = 1..rank."""
        return tuple(f"wp_{self.name}[{k}]" for k in range(1, self.rank + 1))

    @property
    def wire_outputs(self) -> tuple[str, ...]:
        """Output names ``zp_<name>[k]``, k = 1..rank."""
        return tuple(f"zp_{self.name}[{k}]" for k in range(1, self.rank + 1))

    def values_at(self, delta: float) -> tuple[float, ...]:
        """Physical values ``nominal + a delta / (1 - b delta)`` of every field the path reaches.

        Deltas beyond +-1 extrapolate the same map; it exists for ``b delta < 1``.
        """
        if self.skew * delta >= 1.0:
            raise RobustlvError(f"uncertain parameter '{self.name}': found delta = {delta:g}, where the map of an "
                                f"asymmetric range (b = {self.skew:g}) has its pole; expected b delta < 1.")
        t = delta / (1.0 - self.skew * delta)
        out = []
        for (_, nominal), up, down in zip(self.nominal, self.plus, self.minus):
            a = 2.0 * up * down / (up + down)
            out.append(nominal + a * t)
        return tuple(out)


@dataclasses.dataclass(frozen=True, kw_only=True)
class DeltaBlock:
    """One real scalar block of Delta: ``delta * I`` on ``wire_inputs`` / ``wire_outputs``."""

    parameter: str
    wire_inputs: tuple
    wire_outputs: tuple

    @property
    def size(self) -> int:
        return len(self.wire_inputs)


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class IflModel:
    """A nominal vehicle model, its uncertain parameters, and the augmented plant.

    ``plant`` is the nominal model with inputs ``wp_<param>[k]`` and outputs
    ``zp_<param>[k]`` appended; closing ``wp = delta zp`` (one real delta per
    parameter, ``|delta| <= 1``) gives the model of the perturbed vehicle.
    ``convention`` says how :meth:`delta_blocks` groups the wires:
    ``"repeated"`` (one repeated real scalar per parameter, exact for affine
    dependence) or ``"independent"`` (one real scalar per wire, the reference
    tool's convention; a conservative cover).
    """

    nominal: object
    plant: object
    parameters: tuple
    convention: str
    svd_tolerance: float

    def parameter(self, name: str) -> ParameterUncertainty:
        """The :class:`ParameterUncertainty` called ``name``."""
        for parameter in self.parameters:
            if parameter.name == name:
                return parameter
        raise RobustlvError(f"IFL model: found no uncertain parameter '{name}'; expected one of "
                            f"{', '.join(p.name for p in self.parameters)}.")

    def delta_blocks(self, axis: str | None = None) -> tuple[DeltaBlock, ...]:
        """Blocks of Delta for ``axis`` ("pitch" or "lateral": its own and the coupled wires; None: all)."""
        blocks = []
        for parameter in self.parameters:
            keep = [k for k, wire_axis in enumerate(parameter.wire_axes)
                    if axis is None or wire_axis in (axis, COUPLED)]
            if not keep:
                continue
            ins = [parameter.wire_inputs[k] for k in keep]
            outs = [parameter.wire_outputs[k] for k in keep]
            if self.convention == REPEATED:
                blocks.append(DeltaBlock(parameter=parameter.name, wire_inputs=tuple(ins),
                                         wire_outputs=tuple(outs)))
            else:
                blocks.extend(DeltaBlock(parameter=parameter.name, wire_inputs=(i,), wire_outputs=(o,))
                              for i, o in zip(ins, outs))
        return tuple(blocks)


def field_unit(dataset: SliceDataset, path: str) -> str:
    """Unit of the dataset field at ``path``, from the record schema."""
    tokens = parse(path)
    last = max(k for k, (kind, _) in enumerate(tokens) if kind == "attr")
    name = tokens[last][1]
    owner = dataset
    if last:
        prefix = "".join(f".{v}" if kind == "attr" else f"[{v}]" for kind, v in tokens[:last]).lstrip(".")
        owner = get_values(dataset, prefix)[0][1]
    for f in dataclasses.fields(owner):
        if f.name == name:
            return f.metadata.get("unit", "")
    return ""


def _sizes(parameter, values):
    plus, minus = [], []
    for _, value in values:
        up, down = parameter.plus_minus(value)
        plus.append(float(up))
        minus.append(float(down))
    return tuple(plus), tuple(minus)


def _skew(name, plus, minus):
    skews = [(u - d) / (u + d) for u, d in zip(plus, minus)]
    if not np.allclose(skews, skews[0], rtol=0, atol=1e-12):
        raise RobustlvError(f"uncertain parameter '{name}': found values whose up/down variation ratios differ "
                            f"({skews}); expected one ratio for every value one delta moves.")
    return skews[0]


def _check_in_range(dataset, parameter, delta):
    """Refuse a variation that takes a field outside its valid range (a mass or an inertia through zero)."""
    for (where, meta), value in zip(value_ranges(dataset, parameter.field), parameter.values_at(delta)):
        allowed = out_of_range(value, meta)
        if allowed:
            raise RobustlvError(
                f"slice {dataset.name}, uncertain parameter '{parameter.name}': found its variation (as scaled) "
                f"taking {where} to {value:.6g} at delta {delta:+g}; expected values {allowed}, the field's valid "
                "range (reduce the variation or the uncertainty scale factor).")


def dataset_at(dataset: SliceDataset, parameters: Sequence[ParameterUncertainty],
               deltas: Mapping[str, float]) -> SliceDataset:
    """The dataset with each parameter moved to its value at the given normalised delta.

    Parameters
    ----------
    dataset : SliceDataset
    parameters : sequence of ParameterUncertainty
    deltas : mapping of str to float
        Normalised delta by parameter name (missing: 0, the nominal value).
    """
    for parameter in parameters:
        delta = float(deltas.get(parameter.name, 0.0))
        if delta == 0.0:
            continue
        values = iter(parameter.values_at(delta))
        dataset = replace_values(dataset, parameter.field, lambda old, v=values: next(v))
    return dataset


def _realised(fit, axes_of_entries, tolerance, skew):
    """Columns, rows, feedthrough ``F = Q + b I``, Hankel singular values, wire axes and dropped values of ``fit``,
    each axis part of the change realised on its own wires."""
    markov = fit.markov(2 * fit.order)
    columns, rows, blocks, kept, wire_axes, dropped = [], [], [], [], [], []
    for axis in (PITCH, LATERAL, COUPLED):
        part = [np.where(axes_of_entries == axis, m, 0.0) for m in markov]
        if not any(m.any() for m in part):
            continue
        realisation = realise(part, tolerance, _ROUNDING)
        columns.append(realisation.columns)
        rows.append(realisation.rows)
        blocks.append(realisation.feedthrough)
        kept.extend(realisation.singular_values)
        wire_axes.extend([axis] * len(realisation.singular_values))
        dropped.extend(realisation.dropped)
    shape = markov[0].shape
    rank = len(kept)
    feedthrough = np.zeros((rank, rank))
    offset = 0
    for block in blocks:
        size = block.shape[0]
        feedthrough[offset:offset + size, offset:offset + size] = block
        offset += size
    return (np.hstack(columns) if columns else np.zeros((shape[0], 0)),
            np.vstack(rows) if rows else np.zeros((0, shape[1])), feedthrough + skew * np.eye(rank),
            tuple(kept), tuple(wire_axes), tuple(sorted(dropped, reverse=True)))


def lft_change(columns, rows, feedthrough, delta):
    """``columns delta (I - F delta)^-1 rows``: the change of ``[A B; C D]`` the wires give at ``delta``."""
    rank = feedthrough.shape[0]
    return columns @ np.linalg.solve(np.eye(rank) - delta * feedthrough, delta * rows)


def _check_levels(dataset, probe):
    """``CHECK_LEVELS`` where the bilinear map exists and every value stays in its field's valid range."""
    levels = []
    for delta in CHECK_LEVELS:
        if probe.skew * delta >= 1.0 - 1e-9:
            continue
        ranges = value_ranges(dataset, probe.field)
        if not any(out_of_range(v, meta) for (_, meta), v in zip(ranges, probe.values_at(delta))):
            levels.append(delta)
    return levels


def parameter_ranges(dataset: SliceDataset, uncertainty_set: UncertaintySet) -> tuple[ParameterUncertainty, ...]:
    """Each parameter of ``uncertainty_set`` as its map from delta to physical values, without wires (rank 0).

    Enough for :func:`dataset_at`; :func:`extract_ifl` adds the wires.
    """
    out = []
    for spec_ in uncertainty_set.parameters:
        values = get_values(dataset, spec_.field)
        plus, minus = _sizes(spec_, values)
        rank0 = np.zeros((0, 0))
        out.append(ParameterUncertainty(
            name=spec_.name, field=spec_.field, unit=field_unit(dataset, spec_.field),
            nominal=tuple((path, float(v)) for path, v in values), plus=plus, minus=minus,
            skew=_skew(spec_.name, plus, minus), order=0, singular_values=(), dropped=(), wire_axes=(),
            nonlinearity=0.0, change_norm=0.0, columns=rank0, rows=rank0, feedthrough=rank0))
    return tuple(out)


def extract_ifl(dataset: SliceDataset, uncertainty_set: UncertaintySet | None = None, *,
                build: Callable[..., control.StateSpace] | None = None,
                convention: Literal["repeated", "independent"] = REPEATED, **build_options: object) -> IflModel:
    """Pull the uncertain parameters of ``dataset`` out of its vehicle model as normalised IFL wires.

    Builds the nominal model and, for each parameter, the models at the
    ``FIT_LEVELS`` and ``CHECK_LEVELS`` of its delta (at most ``1 + 10 n``
    builds), fits and realises the exact rational dependence and forms the
    wires as the module docstring states.

    Parameters
    ----------
    dataset : SliceDataset
    uncertainty_set : UncertaintySet, optional
        Default: the set the dataset names (``dataset.uncertainty_set``).
    build : callable, optional
        ``build(dataset, **build_options) -> control.StateSpace``; default
        :func:`robustlv.vehicle.build_model`.
    convention : {"repeated", "independent"}
        Block grouping of :meth:`IflModel.delta_blocks`.
    **build_options
        Passed to ``build`` (``slosh``, ``flex``, ``twd``, ``n_modes``).

    Returns
    -------
    IflModel
    """
    if build is None:
        from robustlv.vehicle import build_model as build
    if convention not in (REPEATED, INDEPENDENT):
        raise RobustlvError(f"extract_ifl: found convention '{convention}'; expected '{REPEATED}' (one repeated "
                            f"real scalar per parameter) or '{INDEPENDENT}' (one real scalar per wire).")
    uncertainty_set = uncertainty_set or dataset.uncertainty_set
    if uncertainty_set is None or not uncertainty_set.parameters:
        raise RobustlvError(f"slice {dataset.name}: found no uncertain parameters; expected an uncertainty set "
                            "(the dataset's 'uncertainty' file, or one passed in) with at least one parameter.")
    nominal = build(dataset, **build_options)
    p0 = stacked(nominal)
    axes_of_entries = entry_axes(*signal_axes(nominal))
    parameters = []
    for spec_, probe in zip(uncertainty_set.parameters, parameter_ranges(dataset, uncertainty_set)):
        skew = probe.skew
        for delta in FIT_LEVELS:
            _check_in_range(dataset, probe, delta)
        levels = list(FIT_LEVELS) + _check_levels(dataset, probe)
        changes = {}
        for delta in levels:
            model = build(dataset_at(dataset, [probe], {spec_.name: delta}), **build_options)
            same_signals(nominal, model, f"slice {dataset.name}, parameter '{spec_.name}' at delta {delta:+g}")
            changes[delta] = stacked(model) - p0
        change_norm = max(np.linalg.norm(changes[1.0], 2), np.linalg.norm(changes[-1.0], 2))
        t = np.array([d / (1.0 - skew * d) for d in FIT_LEVELS])
        best = None
        for order in range(1, MAX_ORDER + 1):
            fit = fit_rational(t, [changes[d] for d in FIT_LEVELS], order)
            realised = _realised(fit, axes_of_entries, uncertainty_set.svd_tolerance, skew)
            error = max(np.linalg.norm(lft_change(*realised[:3], d) - h, 2) for d, h in changes.items())
            residual = error / change_norm if change_norm else 0.0
            if best is None or residual < best[0]:
                best = (residual, order, realised)
            if residual <= EXACT:
                break
        residual, order, (columns, rows, feedthrough, kept, wire_axes, dropped) = best
        parameters.append(dataclasses.replace(
            probe, order=order, singular_values=kept, dropped=dropped,
            wire_axes=wire_axes, nonlinearity=float(residual), change_norm=float(change_norm), columns=columns,
            rows=rows, feedthrough=feedthrough))
    return IflModel(nominal=nominal, plant=augmented_plant(nominal, parameters), parameters=tuple(parameters),
                    convention=convention, svd_tolerance=uncertainty_set.svd_tolerance)


def augmented_plant(nominal: control.StateSpace, parameters: Sequence[ParameterUncertainty]) -> control.StateSpace:
    """The nominal model with the wires of ``parameters`` as extra inputs and outputs.

    ``x' = A x + B u + Mx wp``, ``y = C x + D u + My wp``,
    ``zp = Nx x + Nu u + F wp`` (``F`` block diagonal: each parameter's feedthrough on its own wires).
    """
    n = nominal.nstates
    columns = np.hstack([p.columns for p in parameters]) if parameters else np.zeros((n + nominal.noutputs, 0))
    rows = np.vstack([p.rows for p in parameters]) if parameters else np.zeros((0, n + nominal.ninputs))
    rank = sum(p.rank for p in parameters)
    feedthrough = np.zeros((rank, rank))
    offset = 0
    for p in parameters:
        feedthrough[offset:offset + p.rank, offset:offset + p.rank] = p.feedthrough
        offset += p.rank
    mx, my = columns[:n], columns[n:]
    nx, nu = rows[:, :n], rows[:, n:]
    wp = [name for p in parameters for name in p.wire_inputs]
    zp = [name for p in parameters for name in p.wire_outputs]
    return named_ss(nominal.A, np.hstack([nominal.B, mx]), np.vstack([nominal.C, nx]),
                    np.block([[nominal.D, my], [nu, feedthrough]]), states=nominal.state_labels,
                    inputs=list(nominal.input_labels) + wp, outputs=list(nominal.output_labels) + zp)


def perturbed_model(ifl: IflModel, deltas: Mapping[str, ArrayLike],
                    plant: control.StateSpace | None = None) -> control.StateSpace:
    """The LFT closed with the given deltas: ``F_u(plant, Delta)`` (names kept).

    ``deltas`` maps parameter names to a normalised delta (every wire of the
    parameter) or to one delta per wire (the independent convention);
    missing parameters are at 0. ``plant`` defaults to ``ifl.plant`` and may
    be any system carrying the same wires (a closed loop, for instance).
    """
    plant = ifl.plant if plant is None else plant
    unknown = sorted(set(deltas) - {p.name for p in ifl.parameters})
    if unknown:
        raise RobustlvError(f"perturbed_model: found deltas for {unknown}; expected parameter names among "
                            f"{', '.join(p.name for p in ifl.parameters)}.")
    diagonal = []
    for p in ifl.parameters:
        value = np.broadcast_to(np.asarray(deltas.get(p.name, 0.0), float), (p.rank,)) if p.rank else ()
        diagonal.extend(value)
    wp = [name for p in ifl.parameters for name in p.wire_inputs]
    zp = [name for p in ifl.parameters for name in p.wire_outputs]
    return upper_lft(plant, np.diag(np.asarray(diagonal, float)).reshape(len(wp), len(zp)), wp, zp)
