"""Time simulation of a linear system with non-linear blocks wrapped around it, joined by signal names.

The linear part is a named continuous ``control.StateSpace``
``x' = A x + B u``, ``y = C x + D u``. A block (gimbal actuator, RCS, slosh
pendulum) reads signals by name (outputs of the linear system, or external
inputs) and drives inputs of the linear system by name. A block is any object
with

* ``name``, and tuples of names ``states``, ``inputs``, ``outputs``;
* ``initial_state()`` (array over ``states``) and ``initial_mode()`` (the
  discrete part of its state, an immutable value, or None);
* ``derivative(t, x, u, mode)`` and ``output(t, x, u, mode)``: continuous
  dynamics ``x' = f(t, x, u, mode)``, ``y = h(t, x, u, mode)`` with ``u`` the
  values of ``inputs``;
* ``sample_s``: None for a purely continuous block, else the period of its
  discrete logic, and then ``update(k, t, x, u, mode) -> (x, mode)`` run at
  ``t = k sample_s`` (jet firing, stick/slip of friction, noise samples held
  over the period);
* optionally ``feedthrough(mode)``: the Jacobian ``dh/du`` in that mode (a block whose
  feed-through depends on more than its mode gives none).

Continuous blocks run inside one call of :func:`scipy.integrate.solve_ivp`
over the whole span; with discrete blocks the span is cut at the sample
instants (a fixed step), the logic runs at each instant and the solver
integrates the continuous dynamics between them with the modes held.
Where a block output feeds a linear input that reaches, through ``D``, a
signal the block reads (the tail-wags-dog torque on a gimbal, the tank
acceleration under a pendulum's force), the algebraic loop
``y_b = h(C x + D [w; y_b])`` is solved at each evaluation by Newton steps
``(I - H D) dy = h - y_b`` with the blocks' feed-through Jacobians ``H``
(zero for a block without ``feedthrough``: a fixed-point iteration).
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Mapping, Sequence

import control
import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp
from scipy.linalg import block_diag

from robustlv.sim.errors import SimulationError
from robustlv.sim.history import TimeHistory

LOOP_TOLERANCE = 1e-11
LOOP_ITERATIONS = 60


class _Inputs:
    """External inputs of the simulation, linearly interpolated between the given samples."""

    def __init__(self, names, given, time_s):
        self.names = list(names)
        self.time = np.asarray(time_s, float)
        self.table = np.zeros((len(self.names), self.time.size))
        self.functions = {}
        for name, value in given.items():
            row = self.names.index(name)
            if callable(value):
                self.functions[row] = value
            else:
                value = np.broadcast_to(np.asarray(value, float), self.time.shape)
                self.table[row] = value

        varying = np.ptp(self.table, axis=1) > 0 if self.time.size > 1 else np.zeros(len(self.names), bool)
        self.rows = np.flatnonzero(varying)
        self.constant = self.table[:, 0].copy()
        self.times = self.time.tolist()

    def __call__(self, t):
        w = self.constant.copy()
        if self.rows.size:
            i = min(max(bisect.bisect_right(self.times, t) - 1, 0), len(self.times) - 2)
            frac = (t - self.times[i]) / (self.times[i + 1] - self.times[i])
            w[self.rows] = (1.0 - frac) * self.table[self.rows, i] + frac * self.table[self.rows, i + 1]
        for row, function in self.functions.items():
            w[row] = function(t)
        return w


def _check_names(system, blocks, inputs, initial):
    driven = [y for b in blocks for y in b.outputs]
    clash = sorted({y for y in driven if driven.count(y) > 1})
    if clash:
        raise SimulationError("simulation blocks", f"the inputs {clash} driven by two blocks",
                              "each linear input driven by one block at most")
    lin_in = list(system.input_labels)
    stray = [y for y in driven if y not in lin_in]
    if stray:
        raise SimulationError("simulation blocks", f"block outputs {stray} that are not inputs of {system.name}",
                              f"inputs among {lin_in}")
    both = sorted(set(driven) & set(inputs))
    if both:
        raise SimulationError("simulation inputs", f"the signals {both} given as inputs and driven by blocks",
                              "each input either given or driven")
    unknown = [u for u in inputs if u not in lin_in]
    if unknown:
        raise SimulationError("simulation inputs", f"the signals {unknown}", f"inputs of {system.name} among {lin_in}")
    readable = set(system.output_labels) | set(lin_in)
    for b in blocks:
        missing = [u for u in b.inputs if u not in readable or u in driven and u not in system.output_labels]
        if missing:
            raise SimulationError(f"block {b.name}", f"inputs {missing} that the simulation does not provide",
                                  f"outputs of {system.name} or external inputs")
    states = list(system.state_labels) + [x for b in blocks for x in b.states]
    unknown = [x for x in initial if x not in states]
    if unknown:
        raise SimulationError("initial state", f"the states {unknown}", f"states among {states}")


def simulate(system: control.StateSpace, time_s: ArrayLike, *,
             inputs: Mapping[str, ArrayLike | float | Callable[[float], float]] | None = None,
             blocks: Sequence[object] = (), initial: Mapping[str, float] | None = None, method: str = "DOP853",
             rtol: float = 1e-9, atol: float = 1e-12, sample_s: float | None = None,
             max_step: float = np.inf) -> TimeHistory:
    """Simulate ``system`` with ``blocks`` wrapped around it (module docstring) and return the time history.

    Solves ``x' = A x + B [w; y_b]``, ``x_b' = f_b(t, x_b, u_b, mode_b)``,
    ``y_b = h_b(t, x_b, u_b, mode_b)`` with ``u_b`` the named signals of
    ``C x + D [w; y_b]`` and of ``w``, ``w`` the external inputs.

    Parameters
    ----------
    system : control.StateSpace
        Continuous linear part with named states, inputs and outputs.
    time_s : array_like
        Increasing output times (s); the simulation spans the first to the last.
    inputs : dict, optional
        Input name to samples over ``time_s`` (linearly interpolated between them), a constant, or a
        function of t. Inputs neither given nor driven by a block are zero.
    blocks : sequence
        Non-linear blocks (module docstring).
    initial : dict, optional
        State name (of ``system`` or of a block) to initial value; others start at zero or at the
        block's ``initial_state()``.
    method, rtol, atol, max_step
        Passed to :func:`scipy.integrate.solve_ivp`.
    sample_s : float, optional
        Period of the discrete logic; default the smallest ``sample_s`` of the blocks.

    Returns
    -------
    TimeHistory
        The outputs of ``system``, then the block outputs and block states, then the given inputs.
    """
    time_s = np.asarray(time_s, float)
    if time_s.ndim != 1 or time_s.size < 2 or np.any(np.diff(time_s) <= 0):
        raise SimulationError("simulation times", f"{time_s.size} values, not strictly increasing or fewer than 2",
                              "at least two increasing times")
    inputs, initial, blocks = dict(inputs or {}), dict(initial or {}), tuple(blocks)
    _check_names(system, blocks, inputs, initial)
    lin_in, lin_out = list(system.input_labels), list(system.output_labels)
    driven = [y for b in blocks for y in b.outputs]
    external = [u for u in lin_in if u not in driven]
    a, b, c, d = (np.asarray(m, float) for m in (system.A, system.B, system.C, system.D))
    n = a.shape[0]
    iw = [lin_in.index(u) for u in external]
    ib = [lin_in.index(u) for u in driven]
    read = list(dict.fromkeys(u for blk in blocks for u in blk.inputs if u in lin_out))
    ir = [lin_out.index(u) for u in read]
    b_w, b_b = b[:, iw], b[:, ib]
    c_r, d_rw, d_rb = c[ir], d[np.ix_(ir, iw)], d[np.ix_(ir, ib)]
    looped = bool(np.any(d_rb))
    pool = read + external
    picks = [np.array([pool.index(u) if u in read else len(read) + external.index(u) for u in blk.inputs], int)
             for blk in blocks]
    sizes = np.cumsum([0] + [len(blk.states) for blk in blocks])
    out_sizes = np.cumsum([0] + [len(blk.outputs) for blk in blocks])
    w_of = _Inputs(external, inputs, time_s)

    x0 = np.zeros(n + sizes[-1])
    for j, blk in enumerate(blocks):
        x0[n + sizes[j]:n + sizes[j + 1]] = blk.initial_state()
    all_states = list(system.state_labels) + [x for blk in blocks for x in blk.states]
    for name, value in initial.items():
        x0[all_states.index(name)] = value
    modes = tuple(blk.initial_mode() for blk in blocks)
    guess = np.zeros(out_sizes[-1])

    selection = np.zeros((sum(len(p) for p in picks), len(pool)))
    selection[np.arange(selection.shape[0]), np.concatenate(picks) if picks else []] = 1.0
    loop_gain = selection[:, :len(read)] @ d_rb
    jacobians = [hasattr(blk, "feedthrough") for blk in blocks]
    newton = {}

    def newton_step(modes):
        """``(I - H D)^-1`` for the modes held over the current period."""
        key = id(modes)
        if key not in newton:
            h = block_diag(*[blk.feedthrough(modes[j]) if jacobians[j]
                             else np.zeros((len(blk.outputs), len(blk.inputs))) for j, blk in enumerate(blocks)])
            newton.clear()
            newton[key] = (modes, np.linalg.inv(np.eye(h.shape[0]) - h @ loop_gain))
        return newton[key][1]

    def evaluate(t, state, modes):
        nonlocal guess
        x, w = state[:n], w_of(t)
        base = c_r @ x + d_rw @ w
        y_b = guess
        for _ in range(LOOP_ITERATIONS):
            pool_values = np.concatenate([base + d_rb @ y_b, w])
            us = [pool_values[p] for p in picks]
            xs = [state[n + sizes[j]:n + sizes[j + 1]] for j in range(len(blocks))]
            new = np.concatenate([np.atleast_1d(blk.output(t, xs[j], us[j], modes[j]))
                                  for j, blk in enumerate(blocks)]) if blocks else np.zeros(0)
            if not looped or np.max(np.abs(new - y_b), initial=0.0) <= LOOP_TOLERANCE * (1.0 + np.max(np.abs(new),
                                                                                                     initial=0.0)):
                break
            y_b = y_b + newton_step(modes) @ (new - y_b)
        else:
            raise SimulationError(f"simulation of {system.name} at t = {t:g} s",
                                  "an algebraic loop between the blocks and the linear system that does not settle",
                                  "block outputs whose feed-through, times the linear D, has a gain below 1")
        guess = new
        return x, w, new, us

    def rhs(t, state, modes):
        x, w, y_b, us = evaluate(t, state, modes)
        parts = [a @ x + b_w @ w + b_b @ y_b]
        parts += [np.atleast_1d(blk.derivative(t, state[n + sizes[j]:n + sizes[j + 1]], us[j], modes[j]))
                  for j, blk in enumerate(blocks)]
        return np.concatenate(parts)

    names = lin_out + [y for y in driven if y not in lin_out]
    extra_out = [driven.index(y) for y in driven if y not in lin_out]
    block_states = [n + i for i, x in enumerate(all_states[n:]) if x not in names]
    names += [all_states[i] for i in block_states]
    given = [u for u in inputs if u not in names]
    names += given
    ig = [external.index(u) for u in given]
    order = np.concatenate([iw, ib]).astype(int)
    c_all = c
    d_all = d[:, order]

    def record(t, state, modes):
        x, w, y_b, _ = evaluate(t, state, modes)
        y = c_all @ x + d_all @ np.concatenate([w, y_b])
        return np.concatenate([y, y_b[extra_out], state[block_states], w[ig]])

    t0, tf = time_s[0], time_s[-1]
    periods = [blk.sample_s for blk in blocks if blk.sample_s is not None]
    dt = sample_s if sample_s is not None else (min(periods) if periods else None)
    values = np.zeros((len(names), time_s.size))
    options = dict(method=method, rtol=rtol, atol=atol, max_step=max_step)
    if dt is None:
        sol = solve_ivp(rhs, (t0, tf), x0, t_eval=time_s, args=(modes,), **options)
        _check(sol, system)
        for k, t in enumerate(time_s):
            values[:, k] = record(t, sol.y[:, k], modes)
        return TimeHistory(time_s.copy(), tuple(names), values)
    if dt <= 0:
        raise SimulationError("simulation sample time", f"{dt:g} s", "a positive period of the discrete logic")
    count = max(int(np.ceil((tf - t0) / dt - 1e-9)), 1)
    edges = np.append(t0 + dt * np.arange(count), tf)
    state = x0
    for k, (ta, tb) in enumerate(zip(edges[:-1], edges[1:])):
        _, _, _, us = evaluate(ta, state, modes)
        state, updated = state.copy(), list(modes)
        for j, blk in enumerate(blocks):
            if blk.sample_s is not None:
                xb, updated[j] = blk.update(k, ta, state[n + sizes[j]:n + sizes[j + 1]], us[j], modes[j])
                state[n + sizes[j]:n + sizes[j + 1]] = xb
        modes = tuple(updated)
        last = k == len(edges) - 2
        inside = (time_s >= ta) & ((time_s <= tb) if last else (time_s < tb))
        sol = solve_ivp(rhs, (ta, tb), state, dense_output=True, args=(modes,), first_step=min(tb - ta, max_step),
                        **options)
        _check(sol, system)
        for kk in np.flatnonzero(inside):
            values[:, kk] = record(time_s[kk], sol.sol(time_s[kk]), modes)
        state = sol.y[:, -1]
    return TimeHistory(time_s.copy(), tuple(names), values)


def _check(sol, system):
    if not sol.success:
        raise SimulationError(f"simulation of {system.name}", f"the ODE solver stopping: {sol.message}",
                              "a run to the end time (a diverging response, or a too tight tolerance)")
