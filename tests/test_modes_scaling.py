"""Nastran inch units to vehicle units, against hand values (reference document section 3.3:
generalized mass x12 lb-s^2/in -> slug, slopes x12 rad/in -> rad/ft, displacements unchanged)."""

import pathlib

import pytest

from robustlv.errors import RobustlvError
from robustlv.modes import ModalScaling, read_modal_data, scale_modes

FIXTURES = pathlib.Path(__file__).parent / "fixtures" / "modal"


@pytest.fixture
def modal():
    return read_modal_data(FIXTURES / "beam5.mod", FIXTURES / "beam5.nod")


def test_default_scaling_hand_values(modal):
    scaled = scale_modes(modal)
    assert scaled.units == "vehicle"
    # mode 2: 2.0 lb-s^2/in = 24 slug; gimbal node 3: shape [0, 0.8, 0] in/in, slope rz 0.003 rad/in
    mode = scaled.mode(2)
    assert mode.generalized_mass == pytest.approx(24.0)
    assert mode.frequency_rad_s == 20.5 and mode.damping == 0.005
    shape, slope = scaled.shape_at(2, 3)
    assert list(shape) == pytest.approx([0.0, 0.8, 0.0])
    assert list(slope) == pytest.approx([0.0, 0.0, 0.036])
    # mode 3 (torsion), nose: rx 0.004 rad/in = 0.048 rad/ft
    assert scaled.shape_at(3, 1)[1][0] == pytest.approx(0.048)
    assert scaled.mode(3).generalized_mass == pytest.approx(6.0)


def test_axis_flips_mirror_keeps_rotations_right_handed(modal):
    # x and z reversed (a 180 deg turn about y): translations and rotations both flip on x and z
    turned = scale_modes(modal, ModalScaling(axis_signs=(-1, 1, -1)))
    shape, slope = turned.shape_at(1, 3)
    assert list(shape) == pytest.approx([0.0, 0.0, -0.8])
    assert list(slope) == pytest.approx([0.0, -0.036, 0.0])
    # only y reversed (a mirror): y translation flips; rotations about x and z flip, about y not
    # (rotation vectors are pseudovectors: R = det(S) S)
    mirrored = scale_modes(modal, ModalScaling(axis_signs=(1, -1, 1)))
    shape, slope = mirrored.shape_at(2, 3)
    assert list(shape) == pytest.approx([0.0, -0.8, 0.0])
    assert list(slope) == pytest.approx([0.0, 0.0, -0.036])
    assert list(mirrored.shape_at(1, 3)[1]) == pytest.approx([0.0, -0.036, 0.0])


def test_custom_factors_and_refusals(modal):
    metric = scale_modes(modal, ModalScaling(generalized_mass_factor=1.0, slope_factor=1.0, shape_factor=1.0))
    assert metric.mode(2).generalized_mass == 2.0
    with pytest.raises(RobustlvError, match="already in vehicle units"):
        scale_modes(scale_modes(modal))
    with pytest.raises(RobustlvError, match=r"axis_signs: found \[1, 2, 1\]"):
        scale_modes(modal, ModalScaling(axis_signs=(1, 2, 1)))
