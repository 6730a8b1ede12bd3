"""Plots are written as PNG files with content (checked by signature, size and pixel variety)."""

import numpy as np
from conftest import CLASSIC_CASE
from matplotlib.image import imread

from robustlv.control.slice_analysis import write_slice_plots
from robustlv.data import load_case

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def test_slice_plots_are_non_trivial_pngs(tmp_path):
    dataset = load_case(CLASSIC_CASE).slice("T80")
    files = write_slice_plots(dataset, tmp_path)
    kinds = {f.name.split("_", 1)[1] for f in files}
    assert {"pitch_bode.png", "pitch_nichols.png", "pitch_nyquist.png", "yaw_nichols.png", "roll_bode.png",
            "step.png", "gust.png"} <= kinds
    assert "gust_sensitivity.png" in kinds
    for path in files:
        assert path.read_bytes()[:8] == PNG_SIGNATURE
        assert path.stat().st_size > 10_000
        pixels = imread(path)
        assert len(np.unique(pixels.reshape(-1, pixels.shape[-1]), axis=0)) > 20
