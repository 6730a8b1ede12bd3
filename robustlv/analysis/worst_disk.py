"""The worst-case disk margin over the uncertainty set (what MATLAB's ``wcdiskmargin`` gives), loop at a time.

The disk margin of a loop L with skew sigma is ``alpha = 1 / ||S + c||_inf``,
``S = (1 + L)^-1``, ``c = (sigma - 1) / 2`` (Seiler, Packard and Gahinet, "An
introduction to disk margins", IEEE Control Systems Magazine 40(5), 2020;
:mod:`robustlv.analysis.disk`). With the uncertainty wires of the axis left
open in the loop broken at its demand, ``[z; y] = M [w; d]``, and the break
closed by ``d = r - y``, the channel ``r -> e = d + c r`` is

    N = [[M11 - M12 E M21, M12 E], [-E M21, E + c]],   E = (1 + M22)^-1,

and ``F_u(N, Delta) = S_Delta + c`` for every parameter combination
``Delta`` (one real scalar block per parameter, the robust-stability blocks).
The worst-case margin over the unit box is ``alpha_wc = 1 / gamma_wc``,
``gamma_wc = sup_{|delta| <= 1} ||F_u(N, Delta)||_inf`` (infinite, alpha 0,
when some combination destabilises the loop): a worst-case gain. By the main
loop theorem (Packard and Doyle 1993), adding a complex scalar block
``delta_p`` on the channel (the disk's own perturbation) and scaling the
channel by ``1 / gamma``::

    mu_{Delta, delta_p}(diag(I, 1 / gamma) N(j w)) <= beta < 1
      =>  |F_u(N(j w), Delta)| <= gamma beta  for every Delta of the box

(the perturbations of norm below ``1 / beta > 1`` include the unit box), so
each frequency's D,G upper bound certifies a gain bound there.

Two figures come out, as ``wcdiskmargin`` gives them:

* the attained worst case (``alpha``): a parameter combination inside the box
  found by maximising ``|F_u(N(j w), Delta)|`` over the box (projected
  quasi-Newton, L-BFGS-B, with the analytic gradient
  ``dF / d delta_i = sum_k a_k x_k`` over the block's wires,
  ``a = N21 (I - Delta N11)^-1``, ``x = (I - N11 Delta)^-1 N12``) from the
  first-order vertex of each frequency, at the frequencies where that vertex
  is worst, then alternated with the exact peak over frequency of the loop
  closed there (``control.linfnorm``, slycot ab13dd); its ``alpha`` is exact
  for that combination, an upper bound of the worst case;
* the certified bound (``alpha_certified``): ``1 / max_w gamma(w) beta(w)``
  over the analysis grid and dense points about the attained and the
  nominal peaks. ``gamma`` starts 2 % above the attained gain and doubles,
  for at most ``CERTIFY_ROUNDS`` rounds, at the frequencies whose bound is
  not below 1. A frequency is first screened by the Osborne-balanced
  ``sigma_max`` (an upper bound of mu, nearly free), then, where that is not
  below 1, bounded by D,G scalings (:func:`chained_bounds`, warm started along
  the frequencies as a sweep's grid is, then a cold start where that stays
  above 1), at most ``CERTIFY_BUDGET`` such bounds in all; past that
  budget, or with a frequency still not below 1, nothing is certified
  (``certified`` ``"none"``, 0). Like the sweeps' grid certificates it holds
  at the frequencies evaluated; robust stability, which it needs between
  them, is the RS sweep's (certified on the whole axis): when that is not
  below 1 nothing is certified either. This replaces the suggested bisection
  of full mu sweeps on ``gamma``: one sweep of this channel costs about 10 s
  of CPU per loop at max-Q, the whole worst case here (search, certificate and
  rebuilt check) 2.5 s of CPU for pitch and 4.1 s for the two lateral loops. The
  price: the D,G bound alone, without the sweeps' branch and bound over the
  parameter box, does not certify a loop whose worst case sits on the RS peak (at
  max-Q, pitch and yaw at the LOX slosh, RS mu 0.92); the attained worst
  case is still reported and checked.

When the RS lower bound is at least 1 (a destabilising combination inside
the box) the worst case is that combination, ``alpha`` 0: the rebuilt
vehicle's own (``robustlv.analysis.worst_case.vehicle_worst_case``) when
its size is inside the box, otherwise the RS lower bound's.

The combination is mapped back to the parameters
(``robustlv.analysis.worst_case.block_deltas``) and checked on the
rebuilt vehicle like the RS worst case: the vehicle rebuilt at the deltas and
the nominal flight control system, broken at the same demand, give
``rebuilt_alpha = 1 / ||S + c||_inf`` (0 when that loop closes unstably), the
peak by python-control's ``linfnorm`` (slycot ab13dd: no grid to miss a
lightly damped mode; the tests check it against python-control's
``disk_margins``). The worst case is confirmed when ``rebuilt_alpha`` is
within ``CONFIRM_RTOL`` (2 %) of ``alpha`` (0 exactly for a destabilising
case). The LFT is exact in each parameter alone, not in products
(:mod:`robustlv.analysis.worst_case`), and next to a loss of stability a small
model difference moves the peak of ``S`` a lot: at max-Q the pitch worst case
(alpha 0.090, 15 parameters at a vertex) gives 0.109 on the rebuilt vehicle,
so it is reported as not confirmed, with both figures.

The figures are reported, not gated: ``robustlv check``'s ``disk`` criterion
stays the nominal loop-at-a-time margin against the design file's floor, as
the requirements name no worst-case floor.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence

import control
import numpy as np
from scipy.optimize import minimize

from robustlv.analysis.disk import disk_range
from robustlv.analysis.loop import largest_pole_real
from robustlv.analysis.margins import AXIS_DEMANDS
from robustlv.analysis.rebuilt import Rebuilder
from robustlv.analysis.records import AxisRobustness, WorstCase, WorstCaseDiskMargin
from robustlv.analysis.worst_case import block_deltas, physical
from robustlv.control.loops import break_loops
from robustlv.control.plant import assemble_plant
from robustlv.control.slice_analysis import SliceLoops
from robustlv.data.slice import SliceDataset
from robustlv.mu import BlockStructure, ComplexFull, MuOptions, RealScalar, frequency_response
from robustlv.mu.bounds import fast_upper
from robustlv.mu.upper_fast import osborne_scaling
from robustlv.uncertainty import DeltaBlock, IflModel, named_ss, upper_lft

DISK_INPUT, DISK_OUTPUT = "disk_r", "disk_e"
CONFIRM_RTOL = 0.02
"""A worst case is confirmed when the rebuilt loop's disk margin is within 2 % of ``alpha``."""
CERTIFY_STEP = 1.02
"""``gamma`` of the first certificate, relative to the attained worst-case gain."""
CERTIFY_ROUNDS = 5
CERTIFY_BUDGET = 160
"""Most D,G bounds (one frequency each) a certificate spends (the max-Q roll loop's closes with 129)."""
PEAK_BAND = 0.03
PEAK_POINTS = 41
"""Dense points within 3 % of the attained and nominal peak frequencies, added to the certificate's grid."""
CANDIDATES = 6
"""Frequencies whose first-order vertex is worst, each searched by L-BFGS-B."""
REFINE_ROUNDS = 3
LMI_RTOL = MuOptions().lmi_rtol
"""Tolerance of the eigenvalue check of each D,G bound's LMI (the mu engine's default)."""
CHAIN = 16
COLD_ITERATIONS = 40
WARM_ITERATIONS = 10


def disk_system(broken: control.StateSpace, demand: str, wire_inputs: Sequence[str], wire_outputs: Sequence[str],
                skew: float = 0.0) -> control.StateSpace:
    """``N``: the broken loop with its wires, closed at ``demand`` by ``d = r - y``; the channel ``r -> S + c``.

    ``broken`` has the inputs ``demand`` and ``wire_inputs``, the outputs ``<demand>_loop`` and
    ``wire_outputs`` (:func:`robustlv.control.loops.break_loops` with extra inputs and outputs). Returns the
    inputs ``wire_inputs`` + ``disk_r``, outputs ``wire_outputs`` + ``disk_e`` (see the module text).
    """
    inputs, outputs = list(broken.input_labels), list(broken.output_labels)
    w = [inputs.index(n) for n in wire_inputs]
    z = [outputs.index(n) for n in wire_outputs]
    d, y = [inputs.index(demand)], [outputs.index(f"{demand}_loop")]
    a, b, c, dd = (np.asarray(x, dtype=float) for x in (broken.A, broken.B, broken.C, broken.D))
    b1, b2, c1, c2 = b[:, w], b[:, d], c[z, :], c[y, :]
    d11, d12, d21, d22 = dd[np.ix_(z, w)], dd[np.ix_(z, d)], dd[np.ix_(y, w)], dd[np.ix_(y, d)]
    e = np.linalg.inv(np.eye(1) + d22)
    shift = 0.5 * (skew - 1.0)
    return named_ss(a - b2 @ e @ c2, np.hstack([b1 - b2 @ e @ d21, b2 @ e]),
                    np.vstack([c1 - d12 @ e @ c2, -e @ c2]),
                    np.block([[d11 - d12 @ e @ d21, d12 @ e], [-e @ d21, e + shift]]),
                    states=broken.state_labels, inputs=[*wire_inputs, DISK_INPUT],
                    outputs=[*wire_outputs, DISK_OUTPUT])


def _parts(response):
    return response[..., :-1, :-1], response[..., :-1, -1], response[..., -1, :-1], response[..., -1, -1]


def _value(response, wires):
    """``F_u(N(j w), Delta)`` for a stack of responses and one diagonal ``Delta`` (``wires``: its diagonal)."""
    r11, r12, r21, r22 = _parts(response)
    n = wires.size
    x = np.linalg.solve(np.eye(n) - r11 * wires, r12[..., None])[..., 0]
    return r22 + np.einsum("...i,...i->...", r21, wires * x)


def _search(response, expand, start):
    """L-BFGS-B on the box for the largest ``|F_u(N(j w), Delta)|`` at one frequency; returns (deltas, value)."""
    r11, r12, r21, r22 = _parts(response)
    n, blocks = r11.shape[0], expand.max() + 1
    eye = np.eye(n)

    def negative(deltas):
        wires = deltas[expand]
        try:
            x = np.linalg.solve(eye - r11 * wires, r12)
            a = np.linalg.solve((eye - wires[:, None] * r11).T, r21)
        except np.linalg.LinAlgError:
            return -1e300, np.zeros(blocks)
        f = r22 + r21 @ (wires * x)
        size = max(abs(f), 1e-300)
        gradient = np.bincount(expand, weights=np.real(np.conj(f) * a * x), minlength=blocks) / size
        return -size, -gradient

    found = minimize(negative, start, jac=True, method="L-BFGS-B", bounds=[(-1.0, 1.0)] * blocks)
    return found.x, -float(found.fun)


def _closed(system, deltas, expand, wire_inputs, wire_outputs):
    return upper_lft(system, np.diag(deltas[expand]), wire_inputs, wire_outputs)


def _exact_peak(channel):
    """``(sup_w |F|, its frequency)`` of a closed channel; ``(inf, nan)`` when it is unstable."""
    if channel.nstates and largest_pole_real(channel) >= 0.0:
        return np.inf, np.nan
    peak, frequency = control.linfnorm(channel)
    return float(peak), float(frequency)


@dataclasses.dataclass(frozen=True, kw_only=True)
class AttainedCase:
    """A combination of the box (``deltas`` per block) and its exact worst gain ``gain`` at ``freq_rad_s``."""

    deltas: np.ndarray
    gain: float
    freq_rad_s: float


def attained_worst_case(system: control.StateSpace, sizes: Sequence[int], omega: np.ndarray,
                        starts: Sequence[np.ndarray] = ()) -> AttainedCase:
    """The largest ``||F_u(N, Delta)||_inf`` found over the unit box (see the module text).

    ``system`` is :func:`disk_system`'s ``N`` (wires first, in block order), ``sizes`` the block sizes,
    ``starts`` extra starting combinations (per block, clipped to the box).
    """
    expand = np.repeat(np.arange(len(sizes)), sizes)
    names_in, names_out = list(system.input_labels[:-1]), list(system.output_labels[:-1])
    response = frequency_response(system, omega)
    r12, r21, r22 = response[:, :-1, -1], response[:, -1, :-1], response[:, -1, -1]
    slope = np.real(np.conj(r22)[:, None] * r21 * r12)
    vertices = np.sign(np.stack([np.bincount(expand, weights=s, minlength=len(sizes)) for s in slope]))
    vertices[vertices == 0] = 1.0
    starts = [np.clip(np.asarray(s, float), -1.0, 1.0) for s in starts]
    score = np.array([abs(_value(response[i], vertices[i][expand])) for i in range(omega.size)])
    for s in starts:
        score = np.maximum(score, np.abs(_value(response, s[expand])))
    peaks = [i for i in range(omega.size)
             if score[i] >= score[max(i - 1, 0)] and score[i] >= score[min(i + 1, omega.size - 1)]]
    best = None
    for i in sorted(peaks, key=lambda i: -score[i])[:CANDIDATES]:
        for start in [vertices[i], *starts]:
            deltas, value = _search(response[i], expand, start)
            if best is None or value > best[1]:
                best = (deltas, value)
    deltas = best[0]
    gain, frequency = _exact_peak(_closed(system, deltas, expand, names_in, names_out))
    for _ in range(REFINE_ROUNDS):
        if not (np.isfinite(gain) and np.isfinite(frequency)):
            break
        moved, _ = _search(frequency_response(system, [frequency])[0], expand, deltas)
        new_gain, new_frequency = _exact_peak(_closed(system, moved, expand, names_in, names_out))
        if not new_gain > gain * (1 + 1e-9):
            break
        deltas, gain, frequency = moved, new_gain, new_frequency
    return AttainedCase(deltas=deltas, gain=gain, freq_rad_s=frequency)


def _screen(structure, matrices):
    """Osborne-balanced ``sigma_max`` of each matrix: an upper bound of mu (the scaling is scalar on each block)."""
    padded = structure.pad(matrices)
    t = osborne_scaling(structure, padded)
    return np.linalg.norm(t[:, :, None] * padded / t[:, None, :], ord=2, axis=(-2, -1))


def chained_bounds(structure: BlockStructure, matrices: np.ndarray) -> np.ndarray:
    """Certified D,G upper bounds of mu for matrices in frequency order: the first ``CHAIN`` from Osborne
    balancing (``COLD_ITERATIONS`` BFGS iterations), each later run of ``CHAIN`` warm started from the scalings
    its predecessor reached (``WARM_ITERATIONS``), as a sweep's grid is
    (:func:`robustlv.mu.bounds.fast_upper`, each bound checked by the eigenvalues of its LMI)."""
    padded = structure.pad(matrices)
    beta, warm = np.empty(padded.shape[0]), None
    for lo in range(0, padded.shape[0], CHAIN):
        part = padded[lo:lo + CHAIN]
        start = None if warm is None else tuple(np.repeat(x[-1:], part.shape[0], axis=0) for x in warm)
        bound, _, _, warm = fast_upper(structure, part, COLD_ITERATIONS if start is None else WARM_ITERATIONS,
                                       start, LMI_RTOL)
        beta[lo:lo + part.shape[0]] = bound
    return beta


def certified_gain(response: np.ndarray, sizes: Sequence[int], gamma: float) -> np.ndarray | None:
    """A certified bound of ``max_Delta |F_u(N(j w), Delta)|`` over the unit box at each frequency of ``response``.

    ``response`` is ``N(j w)`` (wires first, the disk channel last), ``gamma`` the first trial level. Each
    round screens the frequencies not yet certified and bounds by D,G those the screen leaves, then doubles
    their level. None when a round would exceed ``CERTIFY_BUDGET`` D,G bounds in all or ``CERTIFY_ROUNDS``
    rounds leave a frequency uncertified.
    """
    structure = BlockStructure.from_blocks([RealScalar(s) for s in sizes] + [ComplexFull(1, 1)])
    bound = np.full(response.shape[0], np.inf)
    level = np.full(response.shape[0], float(gamma))
    todo, spent = np.arange(response.shape[0]), 0
    for _ in range(CERTIFY_ROUNDS):
        scaled = response[todo].copy()
        scaled[:, -1, :] /= level[todo, None]
        beta = _screen(structure, scaled)
        need = np.flatnonzero(beta >= 1.0)
        spent += need.size
        if spent > CERTIFY_BUDGET:
            return None
        if need.size:
            beta[need] = np.minimum(beta[need], chained_bounds(structure, scaled[need]))
            again = need[beta[need] >= 1.0]
            spent += again.size
            if spent > CERTIFY_BUDGET:
                return None
            if again.size:  # a warm start from a neighbour can stall: the cold optimisation there
                cold = fast_upper(structure, structure.pad(scaled[again]), COLD_ITERATIONS, None,
                                  LMI_RTOL)[0]
                beta[again] = np.minimum(beta[again], cold)
        passed = beta < 1.0
        bound[todo[passed]] = level[todo[passed]] * beta[passed]
        todo = todo[~passed]
        if not todo.size:
            return bound
        level[todo] *= 2.0
    return None


def balanced_sensitivity(loop: control.StateSpace, skew: float = 0.0) -> control.StateSpace:
    """``S + (skew - 1) / 2`` of a SISO loop, ``S = (1 + L)^-1``: ``A - B E C, B E, -E C, E + c``,
    ``E = (1 + D)^-1``."""
    a, b, c, d = (np.asarray(x, dtype=float) for x in (loop.A, loop.B, loop.C, loop.D))
    e = np.linalg.inv(np.eye(d.shape[0]) + d)
    return control.ss(a - b @ e @ c, b @ e, -e @ c, e + 0.5 * (skew - 1.0))


def rebuilt_disk_alpha(loop: control.StateSpace, skew: float = 0.0) -> float:
    """Disk margin of a rebuilt SISO loop: 0 when it closes unstably, else ``1 / ||S + c||_inf``, the peak by
    python-control's ``linfnorm`` (slycot ab13dd: no grid to miss a lightly damped mode)."""
    channel = balanced_sensitivity(loop, skew)
    if channel.nstates and largest_pole_real(channel) >= 0.0:
        return 0.0
    return 1.0 / control.linfnorm(channel)[0]


def _dense(omega, frequencies):
    extra = [np.linspace((1 - PEAK_BAND) * w, (1 + PEAK_BAND) * w, PEAK_POINTS) for w in frequencies
             if np.isfinite(w) and w > 0]
    return np.unique(np.concatenate([np.asarray(omega, float), *extra]))


def worst_case_disk_margin(broken: control.StateSpace, demand: str, ifl: IflModel, blocks: Sequence[DeltaBlock],
                           omega: np.ndarray, rebuild: Callable[[Mapping[str, float]], control.StateSpace], *,
                           skew: float = 0.0, rs_upper: float = 0.0,
                           rs_worst_case: WorstCase | None = None) -> WorstCaseDiskMargin:
    """The :class:`WorstCaseDiskMargin` of the loop broken at ``demand`` over the unit box of ``blocks``.

    Parameters
    ----------
    broken : control.StateSpace
        The loop broken at ``demand`` with the wires of ``blocks`` as extra inputs and outputs (see
        :func:`disk_system`).
    demand : str
    ifl : IflModel
        Maps the blocks' deltas to the parameters.
    blocks : sequence of DeltaBlock
        The axis's robust-stability blocks.
    omega : ndarray
        The analysis grid (rad/s).
    rebuild : callable
        ``rebuild(deltas) -> control.StateSpace``: the rebuilt vehicle's loop broken at ``demand``
        (SISO, negative-feedback convention), e.g. a :class:`robustlv.analysis.rebuilt.Rebuilder` whose
        ``close`` breaks the loop.
    skew : float
    rs_upper : float
        Certified upper bound of the axis's robust-stability mu (its sweep certifies it on the whole
        axis); 1 or more leaves the bound uncertified (``alpha_certified`` 0).
    rs_worst_case : WorstCase, optional
        The axis's RS worst case: when its size is at most 1 the box holds a destabilising combination,
        the worst case (``alpha`` 0).
    """
    wire_inputs = [w for b in blocks for w in b.wire_inputs]
    wire_outputs = [z for b in blocks for z in b.wire_outputs]
    sizes = [b.size for b in blocks]
    system = disk_system(broken, demand, wire_inputs, wire_outputs, skew)
    nominal = np.abs(frequency_response(system, omega)[:, -1, -1])
    unstable = rs_worst_case is not None and rs_worst_case.size <= 1.0
    if unstable:
        own = rs_worst_case.vehicle_size is not None and rs_worst_case.vehicle_size <= 1.0
        chosen = rs_worst_case.vehicle_parameters if own else rs_worst_case.parameters
        deltas = {p.name: p.delta for p in chosen}
        records, frequency, gain = chosen, rs_worst_case.frequency_rad_s, np.inf
        bound = None
    elif not blocks:
        gain, frequency = _exact_peak(named_ss(system.A, system.B, system.C, system.D, states=system.state_labels,
                                               inputs=[DISK_INPUT], outputs=[DISK_OUTPUT]))
        deltas, records = {}, ()
        bound = np.array([gain])
    else:
        starts = []
        if rs_worst_case is not None:
            start = {p.name: p.delta for p in rs_worst_case.parameters}
            starts.append(np.array([start.get(b.parameter, 0.0) for b in blocks]))
        attained = attained_worst_case(system, sizes, omega, starts)
        gain, frequency = attained.gain, attained.freq_rad_s
        matrix = np.diag(np.repeat(attained.deltas, sizes)).astype(complex)
        deltas = block_deltas(ifl, blocks, matrix)
        records = physical(ifl, deltas)
        if rs_upper < 1.0 and np.isfinite(gain):
            grid = _dense(omega, [frequency, float(omega[int(np.argmax(nominal))])])
            bound = certified_gain(frequency_response(system, grid), sizes, CERTIFY_STEP * gain)
        else:
            bound = None
    alpha = 1.0 / gain if gain > 0 else np.inf
    certified = "none" if bound is None else "grid"
    top = np.inf if bound is None else float(np.max(bound))
    alpha_certified = min(1.0 / top, alpha) if certified == "grid" else 0.0
    rebuilt = rebuilt_disk_alpha(rebuild(deltas), skew)
    confirmed = (rebuilt == 0.0) if alpha == 0.0 else abs(rebuilt - alpha) <= CONFIRM_RTOL * alpha
    low, high, phase = disk_range(alpha, skew)
    return WorstCaseDiskMargin(loop=demand, skew=float(skew), alpha=float(alpha),
                               alpha_certified=float(alpha_certified), freq_rad_s=float(frequency),
                               gain_db=(low, high), phase_deg=phase, parameters=tuple(records),
                               rebuilt_alpha=float(rebuilt), confirmed=bool(confirmed), certified=certified)


def breaking(loops: SliceLoops, demand: str) -> Callable[..., control.StateSpace]:
    """``close(plant, extra_inputs, extra_outputs)``: the slice's FCS, mixing and actuators around ``plant``, the
    loop broken at ``demand`` (inputs ``demand`` + extra, outputs ``<demand>_loop`` + extra), as
    :func:`robustlv.control.loops.break_loops` breaks the report's loops."""

    def close(plant, extra_inputs=(), extra_outputs=()):
        return break_loops(assemble_plant(plant, loops.mixing, loops.actuators), loops.fcs, [demand],
                           extra_inputs=list(extra_inputs), extra_outputs=list(extra_outputs))

    return close


def axis_worst_cases(dataset: SliceDataset, axis: str, ifl: IflModel, loops: SliceLoops, omega: np.ndarray,
                     robustness: AxisRobustness, *, skew: float = 0.0, build: Callable[..., control.StateSpace],
                     **build_options: object) -> tuple[WorstCaseDiskMargin, ...]:
    """:func:`worst_case_disk_margin` of each loop of ``axis`` (``pitch``; ``roll`` and ``yaw``) on the slice's
    control layer, the axis's robust-stability blocks and its RS result ``robustness``
    (:class:`robustlv.analysis.AxisRobustness`); the vehicle rebuilt by ``build``."""
    blocks = ifl.delta_blocks(axis)
    wire_inputs = [w for b in blocks for w in b.wire_inputs]
    wire_outputs = [z for b in blocks for z in b.wire_outputs]
    found = []
    for demand in [d for d in AXIS_DEMANDS[axis] if d in loops.demands]:
        close = breaking(loops, demand)
        rebuild = Rebuilder(dataset, ifl.parameters, build=build, close=close, **build_options)
        found.append(worst_case_disk_margin(close(ifl.plant, wire_inputs, wire_outputs), demand, ifl, blocks, omega,
                                            rebuild, skew=skew, rs_upper=robustness.rs_peak.upper,
                                            rs_worst_case=robustness.rs_worst_case))
    return tuple(found)
