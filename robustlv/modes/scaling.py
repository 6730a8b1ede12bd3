"""Finite-element units and axes to vehicle units and axes.

A Nastran model in inches gives the generalized mass in lb-s^2/in ("snails")
and the slopes in rad/in per unit modal coordinate; the vehicle data wants
slug (lb-s^2/ft) and rad/ft. Reference document section 3.3: multiply the
generalized mass by 12, the slopes by 12, and leave the displacements (in/in =
ft/ft) as they are.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.schema import spec
from robustlv.errors import RobustlvError
from robustlv.modes.modal_data import ModalData

NASTRAN_INCH = "nastran-in"
VEHICLE = "vehicle"


@dataclasses.dataclass(frozen=True, kw_only=True)
class ModalScaling:
    """Factors and axis signs that take finite-element modal data to vehicle units and axes."""

    generalized_mass_factor: float = spec("-", "generalized mass multiplier (12: lb-s^2/in to slug)",
                                          default=12.0, low=0, low_open=True)
    slope_factor: float = spec("-", "slope multiplier (12: rad/in to rad/ft)", default=12.0, low=0, low_open=True)
    shape_factor: float = spec("-", "displacement multiplier (1: in/in to ft/ft)", default=1.0, low=0,
                               low_open=True)
    axis_signs: tuple[int, int, int] = spec("-", "sign of each vehicle axis x, y, z along the same "
                                            "finite-element axis (+1 or -1)", default=(1, 1, 1))

    def _problems(self):
        if any(s not in (1, -1) for s in self.axis_signs):
            yield ("axis_signs", f"{list(self.axis_signs)}", "three values, each +1 or -1")


def scale_modes(modal: ModalData, scaling: ModalScaling = ModalScaling()) -> ModalData:
    """Modal data in vehicle units and axes.

    With S = diag(axis_signs), every mode becomes

        m_vehicle = k_m m,    phi_vehicle = k_phi S phi,    sigma_vehicle = k_sigma det(S) S sigma

    (k_m, k_phi, k_sigma the factors); the det(S) keeps the rotations right-handed
    when one or three axes flip (a mirror turns rotation vectors the other way).
    Frequencies, damping and the node map are unchanged.

    Parameters
    ----------
    modal : ModalData
        Data in finite-element units (``units == "nastran-in"``).
    scaling : ModalScaling
        Factors and signs.

    Returns
    -------
    ModalData
        A new record with ``units == "vehicle"``.
    """
    if modal.units != NASTRAN_INCH:
        raise RobustlvError(f"{modal.source}: modal data already in {modal.units} units; scaling them again "
                            "would multiply the generalized masses and slopes by 12 twice")
    for key, found, expected in scaling._problems():
        raise RobustlvError(f"modal scaling {key}: found {found}; expected {expected}")
    signs = np.asarray(scaling.axis_signs, float)
    rotation_signs = signs * np.prod(signs)

    def mode(m):
        shapes = tuple(tuple(float(v) for v in scaling.shape_factor * signs * np.asarray(s)) for s in m.shapes)
        slopes = tuple(tuple(float(v) for v in scaling.slope_factor * rotation_signs * np.asarray(s))
                       for s in m.slopes)
        return dataclasses.replace(m, generalized_mass=scaling.generalized_mass_factor * m.generalized_mass,
                                   shapes=shapes, slopes=slopes)

    return dataclasses.replace(modal, units=VEHICLE, modes=tuple(mode(m) for m in modal.modes))
