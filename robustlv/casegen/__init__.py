"""Case generator: a vehicle's datasets from one physical description.

``robustlv new CASE_DIR --from DESCRIPTION.toml`` (:mod:`robustlv.casegen.scaffold`) makes a new
case from a description; ``python -m robustlv.casegen CASE_DIR`` (``robustlv casegen``) reads
``CASE_DIR/vehicle_description.toml``
(:mod:`robustlv.casegen.description`) and rewrites every generated file of the
case (:mod:`robustlv.casegen.writer`); every float is written rounded to 6
significant digits (:mod:`robustlv.casegen.toml_text`), so the output is the same on
any machine up to one unit in the 6th digit, and every file starts with a
comment naming the description and the robustlv version that made it. The
uncertainty sets (``uncertainty/``) and control designs (``design/``) are
hand-edited data and are never regenerated.

The chain, one idea per module:

- :mod:`~robustlv.casegen.atmosphere`: 1976 US Standard Atmosphere, English units;
- :mod:`~robustlv.casegen.solid_motor`, :mod:`~robustlv.casegen.propulsion`: a stage's thrust and flow
  versus time, liquid engines or a solid motor's grain and burn-rate law;
- :mod:`~robustlv.casegen.trajectory`: point-mass gravity-turn ascent, stage 1 then stage 2;
- :mod:`~robustlv.casegen.mass_properties`: mass, CG and inertias as the tanks drain;
- :mod:`~robustlv.casegen.slosh`: first slosh mode by the pendulum analogy versus fill;
- :mod:`~robustlv.casegen.aero`: slender-body and crossflow coefficients versus Mach and alpha;
- :mod:`~robustlv.casegen.beam`, :mod:`~robustlv.casegen.structural_model`: free-free beam
  bending modes with the engine-rocking mode;
- :mod:`~robustlv.casegen.modal_files`: Nastran-style ``.mod`` / ``.nod`` files;
- :mod:`~robustlv.casegen.flex_sets`: modal files per slice and the selected flex sets;
- :mod:`~robustlv.casegen.slices`, :mod:`~robustlv.casegen.stage_tables`: slice datasets,
  stage base files and stage tables;
- :mod:`~robustlv.casegen.tuning`: the one-off fit of classic_lv's tuned knobs to its reference figures
  (:func:`~robustlv.casegen.tuning.tune_steering` fits any description's stage-2 steering to its orbit);
- :mod:`~robustlv.casegen.scaffold`: a new case's initial uncertainty sets and LQR designs.

Modal data files (``structure/``), inch-based Nastran units:

``<name>.mod``, one frame per mode, ``#`` lines are comments::

    MODE <number> <frequency rad/s> <damping ratio> <generalized mass lb-s^2/in>
    <node number> <tx> <ty> <tz> <rx> <ry> <rz>        one line per node, in .nod order

translations per unit modal displacement (in/in), rotations in rad/in.

``<name>.nod``, one line per node::

    <node number> <node ID> "<description>" <x ft> <y ft> <z ft>

with the location in the vehicle frame (reference only). To vehicle units:
generalized mass x 12 -> slug, rotations x 12 -> rad/ft, translations as they
are. Modes 1-10 are 5 bending frequencies in pitch/yaw pairs: odd numbers
pitch-plane modes (tz, ry = -dw/dx), even numbers yaw-plane modes (ty, rz = +dw/dx);
modes 11-12 are torsion modes (rx only, twist per ft of modal displacement / 12).
"""
