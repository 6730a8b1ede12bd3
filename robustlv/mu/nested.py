"""Robust stability and robust performance peaks: sharpened by the ray search, consistent with each other.

A sweep's lower bound comes from frequency-domain searches at a few frequencies; the ray search of
the state-space model (:func:`robustlv.mu.ray_lower_bound`) sees every frequency at once, so
:func:`ray_seeded_sweep` runs it first and hands its perturbation to the sweep.

The robust-stability problem is the principal sub-problem of the robust-performance one: with
``M = [[M11, M12], [M21, M22]]`` and ``Delta_RP = diag(Delta, Delta_p)``, ``Delta_p = 0`` gives
``det(I - M Delta_RP) = det(I - M11 Delta)``, so at every frequency

    mu_RS(M11(j w)) <= mu_RP(M(j w)).

Two sweeps refine their peaks on their own frequencies, and a narrow spike that one finds can
fall between the other's points; then the RS lower bound could exceed the RP upper bound, which
no true pair of curves does. :func:`nested_sweeps` evaluates each sweep at the other's peak
frequencies and gives RP the RS perturbation (padded with ``Delta_p = 0``) when that one is
larger, so ``rs.peak_lower <= rp.peak_lower`` and ``rp.peak_upper >= rs.peak_lower``. The other
way, an RP worst case with a small performance block lies next to a stability crossing: the RS
local search starts from its real blocks near its frequency. And where both sweeps evaluated a
frequency, an RS upper bound above RP's is lowered to it (on the bundled T140 the RS peak upper
bound was 0.870 against RP's 0.864).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.mu.blocks import BlockStructure
from robustlv.mu.bounds import mu
from robustlv.mu.frequency_response import frequency_response, response_function
from robustlv.mu.lower_ray import RayBound, ray_lower_bound
from robustlv.mu.lower_search import local_search
from robustlv.mu.options import MuOptions
from robustlv.mu.sweep import MuSweep, mu_sweep
from robustlv.mu.upper_box import box_tightened

RP_START_BRACKET = 0.05
"""Relative half-width of the frequency interval searched from the RP worst case's real blocks."""


def with_frequencies(sweep: MuSweep, system: control.StateSpace, blocks: Sequence, omegas: ArrayLike,
                     options: MuOptions) -> MuSweep:
    """``sweep`` with certified bounds added at ``omegas`` (rad/s) and its peaks updated; an upper bound above the
    sweep's peak is lowered to it where the box branch and bound certifies that (as the sweep's own are)."""
    omegas = np.array(sorted(set(float(w) for w in omegas) - set(sweep.evaluated_omega.tolist())))
    if omegas.size == 0:
        return sweep
    response = frequency_response(system, omegas)
    bounds = mu(response, blocks, options=options)
    # The sweep's own upper bounds went through the box branch and bound down to its peak; so do these, each
    # from the partition of the nearest frequency the sweep certified.
    upper = box_tightened(bounds.structure, response, np.atleast_1d(bounds.upper), sweep.peak_upper, options,
                          omegas, sweep.box_partitions)
    lower = np.atleast_1d(bounds.lower)
    all_omega = np.concatenate([sweep.evaluated_omega, omegas])
    order = np.argsort(all_omega, kind="stable")
    changes = dict(evaluated_omega=all_omega[order],
                   evaluated_upper=np.concatenate([sweep.evaluated_upper, upper])[order],
                   evaluated_lower=np.concatenate([sweep.evaluated_lower, lower])[order])
    top = int(np.argmax(upper))
    # A sweep certified on the whole axis keeps its covering's bound: a looser bound at a point does not raise it.
    if upper[top] > sweep.peak_upper and sweep.certified != "axis":
        changes.update(peak_upper=float(upper[top]), peak_upper_omega=float(omegas[top]))
    sweep = dataclasses.replace(sweep, **changes)
    best = int(np.argmax(lower))
    if lower[best] > sweep.peak_lower:
        delta = bounds.delta if bounds.delta.ndim == 3 else bounds.delta[None]
        sweep = sweep.with_peak_lower(lower[best], omegas[best], delta[best])
    return sweep


def ray_seeded_sweep(system: control.StateSpace, blocks: Sequence, omega: ArrayLike, options: MuOptions,
                     starts: Sequence[np.ndarray] = (), stability: RayBound | None = None) -> tuple[MuSweep, RayBound]:
    """:func:`robustlv.mu.mu_sweep` of ``system`` seeded with the ray search's lower bound; returns the sweep
    and the ray bound.

    The ray search runs first (``starts``: perturbations to start it from; ``stability``: for robust
    performance, the ray bound of the robust-stability sweep, whose real search it then reuses), and its
    perturbation, verified again by the sweep, prunes the sweep's peak search and is its peak lower bound
    when larger than the sweep's own.
    """
    bound = ray_lower_bound(system, blocks, omega=omega, starts=starts, seed=options.seed, stability=stability)
    known = (bound.lower, bound.omega, bound.delta) if bound.lower > 0 else None
    return mu_sweep(system, blocks, omega, options=options, known_lower=known), bound


def padded_delta(delta: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """``diag(delta, 0)``: the RS perturbation as an RP one with no performance perturbation."""
    out = np.zeros(shape, dtype=complex)
    out[: delta.shape[0], : delta.shape[1]] = delta
    return out


def _from_performance_worst_case(rs, rp, rs_system, rs_blocks, options):
    """``rs`` with the local search on (parameters, frequency) started at the RP worst case's real blocks.

    An RP perturbation with a small performance block sits next to a stability crossing, which the
    search from its real blocks (no performance perturbation), within ``RP_START_BRACKET`` of its
    frequency, reaches; a larger verified RS bound replaces the peak (its frequency is evaluated too).
    """
    if not rp.peak_lower > 0 or not 0 < rp.peak_omega < np.inf:
        return rs
    structure = BlockStructure.from_blocks(list(rs_blocks))
    rows, cols = structure.delta_shape
    start = np.diag(np.real(np.diag(rp.peak_delta)[:min(rows, cols)])).astype(complex)
    response = response_function(rs_system)
    value, delta, omega = local_search(structure, lambda w: response(np.array([w]))[0], [start],
                                       omega_bracket=((1 - RP_START_BRACKET) * rp.peak_omega,
                                                      (1 + RP_START_BRACKET) * rp.peak_omega),
                                       omega_start=rp.peak_omega)
    if value <= rs.peak_lower:
        return rs
    rs = with_frequencies(rs, rs_system, rs_blocks, [omega], options)
    if value <= rs.peak_lower:
        return rs
    return rs.with_peak_lower(value, omega, delta)


def nested_sweeps(rs: MuSweep, rp: MuSweep, rs_system: control.StateSpace, rp_system: control.StateSpace,
                  rs_blocks: Sequence, rp_blocks: Sequence, options: MuOptions) -> tuple[MuSweep, MuSweep]:
    """The RS and RP sweeps, each evaluated at the other's peak frequencies, RS searched from the RP worst
    case, RP's lower bound at least RS's, RS's upper bound at most RP's wherever both evaluated.

    Parameters
    ----------
    rs, rp : MuSweep
    rs_system, rp_system : control.StateSpace
        ``M11`` and ``M``.
    rs_blocks, rp_blocks : sequence of blocks
        The RS structure and the RP structure (the RS blocks then the performance block).
    options : MuOptions

    Returns
    -------
    tuple of MuSweep
    """
    rs = with_frequencies(rs, rs_system, rs_blocks, [rp.peak_omega, rp.peak_upper_omega], options)
    rs = _from_performance_worst_case(rs, rp, rs_system, rs_blocks, options)
    rp = with_frequencies(rp, rp_system, rp_blocks, [rs.peak_omega, rs.peak_upper_omega], options)
    if rs.peak_lower > rp.peak_lower:
        rp = rp.with_peak_lower(rs.peak_lower, rs.peak_omega,
                                padded_delta(rs.peak_delta, BlockStructure.from_blocks(rp_blocks).delta_shape))
    return _capped_by_performance(rs, rp), rp


def _capped_by_performance(rs, rp):
    """``rs`` with its upper bound lowered to RP's at every frequency both evaluated (``mu_RS <= mu_RP``
    there, so a certified RP bound is an RS bound), never below RS's own lower bound there; its peak
    upper bound is then the largest over its frequencies again; for a sweep certified on the whole axis, the
    smaller of its covering's bound and RP's (an RP covering bounds ``mu_RS`` at every frequency too)."""
    rp_upper = {}
    for w, up in zip(rp.evaluated_omega.tolist(), rp.evaluated_upper.tolist()):
        rp_upper[w] = min(up, rp_upper.get(w, np.inf))
    cap = np.array([rp_upper.get(w, np.inf) for w in rs.evaluated_omega.tolist()])
    evaluated = np.maximum(np.minimum(rs.evaluated_upper, cap), rs.evaluated_lower)
    grid_cap = np.array([rp_upper.get(w, np.inf) for w in rs.omega.tolist()])
    grid = np.maximum(np.minimum(rs.upper, grid_cap), rs.lower)
    top = int(np.argmax(evaluated))
    peak_upper, peak_upper_omega = float(evaluated[top]), float(rs.evaluated_omega[top])
    if rs.certified == "axis":
        peak_upper, peak_upper_omega = rs.peak_upper, rs.peak_upper_omega
        if rp.certified == "axis" and rp.peak_upper < peak_upper:
            peak_upper, peak_upper_omega = rp.peak_upper, rp.peak_upper_omega
    return dataclasses.replace(rs, upper=grid, evaluated_upper=evaluated, peak_upper=peak_upper,
                               peak_upper_omega=peak_upper_omega)
