"""Datasets the vehicle equations cannot use are refused with a DatasetError naming key, finding and expectation."""

import dataclasses
import pathlib

import pytest

import robustlv
from robustlv.errors import DatasetError
from robustlv.vehicle import build_model

MINI = pathlib.Path(__file__).parent / "fixtures" / "mini_lv"


@pytest.fixture(scope="module")
def t10():
    return robustlv.load_case(MINI).slice("T10")


def _refused(dataset, match, **switches):
    with pytest.raises(DatasetError, match=match) as info:
        build_model(dataset, **switches)
    assert str(info.value).startswith(dataset.source)
    return info.value


def test_sensor_outside_the_vehicle(t10):
    d = dataclasses.replace(t10, sensors=dataclasses.replace(t10.sensors, imu_ft=(5.0, 0.0, 0.0)))
    err = _refused(d, r"sensors\.imu_ft: found \[5\.0, 0\.0, 0\.0\], outside the vehicle; expected a point inside")
    assert err.key == "sensors.imu_ft"


def test_slosh_mass_outside_the_vehicle(t10):
    tank = dataclasses.replace(t10.slosh[0], position_ft=(-40.0, 0.0, 9.0))
    d = dataclasses.replace(t10, slosh=(tank,))
    _refused(d, r"slosh\[LOX\]\.position_ft: found \[-40\.0, 0\.0, 9\.0\], outside the vehicle.*radius up to 5 ft")
    assert build_model(d, slosh=False).nstates == 10  # without slosh the tank position is not used


def test_mode_without_a_needed_point(t10):
    mode = t10.flex_modes[0]
    points = {k: v for k, v in mode.points.items() if k != "imu"}
    d = dataclasses.replace(t10, flex_modes=(dataclasses.replace(mode, points=points),))
    _refused(d, r"flex\.modes_file: found mode 1 without the points \['imu'\]; expected a shape and slope")
    assert "eta_1" not in build_model(d, flex=False).state_labels


def test_zero_velocity(t10):
    d = dataclasses.replace(t10, flight=dataclasses.replace(t10.flight, velocity_ft_s=0.0))
    _refused(d, r"flight\.velocity_ft_s: found 0 with qbar_psf = 55; expected a positive airspeed")


def test_slosh_without_axial_acceleration(t10):
    d = dataclasses.replace(t10, flight=dataclasses.replace(t10.flight, axial_accel_ft_s2=-1.0))
    _refused(d, r"flight\.axial_accel_ft_s2: found -1; expected a positive axial acceleration")
    _refused(d, r"axial_accel_ft_s2", slosh=False, external_slosh=True)


def test_more_modes_than_the_slice_uses(t10):
    _refused(t10, r"flex\.n_modes: found a request for 3 modes; expected between 0 and the 1 modes", n_modes=3)
