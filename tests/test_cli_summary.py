"""The command line: help, version, the summary table and JSON, exit codes on bad input."""

import json
import subprocess
import sys

from robustlv import __version__
from robustlv.cli.main import main


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "robustlv.cli.main", *args], capture_output=True, text=True)


def test_help_lists_subcommands():
    out = run_cli("--help")
    assert out.returncode == 0 and "summary" in out.stdout


def test_version():
    out = run_cli("--version")
    assert out.returncode == 0 and out.stdout.strip() == f"robustlv {__version__}"


def test_summary_json(mini_case, capsys):
    assert main(["summary", str(mini_case), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["case"] == "mini_lv"
    t10 = data["slices"]["T10"]
    assert t10 == {"stage": 1, "time_s": 10.0, "mach": 0.2, "velocity_ft_s": 220.0, "qbar_psf": 55.0,
                   "mass_slug": 3000.0, "thrust_lbf": 140000.0, "n_flex_modes": 1, "n_uncertain": 3}


def test_summary_table(mini_case, capsys):
    assert main(["summary", str(mini_case)]) == 0
    out = capsys.readouterr().out
    assert "case mini_lv: 2 slices" in out and out.splitlines()[2].split()[:3] == ["T10", "1", "10.0"]


def test_malformed_file_exits_2_naming_file_and_key(mini_case):
    path = mini_case / "slices" / "T60.toml"
    path.write_text(path.read_text().replace("qbar_psf = 450.0", "qbar_psf = -450.0"))
    out = run_cli("summary", str(mini_case))
    assert out.returncode == 2
    assert "T60.toml: flight.qbar_psf: found -450.0; expected a number >= 0 (psf)" in out.stderr
    assert "Traceback" not in out.stderr


def test_no_command_is_a_usage_error():
    out = run_cli()
    assert out.returncode == 2 and "usage: robustlv" in out.stderr


def test_missing_case_folder(tmp_path):
    out = run_cli("summary", str(tmp_path / "nowhere"))
    assert out.returncode == 2 and "found no such folder" in out.stderr and "Traceback" not in out.stderr
