"""The broken loops of one axis around vehicles rebuilt at drawn parameters, as upper LFTs built once per slice.

Breaking a loop by signal names (:func:`robustlv.control.loops.break_loops`) costs more than the margins read from
it, and the rebuilt vehicle differs from the nominal one only in its matrices. So, as
:class:`robustlv.analysis.Rebuilder` does for the closed loop, each broken loop is built once around the nominal
vehicle with a full matrix channel (:func:`robustlv.analysis.rebuilt.with_channel`: inputs ``w`` into the state
derivatives and outputs, outputs ``z = [x; u]``), and with ``dP = [A B; C D](rebuilt) - [A B; C D](nominal)``
the loop of a rebuilt vehicle is the exact upper LFT

    L(rebuilt) = F_u(L_with_channel, dP)

(:func:`robustlv.uncertainty.upper_lft`, partitioned once per loop: :class:`robustlv.uncertainty.lft.UpperLft`):
the same matrices, to rounding, as assembling the rebuilt vehicle with the nominal mixing and actuators and breaking
it again (:func:`robustlv.montecarlo.sample.flown_by_nominal_fcs`), with the same state names. The loops of an
axis are broken together once; each broken alone (the other closed) and the response of the two together come
from closing that realisation (:func:`loops_from_one_closure`), so that two loops cost two eigen-decompositions,
not three. The rigid loops (without slosh and flex) get their own
channel around the nominal rigid vehicle.
"""

import dataclasses
from collections.abc import Callable

import control
import numpy as np

from robustlv.analysis.margins import AXIS_DEMANDS
from robustlv.analysis.rebuilt import with_channel
from robustlv.control.loops import break_loops
from robustlv.control.modal import frequency_response
from robustlv.control.plant import analysis_vehicle, assemble_plant
from robustlv.uncertainty import stacked
from robustlv.uncertainty.lft import UpperLft
from robustlv.uncertainty.named import named_ss


@dataclasses.dataclass(frozen=True, kw_only=True)
class AxisLoops:
    """The broken loops of one axis for one vehicle.

    Attributes
    ----------
    loops, rigid : dict
        Demand to its loop broken alone (the others closed), with slosh and flex and without.
    multiloop : control.StateSpace
        The axis's loops broken together (the single loop for pitch).
    multiloop_response : callable
        ``omega -> L(j omega)`` of ``multiloop``, shape ``(len(omega), loops, loops)``, from the decomposition of a
        single loop's state matrix (:func:`loops_from_one_closure`).
    """

    loops: dict
    rigid: dict
    multiloop: control.StateSpace
    multiloop_response: Callable[[np.ndarray], np.ndarray]


def closed_except(loop: control.StateSpace, kept: int) -> control.StateSpace:
    """The broken loops ``loop`` (``z = L u``, closed by ``u = -z``) with every channel but ``kept`` closed through an
    injection ``d``: ``u_c = d_c - z_c``. Inputs ``[u_kept, d_c]``, outputs ``[z_kept, z_c]``, the same states.

    With ``M = (I + D_cc)^-1`` (``k`` the kept channel, ``c`` the others; the feedback formulas of Zhou, Doyle and
    Glover, Robust and Optimal Control, 1996, sec. 3.6):

        A' = A - B_c M C_c,  B' = [B_k - B_c M D_ck,  B_c - B_c M D_cc],
        C' = [C_k - D_kc M C_c;  M C_c],  D' = [D_kk - D_kc M D_ck,  D_kc - D_kc M D_cc;  M D_ck,  M D_cc].
    """
    a, b, c, d = (np.asarray(m, float) for m in (loop.A, loop.B, loop.C, loop.D))
    k, o = [kept], [i for i in range(loop.ninputs) if i != kept]
    m = np.linalg.inv(np.eye(len(o)) + d[np.ix_(o, o)])
    bm, mc = b[:, o] @ m, m @ c[o]
    dm = d[np.ix_(k, o)] @ m
    a2 = a - bm @ c[o]
    b2 = np.hstack([b[:, k] - bm @ d[np.ix_(o, k)], b[:, o] - bm @ d[np.ix_(o, o)]])
    c2 = np.vstack([c[k] - dm @ c[o], mc])
    d2 = np.block([[d[np.ix_(k, k)] - dm @ d[np.ix_(o, k)], d[np.ix_(k, o)] - dm @ d[np.ix_(o, o)]],
                   [m @ d[np.ix_(o, k)], m @ d[np.ix_(o, o)]]])
    names = list(loop.input_labels)
    return named_ss(a2, b2, c2, d2, states=loop.state_labels, inputs=[names[kept], *(f"d_{names[i]}" for i in o)],
                    outputs=[loop.output_labels[kept], *(loop.output_labels[i] for i in o)])


def loops_from_one_closure(multiloop: control.StateSpace, demands: tuple) -> tuple[dict, Callable]:
    """Each loop of two broken together (``multiloop``, demands ``demands``) broken alone, and the response of the
    two, from the closures :func:`closed_except`: loop ``j`` alone is the SISO part of ``G_j = closed_except(L, j)``
    (``L_11 - L_12 (1 + L_22)^-1 L_21`` for the first), and, from ``G = G_0`` at each frequency, with
    ``q = 1 / (1 - G_22) = 1 + L_22``, ``L_22 = G_22 q``, ``L_21 = G_21 q``, ``L_12 = G_12 q`` and
    ``L_11 = G_11 + G_12 G_21 q``: the multi-loop response shares the state matrix, hence the eigen-decomposition
    (:func:`robustlv.control.modal.eigen`), of the first loop alone. One demand: the loop itself."""
    if len(demands) == 1:
        return {demands[0]: multiloop}, lambda omega: frequency_response(multiloop, omega)
    closed = [closed_except(multiloop, j) for j in range(len(demands))]
    singles = {d: named_ss(g.A, g.B[:, :1], g.C[:1], g.D[:1, :1], states=g.state_labels, inputs=[d],
                           outputs=[f"{d}_loop"]) for d, g in zip(demands, closed)}

    def response(omega):
        g = frequency_response(closed[0], omega)
        q = 1.0 / (1.0 - g[:, 1, 1])
        return np.stack([np.stack([g[:, 0, 0] + g[:, 0, 1] * g[:, 1, 0] * q, g[:, 0, 1] * q], axis=-1),
                         np.stack([g[:, 1, 0] * q, g[:, 1, 1] * q], axis=-1)], axis=-2)

    return singles, response


class _Channelled:
    """One vehicle's nominal model with its channel, and the loops broken around it."""

    def __init__(self, nominal, loops, groups):
        self.nominal = stacked(nominal)
        plant, self.w, self.z = with_channel(nominal)
        plant = assemble_plant(plant, loops.mixing, loops.actuators)
        self.broken = {group: UpperLft(break_loops(plant, loops.fcs, list(group), name=f"{'+'.join(group)}_loop",
                                                   extra_inputs=self.w, extra_outputs=self.z), self.w, self.z)
                       for group in groups}

    def at(self, model):
        change = stacked(model) - self.nominal
        return {group: loop(change) for group, loop in self.broken.items()}


class PerturbedLoops:
    """The broken loops of ``axis`` of a slice's control layer ``loops``
    (:class:`robustlv.control.slice_analysis.SliceLoops`) around rebuilt vehicles:
    ``perturbed.at(vehicle, rigid_vehicle) -> AxisLoops``, with ``vehicle`` and ``rigid_vehicle`` the analysis
    vehicle of the perturbed dataset with and without slosh and flex
    (:func:`robustlv.control.plant.analysis_vehicle`)."""

    def __init__(self, dataset, loops, axis):
        self.demands = tuple(d for d in AXIS_DEMANDS[axis] if d in loops.demands)
        self._full = _Channelled(analysis_vehicle(dataset), loops, [self.demands])
        self._rigid = _Channelled(analysis_vehicle(dataset, slosh=False, flex=False), loops,
                                  [(d,) for d in self.demands])

    def at(self, vehicle: control.StateSpace, rigid_vehicle: control.StateSpace) -> AxisLoops:
        multiloop, rigid = self._full.at(vehicle)[self.demands], self._rigid.at(rigid_vehicle)
        singles, response = loops_from_one_closure(multiloop, self.demands)
        return AxisLoops(loops=singles, rigid={d: rigid[(d,)] for d in self.demands}, multiloop=multiloop,
                         multiloop_response=response)
