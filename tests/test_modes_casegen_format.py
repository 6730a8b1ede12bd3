"""The modes reader reads exactly what robustlv.casegen.modal_files writes (the bundled case's format).

Source: the writer's own ``mod_text`` / ``nod_text`` run in the test, on frames
with hand-chosen numbers; the values must come back unchanged.
"""

import pytest

from robustlv.casegen.modal_files import ModalFrame, Node, mod_text, nod_text
from robustlv.modes import read_modal_data, scale_modes


def test_round_trip_through_the_casegen_writer(tmp_path):
    nodes = [Node(1, 1001, "Nose tip, gust", (0.0, 0.0, 0.0)), Node(2, 1002, "IMU", (-10.5, 0.0, 0.0)),
             Node(3, 1003, "TVC gimbal", (-51.5, 0.0, 0.0))]
    frames = [ModalFrame(1, 12.5, 0.005, 1.25e-1, ((0.0, 0.0, 1.0), (0.0, 0.0, -0.5), (0.0, 0.0, 0.75)),
                         ((0.0, -1.5e-3, 0.0), (0.0, 2e-3, 0.0), (0.0, -3.25e-3, 0.0))),
              ModalFrame(2, 12.5, 0.005, 1.25e-1, ((0.0, 1.0, 0.0), (0.0, -0.5, 0.0), (0.0, 0.75, 0.0)),
                         ((0.0, 0.0, 1.5e-3), (0.0, 0.0, -2e-3), (0.0, 0.0, 3.25e-3)))]
    (tmp_path / "s.mod").write_text(mod_text(frames, nodes, "Stage 2, 100 % full\nsecond header line"))
    (tmp_path / "s.nod").write_text(nod_text(nodes, "Stage 2 nodes"))
    modal = read_modal_data(tmp_path / "s.mod", tmp_path / "s.nod")
    assert modal.title == "Stage 2, 100 % full"
    assert [(n.number, n.node_id, n.description) for n in modal.nodes] == [
        (1, 1001, "Nose tip, gust"), (2, 1002, "IMU"), (3, 1003, "TVC gimbal")]
    assert modal.nodes[2].location == (-51.5, 0.0, 0.0)
    for frame, mode in zip(frames, modal.modes):
        assert (mode.number, mode.frequency_rad_s, mode.damping, mode.generalized_mass) == (
            frame.number, frame.frequency_rad_s, frame.damping, frame.generalized_mass_lb_s2_in)
        assert mode.shapes == frame.translations and mode.slopes == frame.rotations_per_in
    # modal_files' docstring: generalized mass x 12 -> slug, rotations x 12 -> rad/ft
    scaled = scale_modes(modal)
    assert scaled.mode(1).generalized_mass == pytest.approx(1.5)
    assert scaled.shape_at(1, 3)[1][1] == pytest.approx(-0.039)
