"""``robustlv simulate CASE SLICE --scenario NAME``: time simulation of a slice, a PNG plot and a CSV."""

import argparse
import pathlib

import numpy as np

from robustlv.data import load_case
from robustlv.sim.run import run_scenario
from robustlv.sim.scenario import BUILT_IN, load_scenario

ANGLES = ("phi", "theta", "psi", "alpha", "beta")


def add_parser(sub):
    parser = sub.add_parser(
        "simulate", help="time simulation of a slice (commands, gusts, RCS, non-linear slosh)",
        description="Simulate the closed loop of one time slice for a scenario and write a CSV of the time "
                    "histories and PNG plots. Built-in scenarios: " + ", ".join(
                        f"{name} ({s.title})" for name, s in BUILT_IN.items()) + ". A scenario can also be "
                    "a TOML file (see robustlv.sim.scenario).",
        epilog="Example: robustlv simulate cases/classic_lv T350 --scenario slosh-t350 --out sim_T350",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", help="case folder (holding case.toml)")
    parser.add_argument("slice", help="time slice name, e.g. T80")
    parser.add_argument("--scenario", default="step", help="built-in scenario name or scenario .toml file")
    parser.add_argument("--out", default=".", help="folder for the CSV and plots (created if missing)")
    parser.add_argument("--duration", type=float, default=None, help="simulated time (s), instead of the scenario's")
    parser.set_defaults(run=run)


def _panels(history, incidences):
    """Groups of signals to plot, those the history holds (alpha and beta only with ``incidences``)."""
    gimbals = tuple(n for n in history.names if n[:3] in ("dy_", "dz_") and n[3:].isdigit())
    jets = tuple(n for n in history.names if n.startswith("rcs_"))
    tanks = tuple(n for n in history.names if n.startswith("pendulum_") and n.endswith("_theta"))
    spins = tuple(n for n in history.names if n.startswith("pendulum_") and n.endswith("_phi_dot"))
    panels = [("attitude (deg)", ("phi", "theta", "psi"), True), ("body rate (deg/s)", ("p", "q", "r"), True),
              ("gimbal (deg)", gimbals, True)]
    if incidences:
        panels.insert(2, ("incidence (deg)", ("alpha", "beta"), True))
    if jets:
        panels.append(("RCS jets (lbf)", jets, False))
    if tanks:
        panels.append(("pendulum angle (deg)", tanks, True))
        panels.append(("pendulum spin rate (deg/s)", spins, True))
    return [(label, names, degrees) for label, names, degrees in panels if names]


def write_plots(history, path, title, *, incidences=True):
    """One PNG with a panel per signal group over time; returns the path."""
    from matplotlib.figure import Figure

    panels = _panels(history, incidences)
    fig = Figure(figsize=(8, 2.1 * len(panels)))
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)
    for ax, (label, names, degrees) in zip(axes[:, 0], panels):
        for name in names:
            values = history[name]
            ax.plot(history.time_s, np.degrees(values) if degrees else values, label=name, lw=1)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, loc="upper right", ncol=min(len(names), 4))
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def summary_lines(history):
    """Peak and late-time half peak-to-peak (the limit-cycle amplitude over the last third) of the main signals."""
    late = history.after(history.time_s[-1] * 2.0 / 3.0)
    lines = [f"{'signal':<22}{'peak':>12}{'late amplitude':>16}  unit"]
    for name in history.names:
        angle = name in ANGLES or name[:3] in ("dy_", "dz_") and name[3:].isdigit() or name.endswith("_theta")
        rate = name in ("p", "q", "r") or name.endswith("_phi_dot")
        if not (angle or rate):
            continue
        scale = np.degrees(1.0)
        peak = np.max(np.abs(history[name])) * scale
        amplitude = 0.5 * np.ptp(late[name]) * scale
        lines.append(f"{name:<22}{peak:>12.4g}{amplitude:>16.4g}  {'deg' if angle else 'deg/s'}")
    return lines


def run(args):
    case = load_case(args.case)
    dataset = case.slice(args.slice)
    scenario = load_scenario(args.scenario)
    history = run_scenario(dataset, scenario, duration_s=args.duration)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"{dataset.name}_{scenario.name}"
    csv = history.write_csv(out / f"{stem}.csv")
    # below 1 psf the incidences carry no load and only follow the attitude
    png = write_plots(history, out / f"{stem}.png", f"{case.name} {dataset.name}: {scenario.title or scenario.name}",
                      incidences=dataset.flight.qbar_psf > 1.0)
    print(f"robustlv simulate: {dataset.name}, scenario {scenario.name}, {history.time_s[-1]:g} s")
    print("\n".join(summary_lines(history)))
    print(f"wrote {csv}\nwrote {png}")
    return 0
