"""Bar chart of mode strength versus mode number (log scale), selected modes highlighted."""

from __future__ import annotations

import os
import textwrap
from collections.abc import Collection, Sequence

import numpy as np
from matplotlib.figure import Figure

SELECTED_COLOUR, OTHER_COLOUR = "tab:green", "tab:red"


def strength_chart(numbers: Sequence[int], strengths: Sequence[float], selected: Collection[int],
                   path: str | os.PathLike[str], title: str = "",
                   threshold: float | None = None) -> str | os.PathLike[str]:
    """Write a PNG bar chart of relative mode strength (strength / strongest) on a log axis.

    Bars of the ``selected`` mode numbers are green, the others red, as in the
    reference document's mode-selection chart (section 3.3); a ``threshold``
    (fraction of the strongest) is drawn as a dashed line.
    """
    numbers = [int(n) for n in numbers]
    relative = np.asarray(strengths, float) / np.max(strengths)
    colours = [SELECTED_COLOUR if n in selected else OTHER_COLOUR for n in numbers]
    figure = Figure(figsize=(7.0, 4.0), layout="constrained")
    axes = figure.add_subplot()
    lowest = min(np.min(relative[relative > 0], initial=1.0), threshold or 1.0)
    floor = max(lowest / 10.0, 1e-12)
    labels = [str(n) for n in numbers]
    axes.bar(labels, np.where(relative > 0, relative - floor, 0.0), bottom=floor, color=colours)
    for label, value in zip(labels, relative):
        if value <= 0:
            axes.annotate("0", (label, floor), ha="center", va="bottom")
    axes.set_yscale("log")
    axes.set_xlabel("mode number")
    axes.set_ylabel("strength / strongest mode")
    if threshold is not None:
        axes.axhline(threshold, color="black", linestyle="--", linewidth=1.0, label=f"threshold {threshold:g}")
        axes.legend(loc="upper right")
    axes.set_ylim(floor, 2.0)
    axes.set_title(textwrap.shorten(title or "Mode strength", width=80), fontsize=10)
    axes.grid(True, axis="y", which="both", alpha=0.3)
    figure.savefig(path, dpi=100)
    return path
