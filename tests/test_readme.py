"""The README's quick start is exactly two commands, and .ci/run runs both verbatim in a fresh venv."""

import re

from conftest import ROOT


def quick_start_commands():
    text = (ROOT / "README.md").read_text()
    section = re.search(r"^## Quick start$(.*?)(?=^## )", text, re.S | re.M).group(1)
    blocks = re.findall(r"```bash\n(.*?)```", section, re.S)
    return [line.strip() for block in blocks for line in block.splitlines() if line.strip()]


def test_quick_start_is_two_commands_that_install_what_they_need():
    commands = quick_start_commands()
    assert len(commands) == 2
    assert all(c.startswith("python -m pip install ") for c in commands)
    assert "robustlv report cases/classic_lv" in commands[0]
    assert "pytest" in commands[1]


def test_ci_runs_both_commands_verbatim_in_a_fresh_venv():
    ci = (ROOT / ".ci" / "run").read_text()
    assert "set -euo pipefail" in ci and "python3 -m venv" in ci
    lines = [line.strip() for line in ci.splitlines()]
    for command in quick_start_commands():
        assert command in lines, f"README command not run verbatim by .ci/run: {command}"
