"""``robustlv static``: runs on the bundled case and writes its files; bad input exits 2 with a clear message."""

import csv
import json

import pytest
from conftest import CLASSIC_CASE

from robustlv import load_case
from robustlv.cli import main as cli


@pytest.fixture(autouse=True)
def static_registered(monkeypatch):
    """Run through the real entry point with the static subcommand registered."""
    if "static" not in cli.SUBCOMMANDS:
        monkeypatch.setattr(cli, "SUBCOMMANDS", cli.SUBCOMMANDS + ("static",))


def test_static_stage2_writes_tables_and_plots(tmp_path, capsys):
    out = tmp_path / "s2"
    assert cli.main(["static", str(CLASSIC_CASE), "--stage", "2", "--out", str(out), "--time", "200"]) == 0
    summary = capsys.readouterr().out
    n_times = len(load_case(CLASSIC_CASE).stage(2).trajectory.time_s)
    assert f"trimmed at {n_times} of {n_times} times" in summary
    names = {p.name for p in out.iterdir()}
    expected = {"static_stage2.csv", "static_stage2.json", "trim_stage2.json", "aero_coefficients.png",
                "aero_derivatives.png", "trajectory.png", "trim_residuals.png", "trim_commands.png",
                "static_performance.png", "vectors_lateral_authority.png", "vectors_pitch_partials.png"}
    assert expected <= names
    assert all((out / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for n in names if n.endswith(".png"))
    table = json.loads((out / "static_stage2.json").read_text())
    with open(out / "static_stage2.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(table["columns"]["time_s"]) == n_times
    # The CSV and JSON hold the same numbers (8 significant digits in the CSV).
    assert float(rows[10]["t2_pitch_s [s]"]) == pytest.approx(table["columns"]["t2_pitch_s"][10], rel=1e-7)
    assert table["units"]["q_alpha_psf_deg"] == "psf deg"


def test_stage_without_tables_exits_2_naming_the_key(mini_case, capsys):
    assert cli.main(["static", str(mini_case), "--stage", "1"]) == 2
    err = capsys.readouterr().err
    assert "stages[1].mass_table" in err and "expected a mass table file" in err and "Traceback" not in err


def test_time_outside_the_trajectory_exits_2(tmp_path, capsys):
    assert cli.main(["static", str(CLASSIC_CASE), "--stage", "1", "--out", str(tmp_path), "--time", "900"]) == 2
    assert "--time 900 s is outside the stage-1 trajectory" in capsys.readouterr().err


def test_unreadable_trim_file_exits_2(tmp_path, capsys):
    bad = tmp_path / "trim.json"
    bad.write_text("not json")
    assert cli.main(["static", str(CLASSIC_CASE), "--stage", "1", "--out", str(tmp_path),
                     "--trim-init", str(bad)]) == 2
    assert "cannot be read as JSON" in capsys.readouterr().err


def test_negative_dispersion_exits_2(tmp_path, capsys):
    assert cli.main(["static", str(CLASSIC_CASE), "--stage", "1", "--out", str(tmp_path), "--alpha-max", "-4"]) == 2
    assert "alpha_max_deg = -4 is not usable" in capsys.readouterr().err
