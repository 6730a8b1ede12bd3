"""Choosing modes by strength or by number, and the selected set as a :class:`FlexModeSet`."""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence

import numpy as np

from robustlv.data.vehicle import FlexMode, FlexModeSet, ModePoint
from robustlv.errors import RobustlvError
from robustlv.modes.modal_data import ModalData
from robustlv.modes.scaling import VEHICLE


def _by_strength(numbers, strengths):
    numbers, strengths = np.asarray(numbers), np.asarray(strengths, float)
    if numbers.shape != strengths.shape or not numbers.size:
        raise RobustlvError(f"{numbers.size} mode numbers and {strengths.size} strengths: expected one strength "
                            "per mode, at least one mode")
    order = np.argsort(-strengths, kind="stable")
    return numbers[order], strengths[order]


def strongest(numbers: Sequence[int], strengths: Sequence[float], count: int) -> tuple[int, ...]:
    """The ``count`` strongest modes, strongest first."""
    ranked, _ = _by_strength(numbers, strengths)
    if not 1 <= count <= ranked.size:
        raise RobustlvError(f"{count} strongest modes: expected a count from 1 to the {ranked.size} modes")
    return tuple(int(n) for n in ranked[:count])


def above_threshold(numbers: Sequence[int], strengths: Sequence[float], threshold: float) -> tuple[int, ...]:
    """Modes whose strength is at least ``threshold`` times the strongest, strongest first."""
    ranked, values = _by_strength(numbers, strengths)
    if not 0 < threshold <= 1:
        raise RobustlvError(f"threshold {threshold:g}: expected a fraction of the strongest mode's strength "
                            "in (0, 1], e.g. 0.01")
    return tuple(int(n) for n, s in zip(ranked, values) if s >= threshold * values[0])


def by_number(numbers: Sequence[int], strengths: Sequence[float], chosen: Collection[int]) -> tuple[int, ...]:
    """The modes numbered ``chosen``, strongest first; a number not in ``numbers`` is an error."""
    known = [int(n) for n in numbers]
    unknown = [n for n in chosen if n not in known]
    if unknown or not chosen or len(set(chosen)) != len(chosen):
        what = f"modes {unknown}, not in the data" if unknown else f"mode list {list(chosen)}"
        raise RobustlvError(f"{what}: expected distinct mode numbers among {known}")
    ranked, _ = _by_strength(numbers, strengths)
    return tuple(int(n) for n in ranked if int(n) in chosen)


def _rounded(vector):
    # 12 significant digits: the x12 unit factors leave float noise (0.036000000000000004) in the file
    return tuple(float(f"{v:.12g}") for v in vector)


def flex_mode_set(modal: ModalData, numbers: Sequence[int], locations: Mapping[str, int], *, title: str,
                  notes: str) -> FlexModeSet:
    """The modes ``numbers`` of ``modal`` (vehicle units) at the vehicle ``locations`` ({name: node}).

    Each :class:`FlexMode` keeps its finite-element mode number and carries, for
    every location, the shape and slope of the node the location maps to.
    """
    if modal.units != VEHICLE:
        raise RobustlvError(f"{modal.source}: modal data in {modal.units} units; scale them to vehicle units "
                            "(robustlv.modes.scale_modes) before writing a flex-mode set")
    modes = []
    for number in numbers:
        mode = modal.mode(number)
        points = {}
        for name, node in locations.items():
            shape, slope = modal.shape_at(number, node)
            points[name] = ModePoint(shape=_rounded(shape), slope=_rounded(slope))
        modes.append(FlexMode(number=mode.number, frequency_rad_s=mode.frequency_rad_s, damping=mode.damping,
                              generalized_mass_slug=mode.generalized_mass, points=points))
    return FlexModeSet(title=title, notes=notes, modes=tuple(modes))
