"""What a Monte Carlo run says about one slice and axis: unstable samples, margin percentiles, the worst sample,
and whether a robust-stability certificate holds on the samples inside its region.

Percentiles are of the stable samples' margins, each read so that a larger number is a larger margin: the
``"1"`` figure is met by 99 % of them. For ``gain_low_db`` (negative: a gain reduction) that is NumPy's 99th
percentile, for every other figure the 1st; both with NumPy's ``method="lower"`` (an observed sample, also when
some figures are infinite: no crossing).

A robust-stability peak ``mu_u`` of the axis certifies that every combination ``max_i |delta_i| <= 1 / mu_u``
of its parameters keeps the closed loop stable (with ``mu_u < 1`` the whole stated range). A sample inside that
region whose rebuilt closed loop is unstable contradicts the certificate: a bug in the analysis, which the
record flags (``bug``) and the command reports.
"""

import dataclasses

import numpy as np

PERCENTILES = (1, 5, 50)
LOWER_IS_LARGER_MARGIN = ("gain_low_db",)
"""Figures whose margin grows as they decrease (a gain reduction in negative dB)."""
PERCENTILE_METHOD = "lower"
REPORTED_BUGS = 10
"""Contradicting samples kept in the record (the worst first); ``inside_unstable`` counts them all."""


def margin_percentiles(values, figure):
    """``{"1": ..., "5": ..., "50": ...}`` of ``values`` of ``figure``, the margin met by 99, 95 and 50 % of them;
    None when there are no values."""
    values = np.asarray(values, float)
    if not values.size:
        return {str(p): None for p in PERCENTILES}
    sign = -1.0 if figure in LOWER_IS_LARGER_MARGIN else 1.0
    levels = np.percentile(sign * values, PERCENTILES, method=PERCENTILE_METHOD)
    return {str(p): float(sign * v) for p, v in zip(PERCENTILES, levels)}


def worst_sample(samples):
    """The unstable sample of the largest pole real part; without any, the sample of the smallest disk margin."""
    unstable = [s for s in samples if not s.stable]
    if unstable:
        return max(unstable, key=lambda s: (s.max_pole_real, -s.index))
    return min(samples, key=lambda s: (s.disk_alpha, s.index))


@dataclasses.dataclass(frozen=True, kw_only=True)
class CertificateCheck:
    """A robust-stability certificate tried on the Monte Carlo samples of an axis.

    Attributes
    ----------
    rs_upper : float
        The axis's certified robust-stability mu peak (upper bound).
    radius : float
        ``1 / rs_upper``: the certified region ``max_i |delta_i| <= radius``.
    inside : int
        Samples inside it.
    contradicting : tuple of SampleOutcome
        Those among them that are unstable, the largest pole real part first.
    """

    rs_upper: float
    radius: float
    inside: int
    contradicting: tuple

    @property
    def bug(self):
        """A sample inside the certified region is unstable."""
        return bool(self.contradicting)

    @property
    def certifies_robust_stability(self):
        """The region holds the whole stated range (``rs_upper < 1``)."""
        return self.rs_upper < 1.0


def certificate_check(samples, rs_upper):
    """The :class:`CertificateCheck` of ``rs_upper`` on ``samples``; None when there is no certificate
    (``rs_upper`` None, zero or not finite)."""
    if rs_upper is None or not np.isfinite(rs_upper) or rs_upper <= 0:
        return None
    radius = 1.0 / rs_upper
    inside = [s for s in samples if max((abs(d) for d in s.deltas.values()), default=0.0) <= radius]
    contradicting = sorted((s for s in inside if not s.stable), key=lambda s: (-s.max_pole_real, s.index))
    return CertificateCheck(rs_upper=float(rs_upper), radius=float(radius), inside=len(inside),
                            contradicting=tuple(contradicting))
