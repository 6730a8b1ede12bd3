"""``robustlv uncertainty``: edits are validated, keep comments, are atomic, and --dry-run writes nothing."""

import os

import pytest

from robustlv.cli.main import main
from robustlv.data import load_case


def unc_file(case):
    return case / "uncertainty" / "T10.toml"


def test_list_shows_nominal_values(mini_case, capsys):
    assert main(["uncertainty", "list", str(mini_case), "T10"]) == 0
    out = capsys.readouterr().out
    assert "3 uncertain parameters" in out
    assert "engines[*].thrust_lbf" in out and "nominal 50000, 50000, 40000" in out


def test_show_gives_the_physical_range(mini_case, capsys):
    assert main(["uncertainty", "show", str(mini_case), "T10", "cm_alpha"]) == 0
    out = capsys.readouterr().out
    # 20 % of Cm_alpha = 8.0 /rad: range [6.4, 9.6]
    assert "aero.cm_alpha_per_rad: nominal 8, range [6.4, 9.6]" in out


def test_set_keeps_comments_and_the_file_stays_valid(mini_case, capsys):
    before = unc_file(mini_case).read_text()
    assert main(["uncertainty", "set", str(mini_case), "T10", "cm_alpha", "percent=25"]) == 0
    after = unc_file(mini_case).read_text()
    assert "# aero database uncertainty" in after
    assert after == before.replace("percent = 20.0", "percent = 25", 1)
    assert load_case(mini_case).slice("T10").uncertainty_set.parameters[0].percent == 25.0


def test_add_and_remove(mini_case, capsys):
    assert main(["uncertainty", "add", str(mini_case), "T10", "cz_alpha", "field=aero.cz_alpha_per_rad",
                 "percent=10", 'note="tunnel"']) == 0
    names = [p.name for p in load_case(mini_case).slice("T10").uncertainty_set.parameters]
    assert names == ["cm_alpha", "thrust", "cg_x", "cz_alpha"]
    assert main(["uncertainty", "remove", str(mini_case), "T10", "thrust"]) == 0
    names = [p.name for p in load_case(mini_case).slice("T10").uncertainty_set.parameters]
    assert names == ["cm_alpha", "cg_x", "cz_alpha"]
    assert "# aero database uncertainty" in unc_file(mini_case).read_text()


def test_dry_run_writes_nothing(mini_case, capsys):
    before = unc_file(mini_case).read_text()
    assert main(["uncertainty", "set", str(mini_case), "T10", "cg_x", "absolute=0.8", "--dry-run"]) == 0
    assert "+absolute = 0.8" in capsys.readouterr().out
    assert unc_file(mini_case).read_text() == before


@pytest.mark.parametrize("argv, message", [
    (["set", "T10", "cm_alpha", "percent=-3"], "parameters[cm_alpha].percent: found -3"),
    (["set", "T10", "cm_alpha", "field=aero.cm_alfa_per_rad"], "did you mean 'cm_alpha_per_rad'"),
    (["set", "T10", "cm_alpha", "absolute=1"], "expected exactly one of them"),
    (["set", "T10", "cm_alfa", "percent=3"], 'no parameter "cm_alfa"'),
    (["add", "T10", "cg_x", "field=mass.cg_ft[0]", "absolute=1"], "a parameter of that name already"),
    (["set", "T10", "cm_alpha", "colour=red"], "keys ['colour']"),
    (["list", "T99"], 'no slice "T99"'),
])
def test_invalid_edits_are_refused_with_exit_2(mini_case, capsys, argv, message):
    before = unc_file(mini_case).read_text()
    action, *rest = argv
    assert main(["uncertainty", action, str(mini_case), *rest]) == 2
    assert message in capsys.readouterr().err
    assert unc_file(mini_case).read_text() == before


def test_a_write_killed_half_way_leaves_the_original(mini_case, monkeypatch, capsys):
    before = unc_file(mini_case).read_text()
    real_fsync = os.fsync

    def die_after_flush(fd):
        real_fsync(fd)
        raise KeyboardInterrupt  # the process is stopped after the temporary file is written, before the rename

    monkeypatch.setattr(os, "fsync", die_after_flush)
    assert main(["uncertainty", "set", str(mini_case), "T10", "cm_alpha", "percent=30"]) == 130
    assert unc_file(mini_case).read_text() == before
    assert sorted(p.name for p in unc_file(mini_case).parent.iterdir()) == ["T10.toml"]
