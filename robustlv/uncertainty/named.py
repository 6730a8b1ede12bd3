"""Named state-space helpers: stacked matrices, and systems rebuilt with their names kept.

python-control's indexing and ``lft`` return systems whose state names are
regenerated; the uncertainty and analysis layers pass names across layer
boundaries, so every system they return is built here with explicit names.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.errors import RobustlvError


def named_ss(a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike, *, states: Sequence[str],
             inputs: Sequence[str], outputs: Sequence[str], name: str | None = None) -> control.StateSpace:
    """A ``control.StateSpace`` with the given matrices and signal names."""
    a, b, c, d = (np.atleast_2d(np.asarray(m, float)) for m in (a, b, c, d))
    n, m, p = len(states), len(inputs), len(outputs)
    a = a.reshape(n, n)
    b = b.reshape(n, m)
    c = c.reshape(p, n)
    d = d.reshape(p, m)
    kwargs = {"name": name} if name else {}
    return control.ss(a, b, c, d, states=list(states), inputs=list(inputs), outputs=list(outputs), **kwargs)


def stacked(system: control.StateSpace) -> np.ndarray:
    """The matrix ``[[A, B], [C, D]]`` of ``system``, shape ``(n + p, n + m)``."""
    return np.block([[system.A, system.B], [system.C, system.D]])


def indices(labels, names, what):
    """Positions of ``names`` in ``labels``; an unknown name is a :class:`RobustlvError`."""
    position = {label: k for k, label in enumerate(labels)}
    missing = [name for name in names if name not in position]
    if missing:
        raise RobustlvError(f"{what}: found no signal named {', '.join(missing)}; expected names among "
                            f"{', '.join(labels)}.")
    return [position[name] for name in names]


def subsystem(system: control.StateSpace, inputs: Sequence[str], outputs: Sequence[str]) -> control.StateSpace:
    """The channels ``inputs`` -> ``outputs`` of ``system`` with every state and name kept."""
    i = indices(system.input_labels, inputs, "subsystem inputs")
    o = indices(system.output_labels, outputs, "subsystem outputs")
    return named_ss(system.A, system.B[:, i], system.C[o, :], system.D[np.ix_(o, i)],
                    states=system.state_labels, inputs=inputs, outputs=outputs)


def scaled_channels(system: control.StateSpace, input_scale: Mapping[str, float] | None = None,
                    output_scale: Mapping[str, float] | None = None) -> control.StateSpace:
    """``system`` with inputs multiplied and outputs multiplied by per-name factors (names kept).

    The result is ``diag(output_scale) G(s) diag(input_scale)``; names absent
    from a mapping keep factor 1.
    """
    input_scale = input_scale or {}
    output_scale = output_scale or {}
    indices(system.input_labels, list(input_scale), "scaled inputs")
    indices(system.output_labels, list(output_scale), "scaled outputs")
    si = np.array([input_scale.get(name, 1.0) for name in system.input_labels])
    so = np.array([output_scale.get(name, 1.0) for name in system.output_labels])
    return named_ss(system.A, system.B * si, so[:, None] * system.C, so[:, None] * system.D * si,
                    states=system.state_labels, inputs=system.input_labels, outputs=system.output_labels)


def same_signals(reference, other, what):
    """Refuse ``other`` when its states, inputs or outputs differ from ``reference``'s."""
    for kind in ("state_labels", "input_labels", "output_labels"):
        ref, got = list(getattr(reference, kind)), list(getattr(other, kind))
        if ref != got:
            extra = sorted(set(got) - set(ref))
            lost = sorted(set(ref) - set(got))
            raise RobustlvError(f"{what}: found {kind.split('_')[0]}s that differ from the nominal model's "
                                f"(new: {extra or 'none'}, missing: {lost or 'none'}, or reordered); expected "
                                "the perturbed vehicle to have the same signals, so that its matrices can be "
                                "compared with the nominal ones.")
