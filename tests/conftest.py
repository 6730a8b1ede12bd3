import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
MINI_CASE = ROOT / "tests" / "fixtures" / "mini_lv"
CLASSIC_CASE = ROOT / "cases" / "classic_lv"


@pytest.fixture
def mini_case(tmp_path):
    """A private copy of the hand-written mini case, safe to edit."""
    target = tmp_path / "mini_lv"
    shutil.copytree(MINI_CASE, target)
    return target
