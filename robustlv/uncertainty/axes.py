"""Which analysis axis (pitch or lateral) each signal and each perturbation entry belongs to.

The reference document (section 4.5) analyses pitch and lateral robustness
separately: a delta element that couples with the pitch dynamics goes to the
pitch analysis, one that couples with the lateral (roll and yaw) dynamics to
the lateral analysis, and a parameter such as a CG shift that perturbs both
gives one element to each.

robustlv finds the axis of every signal from the nominal model itself. The
rigid states are the seeds (``theta q alpha`` pitch, ``phi p psi r beta``
lateral); every other state takes the axis of the nearest seed in the
undirected graph of the state matrix A (both axes on a tie, none when it
couples with no seed), so a bending mode in the pitch plane is pitch. An
input belongs to the axes of the states it drives (a gimbal of an engine off
both planes drives pitch and roll: both), an output to those of the states
it reads (or, reading no state, of the inputs it passes through). An entry
of a perturbation ``dP[i, j]`` (signal j acting on signal i) belongs to the
axes both ends share, a signal of no axis sharing any: a single axis makes it a pitch or lateral entry, none
(pitch acting on lateral) or both make it a coupled entry, which both analyses include.
"""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

PITCH = "pitch"
LATERAL = "lateral"
COUPLED = "coupled"
AXES = (PITCH, LATERAL)

PITCH_SEEDS = ("theta", "q", "alpha")
LATERAL_SEEDS = ("phi", "p", "psi", "r", "beta")


def _nonzero(block, tolerance):
    scale = np.abs(block).max() if block.size else 0.0
    return np.abs(block) > tolerance * scale if scale > 0 else np.zeros(block.shape, bool)


def _union(labels, mask):
    return frozenset().union(*[labels[k] for k in np.flatnonzero(mask)])


def signal_axes(model: control.StateSpace, *,
                tolerance: float = 1e-12) -> tuple[tuple[frozenset[str], ...], tuple[frozenset[str], ...]]:
    """Axes of every row and column signal of ``[A B; C D]`` of ``model``.

    Parameters
    ----------
    model : control.StateSpace
        Nominal model with the rigid states named as in ``PITCH_SEEDS`` and
        ``LATERAL_SEEDS`` (missing seeds are skipped).
    tolerance : float
        Couplings below ``tolerance`` times the largest entry of their
        matrix are treated as zero.

    Returns
    -------
    rows, cols : tuple of frozenset
        For each row of ``[A B; C D]`` (states then outputs) and each column
        (states then inputs), the subset of ``{"pitch", "lateral"}`` it belongs to.
    """
    a, b, c, d = (np.asarray(m) for m in (model.A, model.B, model.C, model.D))
    link = _nonzero(a, tolerance)
    link = link | link.T
    np.fill_diagonal(link, False)
    states = list(model.state_labels)
    graph = csr_matrix(link.astype(float))
    distance = {}
    for axis, names in ((PITCH, PITCH_SEEDS), (LATERAL, LATERAL_SEEDS)):
        nodes = [states.index(s) for s in names if s in states]
        distance[axis] = (shortest_path(graph, unweighted=True, indices=nodes, directed=False).min(axis=0)
                          if nodes else np.full(len(states), np.inf))
    state_axes = []
    for k in range(len(states)):
        best = min(distance[PITCH][k], distance[LATERAL][k])
        state_axes.append(frozenset() if not np.isfinite(best) else
                          frozenset(axis for axis in AXES if distance[axis][k] == best))
    b_mask, c_mask = _nonzero(b, tolerance), _nonzero(c, tolerance)
    input_axes = [_union(state_axes, b_mask[:, j]) for j in range(b.shape[1])]
    d_mask = _nonzero(d, tolerance)
    output_axes = [_union(state_axes, c_mask[i]) or _union(input_axes, d_mask[i]) for i in range(c.shape[0])]
    return tuple(state_axes + output_axes), tuple(state_axes + input_axes)


def entry_axes(rows: Sequence[frozenset[str]], cols: Sequence[frozenset[str]]) -> np.ndarray:
    """Axis of every entry of a perturbation of ``[A B; C D]``: an array of PITCH, LATERAL or COUPLED.

    ``rows`` and ``cols`` are the outputs of :func:`signal_axes`.
    """
    both = frozenset(AXES)
    out = np.empty((len(rows), len(cols)), dtype=object)
    for i, row in enumerate(rows):
        for j, col in enumerate(cols):
            shared = (row or both) & (col or both)
            out[i, j] = next(iter(shared)) if len(shared) == 1 else COUPLED
    return out
