"""Nominal stability of the system a mu analysis starts from.

Robust stability by mu assumes the nominal loop ``M(s)`` is stable: for a
stable ``M``, the loop closed by ``Delta`` is stable for every ``Delta`` of the
structure with ``||Delta|| <= 1`` if and only if ``mu(M(j omega)) < 1`` at
every frequency (the small-mu theorem, Packard and Doyle 1993). A pole ``p`` of ``M`` counts as unstable when::

    Re p >= -STABILITY_RTOL * max(1, |p|),

so a pole on the imaginary axis up to rounding (an integrator computed as
``-1e-15``) is refused as well as one in the right half-plane.
"""

import control
import numpy as np

STABILITY_RTOL = 1e-12
"""Relative margin to the imaginary axis below which a pole counts as unstable (see the module docstring)."""


def unstable_poles(system: control.StateSpace) -> np.ndarray:
    """The poles ``p`` of ``system`` with ``Re p >= -STABILITY_RTOL * max(1, |p|)`` (empty for a stable or static
    system)."""
    poles = np.linalg.eigvals(np.asarray(system.A)) if system.nstates else np.array([], dtype=complex)
    return poles[poles.real >= -STABILITY_RTOL * np.maximum(1.0, np.abs(poles))]
