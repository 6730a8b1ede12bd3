"""Slosh and flex modes in the loop: their peaks on the broken loop and the damping the closed loop leaves them.

A lightly damped mode shows on the Nichols chart as a loop rising to a peak.
It is *gain-stabilised* when the peak stays below 0 dB, *phase-stabilised*
when it rises above 0 dB with its phase away from the critical points
(-180 + k 360 deg). A slosh mode is *phase-stable* when the feedback adds
damping to it and *phase-unstable* when it removes damping (reference
document 2.2.2: the LOX mass between the centre of rotation and the CG),
so only the tank's own damping (baffles) keeps it stable.
"""

from __future__ import annotations

import dataclasses

import control
import numpy as np

from robustlv.control.margins import loop_response
from robustlv.data.slice import SliceDataset
from robustlv.vehicle import slosh_frequency_at


@dataclasses.dataclass(frozen=True)
class ModePeak:
    """The peak of one structural or slosh mode on a broken loop.

    Attributes
    ----------
    name : str
        ``slosh_<tank>`` or ``flex_<number>``.
    frequency_rad_s : float
        Frequency of the peak.
    gain_db, phase_deg : float
        Loop gain and phase there (phase in (-360, 0]).
    critical_offset_deg : float
        Phase distance from the nearest critical point -180 + k 360 (0 to 180).
    """

    name: str
    frequency_rad_s: float
    gain_db: float
    phase_deg: float
    critical_offset_deg: float

    @property
    def stabilisation(self) -> str:
        """``"gain"`` below 0 dB, ``"phase"`` above it and more than 40 deg from a critical point, else ``"none"``."""
        if self.gain_db < 0:
            return "gain"
        return "phase" if self.critical_offset_deg > 40.0 else "none"


def mode_frequencies(dataset):
    """Name and open-loop frequency (rad/s) of each slosh tank and used flex mode of the slice."""
    modes = [(f"slosh_{t.name}", float(slosh_frequency_at(t, dataset.flight))) for t in dataset.slosh]
    modes += [(f"flex_{m.number}", float(m.frequency_rad_s)) for m in dataset.used_flex_modes]
    return modes


def mode_peaks(loop: control.StateSpace, dataset: SliceDataset, *, band: float = 0.2,
               points: int = 400) -> tuple[ModePeak, ...]:
    """Peaks of the slice's slosh and flex modes on the broken loop ``loop``.

    The peak of a mode is the largest ``|L(j w)|`` within ``band`` (relative) of
    its open-loop frequency; feedback and coupling move modes a little.
    """
    peaks = []
    for name, w in mode_frequencies(dataset):
        omega = np.linspace((1 - band) * w, (1 + band) * w, points)
        response = loop_response(loop, omega)
        i = int(np.argmax(np.abs(response)))
        phase = float(np.degrees(np.angle(response[i])))
        phase = phase - 360.0 if phase > 0 else phase
        offset = abs((phase + 180.0 + 180.0) % 360.0 - 180.0)
        peaks.append(ModePeak(name, float(omega[i]), float(20 * np.log10(np.abs(response[i]))), phase, offset))
    return tuple(peaks)


@dataclasses.dataclass(frozen=True)
class SloshDamping:
    """Damping of one tank's slosh mode open loop (the tank's own) and with the loops closed."""

    tank: str
    open_loop_damping: float
    closed_loop_damping: float
    closed_loop_frequency_rad_s: float

    @property
    def phase_stable(self) -> bool:
        """Whether the feedback adds damping to the mode."""
        return self.closed_loop_damping > self.open_loop_damping


def slosh_damping(closed_loop: control.StateSpace, dataset: SliceDataset) -> tuple[SloshDamping, ...]:
    """Closed-loop damping of each slosh mode, from the eigenvalues of ``closed_loop``.

    The mode of tank ``t`` is the eigenvalue within 50 % of the tank's slosh
    frequency whose eigenvector lies most in the states ``slosh_<t>_*``; of
    the y and z modes the less damped is reported. The band is wide because a
    heavy sloshing mass moves its mode up on the free vehicle: a pendulum of
    mass m_s on a body of mass M swings at about w_s sqrt(M / (M - m_s)) even
    without rotation (classic_lv T350: 190 of 550 slug, the LOX mode 31 %
    above the pendulum frequency).
    """
    values, vectors = np.linalg.eig(np.asarray(closed_loop.A))
    states = list(closed_loop.state_labels)
    results = []
    for tank in dataset.slosh:
        w = float(slosh_frequency_at(tank, dataset.flight))
        rows = [i for i, s in enumerate(states) if s.startswith(f"slosh_{tank.name}_")]
        share = np.linalg.norm(vectors[rows], axis=0) / np.linalg.norm(vectors, axis=0)
        near = (np.abs(np.abs(values) - w) < 0.5 * w) & (values.imag > 0)
        if not near.any():
            continue
        candidates = np.flatnonzero(near)
        ranked = candidates[np.argsort(-share[candidates])][:2]
        damping = -values[ranked].real / np.abs(values[ranked])
        k = ranked[int(np.argmin(damping))]
        results.append(SloshDamping(tank.name, float(tank.damping), float(-values[k].real / abs(values[k])),
                                    float(abs(values[k]))))
    return tuple(results)
