"""Nastran-style modal data files: ``.mod`` (modes) and ``.nod`` (node map), inch-based units.

``.mod`` format, one frame per mode (``#`` lines are comments)::

    MODE <k> <frequency rad/s> <damping> <generalized mass lb-s^2/in>
    <node> <tx> <ty> <tz> <rx> <ry> <rz>          one line per node, nodes in .nod order

Translations are per unit modal displacement (dimensionless, in/in); rotations
are in rad/in of modal displacement. The generalized mass is in lb-s^2/in.
To vehicle units: generalized mass x 12 -> slug, rotations x 12 -> rad/ft,
translations unchanged (ft/ft).

The frames are normalised as Nastran's ``EIGRL`` with ``NORM=MASS`` writes
them: each shape scaled by 1 / sqrt(m_k) so that its generalized mass is
1 lb-s^2/in (12 slug), the sign kept with the largest deflection positive.
A model built from the frames is unchanged by the scaling (shapes enter the
modal equations as phi phi^T / m).

``.nod`` format, one line per node::

    <node number> <node ID> <description in double quotes> <x ft> <y ft> <z ft>

with the location in the vehicle frame (for reference only). Bending modes of
the axisymmetric vehicle come in pairs at one frequency: a pitch-plane mode
(tz, ry = -dw/dx) and a yaw-plane mode (ty, rz = +dw/dx); torsion modes have
only rx, the twist per unit modal displacement.
"""

import dataclasses

from robustlv.casegen.toml_text import number

INCH_PER_FT = 12.0


@dataclasses.dataclass(frozen=True)
class Node:
    """A node of the modal files: number, Nastran grid ID, description, vehicle-frame location (ft)."""

    number: int
    node_id: int
    description: str
    location_ft: tuple


@dataclasses.dataclass(frozen=True)
class ModalFrame:
    """One mode as the files hold it (Nastran units)."""

    number: int
    frequency_rad_s: float
    damping: float
    generalized_mass_lb_s2_in: float
    translations: tuple   # per node (tx, ty, tz), in/in
    rotations_per_in: tuple   # per node (rx, ry, rz), rad/in


UNIT_GENERALIZED_MASS = 1.0   # lb-s^2/in, Nastran mass normalisation


def planar_pair_frames(modes, stations_ft, damping, first_number=1):
    """Frames of each beam mode in pitch (z) then yaw (y), at the given node stations, mass-normalised."""
    frames = []
    for k in range(len(modes.frequencies_rad_s)):
        shapes = [modes.at(x) for x in stations_ft]
        scale = (float(modes.generalized_mass_slug[k]) / INCH_PER_FT / UNIT_GENERALIZED_MASS) ** -0.5
        w = [scale * float(s[0][k]) for s in shapes]
        slope_in = [scale * float(s[1][k]) / INCH_PER_FT for s in shapes]
        gmass = UNIT_GENERALIZED_MASS
        omega = float(modes.frequencies_rad_s[k])
        pitch = ModalFrame(first_number + 2 * k, omega, damping, gmass, tuple((0.0, 0.0, v) for v in w),
                           tuple((0.0, -s, 0.0) for s in slope_in))
        yaw = ModalFrame(first_number + 2 * k + 1, omega, damping, gmass, tuple((0.0, v, 0.0) for v in w),
                         tuple((0.0, 0.0, s) for s in slope_in))
        frames += [pitch, yaw]
    return tuple(frames)


def torsion_frames(modes, stations_ft, damping, first_number):
    """Frames of each torsion mode (rx only) at the given node stations, the twist taken per ft of modal
    displacement (so, like the bending slopes, rad/in = (rad/ft) / 12 and the generalized mass in lb-s^2/in
    is the generalized inertia in slug ft^2 / 12), mass-normalised as the bending frames."""
    frames = []
    for k in range(len(modes.frequencies_rad_s)):
        scale = (float(modes.generalized_inertia_slug_ft2[k]) / INCH_PER_FT / UNIT_GENERALIZED_MASS) ** -0.5
        twist = [scale * float(modes.at(x)[k]) / INCH_PER_FT for x in stations_ft]
        frames.append(ModalFrame(first_number + k, float(modes.frequencies_rad_s[k]), damping,
                                 UNIT_GENERALIZED_MASS,
                                 tuple((0.0, 0.0, 0.0) for _ in twist), tuple((t, 0.0, 0.0) for t in twist)))
    return tuple(frames)


def mod_text(frames, nodes, header):
    """Text of a ``.mod`` file (module docstring)."""
    lines = [f"# {line}" for line in header.splitlines()]
    lines.append(f"# {len(frames)} modes at {len(nodes)} nodes; columns: node tx ty tz (in/in) rx ry rz (rad/in)")
    for frame in frames:
        lines.append(f"MODE {frame.number} {number(frame.frequency_rad_s)} {number(frame.damping)} "
                     f"{number(frame.generalized_mass_lb_s2_in)}")
        for node, t, r in zip(nodes, frame.translations, frame.rotations_per_in):
            lines.append(f"{node.number} " + " ".join(number(v) for v in (*t, *r)))
    return "\n".join(lines) + "\n"


def nod_text(nodes, header):
    """Text of a ``.nod`` file (module docstring)."""
    lines = [f"# {line}" for line in header.splitlines()]
    lines.append("# node  node_ID  description  x_ft  y_ft  z_ft (vehicle frame)")
    for node in nodes:
        lines.append(f'{node.number} {node.node_id} "{node.description}" '
                     + " ".join(number(v) for v in node.location_ft))
    return "\n".join(lines) + "\n"


def read_mod(text):
    """Frames of a ``.mod`` file's text (the inverse of :func:`mod_text`)."""
    frames, current = [], None
    for line in text.splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split()
        if parts[0] == "MODE":
            current = [int(parts[1]), float(parts[2]), float(parts[3]), float(parts[4]), [], []]
            frames.append(current)
        else:
            values = [float(v) for v in parts[1:]]
            current[4].append(tuple(values[:3]))
            current[5].append(tuple(values[3:]))
    return tuple(ModalFrame(n, w, z, g, tuple(t), tuple(r)) for n, w, z, g, t, r in frames)
