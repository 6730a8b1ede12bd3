"""PNG plots of the static analysis (matplotlib's object API: no display needed, the session's backend untouched).

Every function takes results (records) and a file path, writes one PNG and
returns the path; angles are plotted in degrees.
"""

import math

import numpy as np
from matplotlib.figure import Figure

from robustlv.static.aero_table import aero_curves, nearby_machs

TRAJECTORY_PANELS = (("altitude_ft", "altitude (ft)"), ("velocity_ft_s", "velocity (ft/s)"), ("mach", "Mach"),
                     ("qbar_psf", "Q-bar (psf)"), ("alpha_deg", "alpha (deg)"), ("gamma_deg", "gamma (deg)"),
                     ("mass_slug", "mass (slug)"), ("thrust_lbf", "thrust (lbf)"), ("drag_lbf", "drag (lbf)"),
                     ("axial_accel_ft_s2", "axial acceleration (ft/s^2)"))


def _save(fig, path, left=0.1, bottom=0.08):
    # Fixed margins: tight_layout costs more than drawing these small figures.
    fig.subplots_adjust(left=left, right=0.97, bottom=bottom, top=0.9, wspace=0.35, hspace=0.45)
    fig.savefig(path, dpi=80)
    return path


def _grid(n, width=4.0, height=2.8, columns=3):
    rows = math.ceil(n / columns)
    fig = Figure(figsize=(width * columns, height * rows))
    axes = fig.subplots(rows, columns, squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, axes.flat


def plot_aero_coefficients(table, mach, path, derivatives=False):
    """Ca, Cz, Cm versus alpha and Cy, Cn versus beta at the 5 table Mach numbers nearest ``mach``.

    With ``derivatives`` the slopes Ca_alpha, Cz_alpha, Cm_alpha, Cy_beta, Cn_beta (1/rad) instead.
    """
    alpha_deg = np.linspace(table.alpha_deg[0], table.alpha_deg[-1], 81)
    suffix = "_alpha_per_rad" if derivatives else ""
    panels = (("ca", 1, "alpha"), ("cz", 1, "alpha"), ("cm", 1, "alpha"), ("cz", 1, "beta"), ("cm", -1, "beta"))
    labels = ("Ca", "Cz", "Cm", "Cy", "Cn")
    fig, axes = _grid(len(panels))
    for ax, (name, sign, angle), label in zip(axes, panels, labels):
        for m in nearby_machs(table, mach):
            ax.plot(alpha_deg, sign * aero_curves(table, m, np.radians(alpha_deg))[name + suffix], label=f"M {m:g}")
        ax.set_xlabel(f"{angle} (deg)")
        ax.set_ylabel(f"{label}_{angle} (1/rad)" if derivatives else label)
        ax.grid(True)
    axes[0].legend(fontsize=7)
    kind = "derivatives" if derivatives else "coefficients"
    fig.suptitle(f"Aerodynamic {kind} near Mach {mach:.2f}")
    return _save(fig, path)


def plot_trajectory(data, path):
    """Trajectory columns versus time, with the CG station computed from the mass table."""
    traj = data.trajectory
    t = np.asarray(traj.time_s)
    cg = [data.mass_table.at("cg_x_ft", m) for m in traj.mass_slug]
    panels = [(np.asarray(getattr(traj, key)), label) for key, label in TRAJECTORY_PANELS]
    panels.append((np.asarray(cg), "CG station x (ft, from mass table)"))
    if any(traj.disturbance_torque_ft_lbf):
        for axis, value in zip(("roll", "pitch", "yaw"), traj.disturbance_torque_ft_lbf):
            panels.append((np.full_like(t, value), f"{axis} disturbance torque (ft lbf)"))
    fig, axes = _grid(len(panels))
    for ax, (values, label) in zip(axes, panels):
        ax.plot(t, values)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.grid(True)
    fig.suptitle(f"Stage {data.stage} trajectory")
    return _save(fig, path)


def plot_trim_residuals(history, path):
    """Residual roll, pitch, yaw moments (ft lbf) and axial acceleration (ft/s^2) of the trim."""
    fig, axes = _grid(4, columns=2)
    for k, axis in enumerate(("roll", "pitch", "yaw")):
        axes[k].plot(history.time_s, history.residual_moment_ft_lbf[:, k])
        axes[k].set_ylabel(f"residual {axis} moment (ft lbf)")
    axes[3].plot(history.time_s, history.residual_axial_ft_s2)
    axes[3].set_ylabel("residual axial accel. (ft/s^2)")
    for ax in axes:
        ax.set_xlabel("time (s)")
        ax.grid(True)
    fig.suptitle(f"Stage {history.stage} trim residuals ({int(history.trimmed.sum())} of "
                 f"{len(history.trimmed)} times trimmed)")
    return _save(fig, path)


def plot_trim_commands(history, path):
    """Trim gimbal angles (deg), throttle settings (fraction of thrust) and RCS forces (lbf)."""
    groups = (("dy_", "pitch gimbal (deg)", np.degrees), ("dz_", "yaw gimbal (deg)", np.degrees),
              ("throttle_", "throttle setting (-)", lambda u: 1.0 + u), ("rcs_", "RCS force (lbf)", lambda u: u))
    present = [g for g in groups if any(n.startswith(g[0]) for n in history.names)]
    fig, axes = _grid(len(present), columns=2)
    for ax, (prefix, label, convert) in zip(axes, present):
        for i, name in enumerate(history.names):
            if name.startswith(prefix):
                ax.plot(history.time_s, convert(history.command[:, i]), label=name)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.grid(True)
        ax.legend(fontsize=6, ncol=3)
    fig.suptitle(f"Stage {history.stage} trim commands")
    return _save(fig, path)


def plot_performance(performance, path):
    """T2 inverse, T2, Q-alpha loading, authority needed, maximum accelerations (and LCDP, Cn-beta-dyn)."""
    c, t = performance.columns, performance.columns["time_s"]
    d = performance.dispersions
    panels = [
        ((("t2_inverse_pitch_per_s", "pitch"), ("t2_inverse_yaw_per_s", "yaw")), "T2 inverse (1/s)"),
        ((("t2_pitch_s", "pitch"), ("t2_yaw_s", "yaw")), "time to double T2 (s)"),
        ((("q_alpha_psf_deg", "Q-alpha"), ("q_beta_psf_deg", "Q-beta"), ("q_total_psf_deg", "combined")),
         f"Q-bar x incidence (psf deg), +{d.alpha_max_deg:g}/{d.beta_max_deg:g} deg"),
        ((("authority_pitch_plus", f"pitch +{d.alpha_max_deg:g}"), ("authority_pitch_minus",
                                                                   f"pitch -{d.alpha_max_deg:g}"),
          ("authority_yaw_plus", f"yaw +{d.beta_max_deg:g}"), ("authority_yaw_minus", f"yaw -{d.beta_max_deg:g}"),
          ("authority_roll", "roll")), "authority needed (fraction of max)"),
        ((("max_roll_accel_rad_s2", "roll"), ("min_roll_accel_rad_s2", ""), ("max_pitch_accel_rad_s2", "pitch"),
          ("min_pitch_accel_rad_s2", ""), ("max_yaw_accel_rad_s2", "yaw"), ("min_yaw_accel_rad_s2", "")),
         "max control acceleration (rad/s^2)"),
    ]
    if performance.stage == 2:
        panels += [((("lcdp", "LCDP / Cn_beta"),), "LCDP (normalised)"),
                   ((("cn_beta_dynamic_per_rad", "Cn_beta dyn"),), "Cn-beta-dynamic (1/rad)")]
    fig, axes = _grid(len(panels), columns=2)
    for ax, (series, label) in zip(axes, panels):
        colour = None
        for key, name in series:
            values = np.where(np.isfinite(c[key]), c[key], np.nan)
            # An unnamed series is the negative bound of the named one before it: same colour.
            line, = ax.plot(t, values, label=name or None, color=None if name else colour)
            colour = line.get_color()
        if label.startswith("time to double"):
            finite = c["t2_pitch_s"][np.isfinite(c["t2_pitch_s"])]
            ax.set_ylim(0.0, min(finite.max(), T2_PLOT_LIMIT_S) * 1.05 if finite.size else T2_PLOT_LIMIT_S)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(label)
        ax.grid(True)
        if len(series) > 1:
            ax.legend(fontsize=7)
    fig.suptitle(f"Stage {performance.stage} static performance (gust {d.gust_ft_s:g} ft/s)")
    return _save(fig, path)


T2_PLOT_LIMIT_S = 20.0
COLOURS = {"control": "tab:blue", "disturbance": "tab:red", "demand": "tab:green"}


def plot_vector_diagram(diagram, path):
    """Arrows from the origin for every vector of ``diagram`` (controls blue, disturbances red, demands green)."""
    fig = Figure(figsize=(5.5, 5.0))
    ax = fig.add_subplot()
    # Each axis scaled on its own: the components often have different units.
    extent = [max([abs(v.components[i]) for v in diagram.vectors] + [1e-12]) for i in (0, 1)]
    for v in diagram.vectors:
        x, y = v.components
        ax.annotate("", xy=(x, y), xytext=(0, 0),
                    arrowprops=dict(arrowstyle="->", color=COLOURS[v.kind], lw=2 if v.kind != "demand" else 1))
        # Labels run back toward the origin so they stay inside the axes.
        ax.text(x, y, v.name, fontsize=7, color=COLOURS[v.kind], ha="right" if x > 0 else "left",
                va="bottom" if y >= 0 else "top")
    ax.set_xlim(-1.4 * extent[0], 1.4 * extent[0])
    ax.set_ylim(-1.4 * extent[1], 1.4 * extent[1])
    ax.axhline(0, color="0.6", lw=0.5)
    ax.axvline(0, color="0.6", lw=0.5)
    ax.set_xlabel(diagram.axes[0])
    ax.set_ylabel(diagram.axes[1])
    ax.set_title(diagram.title, fontsize=9)
    return _save(fig, path, left=0.17, bottom=0.12)
