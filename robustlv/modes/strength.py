"""Mode strength: how much a mode passes from chosen excitation points to chosen sensing points.

Reference document section 3.3: forces and torques at excitation nodes, and
translational and rotational sensors at sensing nodes, chosen for the
comparison only (not necessarily the actuators and sensors of the model).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from robustlv.data.schema import spec
from robustlv.errors import RobustlvError
from robustlv.modes.modal_data import FeMode, ModalData
from robustlv.modes.scaling import VEHICLE

AXES = {"x": 0, "y": 1, "z": 2, "roll": 0, "pitch": 1, "yaw": 2}
EXCITATION_KINDS = ("force", "torque")
SENSING_KINDS = ("translation", "rotation")
MEASURES = ("displacement", "rate", "acceleration")


def axis_direction(text: str) -> np.ndarray:
    """Unit vector of a signed axis word: ``"+y"``, ``"-z"``, ``"+roll"`` (roll, pitch, yaw = x, y, z)."""
    word = str(text).strip().lower()
    sign = -1.0 if word.startswith("-") else 1.0
    axis = word.lstrip("+-")
    if axis not in AXES:
        raise RobustlvError(f'direction "{text}": expected a signed axis, one of +x, -x, +y, -y, +z, -z '
                            "(or +roll, +pitch, +yaw for x, y, z)")
    direction = np.zeros(3)
    direction[AXES[axis]] = sign
    return direction


@dataclasses.dataclass(frozen=True, kw_only=True)
class ModalPoint:
    """An excitation (``force``, ``torque``) or sensing (``translation``, ``rotation``) point.

    ``direction`` is a signed axis word (see :func:`axis_direction`); forces and
    translations act on the mode shape, torques and rotations on the slope.
    """

    node: int = spec("-", "node number of the node map", low=1)
    kind: str = spec("-", "force or torque (excitation), translation or rotation (sensing)")
    direction: str = spec("-", "signed axis: +x, -y, +z, ... (+roll, +pitch, +yaw for rotations)")

    def _problems(self):
        if self.kind not in EXCITATION_KINDS + SENSING_KINDS:
            yield ("kind", f'"{self.kind}"', f"one of {', '.join(EXCITATION_KINDS + SENSING_KINDS)}")
        word = str(self.direction).strip().lower().lstrip("+-")
        if word not in AXES:
            yield ("direction", f'"{self.direction}"', "a signed axis: +x, -x, +y, -y, +z, -z, +roll, +pitch, +yaw")

    def vector(self) -> np.ndarray:
        """Unit direction vector in vehicle axes."""
        return axis_direction(self.direction)

    def on_slope(self) -> bool:
        """Whether the point acts on (or reads) the rotation rather than the translation."""
        return self.kind in ("torque", "rotation")


def _gain(modal, mode, point):
    shape, slope = modal.shape_at(mode.number, point.node)
    return float(point.vector() @ (slope if point.on_slope() else shape))


def modal_gains(modal: ModalData, mode: FeMode, excitations: Sequence[ModalPoint],
                sensors: Sequence[ModalPoint]) -> tuple[np.ndarray, np.ndarray]:
    """Input and output vectors of one mode.

    ``b[i] = d_i . phi(n_i)`` for a force (``sigma`` for a torque) and
    ``c[j] = e_j . phi(n_j)`` for a translation (``sigma`` for a rotation),
    with ``d``, ``e`` the unit directions and ``n`` the nodes.
    """
    for point in excitations:
        if point.kind not in EXCITATION_KINDS:
            raise RobustlvError(f'excitation kind "{point.kind}" at node {point.node}: expected force or torque')
    for point in sensors:
        if point.kind not in SENSING_KINDS:
            raise RobustlvError(f'sensing kind "{point.kind}" at node {point.node}: expected translation or '
                                "rotation")
    b = np.array([_gain(modal, mode, p) for p in excitations])
    c = np.array([_gain(modal, mode, p) for p in sensors])
    return b, c


def resonance_peak(frequency_rad_s: float, damping: float, measure: str = "displacement") -> float:
    """Peak over frequency of ``|s^k / (s^2 + 2 zeta w s + w^2)|``, k = 0, 1, 2 for displacement, rate, acceleration.

    Closed forms (zeta < 1/sqrt(2) for k = 0, 2)::

        displacement  1 / (2 zeta sqrt(1 - zeta^2) w^2)    at w sqrt(1 - 2 zeta^2)
        rate          1 / (2 zeta w)                       at w
        acceleration  1 / (2 zeta sqrt(1 - zeta^2))        at w / sqrt(1 - 2 zeta^2)

    For zeta >= 1/sqrt(2) the displacement peak is 1/w^2 at s = 0 and the
    acceleration peak 1 as w -> infinity.
    """
    if measure not in MEASURES:
        raise RobustlvError(f'sensing measure "{measure}": expected one of {", ".join(MEASURES)}')
    w, zeta = float(frequency_rad_s), float(damping)
    if zeta <= 0:
        raise RobustlvError(f"a mode at {w:g} rad/s with damping {zeta:g}: expected a positive damping ratio "
                            "(an undamped mode has an infinite resonance peak)")
    if measure == "rate":
        return 1.0 / (2.0 * zeta * w)
    peak = 1.0 / (2.0 * zeta * np.sqrt(1.0 - zeta**2)) if zeta < np.sqrt(0.5) else 1.0
    return peak / w**2 if measure == "displacement" else peak


def mode_strength(modal: ModalData, excitations: Sequence[ModalPoint], sensors: Sequence[ModalPoint],
                  measure: str = "displacement") -> np.ndarray:
    """Strength of every mode of ``modal`` from ``excitations`` to ``sensors``.

    One mode with modal coordinate eta obeys

        m (eta'' + 2 zeta w eta' + w^2 eta) = b . u,      y = c s^k eta

    (u the forces and torques, y the translations and rotations, k = 0, 1, 2 for
    displacement, rate or acceleration sensing; b, c from :func:`modal_gains`).
    Its transfer c b^T s^k / (m (s^2 + 2 zeta w s + w^2)) has rank one, so its
    largest singular value peaks at

        strength = ||b|| ||c|| P_k(w, zeta) / m

    with P_k the peak of :func:`resonance_peak`; for displacement sensing and
    light damping that is ``|phi_in| |phi_out| / (2 zeta w^2 m)``.

    Parameters
    ----------
    modal : ModalData
        Modes in vehicle units (see :func:`robustlv.modes.scaling.scale_modes`).
    excitations, sensors : sequence of ModalPoint
        Excitation and sensing points.
    measure : {"displacement", "rate", "acceleration"}
        What the sensors read.

    Returns
    -------
    numpy.ndarray
        One strength per mode, in file order; units of sensed quantity per
        unit force or torque.
    """
    if modal.units != VEHICLE:
        raise RobustlvError(f"{modal.source}: modal data in {modal.units} units; scale them to vehicle units "
                            "(robustlv.modes.scale_modes) first, so translations and rotations compare in ft")
    if not excitations or not sensors:
        raise RobustlvError("mode strength needs at least one excitation point and one sensing point")
    strengths = []
    for mode in modal.modes:
        b, c = modal_gains(modal, mode, excitations, sensors)
        peak = resonance_peak(mode.frequency_rad_s, mode.damping, measure)
        strengths.append(np.linalg.norm(b) * np.linalg.norm(c) * peak / mode.generalized_mass)
    return np.array(strengths)
