"""Selecting signals of a named StateSpace by name: the contract between layers."""

import control
import numpy as np
from scipy.linalg import block_diag

from robustlv.control.errors import ControlError


def indices(labels, names, what, kind):
    """Positions of ``names`` in ``labels``; a missing name is a :class:`ControlError` listing what exists."""
    labels = list(labels)
    missing = [n for n in names if n not in labels]
    if missing:
        raise ControlError(what, f"no {kind} {missing}", f"{kind}s among {labels}")
    return [labels.index(n) for n in names]


def renamed(system, *, inputs=None, outputs=None, states=None, name=None):
    """A plain StateSpace copy of ``system`` with signals renamed by the given ``{old: new}`` maps."""
    def apply(labels, mapping):
        return [mapping.get(label, label) for label in labels] if mapping else list(labels)

    return control.ss(system.A, system.B, system.C, system.D,
                      inputs=apply(system.input_labels, inputs), outputs=apply(system.output_labels, outputs),
                      states=apply(system.state_labels, states), name=name or system.name)


def subsystem(system, inputs, outputs, what):
    """The part of ``system`` from the named ``inputs`` to the named ``outputs`` (all states kept)."""
    i = indices(system.input_labels, inputs, what, "input")
    o = indices(system.output_labels, outputs, what, "output")
    return control.ss(system.A, system.B[:, i], system.C[o, :], system.D[np.ix_(o, i)],
                      inputs=list(inputs), outputs=list(outputs), states=list(system.state_labels),
                      name=system.name)


def connect(systems, inputs, outputs, name="connected"):
    """Linear systems joined by signal names, algebraic loops solved.

    Every input of every system that has the name of an output of another
    (or the same) system is driven by it; the remaining inputs named in
    ``inputs`` are external. With the appended systems ``x' = A x + B u``,
    ``y = C x + D u`` and the connections ``u = K y + E w``::

        y  = (I - D K)^-1 (C x + D E w)
        x' = A x + B (K y + E w)

    :func:`control.interconnect` does the same by linearising and stops at
    algebraic loops, such as the gimbal actuator and the vehicle's
    tail-wags-dog load torque (both have feed-through); this solves them.

    Parameters
    ----------
    systems : sequence of control.StateSpace
        Named systems; output names must be unique across them.
    inputs, outputs : sequence of str
        External inputs (undriven input names) and outputs (any output name).
    name : str
        Name of the result.

    Returns
    -------
    control.StateSpace
        States named as in the systems when unique, else ``<system>_<state>``.
    """
    out_names = [y for s in systems for y in s.output_labels]
    in_names = [u for s in systems for u in s.input_labels]
    duplicates = sorted({y for y in out_names if out_names.count(y) > 1})
    if duplicates:
        raise ControlError(f"connection of {[s.name for s in systems]}", f"outputs {duplicates} in two systems",
                           "each signal output by one system only")
    driven = [u for u in inputs if u in out_names]
    if driven:
        raise ControlError(f"connection {name}", f"external inputs {driven} that a system also outputs",
                           "external inputs that no system drives")
    indices(set(in_names), inputs, f"connection {name}", "input")
    indices(out_names, outputs, f"connection {name}", "output")
    a = block_diag(*[np.asarray(s.A) for s in systems])
    b = block_diag(*[np.asarray(s.B) for s in systems])
    c = block_diag(*[np.asarray(s.C) for s in systems])
    d = block_diag(*[np.asarray(s.D) for s in systems])
    if a.shape[0] == 0:
        a = np.zeros((0, 0))
        b, c = np.zeros((0, len(in_names))), np.zeros((len(out_names), 0))
    position = {y: i for i, y in enumerate(out_names)}
    k = np.zeros((len(in_names), len(out_names)))
    e = np.zeros((len(in_names), len(inputs)))
    for j, u in enumerate(in_names):
        if u in position:
            k[j, position[u]] = 1.0
        elif u in inputs:
            e[j, list(inputs).index(u)] = 1.0
    loop = np.eye(len(out_names)) - d @ k
    if np.linalg.cond(loop) > 1e12:
        raise ControlError(f"connection {name}", "an algebraic loop without a unique solution (I - D K singular)",
                           "systems whose feed-through loops can be solved")
    cy = np.linalg.solve(loop, c)
    dy = np.linalg.solve(loop, d @ e)
    rows = [position[y] for y in outputs]
    states = [x for s in systems for x in s.state_labels]
    if len(set(states)) != len(states):
        states = [f"{s.name}_{x}" for s in systems for x in s.state_labels]
    return control.ss(a + b @ k @ cy, b @ (e + k @ dy), cy[rows], dy[rows], inputs=list(inputs),
                      outputs=list(outputs), states=states, name=name)
