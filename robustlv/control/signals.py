"""Selecting signals of a named StateSpace by name: the contract between layers."""

import control
import numpy as np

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


def plain(system, name=None):
    """An interconnected system as a plain StateSpace, state names stripped of unique subsystem prefixes.

    ``control.interconnect`` names states ``<subsystem>_<state>``; where the
    bare state names are unique they are used instead, so the vehicle's
    ``theta`` stays ``theta`` in a closed loop.
    """
    states = list(system.state_labels)
    prefixes = [getattr(s, "name", "") for s in getattr(system, "syslist", [])]
    bare = []
    for label in states:
        stripped = label
        for prefix in prefixes:
            if prefix and label.startswith(prefix + "_"):
                stripped = label[len(prefix) + 1:]
                break
        bare.append(stripped)
    if len(set(bare)) == len(bare):
        states = bare
    return control.ss(system.A, system.B, system.C, system.D, inputs=list(system.input_labels),
                      outputs=list(system.output_labels), states=states, name=name or system.name)


def subsystem(system, inputs, outputs, what):
    """The part of ``system`` from the named ``inputs`` to the named ``outputs`` (all states kept)."""
    i = indices(system.input_labels, inputs, what, "input")
    o = indices(system.output_labels, outputs, what, "output")
    return control.ss(system.A, system.B[:, i], system.C[o, :], system.D[np.ix_(o, i)],
                      inputs=list(inputs), outputs=list(outputs), states=list(system.state_labels),
                      name=system.name)
