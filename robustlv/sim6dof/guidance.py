"""Guidance: the attitude command of the 6-DOF flight (reference section 6.4).

* Pitch, open loop: the pitch attitude above the local horizontal of the case's reference
  trajectory, ``theta_ref(t) = gamma(t) + alpha(t)`` of the stage's trajectory table (stage 2's
  table read at the time since its ignition plus the table's start).
* Heading: on the pad the body ``+z`` axis points to ``PAD_HEADING_DEG``; the roll manoeuvre turns
  it to the launch azimuth between ``ROLL_START_S`` and ``ROLL_END_S`` (a smooth-step in time), and
  stage 1 holds that azimuth.
* Lateral, from ``steering_start_s`` (the first time after max-Q that the stage-1 reference
  trajectory's Q-bar is below ``STEERING_QBAR_PSF``) on: inclination control. The target plane's normal
  ``n_ref`` (ECI) contains the pad at lift-off and has the target inclination on the ascending pass:
  ``n_ref = sin(az_i) N - cos(az_i) E`` at the pad with ``sin(az_i) = cos(i) / cos(lat_c)``. The
  cross-product error ``e = (h x n_ref) . r_hat`` (``h`` the unit angular momentum) is the
  rotation of the orbit plane about the local vertical still needed; the heading command is
  the inertial velocity's heading minus ``INCLINATION_GAIN e`` (limited to ``HEADING_LIMIT_DEG``),
  faded in over ``STEERING_FADE_S`` from the launch azimuth. Yawing about the local vertical turns
  the orbit plane about it: where the flight heads due east (the orbit's vertex) that moves the
  node, not the inclination, so a target inclination above the pad's latitude needs the launch
  azimuth that reaches it (``sin(az) = cos(i) / cos(lat)``) and the control trims what is left.

The command is the quaternion of the frame ``x = cos(theta) D + sin(theta) U``, ``y = D x U``,
``z = x x y`` in ECEF, with ``D`` the horizontal heading direction and ``U`` the local up.
"""

import dataclasses
import math

import numpy as np

from robustlv.sim6dof import quaternion
from robustlv.sim6dof.earth import (
    ecef_to_eci,
    ecef_to_geodetic,
    geodetic_to_ecef,
    local_frame,
)
from robustlv.sim6dof.vectors import cross

PAD_HEADING_DEG = 0.0
ROLL_START_S, ROLL_END_S = 4.0, 14.0
INCLINATION_GAIN = 4.0
HEADING_LIMIT_DEG = 15.0
STEERING_QBAR_PSF = 10.0
STEERING_FADE_S = 10.0


@dataclasses.dataclass(frozen=True)
class Guidance:
    """The reference pitch programs, the launch azimuth and the target plane.

    Attributes
    ----------
    stage_times_s, stage_theta_rad : tuple of numpy.ndarray
        Per stage, the trajectory table's times and ``gamma + alpha``.
    azimuth_rad : float
    plane_normal : numpy.ndarray or None
        ``n_ref`` in ECI; None without a target orbit (no inclination control).
    steering_start_s : float
        When the inclination control starts.
    peg_target : robustlv.sim6dof.upfg.Target or None
        The stage-2 cut-off target; None without a target orbit (stage 2 flies the pitch program).
    peg_stage : robustlv.sim6dof.upfg.Stage
        Stage 2's vacuum thrust and exhaust velocity, as the guidance sees them.
    peg_start_s, peg_ramp_s : float
        When the stage-2 closed-loop guidance engages, and the blend into it.
    """

    stage_times_s: tuple
    stage_theta_rad: tuple
    azimuth_rad: float
    plane_normal: np.ndarray | None
    steering_start_s: float
    peg_target: object
    peg_stage: object
    peg_start_s: float
    peg_ramp_s: float

    def pitch_rad(self, stage, time_s):
        """``theta_ref`` of ``stage`` at the table time ``time_s``."""
        return float(np.interp(time_s, self.stage_times_s[stage - 1], self.stage_theta_rad[stage - 1]))


def target_plane_normal(earth, site, inclination_deg):
    """``n_ref`` of the module docstring (ECI = ECEF at lift-off)."""
    lat, lon = math.radians(site.latitude_deg), math.radians(site.longitude_deg)
    r = geodetic_to_ecef(earth, lat, lon, site.altitude_ft)
    geocentric = math.asin(r[2] / np.linalg.norm(r))
    east = np.array([-math.sin(lon), math.cos(lon), 0.0])
    up = r / np.linalg.norm(r)
    north = cross(up, east)
    s = min(1.0, math.cos(math.radians(inclination_deg)) / math.cos(geocentric))
    c = math.sqrt(1.0 - s * s)
    heading_sign = 1.0 if math.cos(math.radians(site.azimuth_deg)) >= 0 else -1.0
    return s * north - heading_sign * c * east


def steering_start_s(trajectory):
    """First time after the Q-bar peak of a reference trajectory with Q-bar below ``STEERING_QBAR_PSF``."""
    qbar = np.asarray(trajectory.qbar_psf, float)
    peak = int(np.argmax(qbar))
    below = np.nonzero(qbar[peak:] < STEERING_QBAR_PSF)[0]
    return float(trajectory.time_s[peak + below[0]]) if below.size else float(trajectory.time_s[-1])


def _smooth(w):
    w = min(max(w, 0.0), 1.0)
    return w * w * (3.0 - 2.0 * w)


def heading_rad(guidance, time_s, r_eci, v_eci, frame):
    """Heading command (rad from north, clockwise) of the module docstring."""
    pad = math.radians(PAD_HEADING_DEG)
    fixed = pad + (guidance.azimuth_rad - pad) * _smooth((time_s - ROLL_START_S) / (ROLL_END_S - ROLL_START_S))
    if guidance.plane_normal is None or time_s < guidance.steering_start_s:
        return fixed
    east, north = frame[0], frame[1]
    heading = math.atan2(float(v_eci @ east), float(v_eci @ north))
    steered = heading - math.radians(HEADING_LIMIT_DEG) * math.tanh(
        INCLINATION_GAIN * inclination_error(guidance, r_eci, v_eci) / math.radians(HEADING_LIMIT_DEG))
    w = _smooth((time_s - guidance.steering_start_s) / STEERING_FADE_S)
    return fixed + w * math.remainder(steered - fixed, 2.0 * math.pi)


def inclination_error(guidance, r_eci, v_eci):
    """``e = (h x n_ref) . r_hat`` (rad, small)."""
    h = cross(r_eci, v_eci)
    h /= np.linalg.norm(h)
    return float(cross(h, guidance.plane_normal) @ (r_eci / np.linalg.norm(r_eci)))


def command_frame(frame, heading, theta):
    """Columns ``x, y, z`` (ECEF) of the commanded body frame (module docstring)."""
    east, north, up = frame
    d = math.sin(heading) * east + math.cos(heading) * north
    x = math.cos(theta) * d + math.sin(theta) * up
    y = cross(d, up)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, cross(x, y)])


def attitude_command(guidance, earth, stage, table_time_s, time_s, r_ecef, v_ecef, thrust_eci=None):
    """The command quaternion (body in ECEF) at the vehicle's position; with ``thrust_eci`` (the closed-loop
    guidance's unit thrust direction) blended in from ``peg_start_s`` (module docstring)."""
    lat, lon, _ = ecef_to_geodetic(earth, r_ecef)
    frame = local_frame(lat, lon)
    r_eci, v_eci = ecef_to_eci(earth, time_s, r_ecef, v_ecef)
    angle = earth.rotation_rad_s * time_s
    c, s = math.cos(angle), math.sin(angle)
    to_eci = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    heading = heading_rad(guidance, time_s, r_eci, v_eci, frame @ to_eci.T)
    theta = guidance.pitch_rad(stage, table_time_s)
    if thrust_eci is not None:
        d = to_eci.T @ thrust_eci
        east, north, up = frame
        w = _smooth((time_s - guidance.peg_start_s) / guidance.peg_ramp_s)
        theta += w * (math.asin(max(-1.0, min(1.0, float(d @ up)))) - theta)
        heading += w * math.remainder(math.atan2(float(d @ east), float(d @ north)) - heading, 2.0 * math.pi)
    return quaternion.from_matrix(command_frame(frame, heading, theta))
