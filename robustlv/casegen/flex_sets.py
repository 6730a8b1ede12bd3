"""Structural modes of every slice: Nastran-style modal files and the selected flex sets.

For each slice the beam model (:mod:`robustlv.casegen.structural_model`) is
solved at the slice's fill level and written as ``structure/<stage>_<slice>_fill<pct>.mod``
and ``.nod`` (12 modes at one node per named point: gimbal plane, RCS ring if the stage has
one, each tank's slosh mass, IMU, accelerometer, gust point, forward end; 5 bending frequencies,
each in pitch and in yaw, numbers 1-10, then 2 torsion modes, numbers 11-12);
reference sets at full tanks (both stages) and half-full (stage 1) are written
too. The selected set ``modes/<slice>.toml`` keeps, in vehicle units, the
``SELECTED_PAIRS`` strongest pitch/yaw bending pairs below ``MAX_SELECTED_RAD_S`` by the strength

    s_k = |phi_k(gimbal)| |sigma_k(IMU)| / (m_k w_k^2),

the static deflection a unit gimbal side force makes at the gimbal times the
rate-gyro slope it makes at the IMU (reference document section 3.3: TVC
excitation, IMU sensing), strongest first. Modes above ``MAX_SELECTED_RAD_S``
(80 Hz, far beyond the actuator and filter bandwidths) stay in the modal files
but are never selected: they would only stiffen the models. Torsion modes are
not selected either: a gimbal side force does not excite them.
"""

from robustlv.casegen.aero import nose_centre_of_pressure_ft
from robustlv.casegen.modal_files import INCH_PER_FT, Node, mod_text, nod_text, planar_pair_frames, torsion_frames
from robustlv.casegen.slices import body_geometry, engine_positions, rcs_jets, slice_state
from robustlv.casegen.slosh import stage_slosh_modes
from robustlv.casegen.structural_model import vehicle_modes, vehicle_torsion_modes
from robustlv.casegen.toml_text import Inline, document

MODAL_DAMPING = 0.005  # reference figures: zeta = 0.005 for all modes
BENDING_FREQUENCIES = 5
TORSION_MODES = 2
SELECTED_PAIRS = 3
MAX_SELECTED_RAD_S = 500.0


def stage_nodes(description, stage_number, fill, fairing_on=True):
    """The nodes of a stage's modal files at a fill level (module docstring)."""
    stage = description.stage(stage_number)
    slosh = stage_slosh_modes(description, stage_number, fill)
    forward_x = description.fairing.x_forward_ft if fairing_on else description.payload.x_forward_ft
    gust_x = min(-nose_centre_of_pressure_ft(body_geometry(description, stage_number)), forward_x)
    named = [("engine gimbal plane", stage.engines.gimbal_x_ft)]
    if stage.rcs is not None:
        named.append(("RCS thruster ring", stage.rcs.x_ft))
    named += [(f"{s.name} slosh mass", s.position_x_ft) for s in slosh]
    named += [("IMU", description.sensors.imu_x_ft), ("accelerometer", description.sensors.accelerometer_x_ft),
              ("gust (nose centre of pressure)", gust_x)]
    named.append(("interstage, top of stage 1", stage.forward_x_ft) if stage_number == 1
                 else ("forward end", forward_x))
    return tuple(Node(number=k + 1, node_id=1000 * stage_number + 10 * (k + 1), description=text,
                      location_ft=(x, 0.0, 0.0)) for k, (text, x) in enumerate(named))


def _point_nodes(description, stage_number):
    """Which node each dataset location name reads its shape from."""
    stage = description.stage(stage_number)
    names = {name: 0 for name, _, _ in engine_positions(description, stage_number)}
    offset = 1
    if stage.rcs is not None:
        names.update({jet["name"]: 1 for jet in rcs_jets(description, stage_number)})
        offset = 2
    for k, tank in enumerate(stage.tanks):
        names[tank.name] = offset + k
    after_tanks = offset + len(stage.tanks)
    names.update(imu=after_tanks, accelerometer=after_tanks + 1, gust=after_tanks + 2)
    return names


def modal_frames(description, stage_number, fill, fairing_on):
    """Nodes and the 12 modal frames of the vehicle at a fill level."""
    nodes = stage_nodes(description, stage_number, fill, fairing_on)
    stations = [n.location_ft[0] for n in nodes]
    bending = planar_pair_frames(vehicle_modes(description, stage_number, fill, fairing_on, BENDING_FREQUENCIES),
                                 stations, MODAL_DAMPING)
    torsion = torsion_frames(vehicle_torsion_modes(description, stage_number, fill, fairing_on, TORSION_MODES),
                             stations, MODAL_DAMPING, len(bending) + 1)
    return nodes, bending + torsion


def mode_strength(frame, gimbal, imu):
    """Strength s = |phi(gimbal)| |sigma(IMU)| / (m w^2) in Nastran units (module docstring)."""
    axis = 2 if frame.translations[gimbal][2] != 0.0 else 1
    return (abs(frame.translations[gimbal][axis]) * abs(frame.rotations_per_in[imu][3 - axis])
            / (frame.generalized_mass_lb_s2_in * frame.frequency_rad_s ** 2))


def selected_set(description, stage_number, frames, slice_name, modal_file):
    """The FlexModeSet of the strongest pairs, in vehicle units, as a TOML-ready dict."""
    where = _point_nodes(description, stage_number)
    imu = where["imu"]
    candidates = [k for k in range(0, 2 * BENDING_FREQUENCIES, 2)
                  if frames[k].frequency_rad_s <= MAX_SELECTED_RAD_S]
    pairs = sorted(candidates, key=lambda k: -mode_strength(frames[k], 0, imu))[:SELECTED_PAIRS]
    modes = []
    for k in pairs:
        for frame in frames[k:k + 2]:
            points = {name: Inline(shape=list(frame.translations[node]),
                                   slope=[v * INCH_PER_FT for v in frame.rotations_per_in[node]])
                      for name, node in where.items()}
            modes.append({"number": frame.number, "frequency_rad_s": frame.frequency_rad_s,
                          "damping": frame.damping,
                          "generalized_mass_slug": frame.generalized_mass_lb_s2_in * INCH_PER_FT,
                          "points": points})
    numbers = ", ".join(str(m["number"]) for m in modes)
    return {"title": f"{slice_name}: {len(modes)} of {len(frames)} modes of {modal_file}",
            "notes": (f"strongest pitch/yaw pairs below {MAX_SELECTED_RAD_S:g} rad/s by |shape at gimbal| x "
                      f"|slope at IMU| / (m w^2), strongest first (modes {numbers}); vehicle units: generalized "
                      "mass x 12 -> slug, slopes x 12 -> rad/ft"),
            "modes": modes}


def flex_outputs(description, points, header, source):
    """({slice name: (modes_file, n_modes)}, {relative path: text}) of the case's flex data."""
    files, used = {}, {}

    def write(stem, stage_number, fill, fairing_on, what):
        nodes, frames = modal_frames(description, stage_number, fill, fairing_on)
        files[f"structure/{stem}.mod"] = mod_text(frames, nodes, header(what, source))
        files[f"structure/{stem}.nod"] = nod_text(nodes, header(what, source))
        return frames

    for number, fill in ((1, 1.0), (1, 0.5), (2, 1.0)):
        pct = round(100 * fill)
        write(f"stage{number}_fill{pct:03d}", number, fill, True,
              f"Stage-{number} bending and torsion modes at {pct} % fill (robustlv.casegen.structural_model).")
    for spec in description.slices:
        point, _, _, fill = slice_state(description, points, spec)
        stem = f"stage{point.stage}_{spec.name}_fill{round(100 * fill):03d}"
        frames = write(stem, point.stage, fill, point.fairing_on,
                       f"Bending and torsion modes of slice {spec.name} at {100 * fill:.1f} % fill of stage "
                       f"{point.stage}.")
        selected = selected_set(description, point.stage, frames, spec.name, f"{stem}.mod")
        files[f"modes/{spec.name}.toml"] = document(selected, header(f"Selected flex modes of slice {spec.name}.",
                                                                      source))
        used[spec.name] = (f"../modes/{spec.name}.toml", len(selected["modes"]))
    return used, files
