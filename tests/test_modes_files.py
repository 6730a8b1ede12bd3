"""Reading Nastran-style .mod/.nod files: the fixture's values, and malformed files refused by line, mode and node.

Expected values are read by eye from ``tests/fixtures/modal/beam5.mod`` and
``beam5.nod`` (hand-written in the layout of reference document section 3.3).
"""

import pathlib

import pytest

from robustlv.errors import DatasetError
from robustlv.modes import read_modal_data, read_modes, read_node_map

FIXTURES = pathlib.Path(__file__).parent / "fixtures" / "modal"
MOD, NOD = FIXTURES / "beam5.mod", FIXTURES / "beam5.nod"


def test_node_map_reads_numbers_ids_descriptions_locations():
    title, nodes = read_node_map(NOD)
    assert title.startswith("Node map of a five-mode test beam")
    assert [n.number for n in nodes] == [1, 2, 3, 4]
    assert [n.node_id for n in nodes] == [1001, 1020, 1090, 1060]
    assert nodes[2].description == "TVC gimbal"
    assert nodes[3].location == (-720.0, 0.0, 0.0)


def test_modes_read_in_file_units_with_both_frame_layouts():
    modal = read_modal_data(MOD, NOD)
    assert modal.units == "nastran-in"
    assert modal.mode_numbers == (1, 2, 3, 4, 5)
    second = modal.mode(2)
    assert (second.frequency_rad_s, second.damping, second.generalized_mass) == (20.5, 0.005, 2.0)
    # mode 3 has its frequency, damping and mass on the line after "MODE 3"
    third = modal.mode(3)
    assert (third.frequency_rad_s, third.damping, third.generalized_mass) == (45.0, 0.005, 0.5)
    shape, slope = modal.shape_at(1, 3)
    assert list(shape) == [0.0, 0.0, 0.8] and list(slope) == [0.0, -0.003, 0.0]
    # Fortran D exponent: 1.0D-2
    assert modal.shape_at(5, 2)[0][2] == pytest.approx(0.01)


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def _broken_mod(tmp_path, old, new):
    text = MOD.read_text()
    assert old in text
    return _write(tmp_path, "broken.mod", text.replace(old, new, 1))


def test_short_node_line_names_mode_node_and_line(tmp_path):
    path = _broken_mod(tmp_path, "   2   0.0  -0.5     0.0    0.0    0.0    -0.001",
                       "   2   0.0  -0.5     0.0    0.0    0.0")
    with pytest.raises(DatasetError) as err:
        read_modes(path, 4)
    assert err.value.key == "mode 2, node 2 (line 10)"
    assert "the node number 2, then six numbers" in err.value.expected


def test_missing_node_line_is_a_count_error(tmp_path):
    path = _broken_mod(tmp_path, "   4   0.0   0.0     0.0    0.001  0.0     0.0\n", "")
    with pytest.raises(DatasetError) as err:
        read_modal_data(path, NOD)
    assert err.value.key.startswith("mode 3")
    assert err.value.found == "3 node lines" and "4 node lines" in err.value.expected


def test_mod_with_more_nodes_than_the_map_is_refused(tmp_path):
    nod = _write(tmp_path, "three.nod", "".join(NOD.read_text().splitlines(True)[:-1]))
    with pytest.raises(DatasetError, match="3 node lines, one per node of the node map"):
        read_modal_data(MOD, nod)


def test_frame_line_without_generalized_mass(tmp_path):
    path = _broken_mod(tmp_path, "DAMPING =  0.005   GENERALIZED MASS =  2.0", "DAMPING =  0.005")
    with pytest.raises(DatasetError) as err:
        read_modes(path, 4)
    assert err.value.key == "line 8" and "generalized mass" in err.value.expected


def test_negative_frequency_and_repeated_mode(tmp_path):
    path = _broken_mod(tmp_path, "(RAD/SEC) =  60.0", "(RAD/SEC) =  -60.0")
    with pytest.raises(DatasetError, match=r"mode 4 \(line 19\): found frequency -60 rad/s"):
        read_modes(path, 4)
    path = _broken_mod(tmp_path, "MODE    5", "MODE    4")
    with pytest.raises(DatasetError, match="this mode number a second time"):
        read_modes(path, 4)


def test_file_without_frames_and_missing_file(tmp_path):
    with pytest.raises(DatasetError, match="no frame starting with MODE"):
        read_modes(_write(tmp_path, "empty.mod", "just a title\n"), 4)
    with pytest.raises(DatasetError, match="no such file"):
        read_modal_data(tmp_path / "absent.mod", NOD)


def test_node_map_out_of_order_and_repeated_id(tmp_path):
    text = NOD.read_text()
    with pytest.raises(DatasetError) as err:
        read_node_map(_write(tmp_path, "a.nod", text.replace("  3   1090", "  5   1090")))
    assert err.value.key == "line 5" and err.value.found == "node number 5"
    with pytest.raises(DatasetError, match="node ID 1020 a second time"):
        read_node_map(_write(tmp_path, "b.nod", text.replace("1090", "1020")))
    with pytest.raises(DatasetError, match="node number, node ID, description, x, y, z"):
        read_node_map(_write(tmp_path, "c.nod", text.replace("-720.0      0.0      0.0", "-720.0")))


def test_frame_line_variants_and_a_title_starting_with_mode(tmp_path):
    text = MOD.read_text().replace("MODE    2", "Mode # 2").replace("MODE    4", "mode no. 4")
    path = _write(tmp_path, "variants.mod", "Mode shapes of the test beam\n" + text)
    title, modes = read_modes(path, 4)
    assert title.startswith("Mode shapes of the test beam")
    assert [m.number for m in modes] == [1, 2, 3, 4, 5]
