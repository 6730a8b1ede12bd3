"""Mode strength against the peak gain of the modal transfer function computed by python-control.

Independent source: ``control.linfnorm`` (slycot ``ab13dd``, the L-infinity
norm = peak over frequency of the largest singular value) of the one-mode
state-space model  m (eta'' + 2 zeta w eta' + w^2 eta) = b . u,  y = c s^k eta.
"""

import pathlib

import control
import numpy as np
import pytest

from robustlv.errors import RobustlvError
from robustlv.modes import ModalPoint, modal_gains, mode_strength, read_modal_data, resonance_peak, scale_modes

FIXTURES = pathlib.Path(__file__).parent / "fixtures" / "modal"
GIMBAL_IN = [ModalPoint(node=3, kind="force", direction="+y"), ModalPoint(node=3, kind="force", direction="+z"),
             ModalPoint(node=3, kind="torque", direction="+roll")]
IMU_OUT = [ModalPoint(node=2, kind="translation", direction="+y"),
           ModalPoint(node=2, kind="translation", direction="+z"),
           ModalPoint(node=2, kind="rotation", direction="+roll")]


def one_mode_system(w, zeta, m, b, c, measure):
    """State space of one mode with state (eta, eta'), inputs u (forces/torques), outputs y."""
    a = np.array([[0.0, 1.0], [-w**2, -2.0 * zeta * w]])
    bb = np.vstack([np.zeros((1, len(b))), np.atleast_2d(b) / m])
    if measure == "displacement":
        cc, dd = np.column_stack([c, np.zeros(len(c))]), np.zeros((len(c), len(b)))
    elif measure == "rate":
        cc, dd = np.column_stack([np.zeros(len(c)), c]), np.zeros((len(c), len(b)))
    else:
        cc = np.outer(c, a[1])
        dd = np.outer(c, b) / m
    return control.ss(a, bb, cc, dd)


@pytest.mark.parametrize("measure", ["displacement", "rate", "acceleration"])
@pytest.mark.parametrize("w, zeta", [(20.0, 0.005), (3.0, 0.2)])
def test_siso_peak_matches_linfnorm(w, zeta, measure):
    m, b, c = 7.0, np.array([0.8]), np.array([-0.45])
    peak, _ = control.linfnorm(one_mode_system(w, zeta, m, b, c, measure))
    expected = abs(b[0] * c[0]) * resonance_peak(w, zeta, measure) / m
    assert expected == pytest.approx(float(peak), rel=1e-7)


@pytest.mark.parametrize("measure", ["displacement", "rate", "acceleration"])
def test_fixture_strengths_match_linfnorm_of_each_mode(measure):
    modal = scale_modes(read_modal_data(FIXTURES / "beam5.mod", FIXTURES / "beam5.nod"))
    strengths = mode_strength(modal, GIMBAL_IN, IMU_OUT, measure)
    for mode, strength in zip(modal.modes, strengths):
        b, c = modal_gains(modal, mode, GIMBAL_IN, IMU_OUT)
        system = one_mode_system(mode.frequency_rad_s, mode.damping, mode.generalized_mass, b, c, measure)
        peak = float(control.linfnorm(system)[0]) if np.any(b) and np.any(c) else 0.0
        assert strength == pytest.approx(peak, rel=1e-7, abs=1e-15)


def test_hand_value_first_bending_mode():
    # mode 1: b = (0, 0.8, 0) at the gimbal, c = (0, -0.5, 0) at the IMU, m = 12 slug, w = 20, zeta = 0.005:
    # |b||c| / (2 zeta sqrt(1 - zeta^2) w^2 m) = 0.4 / (0.01 * 400 * 12) / sqrt(1 - 2.5e-5)
    modal = scale_modes(read_modal_data(FIXTURES / "beam5.mod", FIXTURES / "beam5.nod"))
    strength = mode_strength(modal, GIMBAL_IN, IMU_OUT)[0]
    assert strength == pytest.approx(0.4 / 48.0 / np.sqrt(1 - 2.5e-5), rel=1e-12)


def test_bad_points_and_damping_refused():
    modal = scale_modes(read_modal_data(FIXTURES / "beam5.mod", FIXTURES / "beam5.nod"))
    with pytest.raises(RobustlvError, match="scale them to vehicle units"):
        mode_strength(read_modal_data(FIXTURES / "beam5.mod", FIXTURES / "beam5.nod"), GIMBAL_IN, IMU_OUT)
    with pytest.raises(RobustlvError, match="expected force or torque"):
        mode_strength(modal, IMU_OUT, IMU_OUT)
    with pytest.raises(RobustlvError, match="at least one excitation point"):
        mode_strength(modal, [], IMU_OUT)
    with pytest.raises(RobustlvError, match="expected a positive damping ratio"):
        resonance_peak(10.0, 0.0)
    with pytest.raises(RobustlvError, match="sensing measure"):
        resonance_peak(10.0, 0.01, "jerk")
