"""Worst-case parameters: the mu lower bound's perturbation in physical units, checked on the rebuilt vehicle.

The lower bound of a sweep comes with a perturbation ``Delta`` that attains
it at the peak frequency ``w*``: ``det(I - M(j w*) Delta) = 0`` with
``||Delta|| = 1 / mu_lower``. Its real scalar blocks are normalised deltas of
the uncertain parameters; :func:`worst_case` maps them to physical values
(:meth:`robustlv.uncertainty.ParameterUncertainty.values_at`), rebuilds the
real vehicle model there (not the LFT) and closes the nominal flight control
system around it:

* robust stability: the rebuilt loop along the ray ``s Delta`` must lose
  stability at a scale ``s`` no larger than 1 (to the LFT's non-linearity);
* robust performance: the rebuilt loop at ``Delta`` must have a scaled
  gust-to-incidence gain at ``w*`` of at least ``mu_lower`` (to the same
  tolerance), i.e. miss the requirement scaled by ``1 / mu``, or lose
  stability at ``Delta`` scaled by ``1 + tolerance``.
"""

import numpy as np

from robustlv.analysis.loop import largest_pole_real
from robustlv.analysis.records import WorstCase, WorstCaseParameter
from robustlv.mu import frequency_response
from robustlv.uncertainty import REPEATED, upper_lft

SCALE_GRID = np.linspace(0.1, 1.5, 15)
"""Scales of the worst-case ray searched for the first unstable rebuilt loop (then bisected)."""

BISECTIONS = 10
BASE_TOLERANCE = 0.02
"""Tolerance on the rebuilt verdict for an affine model; the axis non-linearity (twice) is added to it."""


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


def tolerance(ifl, blocks):
    """Tolerance of a rebuilt-vehicle verdict: ``BASE_TOLERANCE + 2 max non-linearity`` of the axis parameters."""
    names = {b.parameter for b in blocks}
    return BASE_TOLERANCE + 2.0 * max((ifl.parameter(n).nonlinearity for n in names), default=0.0)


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


def worst_case(kind, sweep, ifl, blocks, loop, rebuild, performance=None):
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
        ``qalpha``, ``qbeta``.
    performance : callable, optional
        ``performance(loop, omega) -> float``: scaled performance gain of a
        rebuilt loop (robust performance only).

    Returns
    -------
    WorstCase or None
        None when the lower bound found no perturbation (``peak_lower`` 0).
    """
    if not sweep.peak_lower > 0:
        return None
    deltas = block_deltas(ifl, blocks, sweep.peak_delta)
    tol = tolerance(ifl, blocks)
    lft_pole = _lft_pole(loop, blocks, sweep.peak_delta) if kind == "stability" else np.nan

    def pole_at(scale):
        return largest_pole_real(rebuild({n: scale * d for n, d in deltas.items()}))

    if kind == "stability":
        scale = destabilising_scale(pole_at)
        pole = pole_at(1.0 + tol)
        gain = None
        verified = scale is not None and scale <= 1.0 + tol
    else:
        rebuilt = rebuild(deltas)
        pole = largest_pole_real(rebuilt)
        scale = None
        gain = performance(rebuilt, sweep.peak_omega) if pole < 0 else np.inf
        # A worst case next to the stability crossing (its gain grows without bound there) may cross on the
        # rebuilt vehicle only a little further out: losing stability within the tolerance also breaks it.
        verified = gain >= sweep.peak_lower * (1.0 - tol) or pole_at(1.0 + tol) >= 0.0
    return WorstCase(kind=kind, frequency_rad_s=float(sweep.peak_omega), size=1.0 / sweep.peak_lower,
                     parameters=physical(ifl, deltas), lft_pole_real=float(lft_pole), rebuilt_pole_real=pole,
                     destabilising_scale=scale, performance_gain=gain, verified=bool(verified))


def performance_gain(loop, omega, output, scaling):
    """``|qalpha or qbeta / gust|`` of ``loop`` at ``omega`` in the scaling of the performance channel."""
    response = frequency_response(loop, [omega])[0]
    g = response[list(loop.output_labels).index(output), list(loop.input_labels).index("gust")]
    return float(abs(g) * scaling.gust_ft_s * scaling.output_factor)
