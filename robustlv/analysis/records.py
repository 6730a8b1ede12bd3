"""Frozen result records of the robustness analysis, as the report layer reads them.

Every frequency is in rad/s, every mu value dimensionless. The records hold
figures, not verdicts: pass and fail are decided once, by
``robustlv.report.verdict``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.analysis.region_check import RegionCheck


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class Curve:
    """Bounds over frequency: ``lower <= value <= upper`` at each ``omega``."""

    omega: np.ndarray
    upper: np.ndarray
    lower: np.ndarray


@dataclasses.dataclass(frozen=True, kw_only=True)
class Peak:
    """The largest upper bound of a curve, refined between grid points.

    ``certified`` is ``"axis"`` when ``upper`` bounds mu at every frequency (a covering of ``[0, inf]`` by
    ``intervals`` certified intervals, :func:`robustlv.mu.mu_sweep`), ``"grid"`` when only at the frequencies
    evaluated.
    """

    upper: float
    lower: float
    frequency_rad_s: float
    certified: str = "grid"
    intervals: int = 0

    @property
    def margin(self) -> float:
        """``1 / upper``: how many times the stated uncertainty the loop is certified for."""
        return 1.0 / self.upper if self.upper > 0 else np.inf


@dataclasses.dataclass(frozen=True, kw_only=True)
class WorstCaseParameter:
    """One parameter of a worst-case combination, in physical units."""

    name: str
    field: str
    unit: str
    delta: float
    nominal: tuple
    value: tuple


@dataclasses.dataclass(frozen=True, kw_only=True)
class WorstCase:
    """The lower bound's perturbation at the peak, mapped back to the vehicle and checked on it.

    Attributes
    ----------
    kind : str
        ``"stability"`` (robust stability) or ``"performance"`` (robust performance).
    frequency_rad_s : float
        Where the lower bound's perturbation acts.
    size : float
        ``||Delta||`` of the parameter part, ``1 / mu_lower``.
    parameters : tuple of WorstCaseParameter
        Every parameter of the axis at its worst-case value (delta scaled to ``size``).
    lft_pole_real : float
        Largest real part of the closed-loop poles of the LFT closed with the
        perturbation (0 to rounding: a pole on the imaginary axis).
    rebuilt_pole_real : float
        The same for the rebuilt (non-LFT) vehicle: at ``Delta`` scaled just
        beyond its size (by 1 + the verdict tolerance) for stability, at
        ``Delta`` for performance.
    destabilising_scale : float or None
        Smallest factor on ``Delta`` (bisection, 1 = the lower bound's size) that
        makes the rebuilt closed loop unstable (for a performance case: how
        close its worst case lies to a loss of stability); None when no factor
        up to ``1.5`` does.
    performance_gain : float or None
        Scaled gust-to-incidence gain of the rebuilt closed loop at its peak
        over frequency (robust performance; infinite when the rebuilt loop is
        unstable at ``Delta``); the requirement scaled by ``1 / mu`` is missed
        when it reaches ``mu_lower``.
    verified : bool
        The rebuilt vehicle confirms the bound: unstable from a scale within
        0.5 % of 1 (stability), or a performance gain at least ``mu_lower``
        within 0.5 % or a loss of stability at ``Delta`` scaled by 1.005
        (performance).
    vehicle_size : float or None
        Robust stability: the size (largest ``|delta|``) of the rebuilt
        vehicle's own worst case, searched on the rebuilt model from this one;
        ``1 / vehicle_size`` is the attained lower bound of mu for the vehicle.
        None for performance or when the rebuilt loop did not lose stability.
    vehicle_parameters : tuple of WorstCaseParameter
        That combination in physical units.
    """

    kind: str
    frequency_rad_s: float
    size: float
    parameters: tuple
    lft_pole_real: float
    rebuilt_pole_real: float
    destabilising_scale: float | None
    performance_gain: float | None
    verified: bool
    vehicle_size: float | None = None
    vehicle_parameters: tuple = ()


@dataclasses.dataclass(frozen=True, kw_only=True)
class WorstCaseDiskMargin:
    """The smallest disk margin of one loop over the parameter box, attained and certified
    (:mod:`robustlv.analysis.worst_disk`).

    Attributes
    ----------
    loop : str
        The demand at which the loop is broken.
    skew : float
    alpha : float
        Disk margin of the loop at the attained worst case ``parameters`` (0: they destabilise it): an upper
        bound of the worst case, exact for that combination.
    alpha_certified : float
        Certified lower bound: every combination of the box has a disk margin of at least this, at the
        frequencies evaluated (0 when robust stability is not certified).
    freq_rad_s : float
        Where the attained worst case's disk is smallest (the RS worst case's frequency for alpha 0).
    gain_db, phase_deg
        The gain range ``(low, high)`` and phase that ``alpha`` guarantees (:func:`robustlv.analysis.disk.disk_range`).
    parameters : tuple of WorstCaseParameter
        The worst case in physical units.
    rebuilt_alpha : float
        Disk margin of the rebuilt vehicle's loop at ``parameters`` (0 when it closes unstably).
    confirmed : bool
        ``rebuilt_alpha`` within 2 % of ``alpha`` (both 0 for a destabilising case).
    certified : str
        ``"grid"`` when ``alpha_certified`` holds at every frequency evaluated, ``"none"`` when no bound is
        certified (``alpha_certified`` 0).
    """

    loop: str
    skew: float
    alpha: float
    alpha_certified: float
    freq_rad_s: float
    gain_db: tuple
    phase_deg: float
    parameters: tuple
    rebuilt_alpha: float
    confirmed: bool
    certified: str


@dataclasses.dataclass(frozen=True, kw_only=True)
class SamplingCheck:
    """Random parameter combinations inside the certified region, rebuilt and closed.

    ``radius`` is the largest ``|delta|`` sampled per parameter
    (just below ``1 / mu_upper``); ``max_pole_real`` the largest real part of
    any sample's closed-loop poles.
    """

    samples: int
    radius: dict
    max_pole_real: float

    @property
    def all_stable(self) -> bool:
        return self.max_pole_real < 0.0


@dataclasses.dataclass(frozen=True, kw_only=True)
class OneAtATimeCheck:
    """Every parameter alone at each end of its range (delta = -1, +1), rebuilt and closed.

    ``max_pole_real`` maps ``(parameter name, delta)`` to the largest real part of
    the rebuilt closed loop's poles. Any non-negative entry disproves robust
    stability on its own, whatever the mu bounds say.
    """

    max_pole_real: dict

    @property
    def destabilising(self) -> tuple[tuple[str, float], ...]:
        """The ``(parameter, delta)`` ends that make the rebuilt loop unstable."""
        return tuple(key for key, pole in self.max_pole_real.items() if pole >= 0.0)


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class AxisRobustness:
    """Nominal performance, robust stability and robust performance of one axis.

    ``nominal_performance`` is ``sigma_max`` of the scaled gust-to-incidence
    response (``gust`` times the design gust speed in, ``alpha`` or ``beta``
    divided by the allowed incidence out); ``robust_stability`` is mu of the
    uncertainty channels with one real scalar block per parameter;
    ``robust_performance`` adds a full complex block on the performance channel;
    ``margins`` the classical and disk margins of the axis's full loops
    (:class:`robustlv.analysis.margins.AxisMargins`) when they were asked for;
    ``region_check`` is the certified region sampled on the rebuilt vehicle
    (:mod:`robustlv.analysis.region_check`; None when not run);
    ``rs_sensitivity`` and ``rp_sensitivity`` rank the parameters by how much
    each drives the RS and RP peaks
    (:class:`robustlv.analysis.ParameterSensitivity`, largest first; None when not computed).
    Whether the axis passes is the verdict's (``robustlv.report.verdict``),
    against the design's limits and waivers.
    """

    axis: str
    parameters: tuple
    block_sizes: tuple
    nominal_performance: Curve
    robust_stability: Curve
    robust_performance: Curve
    np_peak: Peak
    rs_peak: Peak
    rp_peak: Peak
    rs_worst_case: WorstCase | None
    rp_worst_case: WorstCase | None
    margins: object = None
    region_check: RegionCheck | None = None
    rs_sensitivity: tuple | None = ()
    rp_sensitivity: tuple | None = ()


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class SliceRobustness:
    """The robustness of one time slice.

    ``parameters`` holds the IFL extraction report of every uncertain
    parameter (:class:`robustlv.uncertainty.ParameterUncertainty`: rank,
    singular values, non-linearity); ``closed_loop_poles_real`` the largest
    real part of the nominal closed-loop poles; ``one_at_a_time`` the
    rebuilt vehicle with each parameter alone at each end of its range.
    """

    slice_name: str
    scale_uncertainty: float
    gust_ft_s: float
    incidence_max_rad: float
    closed_loop_poles_real: float
    parameters: tuple
    axes: dict
    sampling: SamplingCheck | None
    one_at_a_time: OneAtATimeCheck | None = None
