"""split_axes selects the pitch and lateral subsystems by name without losing the in-plane dynamics."""

import dataclasses
import pathlib

import numpy as np
import pytest

import robustlv
from robustlv.errors import RobustlvError
from robustlv.vehicle import build_model
from robustlv.vehicle.axes import split_axes, subsystem

MINI = pathlib.Path(__file__).parent / "fixtures" / "mini_lv"


@pytest.fixture(scope="module")
def model():
    return build_model(robustlv.load_case(MINI).slice("T10"), twd=True)


def test_signals_per_axis(model):
    pitch, lateral = split_axes(model)
    assert pitch.state_labels == ["theta", "q", "alpha", "slosh_LOX_z", "slosh_LOX_zdot", "eta_1", "eta_1_dot"]
    assert lateral.state_labels == ["phi", "p", "psi", "r", "beta", "slosh_LOX_y", "slosh_LOX_ydot", "eta_1",
                                    "eta_1_dot"]
    assert pitch.input_labels == ["dy_1", "dy_2", "ddy_1", "ddy_2", "gust"]
    assert lateral.input_labels == ["dz_1", "dz_2", "ddz_1", "ddz_2"]  # the gust is along +z here
    assert set(pitch.output_labels) | set(lateral.output_labels) == set(model.output_labels)


def test_subsystems_reproduce_the_full_model_in_their_plane(model):
    """The mini vehicle has no products of inertia and no roll-yaw aero terms, so the pitch (lateral)
    responses of the full model are exactly those of the pitch (lateral) subsystem."""
    pitch, lateral = split_axes(model)
    for part in (pitch, lateral):
        for w in (0.1, 1.0, 4.0, 19.0):
            full = model[part.output_labels, part.input_labels](1j * w)
            np.testing.assert_allclose(part(1j * w), full, rtol=1e-10, atol=1e-12 * np.abs(full).max())


def test_lateral_gust_goes_to_the_lateral_subsystem():
    d = robustlv.load_case(MINI).slice("T10")
    d = dataclasses.replace(d, gust=dataclasses.replace(d.gust, azimuth_deg=90.0))
    _, lateral = split_axes(build_model(d))
    assert "gust" in lateral.input_labels


def test_unknown_signal_name(model):
    with pytest.raises(RobustlvError, match=r"found no state named \['w'\]"):
        subsystem(model, states=["w"], inputs=[], outputs=[])
