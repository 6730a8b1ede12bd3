"""Disk margins of a broken loop: each loop alone and all loops of an axis at once.

The disk margin alpha of a loop transfer L (negative feedback) with skew
sigma is ``1 / sup_w mu(S + (sigma - 1) / 2 I)``, ``S = (I + L)^-1`` (mu over
one complex scalar per loop; for one loop the magnitude itself). Every
multiplicative gain and phase change ``f`` of each loop inside the disk::

    D(alpha, sigma) = { (1 + (1 - sigma) delta / 2) / (1 - (1 + sigma) delta / 2) : |delta| < alpha }

keeps the closed loop stable; the disk meets the real axis at
``gamma_min = (1 - alpha (1 - sigma) / 2) / (1 + alpha (1 + sigma) / 2)`` and
``gamma_max = (1 + alpha (1 - sigma) / 2) / (1 - alpha (1 + sigma) / 2)``
(the gain range guaranteed) and guarantees the phase
``arccos((1 + gamma_min gamma_max) / (gamma_min + gamma_max))``. Seiler,
Packard and Gahinet, "An introduction to disk margins", IEEE Control
Systems Magazine 40(5), 2020. The sweep is python-control's ``disk_margins``
computed on the modal frequency response of the loop
(:func:`robustlv.control.margins.frequency_response`: one eigen-decomposition
for the whole grid instead of python-control's solve per frequency), the
multi-loop mu bounded by slycot's ab13md as python-control does; the tests
check it against ``control.disk_margins`` itself.
"""

from __future__ import annotations

import dataclasses

import control
import numpy as np
from numpy.typing import ArrayLike
from slycot import ab13md

from robustlv.control.margins import frequency_response

MARGIN_REFINE_POINTS = 81


@dataclasses.dataclass(frozen=True, kw_only=True)
class DiskMargin:
    """The disk margin of one loop or of several loops at once.

    Attributes
    ----------
    loop : str
        The demand of a single loop, or the demands joined by ``+`` (multi-loop).
    alpha : float
        Disk size (+inf: no frequency limits it).
    skew : float
    freq_rad_s : float
        Where the smallest disk is.
    gain_db : tuple of float
        ``(low, high)``: the guaranteed gain range, 20 log10 of ``gamma_min`` and ``gamma_max``.
    phase_deg : float
        The guaranteed phase change, either way.
    """

    loop: str
    alpha: float
    skew: float
    freq_rad_s: float
    gain_db: tuple
    phase_deg: float


def disk_range(alpha, skew=0.0):
    """``(gain_low_db, gain_high_db, phase_deg)`` that a disk of size ``alpha`` and skew ``skew`` guarantees.

    When ``alpha (1 + skew) / 2 >= 1`` the disk is the half-plane ``Re f > gamma_min`` (or beyond): no upper gain
    limit, and the phase ``arccos(gamma_min)``; ``alpha`` 0 (no disk) guarantees no gain and no phase.
    """
    low = (1 - alpha * (1 - skew) / 2) / (1 + alpha * (1 + skew) / 2)
    low_db = float(20 * np.log10(low)) if low > 0 else -np.inf
    denominator = 1 - alpha * (1 + skew) / 2
    if denominator <= 0:
        return low_db, np.inf, float(np.degrees(np.arccos(np.clip(low, -1.0, 1.0))))
    high = (1 + alpha * (1 - skew) / 2) / denominator
    cosine = (1 + low * high) / (low + high)
    phase = 0.0 if cosine >= 1 else (float(np.degrees(np.arccos(cosine))) if cosine > -1 else np.inf)
    return low_db, float(20 * np.log10(high)), phase


def disk_alphas(loop, omega, skew=0.0):
    """alpha(w) = 1 / mu(S(j w) + (skew - 1) / 2 I) on ``omega`` (one complex scalar per loop)."""
    response = frequency_response(loop, omega)
    n = response.shape[1]
    if response.shape[2] != n:
        raise ValueError(f"disk margin: found a {n}x{response.shape[2]} loop; expected a square loop transfer")
    eye = np.eye(n)
    balanced = np.linalg.inv(eye[None] + response) + 0.5 * (skew - 1.0) * eye[None]
    if n == 1:
        return 1.0 / np.abs(balanced[:, 0, 0])
    return 1.0 / _largest_mu(balanced)


def _largest_mu(matrices):
    """mu upper bounds (ab13md, one complex scalar per loop) where they can set the largest over the grid.

    ``mu <= sigma_max``: the frequencies are visited by decreasing ``sigma_max`` and ab13md stops once
    ``sigma_max`` falls below the largest mu found; elsewhere the value returned is ``sigma_max`` capped at that
    largest mu, an upper bound that does not change the maximum.
    """
    n = matrices.shape[1]
    blocks, kinds = np.ones(n, dtype=int), np.full(n, 2, dtype=int)
    sigma = np.linalg.norm(matrices, ord=2, axis=(1, 2))
    mu = sigma.copy()
    best = 0.0
    for i in np.argsort(-sigma):
        if sigma[i] <= best:
            break
        mu[i] = ab13md(matrices[i], blocks, kinds)[0]
        best = max(best, mu[i])
    return np.minimum(mu, max(best, np.finfo(float).tiny))


def disk_margin(loop: control.StateSpace, omega: ArrayLike, *, skew: float = 0.0,
                name: str | None = None) -> DiskMargin:
    """The :class:`DiskMargin` of a square loop transfer matrix on ``omega``, refined around its minimum.

    Parameters
    ----------
    loop : control.StateSpace
        L, negative-feedback convention (e.g. :func:`robustlv.analysis.broken_loop`); SISO for a
        loop-at-a-time margin, MIMO for the simultaneous one.
    omega : array_like
        Frequencies (rad/s) that resolve the loop's lightly damped modes.
    skew : float
    name : str, optional
        Default: the loop's inputs joined by ``+``.
    """
    omega = np.unique(np.asarray(omega, float))
    alpha = disk_alphas(loop, omega, skew)
    i = int(np.argmin(alpha))
    near = np.linspace(omega[max(i - 1, 0)], omega[min(i + 1, omega.size - 1)], MARGIN_REFINE_POINTS)
    fine = disk_alphas(loop, near, skew)
    if fine.min() < alpha[i]:
        w, a = float(near[np.argmin(fine)]), float(fine.min())
    else:
        w, a = float(omega[i]), float(alpha[i])
    low, high, phase = disk_range(a, skew)
    return DiskMargin(loop=name or "+".join(loop.input_labels), alpha=a, skew=float(skew), freq_rad_s=w,
                      gain_db=(low, high), phase_deg=phase)
