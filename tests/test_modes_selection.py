"""Selecting modes on the five-mode fixture beam.

Expected picks follow from the strengths worked by hand from
``tests/fixtures/modal/beam5.mod`` (relative to mode 1: mode 2 0.476, mode 3
8.5e-4, mode 5 7.0e-4, mode 4 0: an axial mode that neither lateral force nor
roll torque excites), checked against python-control in test_modes_strength.
"""

import pathlib

import pytest

from robustlv.data.vehicle import FlexModeSet
from robustlv.errors import DatasetError, RobustlvError
from robustlv.modes import (
    above_threshold,
    by_number,
    flex_mode_set,
    load_selection_map,
    mode_strength,
    read_modal_data,
    scale_modes,
    strongest,
)

FIXTURES = pathlib.Path(__file__).parent / "fixtures" / "modal"


@pytest.fixture(scope="module")
def ranked():
    modal = scale_modes(read_modal_data(FIXTURES / "beam5.mod", FIXTURES / "beam5.nod"))
    selection_map = load_selection_map(FIXTURES / "beam5_map.toml")
    return modal, modal.mode_numbers, mode_strength(modal, selection_map.excitation, selection_map.sensing)


def test_relative_strengths_by_hand(ranked):
    _, _, s = ranked
    # mode 2 / mode 1 = (0.8 * 0.5 / 24 / 20.5^2) / (0.8 * 0.5 / 12 / 20^2) = 0.5 * (20 / 20.5)^2
    assert s[1] / s[0] == pytest.approx(0.5 * (20 / 20.5) ** 2, rel=1e-9)
    assert s[3] == 0.0


def test_automatic_selection(ranked):
    _, numbers, s = ranked
    assert above_threshold(numbers, s, 0.01) == (1, 2)
    assert above_threshold(numbers, s, 5e-4) == (1, 2, 3, 5)
    assert above_threshold(numbers, s, 1.0) == (1,)
    assert strongest(numbers, s, 3) == (1, 2, 3)
    assert strongest(numbers, s, 5)[-1] == 4


def test_explicit_selection_strongest_first(ranked):
    _, numbers, s = ranked
    assert by_number(numbers, s, [5, 1]) == (1, 5)
    with pytest.raises(RobustlvError, match=r"modes \[7\], not in the data"):
        by_number(numbers, s, [1, 7])
    with pytest.raises(RobustlvError, match="distinct mode numbers"):
        by_number(numbers, s, [2, 2])
    with pytest.raises(RobustlvError, match="a count from 1 to the 5 modes"):
        strongest(numbers, s, 6)
    with pytest.raises(RobustlvError, match="threshold 0"):
        above_threshold(numbers, s, 0.0)


def test_flex_mode_set_carries_scaled_shapes_at_locations(ranked):
    modal, _, _ = ranked
    chosen = flex_mode_set(modal, (2, 1), {"E1": 3, "imu": 2}, title="t", notes="n")
    assert isinstance(chosen, FlexModeSet)
    assert [m.number for m in chosen.modes] == [2, 1]
    first = chosen.modes[1]
    assert first.generalized_mass_slug == pytest.approx(12.0)
    assert first.points["E1"].shape == (0.0, 0.0, 0.8)
    assert first.points["imu"].slope == (0.0, 0.012, 0.0)  # 0.001 rad/in x 12, rounded to 12 digits


def test_selection_map_errors(tmp_path):
    text = (FIXTURES / "beam5_map.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('kind = "torque"', 'kind = "rotation"'))
    with pytest.raises(DatasetError) as err:
        load_selection_map(bad)
    assert err.value.key == "excitation[2].kind" and "force, torque" in err.value.expected
    bad.write_text(text.replace('direction = "+roll"', 'direction = "+spin"', 1))
    with pytest.raises(DatasetError, match="a signed axis"):
        load_selection_map(bad)
    bad.write_text(text.replace('measure = "displacement"', 'meassure = "rate"'))
    with pytest.raises(DatasetError, match="did you mean 'measure'"):
        load_selection_map(bad)
