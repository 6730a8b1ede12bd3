"""Attitude quaternions ``q = (q0, q1, q2, q3)``, scalar first, of the body frame in a reference frame.

Hamilton's convention: ``q = (cos(a/2), sin(a/2) n)`` turns the reference frame into
the body frame by the angle ``a`` about the unit vector ``n``, and body components map to
reference components by ``v_ref = C(q) v_body = q (x) (0, v_body) (x) q*``.
Kinematics: ``q' = q (x) (0, w) / 2`` with ``w`` the body rate relative to the
reference frame in body axes (Kuipers, *Quaternions and Rotation Sequences*, 1999, sec. 11.5).
"""

import math

import numpy as np


def multiply(a, b):
    """Hamilton product ``a (x) b``."""
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return np.array([a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3, a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
                     a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1, a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0])


def conjugate(q):
    """``q*``: the inverse rotation of a unit quaternion."""
    return np.array([q[0], -q[1], -q[2], -q[3]])


def to_matrix(q):
    """``C(q)``: body-to-reference direction cosines of a unit quaternion."""
    q0, q1, q2, q3 = q
    return np.array([[1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
                     [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
                     [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)]])


def from_matrix(c):
    """The unit quaternion (``q0 >= 0``) of a body-to-reference rotation matrix (Shepperd's method)."""
    c = np.asarray(c, float)
    trace = c[0, 0] + c[1, 1] + c[2, 2]
    options = (trace, c[0, 0], c[1, 1], c[2, 2])
    k = int(np.argmax(options))
    if k == 0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = [0.25 * s, (c[2, 1] - c[1, 2]) / s, (c[0, 2] - c[2, 0]) / s, (c[1, 0] - c[0, 1]) / s]
    elif k == 1:
        s = 2.0 * math.sqrt(1.0 + c[0, 0] - c[1, 1] - c[2, 2])
        q = [(c[2, 1] - c[1, 2]) / s, 0.25 * s, (c[0, 1] + c[1, 0]) / s, (c[0, 2] + c[2, 0]) / s]
    elif k == 2:
        s = 2.0 * math.sqrt(1.0 + c[1, 1] - c[0, 0] - c[2, 2])
        q = [(c[0, 2] - c[2, 0]) / s, (c[0, 1] + c[1, 0]) / s, 0.25 * s, (c[1, 2] + c[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + c[2, 2] - c[0, 0] - c[1, 1])
        q = [(c[1, 0] - c[0, 1]) / s, (c[0, 2] + c[2, 0]) / s, (c[1, 2] + c[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    return q if q[0] >= 0 else -q


def rate(q, w):
    """``q' = q (x) (0, w) / 2``."""
    q0, q1, q2, q3 = q
    p, r, s = w
    return 0.5 * np.array([-q1 * p - q2 * r - q3 * s, q0 * p + q2 * s - q3 * r, q0 * r - q1 * s + q3 * p,
                           q0 * s + q1 * r - q2 * p])


def error_angles(q_command, q_body):
    """Small-angle attitude errors (roll, pitch, yaw; rad) of the body from the command, in body axes.

    ``dq = q_command* (x) q_body``; the errors are ``2 sign(dq0) (dq1, dq2, dq3)``, exact to
    second order and equal to the Euler-angle errors for small angles.
    """
    dq = multiply(conjugate(q_command), q_body)
    return 2.0 * math.copysign(1.0, dq[0]) * dq[1:]
