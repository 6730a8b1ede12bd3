"""Real eigenvectors of a Nastran SOL 103 run, as read from any of its outputs, and their modal data on a node map.

Every reader of :mod:`robustlv.io` (``.f06``, punch, OP2) returns the same
record: per mode its Nastran mode number, eigenvalue ``lambda = omega^2``
(rad^2/s^2), generalized mass and the six components ``T1 T2 T3 R1 R2 R3`` at
every grid point printed. :func:`modal_data_on_nodes` then takes the grid
points named by a ``.nod`` node map (:func:`robustlv.modes.read_node_map`; the
node ID of each line is the Nastran grid ID) and returns the
:class:`robustlv.modes.ModalData` that mode selection reads.

Units (reference document section 3.3): the model is in inches, pounds force
and seconds, so masses are in lbf-s^2/in (with ``PARAM,WTMASS`` already
applied when the model's masses were entered in lbm), translations in in/in
and rotations in rad/in per unit modal coordinate. The data keep those units
(``units == "nastran-in"``) until :func:`robustlv.modes.scale_modes` takes them
to slug and rad/ft.

Normalisation: each eigenvector ``phi`` with generalized mass
``m = phi^T M phi`` is divided by ``sqrt(m)``, so every mode has generalized
mass 1 lbf-s^2/in whatever the run's ``NORM`` (MASS, MAX or POINT).

Rigid-body modes (frequency below :data:`RIGID_BODY_HZ`, often a tiny negative
eigenvalue) are not flex modes: they are left out and counted in
:attr:`NastranModes.rigid_body_modes`.
"""

import dataclasses
import math

from robustlv.errors import DatasetError
from robustlv.modes.modal_data import FeMode, ModalData
from robustlv.modes.scaling import NASTRAN_INCH

RIGID_BODY_HZ = 0.01
"""Modes below this frequency (Hz) are rigid-body modes: a free-free run's six are numerically zero."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class NastranEigenvector:
    """One real mode as Nastran printed it.

    Attributes
    ----------
    mode : int
        Nastran mode number.
    eigenvalue : float
        ``omega^2``, rad^2/s^2.
    generalized_mass : float
        ``phi^T M phi`` of the printed ``phi``, lbf-s^2/in.
    grids : dict of int to tuple of 6 float
        Grid ID to ``(T1, T2, T3, R1, R2, R3)``: in/in and rad/in per unit modal coordinate.
    """

    mode: int
    eigenvalue: float
    generalized_mass: float
    grids: dict


@dataclasses.dataclass(frozen=True, kw_only=True)
class NastranModes:
    """The modal data read from a Nastran output and what was left out.

    Attributes
    ----------
    modal : ModalData
        Elastic modes at the nodes of the map, ``units == "nastran-in"``, unit generalized masses.
    rigid_body_modes : tuple of int
        Mode numbers left out as rigid-body modes.
    damping : float
        The damping ratio given to every mode (SOL 103 computes none).
    """

    modal: ModalData
    rigid_body_modes: tuple
    damping: float


def modal_data_on_nodes(path, title, vectors, nodes, damping):
    """Elastic modes of ``vectors`` at the grid points of ``nodes``, mass-normalised.

    With ``phi`` a printed eigenvector and ``m`` its generalized mass, the mode
    kept is ``phi / sqrt(m)`` (generalized mass 1) at frequency
    ``omega = sqrt(lambda)`` rad/s.

    Parameters
    ----------
    path : str or os.PathLike
        The Nastran output, named in errors.
    title : str
    vectors : sequence of NastranEigenvector
    nodes : tuple of robustlv.modes.Node
        The node map; ``node_id`` is the grid ID.
    damping : float
        Damping ratio of every mode, in [0, 1).

    Returns
    -------
    NastranModes

    Raises
    ------
    DatasetError
        Naming the file, the mode and the grid point, when a node of the map is
        not among a mode's grid points; on a non-positive generalized mass, a
        damping outside [0, 1) or no elastic mode.
    """
    if not 0 <= damping < 1:
        raise DatasetError(path, "damping", f"{damping:g}", "a damping ratio in [0, 1) for every mode")
    modes, rigid = [], []
    for vector in vectors:
        hz = math.sqrt(max(vector.eigenvalue, 0.0)) / (2 * math.pi)
        if hz < RIGID_BODY_HZ:
            rigid.append(vector.mode)
            continue
        if not vector.generalized_mass > 0:
            raise DatasetError(path, f"mode {vector.mode}", f"generalized mass {vector.generalized_mass:g}",
                               "a positive generalized mass")
        missing = [n for n in nodes if n.node_id not in vector.grids]
        if missing:
            node = missing[0]
            raise DatasetError(path, f"mode {vector.mode}", f"no eigenvector at grid point {node.node_id} "
                               f"(node {node.number}, {node.description or 'no description'}, of the node map)",
                               f"every grid point of the node map among the {len(vector.grids)} grid points "
                               "printed for the mode (request DISPLACEMENT or VECTOR output for them)")
        scale = 1.0 / math.sqrt(vector.generalized_mass)
        values = [tuple(scale * v for v in vector.grids[n.node_id]) for n in nodes]
        modes.append(FeMode(number=vector.mode, frequency_rad_s=math.sqrt(vector.eigenvalue), damping=damping,
                            generalized_mass=1.0, shapes=tuple(v[:3] for v in values),
                            slopes=tuple(v[3:] for v in values)))
    if not modes:
        raise DatasetError(path, "", f"no elastic mode ({len(rigid)} rigid-body modes below {RIGID_BODY_HZ} Hz)",
                           "SOL 103 eigenvectors of at least one flex mode")
    modal = ModalData(title=title, source=str(path), units=NASTRAN_INCH, nodes=tuple(nodes), modes=tuple(modes))
    return NastranModes(modal=modal, rigid_body_modes=tuple(rigid), damping=float(damping))
