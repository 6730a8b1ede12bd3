"""Saving, editing and field paths: a saved record loads back equal, edits keep comments, writes are atomic."""

import dataclasses
import os

import pytest
import tomlkit

from robustlv.data import (
    SliceDataset,
    UncertaintySet,
    edit_file,
    from_toml,
    get_values,
    load_case,
    load_record,
    replace_values,
    save_record,
    write_atomic,
)
from robustlv.data.paths import PathError
from robustlv.data.toml_io import merge
from robustlv.errors import DatasetError


def check_uncertainty_text(path, text):
    from_toml(UncertaintySet, tomlkit.parse(text).unwrap(), file=path)


def test_saved_slice_loads_back_equal(mini_case, tmp_path):
    dataset = load_case(mini_case).slice("T60")
    plain = dataclasses.replace(dataset, source="")
    path = tmp_path / "T60_flat.toml"
    save_record(plain, path, header="flattened T60")
    again = load_record(SliceDataset, path, tmp_path)
    assert again == plain
    assert path.read_text().startswith("# flattened T60\n")


def test_saved_uncertainty_set_loads_back_equal(mini_case, tmp_path):
    original = load_case(mini_case).slice("T10").uncertainty_set
    path = tmp_path / "u.toml"
    save_record(original, path)
    assert load_record(UncertaintySet, path, tmp_path) == original


def test_edit_keeps_comments_and_layout(mini_case):
    path = mini_case / "uncertainty" / "T10.toml"
    before = path.read_text()

    def change(doc):
        doc["parameters"][0]["percent"] = 25.0

    diff = edit_file(path, change, check_uncertainty_text)
    after = path.read_text()
    assert "# aero database uncertainty" in after and 'note = "wind-tunnel scatter"' in after
    assert after.replace("percent = 25.0", "percent = 20.0", 1) == before
    assert "-percent = 20.0" in diff and "+percent = 25.0" in diff


def test_invalid_edit_is_refused_and_file_untouched(mini_case):
    path = mini_case / "uncertainty" / "T10.toml"
    before = path.read_text()

    def change(doc):
        doc["parameters"][0]["percent"] = -5.0

    with pytest.raises(DatasetError, match="percent: found -5.0"):
        edit_file(path, change, check_uncertainty_text)
    assert path.read_text() == before


def test_dry_run_writes_nothing(mini_case):
    path = mini_case / "uncertainty" / "T10.toml"
    before = path.read_text()
    diff = edit_file(path, lambda doc: doc.__setitem__("title", "new title"), lambda p, t: None, dry_run=True)
    assert '+title = "new title"' in diff and path.read_text() == before


def test_interrupted_write_leaves_the_original(tmp_path, monkeypatch):
    path = tmp_path / "data.toml"
    path.write_text("a = 1\n")

    def crash(src, dst):
        raise OSError("power lost")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError, match="power lost"):
        write_atomic(path, "a = 2\n" * 1000)
    assert path.read_text() == "a = 1\n"
    assert [p.name for p in tmp_path.iterdir()] == ["data.toml"], "temporary file left behind"


def test_paths_read_and_replace(mini_case):
    dataset = load_case(mini_case).slice("T10")
    assert get_values(dataset, "mass.cg_ft[0]") == [("mass.cg_ft[0]", -60.0)]
    assert [v for _, v in get_values(dataset, "engines[*].thrust_lbf")] == [50000.0, 50000.0, 40000.0]
    assert get_values(dataset, "flex_modes[1].points[imu].slope[1]")[0][1] == 0.02
    heavier = replace_values(dataset, "slosh[LOX].mass_slug", lambda m: 2 * m)
    assert heavier.slosh[0].mass_slug == 300.0 and dataset.slosh[0].mass_slug == 150.0
    with pytest.raises(PathError, match="has no element 'E9'; it has E1, E2, E3"):
        get_values(dataset, "engines[E9].thrust_lbf")
    with pytest.raises(PathError, match=r"out of range: it has 3 values"):
        get_values(dataset, "mass.cg_ft[3]")


def test_merge_arrays_of_tables_by_name():
    base = {"engines": [{"name": "A", "t": 1, "x": 0}, {"name": "B", "t": 1, "x": 1}]}
    over = {"engines": [{"name": "B", "t": 2}, {"name": "C", "t": 3}]}
    assert merge(base, over) == {"engines": [{"name": "A", "t": 1, "x": 0}, {"name": "B", "t": 2, "x": 1},
                                             {"name": "C", "t": 3}]}


def test_uncertain_parameter_values():
    from robustlv.data import UncertainParameter
    p = UncertainParameter(name="cm", field="aero.cm_alpha_per_rad", percent=20.0, percent_minus=10.0)
    assert p.value_at(5.0, 1.0) == pytest.approx(6.0)
    assert p.value_at(5.0, -1.0) == pytest.approx(4.5)
    assert p.scaled(2.0).value_at(5.0, 1.0) == pytest.approx(7.0)


def test_case_orbit_and_launch_site_are_read_and_checked(mini_case):
    """case.toml's optional [launch_site] and [orbit] tables load as records; an apogee below perigee is refused."""
    import robustlv
    from robustlv.errors import DatasetError

    assert robustlv.load_case(mini_case).orbit is None
    text = (mini_case / "case.toml").read_text()
    (mini_case / "case.toml").write_text(text + "\n[launch_site]\nlatitude_deg = 28.5\nlongitude_deg = -80.6\n"
                                         "azimuth_deg = 90.0\n\n[orbit]\nperigee_nmi = 100.0\n"
                                         "apogee_nmi = 100.0\ninclination_deg = 28.5\n")
    case = robustlv.load_case(mini_case)
    assert (case.orbit.perigee_nmi, case.orbit.inclination_deg) == (100.0, 28.5)
    assert case.launch_site.azimuth_deg == 90.0 and case.launch_site.altitude_ft == 0.0
    (mini_case / "case.toml").write_text(text + "\n[orbit]\nperigee_nmi = 100.0\napogee_nmi = 90.0\n"
                                         "inclination_deg = 28.5\n")
    with pytest.raises(DatasetError, match="orbit.apogee_nmi"):
        robustlv.load_case(mini_case)
