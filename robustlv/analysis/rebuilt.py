"""The rebuilt (non-LFT) vehicle's closed loop at normalised parameter deltas: the check of every LFT claim.

The vehicle model is rebuilt from the dataset with each uncertain parameter
moved to its value at ``delta`` (:func:`robustlv.uncertainty.dataset_at`) and
closed by the nominal flight control system, as the analysis closes its LFT.
Closing the loop by signal names costs several times the rebuild, so it is
done once, around the nominal vehicle with a full matrix channel: inputs
``w = [w_x; w_y]`` added to the state derivatives and outputs, outputs
``z = [x; u]``. With ``dP = [A B; C D](delta) - [A B; C D](0)`` the rebuilt
loop is then the exact upper LFT

    loop(delta) = F_u(loop_with_channel, dP),

the same matrices as closing the rebuilt vehicle directly (to rounding),
with the states, inputs (``gust``) and outputs (``qalpha``, ``qbeta``) named
as the analysis names them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import control
import numpy as np

from robustlv.analysis.loop import control_layer_close
from robustlv.control.plant import analysis_vehicle
from robustlv.data.slice import SliceDataset
from robustlv.errors import RobustlvError
from robustlv.uncertainty import ParameterUncertainty, dataset_at, named_ss, parameter_ranges, stacked, upper_lft


def with_channel(nominal):
    """``nominal`` with the inputs ``w_k`` into ``[x'; y]`` and the outputs ``z_k`` reading ``[x; u]``."""
    n, m, p = nominal.nstates, nominal.ninputs, nominal.noutputs
    w = [f"rebuilt_w[{k}]" for k in range(n + p)]
    z = [f"rebuilt_z[{k}]" for k in range(n + m)]
    b = np.hstack([nominal.B, np.eye(n, n + p)])
    d = np.block([[nominal.D, np.hstack([np.zeros((p, n)), np.eye(p)])],
                  [np.zeros((n, m)), np.zeros((n, n + p))],
                  [np.eye(m), np.zeros((m, n + p))]])
    c = np.vstack([nominal.C, np.eye(n), np.zeros((m, n))])
    return named_ss(nominal.A, b, c, d, states=nominal.state_labels, inputs=list(nominal.input_labels) + w,
                    outputs=list(nominal.output_labels) + z), w, z


class Rebuilder:
    """The rebuilt vehicle's closed loop at normalised deltas: ``rebuilder(deltas) -> control.StateSpace``.

    Parameters
    ----------
    dataset : SliceDataset
    parameters : sequence of ParameterUncertainty
        The uncertain parameters (their maps from delta to physical values).
    build : callable, optional
        Vehicle builder; default :func:`robustlv.control.plant.analysis_vehicle`.
    close : callable, optional
        ``close(plant, extra_inputs, extra_outputs)``; default the slice's nominal FCS
        (:func:`robustlv.analysis.loop.control_layer_close`).
    **build_options
        Passed to ``build``.
    """

    def __init__(self, dataset: SliceDataset, parameters: Sequence[ParameterUncertainty], *,
             build: Callable[..., control.StateSpace] | None = None,
             close: Callable[..., control.StateSpace] | None = None, **build_options: object) -> None:
        self._dataset, self._parameters = dataset, tuple(parameters)
        self._build = analysis_vehicle if build is None else build
        self._options = build_options
        close = control_layer_close(dataset) if close is None else close
        nominal = self._build(dataset, **build_options)
        self._p0 = stacked(nominal)
        plant, self._w, self._z = with_channel(nominal)
        self._loop = close(plant, self._w, self._z)
        w = [list(self._loop.input_labels).index(name) for name in self._w]
        z = [list(self._loop.output_labels).index(name) for name in self._z]
        self._a, self._b1, self._c1 = self._loop.A, self._loop.B[:, w], self._loop.C[z, :]
        self._d11 = self._loop.D[np.ix_(z, w)]
        self._known = {p.name for p in self._parameters}

    def change(self, deltas: Mapping[str, float]) -> np.ndarray:
        """``[A B; C D](delta) - [A B; C D](0)`` of the rebuilt vehicle."""
        unknown = sorted(set(deltas) - self._known)
        if unknown:
            raise RobustlvError(f"slice {self._dataset.name}: found deltas for {unknown}; expected uncertain "
                                f"parameter names among {', '.join(sorted(self._known))}.")
        return self.change_of(self._build(dataset_at(self._dataset, self._parameters, deltas), **self._options))

    def change_of(self, model: control.StateSpace) -> np.ndarray:
        """``[A B; C D](model) - [A B; C D](0)`` of a vehicle already rebuilt (same states, inputs, outputs)."""
        return stacked(model) - self._p0

    def __call__(self, deltas):
        return upper_lft(self._loop, self.change(deltas), self._w, self._z)

    def largest_pole_real(self, deltas: Mapping[str, float]) -> float:
        """Largest real part of the rebuilt loop's poles: ``A + B1 dP (I - D11 dP)^-1 C1`` without building the
        named system (the same matrix ``__call__`` returns)."""
        return self.largest_pole_real_of_change(self.change(deltas))

    def largest_pole_real_of(self, model: control.StateSpace) -> float:
        """:meth:`largest_pole_real` of a vehicle already rebuilt by the builder (``model``)."""
        return self.largest_pole_real_of_change(self.change_of(model))

    def largest_pole_real_of_change(self, change: np.ndarray) -> float:
        """:meth:`largest_pole_real` of a vehicle given by its change ``[A B; C D] - [A B; C D](0)`` (same
        states, inputs, outputs): a model that is not a rebuild, such as the sum of one-at-a-time changes."""
        e = change @ np.linalg.inv(np.eye(self._d11.shape[0]) - self._d11 @ change)
        return float(np.linalg.eigvals(self._a + self._b1 @ e @ self._c1).real.max())


def rebuilt_closed_loop(slice_dataset: SliceDataset, deltas: Mapping[str, float], *,
                        scale_uncertainty: float = 1.0) -> control.StateSpace:
    """The closed loop of the rebuilt (non-LFT) vehicle of ``slice_dataset`` at normalised parameter deltas.

    Parameters
    ----------
    slice_dataset : SliceDataset
        With its uncertainty set and control design loaded.
    deltas : dict
        Parameter name to normalised delta: 0 nominal, -1 and +1 the ends of its stated range (the map
        ``nominal + a delta / (1 - b delta)`` of :mod:`robustlv.uncertainty.ifl`); missing parameters at 0.
    scale_uncertainty : float
        Factor on every variation, as the analysis's.

    Returns
    -------
    control.StateSpace
        The loop :func:`robustlv.analysis.analyse_slice` closes around its LFT, with the rebuilt vehicle:
        the analysis vehicle (slosh, flex, tail-wags-dog) and the slice's nominal FCS; input ``gust``,
        outputs ``qalpha``, ``qbeta``.
    """
    if slice_dataset.uncertainty_set is None:
        raise RobustlvError(f"slice {slice_dataset.name}: found no uncertainty set; expected the dataset's "
                            "'uncertainty' key to name one (see cases/<vehicle>/uncertainty/).")
    parameters = parameter_ranges(slice_dataset, slice_dataset.uncertainty_set.scaled(scale_uncertainty))
    return Rebuilder(slice_dataset, parameters)(dict(deltas))
