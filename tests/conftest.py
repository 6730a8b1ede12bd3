import os

# One BLAS thread per process: the suite runs on two cores with pytest-xdist, and small dense problems are
# many times slower with a multi-threaded BLAS (set before numpy is first imported).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import pathlib  # noqa: E402
import shutil  # noqa: E402

import pytest  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
MINI_CASE = ROOT / "tests" / "fixtures" / "mini_lv"
CLASSIC_CASE = ROOT / "cases" / "classic_lv"


@pytest.fixture
def mini_case(tmp_path):
    """A private copy of the hand-written mini case, safe to edit."""
    target = tmp_path / "mini_lv"
    shutil.copytree(MINI_CASE, target)
    return target
