"""SOL 103 modal data from whichever Nastran output a user has: ``.f06``, punch or OP2, chosen by suffix."""

import pathlib

from robustlv.errors import DatasetError
from robustlv.io.eigenvectors import modal_data_on_nodes
from robustlv.io.nastran_f06 import read_f06
from robustlv.io.nastran_op2 import read_op2
from robustlv.io.nastran_punch import read_punch
from robustlv.modes.nastran_files import read_node_map

READERS = {".f06": read_f06, ".pch": read_punch, ".op2": read_op2}
"""File suffix (lower case) -> reader of that Nastran output."""

DEFAULT_DAMPING = 0.005
"""Damping ratio given to every mode: SOL 103 computes none; 0.005 is the reference document's (section 3.3)."""


def is_nastran_output(path):
    """Whether ``path`` names a Nastran output robustlv reads (by its suffix: .f06, .pch, .op2)."""
    return pathlib.Path(path).suffix.lower() in READERS


def read_nastran_modes(path, nod_path, *, damping=DEFAULT_DAMPING):
    """The elastic modes of a SOL 103 output at the grid points of a ``.nod`` node map.

    Parameters
    ----------
    path : str or os.PathLike
        ``.f06``, ``.pch`` or ``.op2`` file.
    nod_path : str or os.PathLike
        Node map (:func:`robustlv.modes.read_node_map`) whose node IDs are Nastran grid IDs.
    damping : float
        Damping ratio of every mode.

    Returns
    -------
    NastranModes
        ``modal`` in Nastran inch units with unit generalized masses
        (:func:`robustlv.io.eigenvectors.modal_data_on_nodes`); scale it with
        :func:`robustlv.modes.scale_modes`.

    Raises
    ------
    DatasetError
        On an unknown suffix, a corrupt or truncated file, or a node-map grid
        point that the file does not hold (naming the file and the grid point).
    """
    suffix = pathlib.Path(path).suffix.lower()
    if suffix not in READERS:
        raise DatasetError(path, "", f'the suffix "{suffix}"', f"one of {', '.join(READERS)} (a Nastran output)")
    _, nodes = read_node_map(nod_path)
    title, vectors = READERS[suffix](path)
    return modal_data_on_nodes(path, title or pathlib.Path(path).stem, vectors, nodes, damping)
