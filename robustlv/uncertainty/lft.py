"""Linear fractional transformations that keep signal names.

``upper_lft`` closes uncertainty wires of a plant with a constant real
``Delta``; ``lower_lft`` closes a plant with a dynamic system (a controller)
by matching signal names. python-control's ``lft`` computes the same
matrices but regenerates every name.
"""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.errors import RobustlvError
from robustlv.uncertainty.named import indices, named_ss


class UpperLft:
    """:func:`upper_lft` of one named plant for many ``Delta``: ``UpperLft(system, wire_inputs, wire_outputs)(delta)``
    is ``upper_lft(system, delta, wire_inputs, wire_outputs)``, with the wires located by name, the matrices
    partitioned and the signal names of the result made once.

    ``E = Delta (I - D11 Delta)^-1`` is formed by the push-through identity: with ``U = D11[:, K]`` the columns of
    ``D11`` that are not zero and ``V = Delta[K, :]`` (so ``D11 Delta = U V``),
    ``(I - U V)^-1 = I + U (I - V U)^-1 V`` (Henderson and Searle, SIAM Review 23 (1981) 53, eq. (1); Golub and Van
    Loan, sec. 2.1.4), hence ``E = Delta + (Delta U) (I - V U)^-1 V``: an inverse of the size of ``K`` instead of
    the number of wire outputs. ``I - U V`` is singular exactly when ``I - V U`` is (Sylvester's determinant
    identity), which is checked instead.
    """

    def __init__(self, system: control.StateSpace, wire_inputs: Sequence[str], wire_outputs: Sequence[str]):
        w = indices(system.input_labels, wire_inputs, "upper_lft wire inputs")
        z = indices(system.output_labels, wire_outputs, "upper_lft wire outputs")
        inputs, outputs = set(w), set(z)
        u = [k for k in range(system.ninputs) if k not in inputs]
        y = [k for k in range(system.noutputs) if k not in outputs]
        a, b, c, d = system.A, system.B, system.C, system.D
        self.real = np.isrealobj(a)
        self.a, self.b1, self.b2, self.c1, self.c2 = a, b[:, w], b[:, u], c[z, :], c[y, :]
        self.d12, self.d21, self.d22 = d[np.ix_(z, u)], d[np.ix_(y, w)], d[np.ix_(y, u)]
        d11 = d[np.ix_(z, w)]
        self.feedthrough = np.flatnonzero(np.any(d11 != 0, axis=0))
        self.u = d11[:, self.feedthrough]
        self.shape = (len(w), len(z))
        self.labels = {"states": list(system.state_labels), "inputs": [system.input_labels[k] for k in u],
                       "outputs": [system.output_labels[k] for k in y]}

    def __call__(self, delta: ArrayLike) -> control.StateSpace:
        delta = np.atleast_2d(np.asarray(delta))
        if delta.shape != self.shape:
            raise RobustlvError(f"upper_lft: found a Delta of shape {delta.shape}; expected {self.shape}, wire "
                                "inputs by wire outputs.")
        e = delta
        if self.feedthrough.size:
            v = delta[self.feedthrough, :]
            loop = np.eye(self.feedthrough.size) - v @ self.u
            if np.linalg.cond(loop) > 1e12:
                raise RobustlvError("upper_lft: found I - D11 Delta singular (the wires form an algebraic loop "
                                    "that Delta closes exactly); expected a well-posed interconnection.")
            e = delta + (delta @ self.u) @ np.linalg.solve(loop, v)
        if self.real and np.isrealobj(e):
            e = e.real
        a2 = self.a + self.b1 @ e @ self.c1
        b2 = self.b2 + self.b1 @ e @ self.d12
        c2 = self.c2 + self.d21 @ e @ self.c1
        d2 = self.d22 + self.d21 @ e @ self.d12
        return named_ss(a2, b2, c2, d2, **self.labels)


def upper_lft(system: control.StateSpace, delta: ArrayLike, wire_inputs: Sequence[str],
              wire_outputs: Sequence[str]) -> control.StateSpace:
    """Close ``wire_inputs = delta @ wire_outputs`` around ``system``.

    With the plant partitioned as ``[z; y] = [[P11, P12], [P21, P22]] [w; u]``
    (``w`` the wire inputs, ``z`` the wire outputs), the result is the upper
    LFT ``F_u(P, Delta) = P22 + P21 Delta (I - P11 Delta)^-1 P12``, realised on
    the same states:

        A' = A + B1 E C1,  B' = B2 + B1 E D12,  C' = C2 + D21 E C1,
        D' = D22 + D21 E D12,  with  E = Delta (I - D11 Delta)^-1.

    Parameters
    ----------
    system : control.StateSpace
        Named plant holding the wires.
    delta : array_like, shape (len(wire_inputs), len(wire_outputs))
        The constant (real or complex) perturbation.
    wire_inputs, wire_outputs : sequence of str
        Input and output names of the wires.

    Returns
    -------
    control.StateSpace
        The plant without the wires; states, remaining inputs and outputs
        keep their names.
    """
    return UpperLft(system, wire_inputs, wire_outputs)(delta)


def lower_lft(plant: control.StateSpace, controller: control.StateSpace, *,
              keep_outputs: Sequence[str] | None = None) -> control.StateSpace:
    """Close ``plant`` with ``controller`` by signal names (the lower LFT ``F_l(P, K)``).

    Every controller input is a plant output of the same name; every
    controller output drives the plant input of the same name. With
    ``u = Ck xk + Dk y`` and ``y = C2 x + D21 w + D22 u`` the algebraic loop is
    solved with ``(I - Dk D22)^-1``.

    Parameters
    ----------
    plant : control.StateSpace
        Named plant.
    controller : control.StateSpace
        Named controller; its state names must differ from the plant's.
    keep_outputs : sequence of str, optional
        Plant outputs of the result (default: those the controller does not read).

    Returns
    -------
    control.StateSpace
        States: plant states then controller states; inputs: the plant
        inputs the controller does not drive; outputs: ``keep_outputs``.
    """
    clash = set(plant.state_labels) & set(controller.state_labels)
    if clash:
        raise RobustlvError(f"lower_lft: found states named in both plant and controller ({sorted(clash)}); "
                            "expected distinct state names.")
    ui = indices(plant.input_labels, controller.output_labels, "lower_lft plant inputs the controller drives")
    yi = indices(plant.output_labels, controller.input_labels, "lower_lft plant outputs the controller reads")
    wi = [k for k in range(plant.ninputs) if k not in set(ui)]
    if keep_outputs is None:
        keep_outputs = [name for name in plant.output_labels if name not in set(controller.input_labels)]
    zi = indices(plant.output_labels, keep_outputs, "lower_lft kept outputs")
    a, b, c, d = plant.A, plant.B, plant.C, plant.D
    ak, bk, ck, dk = controller.A, controller.B, controller.C, controller.D
    d22 = d[np.ix_(yi, ui)]
    loop = np.eye(len(ui)) - dk @ d22
    if np.linalg.cond(loop) > 1e12:
        raise RobustlvError("lower_lft: found I - Dk D22 singular; expected a well-posed feedback loop.")
    e = np.linalg.inv(loop)
    n, nk = plant.nstates, controller.nstates
    # u = Fx x + Fk xk + Fw w
    fx = e @ dk @ c[yi, :]
    fk = e @ ck
    fw = e @ dk @ d[np.ix_(yi, wi)]
    # y = C2 x + D21 w + D22 u
    yx = c[yi, :] + d22 @ fx
    yk = d22 @ fk
    yw = d[np.ix_(yi, wi)] + d22 @ fw
    top = np.hstack([a + b[:, ui] @ fx, b[:, ui] @ fk])
    bottom = np.hstack([bk @ yx, ak + bk @ yk])
    a2 = np.vstack([top, bottom]).reshape(n + nk, n + nk)
    b2 = np.vstack([b[:, wi] + b[:, ui] @ fw, bk @ yw]).reshape(n + nk, len(wi))
    c2 = np.hstack([c[zi, :] + d[np.ix_(zi, ui)] @ fx, d[np.ix_(zi, ui)] @ fk]).reshape(len(zi), n + nk)
    d2 = d[np.ix_(zi, wi)] + d[np.ix_(zi, ui)] @ fw
    return named_ss(a2, b2, c2, d2, states=list(plant.state_labels) + list(controller.state_labels),
                    inputs=[plant.input_labels[k] for k in wi], outputs=list(keep_outputs))
