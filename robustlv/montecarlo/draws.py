"""Monte Carlo draws: one normalised delta per uncertain parameter, inside its stated range.

Each sample has its own generator, ``numpy.random.default_rng([seed, crc32(slice), axis, index])``, so a
sample's draw depends on the run's seed, the slice, the axis and its number only: not on how the samples are
split into tasks nor on the worker that runs them.

A parameter's value is drawn in physical units and mapped to the normalised delta of the IFL analysis
(:mod:`robustlv.uncertainty.ifl`). With ``up``, ``down`` the stated variation sizes (of the first value the
field path reaches; every value moves by the same ``t``), the physical offset ``x`` from nominal is

* ``uniform`` (the default): ``x = -down + u (up + down)``, ``u`` uniform on [0, 1): every value of the range
  ``[nominal - down, nominal + up]`` equally likely;
* ``normal``: ``x = s up`` for ``s >= 0``, ``s down`` below, with ``s`` normal of standard deviation ``sigma``
  truncated to [-1, 1] (``s = sigma Phi^-1(...)`` by SciPy's ``truncnorm.ppf`` of the same uniform ``u``);

and the delta is the inverse of the bilinear map ``x = a t``, ``t = delta / (1 - b delta)``:
``delta = t / (1 + b t)``, ``t = x / a``, ``a = 2 up down / (up + down)``, ``b = (up - down) / (up + down)``
(``delta = -1`` at ``x = -down``, +1 at ``x = up``).
"""

import zlib

import numpy as np
from scipy.stats import truncnorm

from robustlv.data.uncertainty import NORMAL

AXIS_NUMBERS = {"pitch": 0, "lateral": 1}


def sample_generator(seed, slice_name, axis, index):
    """The generator of one sample: independent of every other sample's, the same wherever it runs."""
    return np.random.default_rng([int(seed), zlib.crc32(slice_name.encode()), AXIS_NUMBERS[axis], int(index)])


def delta_of_offset(x, up, down):
    """The normalised delta at physical offset ``x`` from nominal (``-down <= x <= up``) of the IFL map."""
    if up + down == 0:
        return 0.0
    a, b = 2.0 * up * down / (up + down), (up - down) / (up + down)
    t = x / a
    return float(np.clip(t / (1.0 + b * t), -1.0, 1.0))


def draw_delta(spec, parameter, u):
    """The delta of ``parameter`` (:class:`robustlv.uncertainty.ParameterUncertainty`) at the uniform number
    ``u`` in [0, 1), by the distribution of ``spec`` (:class:`robustlv.data.UncertainParameter`)."""
    up, down = parameter.plus[0], parameter.minus[0]
    if spec.distribution == NORMAL:
        s = float(truncnorm.ppf(u, -1.0 / spec.sigma, 1.0 / spec.sigma)) * spec.sigma
        x = s * (up if s >= 0 else down)
    else:
        x = -down + u * (up + down)
    return delta_of_offset(x, up, down)


def draw_sample(specs, parameters, seed, slice_name, axis, index):
    """``{name: delta}`` of one sample of the parameters ``parameters`` (their set entries ``specs``, same
    order)."""
    u = sample_generator(seed, slice_name, axis, index).random(len(parameters))
    return {p.name: draw_delta(s, p, float(v)) for s, p, v in zip(specs, parameters, u)}
