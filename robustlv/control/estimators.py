"""Angle-of-attack and sideslip estimators from the accelerometers (reference document sections 2.2.4, 6.5, 6.6)."""

import dataclasses

from robustlv.control.filters import gain_block, integrator, notch
from robustlv.control.signals import connect


@dataclasses.dataclass(frozen=True)
class IncidenceEstimator:
    """An estimator of ``alpha`` (or ``beta``) that solves the normal (lateral) acceleration equation.

    The accelerometer reads ``a = N_i x + sum_k N_k delta_k`` (ft/s^2) with x the
    incidence and delta_k the gimbal angles of the plane. The estimate is
    driven in closed loop to satisfy it::

        x_est' = G notch(s) (a - N_i x_est - sum_k N_k delta_k),   G = bandwidth / N_i

    so that x_est follows the solution of the equation with a first-order lag
    of ``bandwidth_rad_s``; the notch at the slosh frequency keeps the slosh
    part of the accelerometer signal out of the estimate.

    Attributes
    ----------
    incidence : str
        ``"alpha"`` or ``"beta"``; the output is ``<incidence>_est`` (rad).
    accelerometer : str
        Input signal of the accelerometer (``acc_z``, ``acc_y``), ft/s^2.
    incidence_coefficient : float
        N_i, ft/s^2 per rad of incidence.
    deflection_coefficients : tuple of (str, float)
        (gimbal signal, N_k in ft/s^2 per rad) pairs.
    bandwidth_rad_s : float
        Estimator bandwidth, rad/s.
    notch_frequency_rad_s : float
        Notch centre (rad/s); 0 for no notch.
    notch_zero_damping, notch_pole_damping : float
        Damping ratios of the notch zeros and poles.
    """

    incidence: str
    accelerometer: str
    incidence_coefficient: float
    deflection_coefficients: tuple
    bandwidth_rad_s: float
    notch_frequency_rad_s: float = 0.0
    notch_zero_damping: float = 0.05
    notch_pole_damping: float = 0.5

    @property
    def output(self):
        return f"{self.incidence}_est"


def estimator_system(estimator):
    """The estimator as a named StateSpace: inputs the accelerometer and gimbal signals, output ``<x>_est``."""
    x, est = estimator.incidence, estimator.output
    deflections = [name for name, _ in estimator.deflection_coefficients]
    residual = gain_block([[1.0, -estimator.incidence_coefficient]
                           + [-c for _, c in estimator.deflection_coefficients]],
                          [estimator.accelerometer, est, *deflections], [f"{x}_residual"], f"{x}_residual")
    gain = estimator.bandwidth_rad_s / estimator.incidence_coefficient
    blocks = [residual]
    if estimator.notch_frequency_rad_s > 0:
        blocks.append(notch(estimator.notch_frequency_rad_s, zero_damping=estimator.notch_zero_damping,
                            pole_damping=estimator.notch_pole_damping, input=f"{x}_residual",
                            output=f"{x}_notched", name=f"{x}_notch"))
        driving = f"{x}_notched"
    else:
        driving = f"{x}_residual"
    blocks.append(gain_block([[gain]], [driving], [f"{x}_rate"], f"{x}_gain"))
    blocks.append(integrator(input=f"{x}_rate", output=est, name=f"{x}_estimator"))
    return connect(blocks, [estimator.accelerometer, *deflections], [est], name=f"{x}_estimator")
