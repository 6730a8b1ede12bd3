"""``robustlv modes list|strength|select``: dry run writes nothing, --write is validated, keeps comments,
and bad input exits 2 with one paragraph and no traceback.

Selection expectations come from the hand-worked fixture strengths (see test_modes_selection).
"""

import pathlib

import pytest

import robustlv.cli.main as cli
from robustlv.data import load_case

FIXTURES = pathlib.Path(__file__).parent / "fixtures" / "modal"
MODAL = ["--mod", str(FIXTURES / "beam5.mod"), "--nod", str(FIXTURES / "beam5.nod")]
MAP = ["--map", str(FIXTURES / "beam5_map.toml")]


@pytest.fixture(autouse=True)
def modes_command(monkeypatch):
    """Register the modes subcommand if robustlv.cli.main does not list it yet."""
    if "modes" not in cli.SUBCOMMANDS:
        monkeypatch.setattr(cli, "SUBCOMMANDS", (*cli.SUBCOMMANDS, "modes"))


def slice_file(case):
    return case / "slices" / "T10.toml"


def test_list_and_strength(capsys):
    assert cli.main(["modes", "list", *MODAL]) == 0
    out = capsys.readouterr().out
    assert "5 modes at 4 nodes" in out and "TVC gimbal" in out
    assert cli.main(["modes", "strength", *MODAL, *MAP]) == 0
    rows = capsys.readouterr().out.splitlines()[1:]
    # mode 2 relative strength 0.5 (20 / 20.5)^2 = 0.4759 (hand value)
    assert rows[1].split()[-1] == "4.759e-01" and rows[3].split()[-1] == "0.000e+00"


def test_select_dry_run_writes_nothing(mini_case, capsys, tmp_path):
    before = slice_file(mini_case).read_text()
    chart = tmp_path / "strength.png"
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, *MAP, "--threshold", "0.01",
                     "--chart", str(chart)]) == 0
    out = capsys.readouterr().out
    assert "kept 2 of 5 modes" in out and ": 1, 2" in out
    assert '+modes_file = "../modes/T10_modes.toml"' in out and "+n_modes = 2" in out
    assert slice_file(mini_case).read_text() == before
    assert not (mini_case / "modes" / "T10_modes.toml").exists()
    assert chart.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_select_write_points_the_slice_at_the_new_set_and_keeps_comments(mini_case, capsys):
    path = slice_file(mini_case)
    path.write_text(path.read_text().replace("[flex]\n", "[flex]   # structural modes\n# chosen with care\n"))
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, *MAP, "--modes", "5,1,3",
                     "--write"]) == 0
    text = path.read_text()
    assert "[flex]   # structural modes\n# chosen with care\n" in text
    dataset = load_case(mini_case).slice("T10")
    assert dataset.flex.n_modes == 3
    assert [m.number for m in dataset.flex_modes] == [1, 3, 5]
    assert dataset.flex_modes[0].generalized_mass_slug == pytest.approx(12.0)
    assert dataset.flex_modes[0].points["LOX"].shape == (0.0, 0.0, -0.3)
    # a second selection replaces the file robustlv wrote
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, *MAP, "--strongest", "1",
                     "--write"]) == 0
    assert load_case(mini_case).slice("T10").flex.n_modes == 1


def test_select_refuses_a_file_it_did_not_write(mini_case, capsys):
    (mini_case / "modes" / "T10_modes.toml").write_text("# my own notes\n")
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, *MAP, "--strongest", "2",
                     "--write"]) == 2
    err = capsys.readouterr().err
    assert "did not write" in err and "Traceback" not in err
    assert (mini_case / "modes" / "T10_modes.toml").read_text() == "# my own notes\n"


def test_missing_location_exits_2_and_writes_nothing(mini_case, capsys, tmp_path):
    text = (FIXTURES / "beam5_map.toml").read_text().replace("LOX = 4\n", "")
    partial = tmp_path / "partial.toml"
    partial.write_text(text)
    before = slice_file(mini_case).read_text()
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, "--map", str(partial), "--strongest",
                     "2", "--write"]) == 2
    err = capsys.readouterr().err
    assert "locations: found no node for LOX" in err
    assert slice_file(mini_case).read_text() == before
    # the same location given on the command line completes the map
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, "--map", str(partial), "--strongest",
                     "2", "--at", "LOX=4"]) == 0


def test_broken_modal_file_exits_2_without_traceback(tmp_path, capsys, mini_case):
    broken = tmp_path / "broken.mod"
    text = (FIXTURES / "beam5.mod").read_text()
    assert "-0.5    0.0    0.001   0.0" in text
    broken.write_text(text.replace("-0.5    0.0    0.001   0.0", "-0.5 x", 1))
    assert cli.main(["modes", "select", str(mini_case), "T10", "--mod", str(broken), "--nod",
                     str(FIXTURES / "beam5.nod"), *MAP, "--strongest", "2"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("robustlv modes: ") and "mode 1, node 2 (line 5)" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_unknown_map_node_exits_2(tmp_path, capsys):
    bad = tmp_path / "map.toml"
    bad.write_text((FIXTURES / "beam5_map.toml").read_text().replace("gust = 1", "gust = 9"))
    assert cli.main(["modes", "strength", *MODAL, "--map", str(bad)]) == 2
    assert "locations.gust: found node 9" in capsys.readouterr().err


def test_out_folder_inside_the_case_only(mini_case, capsys, tmp_path):
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, *MAP, "--strongest", "2", "--write",
                     "--out", str(tmp_path / "elsewhere")]) == 2
    assert "outside the case folder" in capsys.readouterr().err
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, *MAP, "--strongest", "2", "--write",
                     "--out", str(mini_case / "flex")]) == 0
    assert load_case(mini_case).slice("T10").flex.modes_file == "../flex/T10_modes.toml"


@pytest.mark.parametrize("rule, message", [
    (["--threshold", "2"], "threshold 2: expected a fraction"),
    (["--modes", "1,x"], '--modes "1,x": expected integers'),
    (["--modes", "1,9"], "modes [9], not in the data"),
    (["--strongest", "0"], "0 strongest modes"),
])
def test_bad_selection_rules_exit_2(mini_case, capsys, rule, message):
    assert cli.main(["modes", "select", str(mini_case), "T10", *MODAL, *MAP, *rule]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_missing_map_and_unknown_slice_exit_2(mini_case, capsys, tmp_path):
    assert cli.main(["modes", "strength", *MODAL, "--map", str(tmp_path / "none.toml")]) == 2
    assert "none.toml: found no such file" in capsys.readouterr().err
    assert cli.main(["modes", "select", str(mini_case), "T11", *MODAL, *MAP, "--strongest", "1"]) == 2
    assert "did you mean 'T10'" in capsys.readouterr().err
