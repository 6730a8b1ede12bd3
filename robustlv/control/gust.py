"""Sensitivity to wind gusts: singular values from the scaled gust to the normalised incidences (reference 2.2.2)."""

from __future__ import annotations

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.control.errors import ControlError
from robustlv.control.margins import frequency_grid
from robustlv.control.signals import subsystem
from robustlv.data.slice import SliceDataset


def gust_sensitivity(closed_loop: control.StateSpace, dataset: SliceDataset,
                     omega: ArrayLike | None = None) -> tuple[np.ndarray, np.ndarray]:
    """sigma_max(w) of the gust-to-incidence transfer, scaled so that 1 is the allowed dispersion.

    ``sigma_max( W_out G(j w) W_in )`` with G the closed loop from ``gust``
    (ft/s) to the aerodynamic incidences ``qalpha / Q``, ``qbeta / Q`` (rad,
    the incidences of the air flow, wind included, which make the loads),
    ``W_in = gust_velocity_ft_s`` and ``W_out = 1 / gust_dispersion_rad``
    (``Q / qalpha_max_psf_rad`` under a load requirement) from the slice's FCS settings: below 1 at every
    frequency, a gust of that size keeps both incidences within the dispersion.

    Parameters
    ----------
    closed_loop : control.StateSpace
        With input ``gust`` and outputs ``qalpha``, ``qbeta`` (e.g. :func:`robustlv.control.loops.close_loop`).
    dataset : SliceDataset
        Its dynamic pressure Q and the FCS settings ``gust_velocity_ft_s``, ``gust_dispersion_rad``.
    omega : array_like, optional
        Frequencies (rad/s), default :func:`robustlv.control.margins.frequency_grid`.

    Returns
    -------
    omega, sigma : numpy.ndarray
    """
    omega = frequency_grid(1e-2, 1e2, 300) if omega is None else np.asarray(omega, float)
    if dataset.flight.qbar_psf <= 0:
        raise ControlError(f"gust sensitivity of {dataset.name}", "a dynamic pressure of 0",
                           "a slice with aerodynamics (Q-bar > 0)")
    fcs = dataset.control_design.fcs
    g = subsystem(closed_loop, ["gust"], ["qalpha", "qbeta"], "gust sensitivity")
    qbar = dataset.flight.qbar_psf
    scaled = g * (fcs.gust_velocity_ft_s / (fcs.incidence_max_rad(qbar) * qbar))
    sigma = np.atleast_2d(control.singular_values_response(scaled, omega=omega).magnitude)[0]
    return omega, np.asarray(sigma, float)
