"""A new case from a vehicle description: the generated datasets plus initial uncertainty sets and designs.

:func:`new_case` copies the description into the case folder as
``vehicle_description.toml``, writes every generated file
(:func:`robustlv.casegen.writer.write_case`) and then the two kinds of
hand-owned data the generator never rewrites, once:

- ``uncertainty/<slice>.toml``: one-at-a-time variations of the slice's mass
  properties, aerodynamic derivatives, Q-bar, thrust, each slosh tank and the
  first selected flex pair (:func:`uncertainty_set`; the sizes are
  :data:`UNCERTAINTY_RULES`, typical of a vehicle before its modal and wind-tunnel
  tests, each with its note);
- ``design/<slice>.toml``: the LQR weights of the feedback structure the slice's
  stage and Q-bar call for (:func:`design_structure`), the gains the LQR gives for them
  (:func:`robustlv.control.lqr.design_control`), the roll PD gains of the lateral LQR's
  roll row, and FCS settings from the slice's own figures (:func:`fcs_settings`).

Both are starting points for the engineers who own them: ``robustlv design``
iterates the weights, ``robustlv uncertainty`` edits the sets.
"""

import dataclasses
import pathlib

import numpy as np

from robustlv.casegen.description import flying_stage, read_description
from robustlv.casegen.toml_text import Inline, document
from robustlv.casegen.writer import DESCRIPTION_FILE, write_case
from robustlv.control.lqr import design_control, write_design
from robustlv.data import load_case
from robustlv.data.toml_io import read_toml, write_atomic
from robustlv.errors import RobustlvError

# Feedback structures by flight regime, with their starting weights [chosen]: the structures of the
# reference document's designs (section 2.1: attitude control at low Q-bar, load relief with alpha and
# its integral at high Q-bar; section 3.1: no alpha feedback in the upper stage, whose aerodynamics are
# negligible), the weights those of the bundled classic_lv's initial designs.
LOAD_RELIEF_QBAR_PSF = 250.0   # above: the gimbal turns the vehicle into the wind


@dataclasses.dataclass(frozen=True)
class Structure:
    """One feedback structure: its name, why, and the pitch states with their Q weights and the R weight."""

    name: str
    reason: str
    pitch_weights: dict
    r_weight: float


STRUCTURES = {
    "attitude": Structure("attitude", "attitude control: theta and its integral dominate, a little alpha feedback",
                          {"theta": 1.0, "q": 1.5, "alpha": 0.07, "theta_int": 0.2}, 1.0),
    "load_relief": Structure("load_relief", "load relief: alpha and its integral weighted so the gimbal turns the "
                             "vehicle into the wind", {"theta": 0.0014, "q": 0.5, "alpha": 0.5, "alpha_int": 0.0182},
                             1.0),
    "vacuum": Structure("vacuum", "upper stage: no alpha feedback (negligible aerodynamics)",
                        {"theta": 0.28, "q": 0.048, "theta_int": 0.00062}, 3.0),
}
PITCH_TO_YAW = {"theta": "psi", "q": "r", "alpha": "beta", "theta_int": "psi_int", "alpha_int": "beta_int"}
ROLL_WEIGHTS = {"phi": 1.0, "p": 0.5}

# Low-pass filter in each loop [chosen]: in stage 1 at this fraction of the lowest selected flex frequency
# (the filter's phase lag at the 1-3 rad/s rigid crossover stays small while the bending peak is attenuated);
# in the upper stage, whose vacuum weights cross over below 1 rad/s, at classic_lv's T490 value, a decade
# below the bending and engine-rocking modes, so that they are gain-stabilised.
LOWPASS_FRACTION_OF_BENDING = 0.5
UPPER_STAGE_LOWPASS_RAD_S = 8.0
LOWPASS_DAMPING = 0.7
ESTIMATOR_BANDWIDTH_RAD_S = 2.5   # [chosen] classic_lv's 2-3 rad/s: below the slosh, above the rigid crossover
# Gust requirement from loads [chosen], as classic_lv's: the design load is the largest Q-bar of the ascent
# times the allowed incidence dispersion at max-Q, so at low Q-bar a gust may cause a larger incidence
MAX_Q_INCIDENCE_RAD = 0.068

# (parameter, field, kind, size, note) of every slice; {tank} and {mode} are filled per slice.
UNCERTAINTY_RULES = (
    ("mass", "mass.mass_slug", "percent", 2.0, "mass-properties tolerance of a vehicle at this stage of design"),
    ("cg_x", "mass.cg_ft[0]", "absolute", 0.5, "CG station tolerance, ft"),
    ("iyy", "mass.iyy_slug_ft2", "percent", 5.0, "pitch inertia tolerance"),
    ("izz", "mass.izz_slug_ft2", "percent", 5.0, "yaw inertia tolerance"),
    ("cm_alpha", "aero.cm_alpha_per_rad", "percent", 15.0, "aerodynamic database (wind-tunnel and CFD scatter)"),
    ("cz_alpha", "aero.cz_alpha_per_rad", "percent", 10.0, "aerodynamic database"),
    ("cy_beta", "aero.cy_beta_per_rad", "percent", 10.0, "side-force slope, as cz_alpha (axisymmetric body)"),
    ("cn_beta", "aero.cn_beta_per_rad", "percent", 15.0, "yaw-moment slope, as cm_alpha"),
    ("qbar", "flight.qbar_psf", "percent", 10.0, "dynamic-pressure dispersion: winds, atmosphere and trajectory"),
)
LIQUID_THRUST = ("thrust", "engines[*].thrust_lbf", "percent", 2.0, "engine thrust dispersion")
SOLID_THRUST = ("thrust", "engines[*].thrust_lbf", "percent", 5.0,
                "solid-motor thrust dispersion: burn-rate scatter with the grain temperature (r = a p^n)")
TANK_RULES = (
    ("{tank}_mass", "slosh[{tank}].mass_slug", "percent", 10.0, "slosh-mass model (pendulum analogy) error"),
    ("{tank}_frequency", "slosh[{tank}].frequency_1g_rad_s", "percent", 5.0, "slosh-frequency model error"),
    ("{tank}_damping", "slosh[{tank}].damping", "percent", 30.0, "baffle damping: test scatter is large"),
    ("{tank}_x", "slosh[{tank}].position_ft[0]", "absolute", 1.0, "slosh-mass station (ft): fill level and domes"),
)
MODE_RULES = (
    ("bending{k}_frequency", "flex_modes[{mode}].frequency_rad_s", "percent", 10.0,
     "bending frequency: beam model versus modal test, typical pre-test scatter"),
    ("bending{k}_damping", "flex_modes[{mode}].damping", "percent", 50.0,
     "structural damping: 0.005 is a typical lower bound, scatter is large"),
)


def _check_target(case_dir):
    case_dir = pathlib.Path(case_dir)
    if case_dir.exists() and (not case_dir.is_dir() or any(case_dir.iterdir())):
        what = "folder that is not empty" if case_dir.is_dir() else "file"
        raise RobustlvError(f"{case_dir}: found an existing {what}; expected a new or empty folder for the case "
                            "(robustlv new never overwrites a case: regenerate an existing one with robustlv casegen)")
    return case_dir


def _slug(name):
    return name.lower()


def uncertainty_set(slice_name, slice_data, modes_data, solid):
    """The initial uncertainty set of one slice as a TOML-ready dict (module docstring)."""
    rows = list(UNCERTAINTY_RULES) + [SOLID_THRUST if solid else LIQUID_THRUST]
    for tank in slice_data.get("slosh", []):
        rows += [(n.format(tank=_slug(tank["name"])), f.format(tank=tank["name"]), kind, size, note)
                 for n, f, kind, size, note in TANK_RULES]
    numbers = [m["number"] for m in (modes_data or {}).get("modes", [])][:2]
    for k, mode in enumerate(numbers, start=1):
        rows += [(n.format(k=k), f.format(mode=mode), kind, size, note + (" (pitch plane)" if k == 1 else
                                                                          " (yaw plane)"))
                 for n, f, kind, size, note in MODE_RULES]
    return {"title": f"{slice_name} parameter variations", "svd_tolerance": 1e-6,
            "parameters": [{"name": n, "field": f, kind: size, "note": note} for n, f, kind, size, note in rows]}


def design_structure(stage_number, qbar_psf):
    """The feedback structure of a slice: upper stage (vacuum), attitude control or load relief by Q-bar."""
    if stage_number > 1:
        return STRUCTURES["vacuum"]
    return STRUCTURES["load_relief" if qbar_psf > LOAD_RELIEF_QBAR_PSF else "attitude"]


def fcs_settings(lowest_flex_rad_s, structure, design_load_psf_rad):
    """Low-pass filter (module constants; without flex modes the FCS default), the alpha estimator and the gust
    load requirement where the structure feeds alpha back."""
    if "alpha" not in structure.pitch_weights:
        return {"lowpass_bandwidth_rad_s": UPPER_STAGE_LOWPASS_RAD_S, "lowpass_damping": LOWPASS_DAMPING}
    fcs = {"lowpass_damping": LOWPASS_DAMPING, "estimator_bandwidth_rad_s": ESTIMATOR_BANDWIDTH_RAD_S,
           "qalpha_max_psf_rad": round(design_load_psf_rad, 1)}
    if lowest_flex_rad_s is not None:
        fcs["lowpass_bandwidth_rad_s"] = round(LOWPASS_FRACTION_OF_BENDING * lowest_flex_rad_s, 2)
    return fcs


def initial_design(slice_name, stage_number, slice_data, modes_data, design_load_psf_rad):
    """The design file of one slice before its gains: structure, weights and FCS (a TOML-ready dict)."""
    structure = design_structure(stage_number, slice_data["flight"]["qbar_psf"])
    pitch = structure.pitch_weights
    lateral = {**ROLL_WEIGHTS, **{PITCH_TO_YAW[s]: w for s, w in pitch.items()}}
    flex = [m["frequency_rad_s"] for m in (modes_data or {}).get("modes", [])]
    return {"title": f"{slice_name} initial LQR design ({structure.name})",
            "pitch": {"states": list(pitch), "inputs": ["pitch"], "q_weights": Inline(pitch),
                      "r_weights": Inline(pitch=structure.r_weight)},
            "lateral": {"states": list(lateral), "inputs": ["roll", "yaw"], "q_weights": Inline(lateral),
                        "r_weights": Inline(roll=structure.r_weight, yaw=structure.r_weight)},
            "fcs": fcs_settings(min(flex) if flex else None, structure, design_load_psf_rad)}, structure


def _header(what, source):
    return (f"{what}\nWritten once by robustlv new from {source}; hand-editable: the generator never rewrites it.")


def new_case(case_dir, description_path):
    """Scaffold a case in ``case_dir`` (new or empty) from the description at ``description_path``.

    Returns the written paths, sorted.
    """
    case_dir = _check_target(case_dir)
    description_path = pathlib.Path(description_path)
    if not description_path.is_file():
        raise RobustlvError(f"{description_path}: found no such file; expected a vehicle description (TOML)")
    description = read_description(description_path)
    case_dir.mkdir(parents=True, exist_ok=True)
    write_atomic(case_dir / DESCRIPTION_FILE, description_path.read_text())
    written = [case_dir / DESCRIPTION_FILE] + write_case(case_dir)
    structures = {}
    design_load = max(read_toml(case_dir / "stage1" / "trajectory.toml")["qbar_psf"]) * MAX_Q_INCIDENCE_RAD
    for spec in description.slices:
        slice_data = read_toml(case_dir / "slices" / f"{spec.name}.toml")
        modes_file = case_dir / "modes" / f"{spec.name}.toml"
        modes_data = read_toml(modes_file) if modes_file.is_file() else None
        stage_number = flying_stage(description, spec.time_s)
        solid = description.stage(stage_number).motor is not None
        path = case_dir / "uncertainty" / f"{spec.name}.toml"
        path.parent.mkdir(exist_ok=True)
        write_atomic(path, document(uncertainty_set(spec.name, slice_data, modes_data, solid), _header(
            f"Parameter uncertainties of slice {spec.name}. Dotted field paths as in robustlv.data.paths.",
            DESCRIPTION_FILE)))
        design, structures[spec.name] = initial_design(spec.name, stage_number, slice_data, modes_data, design_load)
        path = case_dir / "design" / f"{spec.name}.toml"
        path.parent.mkdir(exist_ok=True)
        write_atomic(path, document(design, _header(
            f"Initial LQR design of slice {spec.name}: {structures[spec.name].reason} (robustlv.casegen.scaffold); "
            "gains from robustlv's LQR.", DESCRIPTION_FILE)))
        written += [case_dir / "uncertainty" / f"{spec.name}.toml", path]
    _write_gains(case_dir)
    return sorted(written)


def _write_gains(case_dir):
    """LQR gains of every slice's weights into its design file, and the roll PD from the lateral LQR's roll row."""
    case = load_case(case_dir)
    for dataset in case.slices.values():
        design = design_control(dataset)
        roll_row = design.lateral.gains[design.lateral.inputs.index("roll")]
        states = list(design.lateral.states)
        roll_pd = tuple(float(np.round(roll_row[states.index(s)], 4)) for s in ("phi", "p"))
        design = dataclasses.replace(design, fcs=dataclasses.replace(design.fcs, roll_pd=roll_pd))
        write_design(case_dir / "design" / f"{dataset.name}.toml", design)
