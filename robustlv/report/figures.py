"""Report figures as PNG bytes, reproducible for the same inputs.

Figures are made with matplotlib's object API (no pyplot), so making them
neither needs a display nor changes the backend of the user's session.
"""

import io

import numpy as np
from matplotlib.figure import Figure


def png_bytes(fig):
    """The figure as PNG bytes, without a timestamp or software tag so the bytes are reproducible."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90, metadata={"Software": None})
    return buffer.getvalue()


def mu_plot(omega, upper, lower, title, *, peak=None, worst=None, limit=1.0):
    """mu upper and lower bounds versus frequency (rad/s), the limit line, the refined peak of the upper bound
    (``peak``: frequency, value) and the worst-case perturbation's lower bound (``worst``: frequency, value),
    which the ray search finds off the grid."""
    fig = Figure(figsize=(6.4, 3.6))
    ax = fig.add_subplot()
    ax.semilogx(omega, upper, "-", color="#1f4e9c", label="upper bound (certified)")
    ax.semilogx(omega, lower, "--", color="#c0392b", label="lower bound (attained)")
    ax.axhline(limit, color="k", lw=0.8, ls=":")
    if peak is not None:
        ax.plot([peak[0]], [peak[1]], "o", color="#1f4e9c", ms=5, label=f"peak {peak[1]:.3f} at {peak[0]:.3g} rad/s")
    if worst is not None:
        ax.plot([worst[0]], [worst[1]], "v", color="#c0392b", ms=6,
                label=f"worst case {worst[1]:.3f} at {worst[0]:.3g} rad/s")
    ax.set_xlabel("frequency (rad/s)")
    ax.set_ylabel("mu")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return png_bytes(fig)


def sigma_plot(omega, sigma, title, *, limit=1.0):
    """Singular values versus frequency (rad/s), with the performance limit."""
    fig = Figure(figsize=(6.4, 3.6))
    ax = fig.add_subplot()
    sigma = np.atleast_2d(np.asarray(sigma).T).T
    for k in range(sigma.shape[1]):
        ax.semilogx(omega, sigma[:, k], lw=1.2 if k == 0 else 0.8)
    ax.axhline(limit, color="k", lw=0.8, ls=":")
    ax.set_xlabel("frequency (rad/s)")
    ax.set_ylabel("singular value (scaled)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return png_bytes(fig)


def peaks_versus_time(times, series, title, *, limit=1.0):
    """Peak values versus flight time (s): ``series`` maps a label to a list of values (None for missing)."""
    fig = Figure(figsize=(7.5, 3.8))
    ax = fig.add_subplot()
    for label, values in series.items():
        values = np.array([np.nan if v is None else v for v in values], float)
        ax.plot(times, values, "o-", ms=4, label=label)
    ax.axhline(limit, color="k", lw=0.8, ls=":")
    ax.set_xlabel("flight time (s)")
    ax.set_ylabel("peak value")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    return png_bytes(fig)
