"""``robustlv new CASE_DIR --from DESCRIPTION.toml``: a case that loads, with designs and uncertainty sets; bad
descriptions and existing folders are refused with exit 2 and one paragraph."""

import pathlib

import numpy as np
import pytest

from robustlv.cli.main import main
from robustlv.control.design_model import design_model
from robustlv.control.lqr import lqr_gains
from robustlv.data import load_case

DESCRIPTION = pathlib.Path(__file__).parent.parent / "cases" / "solid_lv" / "vehicle_description.toml"


def _small_description(tmp_path, keep=("liftoff", "s2_mid")):
    """The solid_lv description with only the slices ``keep``: a solid-stage and a liquid-stage slice."""
    head, *slices = DESCRIPTION.read_text().split("[[slices]]")
    kept = [s for s in slices if any(f'name = "{k}"' in s for k in keep)]
    path = tmp_path / "small.toml"
    path.write_text(head + "".join("[[slices]]" + s for s in kept))
    return path


@pytest.fixture(scope="module")
def scaffolded(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("new")
    case_dir = tmp / "small_lv"
    assert main(["new", str(case_dir), "--from", str(_small_description(tmp))]) == 0
    return case_dir


def test_the_scaffolded_case_loads_with_every_slice_designed(scaffolded):
    case = load_case(scaffolded)
    assert list(case.slices) == ["liftoff", "s2_mid"]
    assert (scaffolded / "vehicle_description.toml").is_file()
    liftoff, s2 = case.slices["liftoff"], case.slices["s2_mid"]
    # one engine per stage; the solid stage has no slosh, the liquid stage its two tanks; roll by RCS in both
    assert [e.name for e in liftoff.engines] == ["E1"] and [e.name for e in s2.engines] == ["E1"]
    assert liftoff.slosh == () and [s.name for s in s2.slosh] == ["LOX", "RP1"]
    assert len(liftoff.rcs_jets) == 4 and len(s2.rcs_jets) == 4
    for dataset in (liftoff, s2):
        assert dataset.uncertainty_set is not None and len(dataset.uncertainty_set.parameters) >= 10
        assert len(dataset.used_flex_modes) >= 4   # pitch/yaw pairs below 500 rad/s
        design = dataset.control_design
        for axis in ("pitch", "lateral"):
            stored = np.array(getattr(design, axis).gains)
            # the stored gains are the LQR solution of the stored weights (python-control's lqr, recomputed)
            np.testing.assert_allclose(stored, lqr_gains(design_model(dataset, axis), getattr(design, axis)),
                                       rtol=1e-6, atol=1e-9)
        roll = design.lateral.gains[design.lateral.inputs.index("roll")]
        assert design.fcs.roll_pd == pytest.approx([roll[0], roll[1]], abs=1e-4)
    assert "alpha" in liftoff.control_design.pitch.states and "alpha" not in s2.control_design.pitch.states
    fields = {p.field for p in s2.uncertainty_set.parameters}
    assert {"slosh[LOX].mass_slug", "slosh[RP1].damping"} <= fields
    assert not any(f.startswith("slosh") for f in (p.field for p in liftoff.uncertainty_set.parameters))


def test_an_existing_case_is_never_overwritten(scaffolded, capsys):
    before = (scaffolded / "design" / "liftoff.toml").read_text()
    assert main(["new", str(scaffolded), "--from", str(DESCRIPTION)]) == 2
    err = capsys.readouterr().err
    assert str(scaffolded) in err and "not empty" in err and "Traceback" not in err and err.count("\n") == 1
    assert (scaffolded / "design" / "liftoff.toml").read_text() == before


@pytest.mark.parametrize("old, new, key, expected", [
    ('count = 1                   # [chosen] one motor', "count = 2  # two", "stage1.engines.count",
     "one gimballed nozzle"),
    ('role = "fuel"', 'role = "kerosene"', "stage2.tanks[RP1].role", "oxidizer, fuel"),
    ("name = \"s2_mid\"\ntime_s = 280.0\ndamping = { LOX = 0.01, RP1 = 0.01 }",
     "name = \"s2_mid\"\ntime_s = 280.0\ndamping = { LOX = 0.01 }", "slices[1].damping", "RP1"),
    ("throat_area_ft2 = 1.3 ", "throat_aera_ft2 = 1.3 ", "stage1.motor.throat_aera_ft2", "throat_area_ft2"),
])
def test_a_bad_description_exits_2_with_one_paragraph(tmp_path, capsys, old, new, key, expected):
    path = _small_description(tmp_path)
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    assert main(["new", str(tmp_path / "case"), "--from", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert str(path) in err and key in err and "found" in err and "expected" in err and expected in err
    assert not (tmp_path / "case").exists()
