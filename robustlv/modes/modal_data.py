"""Finite-element modal data as records: the modes of a ``.mod`` file at the nodes of a ``.nod`` file.

A mode is its natural frequency, damping ratio, generalized mass, and at every
node the three translations (shape, along x, y, z) and three rotations (slope,
about x, y, z) per unit modal coordinate. ``units`` says whether the numbers
are still those of the finite-element model (``"nastran-in"``: generalized
mass in lb-s^2/in, slopes in rad/in) or already vehicle units (``"vehicle"``:
slug, rad/ft), see :mod:`robustlv.modes.scaling`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.errors import DatasetError

Vec3 = tuple[float, float, float]


@dataclasses.dataclass(frozen=True, kw_only=True)
class Node:
    """One node of the node map: a numbered vehicle location of the finite-element model."""

    number: int
    node_id: int
    description: str
    location: Vec3


@dataclasses.dataclass(frozen=True, kw_only=True)
class FeMode:
    """One finite-element mode; ``shapes[k]`` and ``slopes[k]`` belong to the k-th node of the map."""

    number: int
    frequency_rad_s: float
    damping: float
    generalized_mass: float
    shapes: tuple[Vec3, ...]
    slopes: tuple[Vec3, ...]


@dataclasses.dataclass(frozen=True, kw_only=True)
class ModalData:
    """The modes of a ``.mod`` file on the nodes of its ``.nod`` map."""

    title: str
    source: str
    units: str
    nodes: tuple[Node, ...]
    modes: tuple[FeMode, ...]

    @property
    def mode_numbers(self) -> tuple[int, ...]:
        """Mode numbers in file order."""
        return tuple(m.number for m in self.modes)

    def mode(self, number: int) -> FeMode:
        """The mode numbered ``number``; an unknown number is a :class:`DatasetError`."""
        for m in self.modes:
            if m.number == number:
                return m
        raise DatasetError(self.source, "modes", f"no mode {number}",
                           f"a mode number among {list(self.mode_numbers)}")

    def node_index(self, number: int) -> int:
        """Position in the map of node ``number``; an unknown number is a :class:`DatasetError`."""
        for k, node in enumerate(self.nodes):
            if node.number == number:
                return k
        listed = ", ".join(f"{n.number} ({n.description})" for n in self.nodes)
        raise DatasetError(self.source, "nodes", f"no node {number}", f"a node of the map: {listed}")

    def shape_at(self, mode_number: int, node_number: int) -> tuple[np.ndarray, np.ndarray]:
        """(shape, slope) arrays of a mode at a node, in this data's units."""
        m, k = self.mode(mode_number), self.node_index(node_number)
        return np.asarray(m.shapes[k], float), np.asarray(m.slopes[k], float)
