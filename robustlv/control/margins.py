"""Stability margins of a broken loop: gain and phase margins, crossover, and the Nichols exclusion zones."""

import dataclasses

import control
import numpy as np

from robustlv.control.errors import ControlError

NICHOLS_ZONE_DEG = 40.0
NICHOLS_ZONE_DB = 8.0


POLYNOMIAL_STATES = 12
# crossings below this frequency are the static gain of integrating loops, not margins
STATIC_BELOW_RAD_S = 1e-4
REFINE_POINTS = 81


def frequency_grid(low_rad_s=1e-3, high_rad_s=1e3, points=600):
    """Logarithmic frequency grid (rad/s) used for margins and plots."""
    return np.logspace(np.log10(low_rad_s), np.log10(high_rad_s), points)


@dataclasses.dataclass(frozen=True)
class LoopMargins:
    """Margins of a loop transfer L(s), closed as 1 / (1 + L) (negative feedback).

    Attributes
    ----------
    gain_margin_db : float
        Smallest gain increase that makes |L| = 1 where the phase crosses -180 deg (+inf if none).
    gain_reduction_margin_db : float
        Smallest gain decrease (negative dB) at a -180 deg crossing below 0 dB gain, the
        low-frequency margin of an aerodynamically unstable vehicle (-inf if none).
    phase_margin_deg : float
        180 deg + phase of L at the gain crossover with the smallest absolute margin (+inf if none).
    crossover_rad_s : float
        That gain crossover frequency: the control bandwidth.
    gain_margin_rad_s, gain_reduction_margin_rad_s : float
        Phase-crossover frequencies of the two gain margins (nan if none).
    """

    gain_margin_db: float
    gain_reduction_margin_db: float
    phase_margin_deg: float
    crossover_rad_s: float
    gain_margin_rad_s: float
    gain_reduction_margin_rad_s: float

    def meets(self, gain_db, phase_deg):
        """Whether both gain margins exceed ``gain_db`` and the phase margin ``phase_deg``."""
        return (self.gain_margin_db >= gain_db and self.gain_reduction_margin_db <= -gain_db
                and abs(self.phase_margin_deg) >= phase_deg and self.phase_margin_deg > 0)


def loop_response(loop, omega):
    """Complex frequency response L(j w) of a SISO StateSpace on the grid ``omega``."""
    if loop.ninputs != 1 or loop.noutputs != 1:
        raise ControlError(f"loop {loop.name}", f"{loop.noutputs} outputs and {loop.ninputs} inputs",
                           "a single-input single-output broken loop")
    return np.asarray(control.frequency_response(loop, omega).complex).reshape(-1)


def _response_data(loop, omega):
    response = loop_response(loop, omega)
    return np.abs(response), np.degrees(np.angle(response)), omega


def _margins(data):
    gm, pm, _, wpc, wgc, _ = control.stability_margins(data, returnall=True, epsw=STATIC_BELOW_RAD_S)
    return tuple(np.atleast_1d(np.asarray(v, float)) for v in (gm, pm, wpc, wgc))


def loop_margins(loop, omega=None):
    """Gain and phase margins of the broken loop ``loop`` by :func:`control.stability_margins`.

    A loop of at most ``POLYNOMIAL_STATES`` states goes to python-control as
    it is (exact polynomial crossings); a larger one as its frequency
    response (mag, phase, omega), evaluated from the state-space form on
    ``omega`` (default :func:`frequency_grid`), whose crossings python-control
    interpolates, because the transfer-function form of a loop with many
    lightly damped modes is numerically unreliable; the response is then
    evaluated again densely (``REFINE_POINTS`` over +-2 %) around every
    crossing found and the margins taken from that.
    Every -180 deg crossing is a gain margin: above 0 dB gain it is a
    gain-reduction margin (conditionally stable loop), below it the usual one.

    Parameters
    ----------
    loop : control.StateSpace
        SISO loop transfer L(s), negative-feedback convention.
    omega : array_like, optional
        Frequencies (rad/s).

    Returns
    -------
    LoopMargins
    """
    if loop.nstates <= POLYNOMIAL_STATES and omega is None:
        loop_response(loop, [1.0])
        gm, pm, wpc, wgc = _margins(loop)
    else:
        omega = frequency_grid() if omega is None else np.asarray(omega, float)
        gm, pm, wpc, wgc = _margins(_response_data(loop, omega))
        # crossings near lightly damped modes need a finer grid than the sweep: refine around each
        near = [np.linspace(0.98 * w, 1.02 * w, REFINE_POINTS) for w in np.concatenate([wpc, wgc]) if w > 0]
        if near:
            gm, pm, wpc, wgc = _margins(_response_data(loop, np.unique(np.concatenate([omega, *near]))))
    gm_db = 20.0 * np.log10(gm)
    up, down = gm_db > 0, gm_db < 0
    gain_margin = (gm_db[up].min(), wpc[up][np.argmin(gm_db[up])]) if up.any() else (np.inf, np.nan)
    reduction = (gm_db[down].max(), wpc[down][np.argmax(gm_db[down])]) if down.any() else (-np.inf, np.nan)
    pm = (pm + 180.0) % 360.0 - 180.0
    if pm.size:
        i = int(np.argmin(np.abs(pm)))
        phase = (float(pm[i]), float(wgc[i]))
    else:
        phase = (np.inf, np.nan)
    return LoopMargins(gain_margin_db=float(gain_margin[0]), gain_reduction_margin_db=float(reduction[0]),
                       phase_margin_deg=phase[0], crossover_rad_s=phase[1],
                       gain_margin_rad_s=float(gain_margin[1]), gain_reduction_margin_rad_s=float(reduction[1]))


def nichols_coordinates(response):
    """Nichols-chart coordinates of L(j w): phase in degrees, unwrapped and continuous, and gain in dB."""
    phase = np.degrees(np.unwrap(np.angle(response)))
    return phase, 20.0 * np.log10(np.abs(response))


def exclusion_zone_violations(response, omega, *, phase_deg=NICHOLS_ZONE_DEG, gain_db=NICHOLS_ZONE_DB):
    """Frequencies where the Nichols locus enters a critical-point diamond.

    The diamond around each critical point (-180 + k 360 deg, 0 dB) is
    ``|phase - critical| / phase_deg + |gain| / gain_db < 1``.

    Returns
    -------
    numpy.ndarray
        The frequencies (rad/s) of ``omega`` inside a diamond (empty: the locus keeps clear).
    """
    phase, gain = nichols_coordinates(response)
    offset = (phase + 180.0 + 180.0) % 360.0 - 180.0
    inside = np.abs(offset) / phase_deg + np.abs(gain) / gain_db < 1.0
    return np.asarray(omega)[inside]
