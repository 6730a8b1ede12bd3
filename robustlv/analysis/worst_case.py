"""Worst-case parameters: the mu lower bound's perturbation in physical units, checked on the rebuilt vehicle.

The lower bound of a sweep comes with a perturbation ``Delta`` that attains
it at the peak frequency ``w*``: ``det(I - M(j w*) Delta) = 0`` with
``||Delta|| = 1 / mu_lower``. Its real scalar blocks are normalised deltas of
the uncertain parameters; :func:`worst_case` maps them to physical values
(:meth:`robustlv.uncertainty.ParameterUncertainty.values_at`), rebuilds the
real vehicle model there (not the LFT) and closes the nominal flight control
system around it:

* robust stability: the rebuilt loop along the ray ``s Delta`` must lose
  stability at a scale ``s`` within ``CONFIRM_TOLERANCE`` (0.5 %) of 1: the
  vehicle, not only its LFT, is destabilised at ``1 / mu_lower``;
* robust performance: the rebuilt loop at ``Delta`` must have a scaled
  gust-to-incidence gain of at least ``mu_lower`` (within the same
  tolerance) at its peak over frequency, i.e. miss the requirement scaled by
  ``1 / mu`` (an H-infinity requirement, ``sup_w |T22(j w)| < 1``), or lose
  stability at ``Delta`` scaled by ``1 + tolerance``. The peak, not the gain
  at ``w*``: a lightly damped mode that the LFT puts at ``w*`` sits a
  fraction of a percent away on the rebuilt vehicle, and the gain at ``w*``
  alone then falls far below the peak it still has.

The LFT is exact in each parameter alone (:mod:`robustlv.uncertainty.ifl`)
but not in products of parameters, so the rebuilt vehicle may confirm a
worst case only a little beyond the tolerance (at max-Q on the bundled case:
1.6 % along the RP worst case); the tolerance covers the bisection and
rounding, and such a case is reported as not confirmed. Then, for robust
stability, :func:`vehicle_worst_case` searches the rebuilt vehicle itself
from that point for a smaller destabilising combination: its size is the
attained lower bound for the vehicle (``1 / size`` a lower bound of the
vehicle's mu), whatever the LFT says.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import control
import numpy as np

from robustlv.analysis.loop import largest_pole_real
from robustlv.analysis.records import WorstCase, WorstCaseParameter
from robustlv.mu import MuSweep
from robustlv.uncertainty import REPEATED, DeltaBlock, IflModel, upper_lft

SCALE_GRID = np.linspace(0.1, 1.5, 15)
"""Scales of the worst-case ray searched for the first unstable rebuilt loop (then bisected)."""

BISECTIONS = 12
CONFIRM_TOLERANCE = 0.005
"""A worst case is confirmed when the rebuilt vehicle loses stability within 0.5 % of its size."""
SEARCH_STEPS = (0.5, 0.125)
"""Steps on one normalised delta (as a fraction of the largest) of the vehicle's own worst-case search."""


def block_deltas(ifl, blocks, delta):
    """Normalised delta of each parameter of ``blocks`` from a block-diagonal ``Delta`` of a lower bound.

    With the repeated convention each block is one parameter; with the
    independent one a parameter takes the delta of its wire of largest
    singular value (the direction the physical parameter moves the model most).
    """
    out, offset, strongest = {}, 0, {}
    for block in blocks:
        value = float(np.real(delta[offset, offset]))
        offset += block.size
        parameter = ifl.parameter(block.parameter)
        if ifl.convention == REPEATED:
            out[block.parameter] = value
            continue
        sigma = parameter.singular_values[parameter.wire_inputs.index(block.wire_inputs[0])]
        if sigma > strongest.get(block.parameter, -1.0):
            strongest[block.parameter] = sigma
            out[block.parameter] = value
    return out


def physical(ifl, deltas):
    """The :class:`WorstCaseParameter` records of ``deltas``."""
    records = []
    for name, delta in deltas.items():
        p = ifl.parameter(name)
        records.append(WorstCaseParameter(name=name, field=p.field, unit=p.unit, delta=delta,
                                          nominal=tuple(v for _, v in p.nominal), value=p.values_at(delta)))
    return tuple(records)


def _lft_pole(loop, blocks, delta):
    wp = [w for b in blocks for w in b.wire_inputs]
    zp = [z for b in blocks for z in b.wire_outputs]
    return largest_pole_real(upper_lft(loop, np.real(delta[: len(wp), : len(zp)]), wp, zp))


def destabilising_scale(rebuilt_pole, grid=SCALE_GRID, bisections=BISECTIONS):
    """Smallest scale ``s`` on ``grid`` (bisected) where ``rebuilt_pole(s) >= 0``; None if none."""
    previous = 0.0
    for s in grid:
        if rebuilt_pole(s) >= 0.0:
            low, high = previous, s
            for _ in range(bisections):
                mid = 0.5 * (low + high)
                low, high = (low, mid) if rebuilt_pole(mid) >= 0.0 else (mid, high)
            return float(high)
        previous = s
    return None


def worst_case(kind: str, sweep: MuSweep, ifl: IflModel, blocks: Sequence[DeltaBlock], loop: control.StateSpace,
               rebuild: Callable[[Mapping[str, float]], control.StateSpace],
               performance: Callable[[control.StateSpace, float], float] | None = None) -> WorstCase | None:
    """The worst case of a robust stability (``kind="stability"``) or performance sweep.

    Parameters
    ----------
    kind : {"stability", "performance"}
    sweep : robustlv.mu.MuSweep
        Its ``peak_delta`` is block-diagonal over ``blocks`` (then, for
        performance, the 1x1 performance block).
    ifl : IflModel
    blocks : tuple of DeltaBlock
    loop : control.StateSpace
        Closed loop with every wire (unscaled).
    rebuild : callable
        ``rebuild(deltas) -> control.StateSpace``: the rebuilt vehicle's closed
        loop at the normalised parameter deltas, inputs ``gust``, outputs
        ``qalpha``, ``qbeta``; its ``largest_pole_real(deltas)`` is used for
        the stability searches when it has one
        (:class:`robustlv.analysis.rebuilt.Rebuilder`).
    performance : callable, optional
        ``performance(loop) -> float``: scaled performance gain of a stable
        rebuilt loop at its peak over frequency (robust performance only).

    Returns
    -------
    WorstCase or None
        None when the lower bound found no perturbation (``peak_lower`` 0).
    """
    if not sweep.peak_lower > 0:
        return None
    deltas = block_deltas(ifl, blocks, sweep.peak_delta)
    tol = CONFIRM_TOLERANCE
    lft_pole = _lft_pole(loop, blocks, sweep.peak_delta) if kind == "stability" else np.nan
    pole_of = getattr(rebuild, "largest_pole_real", None) or (lambda d: largest_pole_real(rebuild(d)))

    def pole_at(scale):
        return pole_of({n: scale * d for n, d in deltas.items()})

    vehicle = None
    if kind == "stability":
        scale = destabilising_scale(pole_at)
        pole = pole_at(1.0 + tol)
        gain = None
        verified = scale is not None and abs(scale - 1.0) <= tol
        if scale is not None:
            vehicle = vehicle_worst_case(pole_of, {n: scale * d for n, d in deltas.items()})
    else:
        rebuilt = rebuild(deltas)
        pole = largest_pole_real(rebuilt)
        gain = performance(rebuilt) if pole < 0 else np.inf
        # A worst case next to the stability crossing (its gain grows without bound there) may cross on the
        # rebuilt vehicle only a little further out: losing stability within the tolerance also breaks it.
        scale = destabilising_scale(pole_at)
        verified = gain >= sweep.peak_lower * (1.0 - tol) or (scale is not None and scale <= 1.0 + tol)
    return WorstCase(kind=kind, frequency_rad_s=float(sweep.peak_omega), size=1.0 / sweep.peak_lower,
                     parameters=physical(ifl, deltas), lft_pole_real=float(lft_pole), rebuilt_pole_real=pole,
                     destabilising_scale=scale, performance_gain=gain, verified=bool(verified),
                     vehicle_size=None if vehicle is None else vehicle[0],
                     vehicle_parameters=() if vehicle is None else physical(ifl, vehicle[1]))


def vehicle_worst_case(largest_pole_real_at, start):
    """The rebuilt vehicle's own smallest destabilising combination, searched from ``start`` (destabilising).

    Minimises the size ``rho(u)`` (largest ``|delta|``) at which the rebuilt loop first loses stability along
    a direction ``u`` (``max |u_i| = 1``) by coordinate steps of ``SEARCH_STEPS`` on ``u``, each accepted when
    the loop is already unstable at ``0.9999 rho`` along the new direction and then bisected. Returns
    ``(size, deltas)`` of a combination whose rebuilt loop has a pole of real part ``>= 0``.
    """
    names = list(start)
    size = max(abs(d) for d in start.values())
    u = np.array([start[n] / size for n in names])

    def unstable(direction, radius):
        return largest_pole_real_at({n: float(radius * d) for n, d in zip(names, direction)}) >= 0.0

    for step in SEARCH_STEPS:
        for k in range(len(names)):
            for move in (-step, step):
                trial = u.copy()
                trial[k] = np.clip(trial[k] + move, -1.0, 1.0)
                top = np.abs(trial).max()
                if top == 0.0:
                    continue
                trial /= top
                if not unstable(trial, 0.9999 * size):
                    continue
                low, high = 0.0, 0.9999 * size
                for _ in range(BISECTIONS):
                    mid = 0.5 * (low + high)
                    low, high = (low, mid) if unstable(trial, mid) else (mid, high)
                u, size = trial, high
    return float(size), {n: float(size * d) for n, d in zip(names, u)}


def performance_gain(loop, output, scaling):
    """``sup_w |qalpha or qbeta / gust|`` of a stable ``loop``, in the scaling of the performance channel.

    The peak over frequency is the H-infinity norm of the single channel,
    computed by slycot ``ab13dd`` (python-control ``linfnorm``: the
    Bruinsma-Steinbuch bisection on the imaginary-axis eigenvalues of the
    Hamiltonian, so exact to its tolerance, not gridded).
    """
    channel = loop[list(loop.output_labels).index(output), list(loop.input_labels).index("gust")]
    peak, _ = control.linfnorm(channel)
    return float(peak * scaling.gust_ft_s * scaling.output_factor)
