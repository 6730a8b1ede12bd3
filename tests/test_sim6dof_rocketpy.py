"""robustlv's 6-DOF against an independent simulator: RocketPy flies the same unguided single-stage ascent
(tests/sim6dof_rocketpy.py: same masses, constant thrust, drag curve, launch site and 1976 atmosphere) and
both agree on the apogee and its time within 1 %."""

import pathlib
import shutil
import sys

import pytest

from robustlv.data import load_case

pytest.importorskip("rocketpy")
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from sim6dof_rocketpy import robustlv_ascent, rocketpy_ascent

ROOT = pathlib.Path(__file__).resolve().parents[1]
SITE = "\n[launch_site]\nlatitude_deg = 28.5\nlongitude_deg = -80.6\nazimuth_deg = 86.8\n"


def test_apogee_and_its_time_agree_with_rocketpy_within_one_percent(tmp_path):
    """Source: RocketPy 1.13 (an independent, maintained 6-DOF rocket simulator) on the same ascent; 1 % is the
    issue's tolerance. The simulators differ in their gravity models (Somigliana with height against J2 plus
    the centrifugal term) and in Earth's shape (flat against the ellipsoid): 0.1 % on this 51,500 ft apogee."""
    folder = tmp_path / "classic_lv"
    shutil.copytree(ROOT / "cases" / "classic_lv", folder)
    text = (folder / "case.toml").read_text()
    if "[launch_site]" not in text:
        (folder / "case.toml").write_text(text + SITE)
    case = load_case(folder)
    apogee, apogee_time, _ = robustlv_ascent(case)
    reference, reference_time, _ = rocketpy_ascent(case)
    assert apogee == pytest.approx(reference, rel=0.01)
    assert apogee_time == pytest.approx(reference_time, rel=0.01)
    assert apogee > 40000.0
