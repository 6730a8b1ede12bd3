"""The plots of a flight, one PNG per topic (the reference's Figures 6.46 to 6.48 and the load and slosh plots)."""

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

PLOTS = {
    "flight_path": ("Flight-path angle and its reference",
                    (("gamma_deg", "gamma (Earth-relative)"),
                     ("theta_ref_deg", "pitch of the case's ascent (gamma + alpha)"),
                     ("inertial_gamma_deg", "gamma (inertial)")), "deg"),
    "pitch_inclination": ("Pitch attitude and inclination", (("theta_deg", "pitch attitude above horizontal"),
                                                             ("theta_cmd_deg", "pitch command"),
                                                             ("inclination_deg", "inclination")), "deg"),
    "loads": ("Q-alpha and Q-beta", (("qalpha_psf_deg", "Q-alpha"), ("qbeta_psf_deg", "Q-beta")), "psf deg"),
}


def _series(history, prefix, suffix):
    return [n for n in history.names if n.startswith(prefix) and n.endswith(suffix)]


def write_plots(history, folder, title):
    """Write the PNGs into ``folder``; returns their paths."""
    folder = pathlib.Path(folder)
    t = history.time_s
    paths = []

    def save(fig, name):
        fig.tight_layout()
        path = folder / f"{name}.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        paths.append(path)

    for name, (label, signals, unit) in PLOTS.items():
        fig, ax = plt.subplots(figsize=(8, 4))
        for signal, text in signals:
            ax.plot(t, history[signal], label=text)
        ax.set(xlabel="time (s)", ylabel=unit, title=f"{title}: {label}")
        ax.grid(True)
        ax.legend()
        save(fig, name)
    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for col, letter in enumerate("yz"):
        for n in _series(history, f"d{letter}_", "_deg"):
            axes[0, col].plot(t, history[n], lw=0.8)
        for n in _series(history, f"xp{letter}_", "_in"):
            axes[1, col].plot(t, history[n], lw=0.8)
        axes[0, col].set(title=f"gimbal d{letter} (deg), engines 1-9", ylabel="deg")
        axes[1, col].set(title=f"shaft extension xp{letter} (in)", ylabel="in", xlabel="time (s)")
    for ax in axes.flat:
        ax.grid(True)
    fig.suptitle(f"{title}: gimbal deflections and actuator shaft extensions")
    save(fig, "gimbals")
    fig, ax = plt.subplots(figsize=(8, 4))
    for n in _series(history, "slosh_", "_ft"):
        ax.plot(t, history[n], label=n[6:-3], lw=0.8)
    ax.set(xlabel="time (s)", ylabel="ft", title=f"{title}: slosh-mass motion (body y, z from the tank axis)")
    ax.grid(True)
    ax.legend()
    save(fig, "slosh")
    fig, ax = plt.subplots(figsize=(8, 4))
    for n in _series(history, "rcs_", "_lbf"):
        ax.plot(t, history[n], label=n[:-4], lw=0.8, drawstyle="steps-post")
    ax.set(xlabel="time (s)", ylabel="lbf", title=f"{title}: RCS jet firings (signed thrust)")
    ax.grid(True)
    ax.legend()
    save(fig, "rcs")
    return paths
