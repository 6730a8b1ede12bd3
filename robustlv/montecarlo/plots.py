"""Figures of a Monte Carlo run: histograms of each margin and a gain-phase margin scatter (PNG bytes, matplotlib's
object API on the Agg canvas, reproducible bytes by ``robustlv.report.figures.png_bytes``)."""

import numpy as np
from matplotlib.figure import Figure

from robustlv.montecarlo.sample import FIGURES
from robustlv.report.figures import png_bytes

LABELS = {"gain_low_db": "low-frequency gain margin (dB)", "gain_high_db": "rigid gain margin (dB)",
          "phase_deg": "phase margin (deg)", "disk_alpha": "disk margin alpha",
          "disk_phase_deg": "disk phase margin (deg)"}


def histograms(samples, title):
    """One histogram per margin of :data:`robustlv.montecarlo.sample.FIGURES` over the stable samples, with the
    1 % margin (met by 99 % of them) marked; infinite margins (no crossing) are counted in the title."""
    fig = Figure(figsize=(10.0, 5.6))
    stable = [s for s in samples if s.stable]
    for k, name in enumerate(FIGURES):
        ax = fig.add_subplot(2, 3, k + 1)
        values = np.array([s.figure(name) for s in stable], float)
        finite = values[np.isfinite(values)]
        if finite.size:
            spread = np.ptp(finite) > 1e-9 * max(1.0, float(np.abs(finite).max()))
            ax.hist(finite, bins=min(40, max(5, finite.size // 5)) if spread else 1,
                    range=None if spread else (finite[0] - 0.5, finite[0] + 0.5), color="#1f4e9c", alpha=0.8)
            one = np.percentile(finite, 99 if name == "gain_low_db" else 1, method="lower")
            ax.axvline(one, color="#c0392b", ls="--", lw=1, label=f"1 %: {one:.3g}")
            ax.legend(fontsize=7)
        none = values.size - finite.size
        ax.set_title(LABELS[name] + (f"\n({none} without a crossing)" if none else ""), fontsize=8)
        ax.tick_params(labelsize=7)
    fig.suptitle(f"{title}: {len(stable)} stable of {len(samples)} samples", fontsize=10)
    fig.tight_layout()
    return png_bytes(fig)


def margin_scatter(samples, title, radius=None):
    """Phase margin against rigid gain margin of every sample: stable ones, those inside the certified region
    ``max |delta| <= radius`` (when given) and unstable ones told apart."""
    fig = Figure(figsize=(6.4, 4.4))
    ax = fig.add_subplot()

    def points(chosen):
        return ([s.gain_high_db for s in chosen], [s.phase_deg for s in chosen])

    def inside(s):
        return radius is not None and max(abs(d) for d in s.deltas.values()) <= radius

    stable = [s for s in samples if s.stable]
    ax.plot(*points([s for s in stable if not inside(s)]), ".", color="#7f8c8d", ms=3, label="stable")
    if radius is not None:
        ax.plot(*points([s for s in stable if inside(s)]), ".", color="#1f4e9c", ms=3,
                label=f"stable, inside the certified region (|delta| <= {radius:.3g})")
    unstable = [s for s in samples if not s.stable]
    if unstable:
        ax.plot(*points(unstable), "x", color="#c0392b", ms=5, label=f"unstable ({len(unstable)})")
    ax.set_xlabel(LABELS["gain_high_db"])
    ax.set_ylabel(LABELS["phase_deg"])
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return png_bytes(fig)
