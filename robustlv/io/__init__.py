"""Foreign formats: Nastran SOL 103 modal results in, MATLAB ``.mat`` state space and LFTs out and in.

Nastran (:mod:`.nastran_f06`, :mod:`.nastran_punch`, :mod:`.nastran_op2`) is
read by robustlv's own readers of the published layouts, into the
:class:`robustlv.modes.ModalData` that mode selection uses
(:func:`read_nastran_modes`). MATLAB files (:mod:`.matlab`) hold top-level
``A, B, C, D`` and ``StateName, InputName, OutputName`` cell arrays, so that
``ss(A, B, C, D, 'StateName', StateName, ...)`` rebuilds the system;
:func:`load_state_space` reads them back into a named ``control.StateSpace``.
What ``robustlv export`` puts in them is :mod:`robustlv.io.exports` (not
imported here: it builds models and runs analyses).
"""

from robustlv.io.eigenvectors import RIGID_BODY_HZ, NastranEigenvector, NastranModes, modal_data_on_nodes
from robustlv.io.matlab import load_state_space, save_variables, state_space_variables
from robustlv.io.nastran_f06 import read_f06
from robustlv.io.nastran_modes import DEFAULT_DAMPING, is_nastran_output, read_nastran_modes
from robustlv.io.nastran_op2 import read_op2
from robustlv.io.nastran_punch import read_punch

__all__ = [
    "DEFAULT_DAMPING", "NastranEigenvector", "NastranModes", "RIGID_BODY_HZ", "is_nastran_output",
    "load_state_space", "modal_data_on_nodes", "read_f06", "read_nastran_modes", "read_op2", "read_punch",
    "save_variables", "state_space_variables",
]
