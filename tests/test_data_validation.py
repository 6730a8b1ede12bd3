"""Every class of dataset error is refused with a message naming the file, the key, what was found and
what was expected (the foundation's validation contract)."""

import math
import re

import pytest

from robustlv.data import load_case
from robustlv.errors import DatasetError


def edit(path, old, new):
    text = path.read_text()
    assert old in text, f"fixture text {old!r} not found in {path}"
    path.write_text(text.replace(old, new, 1))


def error_of(case):
    with pytest.raises(DatasetError) as info:
        load_case(case)
    return info.value


def test_the_mini_case_loads(mini_case):
    case = load_case(mini_case)
    assert case.slice_names == ["T10", "T60"]
    t60 = case.slice("T60")
    # T60 overrides the thrust of E1 and E2 by name and inherits E3 and the positions from the base file
    assert [e.thrust_lbf for e in t60.engines] == [53000.0, 53000.0, 40000.0]
    assert t60.engines[0].position_ft == (-95.0, 0.0, 2.5)
    assert case.slice("T10").flex_modes[0].frequency_rad_s == 19.0


def test_wrong_type(mini_case):
    edit(mini_case / "slices/T10.toml", "mass_slug = 3000.0", 'mass_slug = "heavy"')
    err = error_of(mini_case)
    assert err.file.endswith("T10.toml") and err.key == "mass.mass_slug"
    assert 'found "heavy"; expected a number > 0 (slug)' in str(err)


def test_missing_field(mini_case):
    edit(mini_case / "slices/T10.toml", "qbar_psf = 55.0\n", "")
    err = error_of(mini_case)
    assert err.key == "flight.qbar_psf"
    assert "found nothing; expected a number >= 0 (psf): dynamic pressure" in str(err)


def test_non_finite_number(mini_case):
    edit(mini_case / "slices/T10.toml", "velocity_ft_s = 220.0", "velocity_ft_s = nan")
    err = error_of(mini_case)
    assert err.key == "flight.velocity_ft_s" and "found nan; expected a finite number" in str(err)


def test_negative_mass(mini_case):
    edit(mini_case / "slices/T10.toml", "mass_slug = 3000.0", "mass_slug = -3000.0")
    assert "mass.mass_slug: found -3000.0; expected a number > 0 (slug)" in str(error_of(mini_case))


def test_damping_outside_unit_interval(mini_case):
    edit(mini_case / "slices/T10.toml", "damping = 0.005", "damping = 1.0")
    err = error_of(mini_case)
    assert err.key == "slosh[LOX].damping"
    assert "found 1.0; expected a number >= 0 and < 1" in str(err)


def test_inertia_not_positive_definite(mini_case):
    # |Ixy| larger than sqrt(Ixx Iyy) makes the tensor indefinite although each moment is positive
    edit(mini_case / "slices/T10.toml", "ixx_slug_ft2 = 40000.0", "ixx_slug_ft2 = 40000.0\nixy_slug_ft2 = 5.0e5")
    err = error_of(mini_case)
    assert err.key == "mass.ixx_slug_ft2" and "expected a positive-definite inertia tensor" in str(err)


def test_unknown_key_with_did_you_mean(mini_case):
    edit(mini_case / "slices/T10.toml", "mass_slug = 3000.0", "mass_slugs = 3000.0")
    err = error_of(mini_case)
    assert err.key == "mass.mass_slugs"
    assert "found an unknown key" in str(err) and "(did you mean 'mass_slug'?)" in str(err)


def test_sensor_outside_the_vehicle(mini_case):
    edit(mini_case / "stage1/base.toml", "imu_ft = [-30.0, 0.0, 0.0]", "imu_ft = [-130.0, 0.0, 0.0]")
    err = error_of(mini_case)
    assert err.key == "sensors.imu_ft" and "expected a point inside the vehicle" in str(err)


def test_include_cycle(mini_case):
    edit(mini_case / "stage1/base.toml", "stage = 1", 'stage = 1\ninclude = "../slices/T10.toml"')
    err = error_of(mini_case)
    assert err.key == "include" and re.search(r"found an include cycle \(T10.toml -> base.toml -> T10.toml\)",
                                              str(err))


def test_include_outside_the_case(mini_case, tmp_path):
    (tmp_path / "outside.toml").write_text("stage = 1\n")
    edit(mini_case / "slices/T10.toml", 'include = "../stage1/base.toml"',
         'include = ["../stage1/base.toml", "../../outside.toml"]')
    err = error_of(mini_case)
    assert err.key == "include" and "outside the case folder" in str(err)


def test_reference_outside_the_case(mini_case, tmp_path):
    edit(mini_case / "slices/T10.toml", 'uncertainty = "../uncertainty/T10.toml"',
         'uncertainty = "../../elsewhere.toml"')
    err = error_of(mini_case)
    assert err.key == "uncertainty" and "outside the case folder" in str(err)


def test_missing_referenced_file_with_did_you_mean(mini_case):
    edit(mini_case / "slices/T10.toml", 'design = "../design/T10.toml"', 'design = "../design/T01.toml"')
    err = error_of(mini_case)
    assert err.key == "design" and "does not exist" in str(err) and "did you mean 'T10.toml'" in str(err)


def test_invalid_toml_syntax(mini_case):
    edit(mini_case / "slices/T60.toml", "[mass]", "[mass")
    err = error_of(mini_case)
    assert err.file.endswith("T60.toml") and "found invalid TOML" in str(err)


def test_flex_set_missing_a_point(mini_case):
    edit(mini_case / "modes/T10_selected.toml", "imu = { shape", "gyro = { shape")
    err = error_of(mini_case)
    assert err.key == "flex.modes_file" and "mode 1 without points ['imu']" in str(err)


def test_uncertain_field_that_does_not_exist(mini_case):
    edit(mini_case / "uncertainty/T10.toml", 'field = "aero.cm_alpha_per_rad"', 'field = "aero.cm_alfa_per_rad"')
    err = error_of(mini_case)
    assert err.key == "parameters[cm_alpha].field"
    assert "has no field 'cm_alfa_per_rad' (did you mean 'cm_alpha_per_rad'?)" in str(err)


def test_uncertain_parameter_needs_exactly_one_variation(mini_case):
    edit(mini_case / "uncertainty/T10.toml", "percent = 20.0", "percent = 20.0\nabsolute = 1.0")
    err = error_of(mini_case)
    assert err.key == "parameters[cm_alpha].percent" and "expected exactly one of them" in str(err)


def test_duplicate_names_in_an_array_of_tables(mini_case):
    edit(mini_case / "stage1/base.toml", 'name = "E2"', 'name = "E1"')
    err = error_of(mini_case)
    assert "engines[E1]" in err.key or "engines[E1]" in str(err)


def test_unknown_slice_name_has_a_did_you_mean(mini_case):
    case = load_case(mini_case)
    with pytest.raises(DatasetError, match=r"no slice \"T06\".*did you mean 'T60'"):
        case.slice("T06")


def test_design_weight_on_unknown_state(mini_case):
    edit(mini_case / "design/T10.toml", "alpha = 0.1, theta_int", "alfa = 0.1, theta_int")
    err = error_of(mini_case)
    assert err.key == "pitch.q_weights[alfa]"


def test_zero_velocity_with_aero_on(mini_case):
    edit(mini_case / "slices/T10.toml", "velocity_ft_s = 220.0", "velocity_ft_s = 0.0")
    err = error_of(mini_case)
    assert err.key == "flight.velocity_ft_s" and "(aerodynamics on)" in str(err)
    assert not math.isnan(float(err.found.split()[0]))


def test_design_waiver_of_an_unknown_criterion(mini_case):
    path = mini_case / "design/T10.toml"
    path.write_text(path.read_text() + '\n[[waivers]]\naxes = ["pitch"]\ncriteria = ["rs", "gm"]\n'
                    'reason = "accepted by simulation"\nevidence = "a test"\n')
    err = error_of(mini_case)
    assert err.key == "waivers[0].criteria" and "'gm'" in err.found and "np, rs, rp" in err.expected
