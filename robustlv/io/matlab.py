"""MATLAB ``.mat`` (and JSON) files of state-space models, LFTs and mu results, written and read with scipy.io.

A state space is stored as top-level variables::

    A (n x n), B (n x m), C (p x n), D (p x m)          real matrices
    StateName (n x 1), InputName (m x 1), OutputName (p x 1)   cell arrays of strings

so that in MATLAB ``sys = ss(A, B, C, D, 'StateName', StateName,
'InputName', InputName, 'OutputName', OutputName)`` rebuilds it. Other
variables are nested records: a dict becomes a struct, a list of dicts a
1 x k struct array, a list of strings a k x 1 cell array, ``None`` the empty
matrix ``[]``. Files are MATLAB 5 (``-v7``-readable, the format ``save`` writes
by default); MATLAB 7.3 (HDF5) files are not read. The JSON form holds the same
variables, matrices as lists of rows.
"""

import json
import math
import pathlib

import control
import numpy as np
import scipy.io

from robustlv.errors import DatasetError
from robustlv.io.files import read_bytes

FORMATS = ("mat", "json")
MATRICES = ("A", "B", "C", "D")
NAMES = {"StateName": "states", "InputName": "inputs", "OutputName": "outputs"}
WHAT = ".mat file with A, B, C, D and StateName, InputName, OutputName cell arrays of strings"


def state_space_variables(system):
    """The seven variables of ``system`` (a named python-control ``StateSpace``) in the layout above."""
    return {"A": np.asarray(system.A, float), "B": np.asarray(system.B, float), "C": np.asarray(system.C, float),
            "D": np.asarray(system.D, float), "StateName": list(system.state_labels),
            "InputName": list(system.input_labels), "OutputName": list(system.output_labels)}


def _to_mat(value):
    if isinstance(value, dict):
        return {key: _to_mat(item) for key, item in value.items()}
    if value is None:
        return np.zeros((0, 0))
    if isinstance(value, (list, tuple)) and value and all(isinstance(v, dict) for v in value):
        keys = list(value[0])
        array = np.empty((1, len(value)), dtype=[(key, object) for key in keys])
        for k, record in enumerate(value):
            array[0, k] = tuple(_to_mat(record[key]) for key in keys)
        return array
    if isinstance(value, (list, tuple)) and all(isinstance(v, str) for v in value):
        cell = np.empty((len(value), 1), dtype=object)
        for k, text in enumerate(value):
            cell[k, 0] = text
        return cell
    return value


def _to_json(value):
    if isinstance(value, dict):
        return {key: _to_json(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_to_json(item) for item in value]
    if isinstance(value, np.ndarray):
        return _to_json(value.tolist())
    if isinstance(value, (float, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else str(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def save_variables(path, variables, file_format):
    """Write ``variables`` (a dict of top-level variables) as a MATLAB 5 ``.mat`` or a JSON file; returns the path."""
    path = pathlib.Path(path)
    if file_format == "mat":
        scipy.io.savemat(path, {key: _to_mat(value) for key, value in variables.items()}, format="5",
                         long_field_names=True, do_compression=True)
    else:
        path.write_text(json.dumps(_to_json(variables), indent=1) + "\n")
    return path


def _load(path):
    suffix = pathlib.Path(path).suffix.lower()
    data = read_bytes(path, WHAT)
    if suffix == ".json":
        try:
            variables = json.loads(data.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise DatasetError(path, "", f"text that is not JSON ({exc})", "a JSON object of the variables "
                               "robustlv export writes") from None
        if not isinstance(variables, dict):
            raise DatasetError(path, "", f"a JSON {type(variables).__name__}", "a JSON object of variables")
        return variables
    if suffix != ".mat":
        raise DatasetError(path, "", f'the suffix "{suffix}"', "a .mat or .json file")
    if data[:128].find(b"MATLAB 7.3") >= 0:
        raise DatasetError(path, "", "a MATLAB 7.3 (HDF5) file", "a MATLAB 5 file: save(file, ..., '-v7')")
    try:
        return scipy.io.loadmat(path)
    except Exception as exc:  # scipy raises ValueError, TypeError, OSError ... on a file that is not .mat
        raise DatasetError(path, "", f"a file scipy.io cannot read as .mat ({exc.__class__.__name__}: {exc})",
                           f"a MATLAB 5 {WHAT}") from None


def _matrix(path, variables, key):
    value = np.asarray(variables[key])
    if value.dtype.kind not in "biuf" or value.ndim > 2:
        raise DatasetError(path, key, f"a {value.ndim}-dimensional array of {value.dtype}", "a real matrix")
    matrix = np.atleast_2d(value.astype(float))
    if not np.all(np.isfinite(matrix)):
        raise DatasetError(path, key, "a NaN or infinite entry", "finite numbers")
    return matrix


def _text(item):
    while isinstance(item, np.ndarray) and item.dtype == object and item.size == 1:
        item = item.flat[0]
    if isinstance(item, np.ndarray) and item.dtype.kind == "U":
        return "".join(item.ravel().tolist()) if item.size else ""
    return item if isinstance(item, str) else None


def _names(path, variables, key, count):
    value = variables[key]
    if isinstance(value, np.ndarray) and value.dtype.kind == "U":
        names = [str(v).rstrip() for v in value.ravel()] if value.ndim else [str(value)]  # a char matrix
    elif isinstance(value, (list, np.ndarray)):
        names = [_text(item) for item in (value.ravel() if isinstance(value, np.ndarray) else value)]
    else:
        names = [None]
    if count == 0 and len(names) == 1 and names[0] == "":
        names = []
    if any(not isinstance(n, str) or not n for n in names):
        raise DatasetError(path, key, "an entry that is not a non-empty string", "a cell array of strings")
    if len(names) != count:
        raise DatasetError(path, key, f"{len(names)} names", f"{count}, one per {NAMES[key][:-1]}")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise DatasetError(path, key, f"the name {repeated[0]} more than once", "distinct names")
    return names


def load_state_space(path):
    """Read a state space from a ``.mat`` (or ``.json``) file in the layout of the module docstring.

    The file may be one ``robustlv export`` wrote or a MATLAB user's own, saved
    with ``[A, B, C, D] = ssdata(sys); StateName = sys.StateName; ...
    save(file, 'A', 'B', 'C', 'D', 'StateName', 'InputName', 'OutputName')``.
    A system without states may give ``B`` and ``C`` as ``[]``.

    Returns
    -------
    control.StateSpace
        Continuous-time, with the file's state, input and output names; its
        name is the file's stem.

    Raises
    ------
    DatasetError
        Naming the file and the variable: a missing variable, a matrix that is
        not real and finite, inconsistent dimensions, names that are not a cell
        array of distinct strings of the right length, or a file that is not
        MATLAB 5 (``.mat``) or JSON.
    """
    variables = _load(path)
    missing = [key for key in (*MATRICES, *NAMES) if key not in variables]
    if missing:
        found = sorted(k for k in variables if not k.startswith("__"))
        raise DatasetError(path, missing[0], f"no variable {missing[0]} (variables: {', '.join(found) or 'none'})",
                           f"a {WHAT}")
    a, b, c, d = (_matrix(path, variables, key) for key in MATRICES)
    n = a.shape[0] if a.size else 0
    p, m = d.shape
    b = np.zeros((0, m)) if n == 0 and b.size == 0 else b
    c = np.zeros((p, 0)) if n == 0 and c.size == 0 else c
    for key, matrix, shape in (("A", a if n else np.zeros((0, 0)), (n, n)), ("B", b, (n, m)), ("C", c, (p, n))):
        if matrix.shape != shape:
            raise DatasetError(path, key, f"a {matrix.shape[0]} x {matrix.shape[1]} matrix",
                               f"{shape[0]} x {shape[1]} (A is n x n, B n x m, C p x n, D p x m; D is {p} x {m})")
    names = {label: _names(path, variables, key, count)
             for (key, label), count in zip(NAMES.items(), (n, m, p))}
    return control.ss(a if n else np.zeros((0, 0)), b, c, d, name=pathlib.Path(path).stem, **names)
