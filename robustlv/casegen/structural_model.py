"""The beam model of the vehicle flying a stage at a fill level, and its bending modes.

Mass: every lumped item of :mod:`robustlv.casegen.mass_properties` is spread
over the elements it covers (its mass per length on the overlap); point items
go to the nearest node with their rotary inertia. The sloshing part of each
tank's liquid (:mod:`robustlv.casegen.slosh`) is left out, because the vehicle
models carry it as separate pendulums; rotary inertia of distributed items is
neglected (Euler-Bernoulli). Stiffness: the stage barrels' EI, and the
interstage EI over the interstage. The gimballing parts of the TVC engines
hang on the actuator stiffness K = 1 / (1/K_piston + 1/K_mount + 1/K_nozzle),
the cluster lumped into one rocking body (pitch and yaw alike).

Torsion: the thin-walled circular barrels have GJ = EI / (1 + nu) (I = pi r^3 t,
J = 2 pi r^3 t, G = E / (2 (1 + nu)), aluminium nu = 0.3); shells, engines and
point items carry their roll inertia, the liquids none (an inviscid liquid does
not follow the tank wall in roll).
"""

import dataclasses

import numpy as np

from robustlv.casegen.beam import GimballedEngine, free_free_modes, free_free_torsion
from robustlv.casegen.mass_properties import vehicle_items
from robustlv.casegen.slosh import stage_slosh_modes

NODE_SPACING_FT = 1.0
POISSON_RATIO = 0.3


def _stiffness_at(description, stage_number, x_ft):
    s1 = description.stage1
    if stage_number == 1 and x_ft < s1.interstage_aft_x_ft:
        return s1.bending_stiffness_lbf_ft2
    if stage_number == 1 and x_ft < s1.forward_x_ft:
        return s1.interstage_stiffness_lbf_ft2
    return description.stage2.bending_stiffness_lbf_ft2


def series_stiffness(actuator):
    """Actuator, mount and nozzle stiffnesses in series (ft lbf/rad)."""
    return 1.0 / (1.0 / actuator.piston_stiffness_ft_lbf_rad + 1.0 / actuator.mount_stiffness_ft_lbf_rad
                  + 1.0 / actuator.nozzle_stiffness_ft_lbf_rad)


def gimballed_cluster(description, stage_number):
    """The TVC engines' gimballing parts as one rocking body on the summed actuator stiffness."""
    stage = description.stage(stage_number)
    e, n = stage.engines, stage.engines.tvc_count
    return GimballedEngine(x_ft=e.gimbal_x_ft, mass_slug=n * e.gimballed_mass_slug, cg_aft_ft=e.gimballed_cg_aft_ft,
                           inertia_gimbal_slug_ft2=n * e.gimballed_inertia_slug_ft2,
                           stiffness_ft_lbf_rad=n * series_stiffness(stage.actuator))


def _beam_items(description, stage_number, fill, fairing_on):
    items = vehicle_items(description, stage_number, fill, fairing_on)
    slosh = {f"stage{stage_number}_{m.name}": m.mass_slug for m in stage_slosh_modes(description, stage_number, fill)}
    cluster = gimballed_cluster(description, stage_number)
    out = []
    # the item that holds the TVC engines: their ring, or the engines on the axis when the ring has no radius
    engines = description.stage(stage_number).engines
    tvc_item = f"stage{stage_number}_{'tvc' if engines.ring_radius_ft > 0 else 'fixed'}_engines"
    for item in items:
        mass = item.mass_slug - slosh.get(item.name, 0.0)
        if item.name == tvc_item:
            mass -= cluster.mass_slug
        out.append(dataclasses.replace(item, mass_slug=mass))
    return [i for i in out if i.mass_slug > 0]


def _nodes(description, stage_number, items):
    aft = description.stage(stage_number).aft_x_ft
    forward = max(i.x_forward_ft for i in items)
    return np.linspace(aft, forward, int(round((forward - aft) / NODE_SPACING_FT)) + 1)


def _per_element(nodes, items, value):
    """Sum over distributed items of value(item) / span on each element's overlap (per unit length)."""
    lengths = np.diff(nodes)
    out = np.zeros(len(lengths))
    for item in items:
        span = item.x_forward_ft - item.x_aft_ft
        if span > 0:
            overlap = np.clip(np.minimum(nodes[1:], item.x_forward_ft) - np.maximum(nodes[:-1], item.x_aft_ft),
                              0, None)
            out += value(item) / span * overlap / lengths
    return out


def vehicle_torsion_modes(description, stage_number, fill, fairing_on=True, n_modes=2):
    """Torsion modes of the vehicle flying ``stage_number`` with ``fill`` of its usable propellant."""
    items = _beam_items(description, stage_number, fill, fairing_on)
    liquids = {f"stage{stage_number}_{t.name}" for t in description.stage(stage_number).tanks}
    solid = [i for i in items if i.name not in liquids]
    nodes = _nodes(description, stage_number, items)
    mid = 0.5 * (nodes[1:] + nodes[:-1])
    gj = np.array([_stiffness_at(description, stage_number, x) for x in mid]) / (1.0 + POISSON_RATIO)
    polar = _per_element(nodes, solid, lambda i: i.ix_slug_ft2)
    points = [(i.x_ft, i.ix_slug_ft2) for i in solid if i.x_forward_ft == i.x_aft_ft]
    return free_free_torsion(nodes, gj, polar, points, n_modes)


def vehicle_modes(description, stage_number, fill, fairing_on=True, n_modes=6):
    """Bending modes (one plane) of the vehicle flying ``stage_number`` with ``fill`` of its usable propellant."""
    items = _beam_items(description, stage_number, fill, fairing_on)
    nodes = _nodes(description, stage_number, items)
    mid = 0.5 * (nodes[1:] + nodes[:-1])
    mu = _per_element(nodes, items, lambda i: i.mass_slug)
    points = [(i.x_ft, i.mass_slug, i.it_slug_ft2) for i in items if i.x_forward_ft == i.x_aft_ft]
    ei = np.array([_stiffness_at(description, stage_number, x) for x in mid])
    return free_free_modes(nodes, ei, mu, points, gimballed_cluster(description, stage_number), n_modes)
