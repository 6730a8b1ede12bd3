"""Mode selection on the bundled classic_lv case, stage 2 at T180.

Sources: reference figures ("Slosh and flexibility": stage 2 T180 modal data,
12 modes at 8 nodes, zeta = 0.005; selection with excitation at the TVC gimbal,
+Y force, +Z force, +roll torque, and sensing at the IMU, Y, Z, roll; 9 of 12
kept), and, as a second implementation, the flex set robustlv.casegen selected
and wrote for T180 (``cases/classic_lv/modes/T180.toml``) with its own strength
|phi(gimbal)| |sigma(IMU)| / (m w^2) and its own unit conversion.

The generated modal data has 5 bending modes of an axisymmetric beam, each in
pitch and in yaw at the same frequency with the same shapes (one strength per
y/z pair), and 2 torsion modes (modes 11 and 12), which only the roll torque
and roll sensing see. With the threshold 0.005 (of the strongest mode)
robustlv keeps 9 of 12, as the reference does: the bending pairs at 182, 49
(the engine rocking pair, relative strength 0.48), 641 and 1204 rad/s (8.0e-3)
and the first torsion mode at 346 rad/s (1.1e-2), dropping the pair at
1966 rad/s (1.8e-4) and the second torsion mode (3.8e-3).
"""

import dataclasses
import shutil

import numpy as np
import pytest
from conftest import CLASSIC_CASE, ROOT

import robustlv.cli.main as cli
from robustlv.data import load_case
from robustlv.modes import (
    ModalPoint,
    above_threshold,
    flex_mode_set,
    load_selection_map,
    mode_strength,
    read_modal_data,
    scale_modes,
    strongest,
    vehicle_locations,
)

STRUCTURE = CLASSIC_CASE / "structure"
MOD, NOD = STRUCTURE / "stage2_T180_fill100.mod", STRUCTURE / "stage2_T180_fill100.nod"
MAP = ROOT / "tests" / "fixtures" / "modal" / "classic_lv_stage2_map.toml"
THRESHOLD = 0.005


@pytest.fixture(scope="module")
def t180():
    selection_map = load_selection_map(MAP)
    modal = scale_modes(read_modal_data(MOD, NOD), selection_map.scaling)
    return modal, selection_map


def test_t180_modal_data_as_the_reference_describes(t180):
    modal, _ = t180
    assert len(modal.modes) == 12 and len(modal.nodes) == 8
    assert {m.damping for m in modal.modes} == {0.005}
    assert [n.description for n in modal.nodes][:1] == ["engine gimbal plane"]
    assert modal.nodes[4].description == "IMU"


def test_reference_excitation_and_sensing_keep_9_of_12(t180):
    modal, selection_map = t180
    s = mode_strength(modal, selection_map.excitation, selection_map.sensing, selection_map.measure)
    kept = above_threshold(modal.mode_numbers, s, THRESHOLD)
    assert sorted(kept) == [1, 2, 3, 4, 5, 6, 7, 8, 11]
    # bending twins in pitch and yaw have equal strengths; the torsion modes have no twin
    assert np.allclose(s[0:10:2], s[1:10:2], rtol=1e-12)
    # a threshold just below each mode's relative strength keeps that mode (s / s.max() * s.max() may round below s)
    counts = {len(above_threshold(modal.mode_numbers, s, t * (1.0 - 1e-9))) for t in s / s.max()}
    assert counts == {2, 4, 6, 7, 9, 10, 12}


def test_same_selection_as_casegen_with_its_strength(t180):
    """casegen ranks pairs by the IMU slope a gimbal side force makes; robustlv with that sensing must agree."""
    modal, selection_map = t180
    imu_slopes = (ModalPoint(node=5, kind="rotation", direction="+pitch"),
                  ModalPoint(node=5, kind="rotation", direction="+yaw"))
    forces = selection_map.excitation[:2]
    s = mode_strength(modal, forces, imu_slopes)
    written = load_case(CLASSIC_CASE).slice("T180")
    chosen = strongest(modal.mode_numbers, s, len(written.flex_modes))
    assert chosen == tuple(m.number for m in written.flex_modes)
    locations = vehicle_locations(selection_map, written, MAP)
    mine = flex_mode_set(modal, chosen, locations, title="", notes="")
    # both files are written to 6 significant digits (robustlv.casegen.toml_text), in different units
    for ours, theirs in zip(mine.modes, written.flex_modes):
        assert ours.frequency_rad_s == pytest.approx(theirs.frequency_rad_s, rel=2e-5)
        assert ours.generalized_mass_slug == pytest.approx(theirs.generalized_mass_slug, rel=2e-5)
        for name, point in theirs.points.items():
            assert ours.points[name].shape == pytest.approx(point.shape, rel=2e-5, abs=1e-9)
            assert ours.points[name].slope == pytest.approx(point.slope, rel=2e-5, abs=1e-9)


def test_select_write_on_a_copy_of_the_case(tmp_path, monkeypatch, capsys):
    if "modes" not in cli.SUBCOMMANDS:
        monkeypatch.setattr(cli, "SUBCOMMANDS", (*cli.SUBCOMMANDS, "modes"))
    case = tmp_path / "classic_lv"
    shutil.copytree(CLASSIC_CASE, case, ignore=shutil.ignore_patterns("*.mod", "*.nod"))
    assert cli.main(["modes", "select", str(case), "T180", "--mod", str(MOD), "--nod", str(NOD), "--map", str(MAP),
                     "--threshold", str(THRESHOLD), "--write"]) == 0
    assert "kept 9 of 12 modes" in capsys.readouterr().out
    dataset = load_case(case).slice("T180")
    assert dataset.flex.modes_file == "../modes/T180_modes.toml" and dataset.flex.n_modes == 9
    assert [m.number for m in dataset.flex_modes] == [3, 4, 1, 2, 5, 6, 11, 7, 8]
    untouched = load_case(CLASSIC_CASE).slice("T180")
    assert dataclasses.replace(dataset, flex=untouched.flex, flex_modes=untouched.flex_modes,
                               source=untouched.source) == untouched
