"""Mixing logic: P K = I on the demand axes and K is the weighted minimum-norm solution."""

import dataclasses
import pathlib

import numpy as np
import pytest

import robustlv
from robustlv.errors import DatasetError
from robustlv.vehicle import effector_partials
from robustlv.vehicle.mixing import mixing_loop_gains, mixing_matrix

MINI = pathlib.Path(__file__).parent / "fixtures" / "mini_lv"


@pytest.fixture(scope="module")
def t10():
    return robustlv.load_case(MINI).slice("T10")


def test_partials_of_one_gimbal_from_first_principles(t10):
    """Engine E1 gimballing dy: force -T z at the gimbal (35 ft aft of the CG), pitch acceleration
    -T l / I_yy; dz: force +T y at z = +2.5 ft gives roll -2.5 T / I_xx and yaw -T l / I_zz."""
    p, rows, cols = effector_partials(t10)
    e = t10.tvc_engines[0]
    lever = t10.mass.cg_ft[0] - e.position_ft[0]
    np.testing.assert_allclose(p[:, cols.index("dy_1")], [0.0, -e.thrust_lbf * lever / t10.mass.iyy_slug_ft2, 0.0],
                               atol=1e-12)
    np.testing.assert_allclose(p[:, cols.index("dz_1")], [-e.position_ft[2] * e.thrust_lbf / t10.mass.ixx_slug_ft2,
                                                          0.0, -e.thrust_lbf * lever / t10.mass.izz_slug_ft2],
                               atol=1e-12)


def test_mixing_identity_and_minimum_norm(t10):
    """P K = I, and K equals the minimum-norm solution computed independently as
    K = W^(1/2) pinv(P W^(1/2)) (SVD pseudo-inverse of the scaled partials, numpy)."""
    mix = mixing_matrix(t10)
    p, _, cols = effector_partials(t10)
    assert mix.commands == cols
    np.testing.assert_allclose(p @ mix.matrix, np.eye(3), atol=1e-12)
    scale = np.array([np.radians(6.0)] * 4)
    np.testing.assert_allclose(mix.matrix, scale[:, None] * np.linalg.pinv(p * scale), rtol=1e-10, atol=1e-14)
    sys = mix.as_system()
    assert sys.input_labels == ["roll", "pitch", "yaw"] and sys.output_labels == list(cols)
    np.testing.assert_allclose(sys.D, mix.matrix)


def test_static_four_dof_form_with_throttles(t10):
    """With throttles the axial-acceleration row a_x = T d0_x / m per unit throttle joins: P K = I (4 x 4)."""
    engines = tuple(dataclasses.replace(e, throttle=True, throttle_range=(0.8, 1.1)) for e in t10.engines)
    d = dataclasses.replace(t10, engines=engines)
    mix = mixing_matrix(d, throttles=True, axial=True)
    p, rows, cols = effector_partials(d, throttles=True, axial=True)
    assert rows == ("roll", "pitch", "yaw", "axial") and len(cols) == 7
    np.testing.assert_allclose(p[3, cols.index("throttle_3")], engines[2].thrust_lbf / d.mass.mass_slug)
    np.testing.assert_allclose(p @ mix.matrix, np.eye(4), atol=1e-10)


def test_fixed_matrix_times_loop_gains(t10):
    """A slice whose thrusts are all scaled by c has partials c P, so the exact matrix is K0 / c: the loop
    gains of the fixed matrix must be 1/c on every axis and reproduce it."""
    fixed = mixing_matrix(t10)
    c = 1.3
    d = dataclasses.replace(t10, engines=tuple(dataclasses.replace(e, thrust_lbf=c * e.thrust_lbf)
                                               for e in t10.engines))
    gains = mixing_loop_gains(fixed, d)
    np.testing.assert_allclose(list(gains.values()), 1 / c, rtol=1e-12)
    np.testing.assert_allclose(fixed.with_loop_gains(gains).matrix, mixing_matrix(d).matrix, rtol=1e-12)


def test_effectors_that_cannot_roll_are_refused(t10):
    """One centreline engine has no roll authority: P W P^T is singular."""
    d = dataclasses.replace(t10, engines=(dataclasses.replace(t10.engines[0], position_ft=(-95.0, 0.0, 0.0)),))
    with pytest.raises(DatasetError, match=r"span 2 of the 3 axes; expected effectors that can accelerate"):
        mixing_matrix(d)
