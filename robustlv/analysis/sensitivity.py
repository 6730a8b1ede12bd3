"""Which uncertain parameter drives a mu peak: the change of the peak when one parameter's range is scaled.

Scaling the range of parameter ``p`` by ``1 + h`` scales its blocks of
``Delta``; in the loop ``w = Delta z`` that is the same as scaling the rows of
``M`` that feed those blocks:

    F_u(M, diag(..., (1 + h) Delta_p, ...)) = F_u(S_p M, Delta),
    S_p = diag(1 + h on the rows of p's blocks, 1 elsewhere).

The peak ``sup_w mu(M(j w))`` changes, to first order, as ``mu`` at the peak
frequency ``w*`` does (the envelope theorem: Danskin 1967, the derivative of
a maximum is the derivative at the maximiser), so each parameter costs one
bound at ``w*``, not a sweep:

    d_peak(p) = mu_upper(S_p M(j w*)) - mu_upper(M(j w*)),   h = SENSITIVITY_STEP,

both bounds from the same :func:`robustlv.mu.mu` call on one stack, so their
difference is not polluted by two different methods. Over a finite step the
peak may also move in frequency; the change at ``w*`` is then a lower
estimate of the peak's change (the new peak is at least the new value at
``w*``). This is the figure MATLAB's ``robstab`` reports as the sensitivity
of the margin to each uncertainty (there per percent of range), here as a
change of mu for ranges ``100 h`` % wider.

mu itself cannot fall when a range widens (``S_p`` commutes with Delta and
``S_p >= I``, so every destabilising ``Delta`` for ``M`` is one of no larger
norm for ``S_p M``); the upper bounds are optimised to a tolerance, so a
parameter that does not drive the peak can show a small negative
``d_peak`` (down to about -0.2 % of the peak on the bundled case at max-Q):
that is the resolution of the ranking.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import control
import numpy as np

from robustlv.mu import ComplexFull, MuOptions, RealScalar, frequency_response, mu
from robustlv.uncertainty import DeltaBlock

SENSITIVITY_STEP = 0.1
"""``h``: each parameter's range is widened by 10 %."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class ParameterSensitivity:
    """The change ``d_peak`` of a mu peak's upper bound when ``parameter``'s range is ``1 + SENSITIVITY_STEP``
    times wider (the others unchanged)."""

    parameter: str
    d_peak: float


def peak_sensitivity(system: control.StateSpace, blocks: Sequence[DeltaBlock], frequency_rad_s: float, *,
                     performance: bool, options: MuOptions) -> tuple[ParameterSensitivity, ...]:
    """Every parameter's ``d_peak`` at the peak frequency, largest first.

    Parameters
    ----------
    system : control.StateSpace
        ``M(s)``: the wire channels of ``blocks`` (in their order) and, when
        ``performance``, the scaled performance channel last.
    blocks : sequence of DeltaBlock
        The real scalar blocks, one or more per parameter.
    frequency_rad_s : float
        ``w*``, the frequency of the sweep's peak.
    performance : bool
        Robust performance: a 1x1 complex block closes the last channel.
    options : MuOptions
    """
    structure = [RealScalar(b.size) for b in blocks] + ([ComplexFull(1, 1)] if performance else [])
    matrix = frequency_response(system, [frequency_rad_s])[0]
    rows, offset = {}, 0
    for block in blocks:
        rows.setdefault(block.parameter, []).extend(range(offset, offset + block.size))
        offset += block.size
    stack = [matrix]
    for indices in rows.values():
        scaled = matrix.copy()
        scaled[indices, :] *= 1.0 + SENSITIVITY_STEP
        stack.append(scaled)
    upper = np.atleast_1d(mu(np.stack(stack), structure, options=options).upper)
    found = [ParameterSensitivity(parameter=name, d_peak=float(upper[k + 1] - upper[0]))
             for k, name in enumerate(rows)]
    return tuple(sorted(found, key=lambda s: -s.d_peak))
