"""Which analysis axis (pitch or lateral) each signal and each perturbation entry belongs to.

The reference document (section 4.5) analyses pitch and lateral robustness
separately: a delta element that couples with the pitch dynamics goes to the
pitch analysis, one that couples with the lateral (roll and yaw) dynamics to
the lateral analysis, and a parameter such as a CG shift that perturbs both
gives one element to each.

robustlv finds the axis of every signal from the nominal model itself. The
rigid states are the seeds (``theta q alpha`` pitch, ``phi p psi r beta``
lateral); every other state, input and output takes the axis of the nearest
seed in the undirected graph of the model's non-zero couplings (A, B, C, D),
both axes on a tie (a flex mode bending in both planes, a gust that blows in
both), none when it couples with no seed. An entry of a perturbation
``dP[i, j]`` (signal j acting on signal i) belongs to the axes both ends share,
a signal of no axis sharing any: a single axis makes it a pitch or lateral
entry, none (pitch acting on lateral) or both make it a coupled entry, which
both analyses include.
"""

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import shortest_path

PITCH = "pitch"
LATERAL = "lateral"
COUPLED = "coupled"
AXES = (PITCH, LATERAL)

PITCH_SEEDS = ("theta", "q", "alpha")
LATERAL_SEEDS = ("phi", "p", "psi", "r", "beta")


def signal_axes(model, *, tolerance=1e-12):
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
    n, m, p = model.nstates, model.ninputs, model.noutputs
    # graph nodes: states 0..n-1, inputs n..n+m-1, outputs n+m..n+m+p-1
    size = n + m + p
    link = np.zeros((size, size), bool)

    def nonzero(block):
        scale = np.abs(block).max() if block.size else 0.0
        return np.abs(block) > tolerance * scale if scale > 0 else np.zeros(block.shape, bool)

    link[:n, :n] = nonzero(model.A)
    link[:n, n:n + m] = nonzero(model.B)
    link[n + m:, :n] = nonzero(model.C)
    link[n + m:, n:n + m] = nonzero(model.D)
    link = link | link.T
    np.fill_diagonal(link, False)
    states = list(model.state_labels)
    seeds = {axis: [states.index(s) for s in names if s in states]
             for axis, names in ((PITCH, PITCH_SEEDS), (LATERAL, LATERAL_SEEDS))}
    graph = csr_matrix(link.astype(float))
    distance = {}
    for axis, nodes in seeds.items():
        if nodes:
            distance[axis] = shortest_path(graph, unweighted=True, indices=nodes, directed=False).min(axis=0)
        else:
            distance[axis] = np.full(size, np.inf)
    labels = []
    for k in range(size):
        best = min(distance[PITCH][k], distance[LATERAL][k])
        labels.append(frozenset() if not np.isfinite(best) else
                      frozenset(axis for axis in AXES if distance[axis][k] == best))
    state_axes, input_axes, output_axes = labels[:n], labels[n:n + m], labels[n + m:]
    return tuple(state_axes + output_axes), tuple(state_axes + input_axes)


def entry_axes(rows, cols):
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
