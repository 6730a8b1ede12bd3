"""Reading Nastran-style modal files: ``.mod`` (mode frames) and ``.nod`` (node map).

``.nod``, the node map: title lines, then one line per node::

    <node number> <node ID> <description ...> <x> <y> <z>

node numbers 1, 2, ... in order, the node ID being the node's number in the
finite-element model, the description optionally in double quotes, and x, y, z
its location (for reference only). This is what
:mod:`robustlv.casegen.modal_files` writes.

``.mod``, the modal data: title lines, then one frame per mode::

    MODE <number> ... <frequency rad/s> ... <damping> ... <generalized mass>
    <node> <x> <y> <z> <rx> <ry> <rz>        one line per node of the map

The frame line starts with the word ``MODE`` and the mode number (``MODE 3``,
``MODE # 3``, ``MODE NO. 3``); its numbers are, in order, the
mode number, the frequency, the damping ratio and the generalized mass, with
any words between them (``FREQUENCY (RAD/SEC) =``) ignored; the last three may
instead stand alone on the next line. A node line holds the three translations
and three rotations of the mode at that node, optionally after the node number.
Blank lines and lines starting with ``#`` are skipped everywhere. Numbers may
use Fortran ``D`` exponents.

The outputs of a Nastran SOL 103 run itself (``.f06``, punch, OP2) are read by
:func:`robustlv.io.read_nastran_modes` on the same node map, its node IDs then
being grid IDs; ``robustlv modes`` chooses the reader by the file's suffix.
"""

import pathlib
import re

from robustlv.errors import DatasetError
from robustlv.modes.modal_data import FeMode, ModalData, Node

_FRAME = re.compile(r"^\s*MODE\s*(#|NO\.?|NUMBER)?\s*[:=]?\s*\d+(\s|$)", re.IGNORECASE)
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")


def _numbers(tokens):
    return [float(t.replace("D", "E").replace("d", "e")) for t in tokens if _NUMBER.match(t)]


def _tokens(line):
    return re.split(r"[\s=,:;]+", line.strip().replace("#", " "))


def _text(path, what):
    path = pathlib.Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="strict")
    except FileNotFoundError:
        raise DatasetError(path, "", "no such file", f"an existing {what}") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise DatasetError(path, "", f"a file that cannot be read ({exc.__class__.__name__})",
                           f"a readable text {what}") from None
    return text


def _lines(path, what):
    return [(i, line) for i, line in enumerate(_text(path, what).splitlines(), start=1)
            if line.strip() and not line.lstrip().startswith("#")]


def _first_comment(path):
    for line in _text(path, "text file").splitlines():
        if line.lstrip().startswith("#") and line.strip("# \t"):
            return line.strip("# \t")
    return ""


def _is_int(token):
    return re.fullmatch(r"[+-]?\d+", token) is not None


def read_node_map(path):
    """Read a ``.nod`` node map (format in the module docstring).

    Returns
    -------
    title : str
        The title lines, joined.
    nodes : tuple of :class:`Node`
        The nodes in file order.

    Raises
    ------
    DatasetError
        On a node line without two integers and three coordinates, node
        numbers out of sequence, a repeated node ID or a map without nodes.
    """
    title, nodes = [], []
    for number, line in _lines(path, ".nod node map"):
        tokens = line.split()
        if not nodes and not (len(tokens) >= 2 and _is_int(tokens[0]) and _is_int(tokens[1])):
            title.append(line.strip())
            continue
        where = f"line {number}"
        if len(tokens) < 5 or not (_is_int(tokens[0]) and _is_int(tokens[1])) or len(_numbers(tokens[-3:])) != 3:
            raise DatasetError(path, where, f'"{line.strip()}"',
                               "a node line: node number, node ID, description, x, y, z")
        node_number, node_id = int(tokens[0]), int(tokens[1])
        if node_number != len(nodes) + 1:
            raise DatasetError(path, where, f"node number {node_number}", f"node number {len(nodes) + 1} "
                               "(nodes numbered 1, 2, ... in order)")
        if node_id in [n.node_id for n in nodes]:
            raise DatasetError(path, where, f"node ID {node_id} a second time", "a distinct ID for every node")
        nodes.append(Node(number=node_number, node_id=node_id, description=" ".join(tokens[2:-3]).strip('"'),
                          location=tuple(_numbers(tokens[-3:]))))
    if not nodes:
        raise DatasetError(path, "", "no node lines", "at least one line: node number, node ID, description, x, y, z")
    return " ".join(title), tuple(nodes)


def _frame_header(path, lines, start):
    """Mode number, frequency, damping, generalized mass of the frame at ``lines[start]``; next index."""
    number, line = lines[start]
    values = _numbers(_tokens(line)[1:])
    nxt = start + 1
    if len(values) == 1 and nxt < len(lines):
        extra = _numbers(_tokens(lines[nxt][1]))
        if len(extra) == 3 and len(_tokens(lines[nxt][1])) == 3:
            values, nxt = values + extra, nxt + 1
    if len(values) != 4 or values[0] != int(values[0]) or values[0] < 1:
        raise DatasetError(path, f"line {number}", f'the frame line "{line.strip()}"',
                           "MODE, then the mode number, frequency (rad/s), damping and generalized mass")
    mode, frequency, damping, mass = values
    where = f"mode {int(mode)} (line {number})"
    if frequency <= 0:
        raise DatasetError(path, where, f"frequency {frequency:g} rad/s", "a positive frequency (rad/s)")
    if not 0 <= damping < 1:
        raise DatasetError(path, where, f"damping {damping:g}", "a damping ratio in [0, 1)")
    if mass <= 0:
        raise DatasetError(path, where, f"generalized mass {mass:g}", "a positive generalized mass")
    return (int(mode), frequency, damping, mass), nxt


def read_modes(path, n_nodes):
    """Read the frames of a ``.mod`` file with ``n_nodes`` node lines each (format in the module docstring).

    Returns
    -------
    title : str
        The title lines, joined (without any: the first comment line).
    modes : tuple of :class:`FeMode`
        The modes in file order, in the file's units.

    Raises
    ------
    DatasetError
        Naming the line, mode and node, on a malformed frame line, a node line
        without six numbers, a frame with more or fewer than ``n_nodes`` node
        lines, a repeated mode number or a file without frames.
    """
    lines = _lines(path, ".mod modal data file")
    starts = [k for k, (_, line) in enumerate(lines) if _FRAME.match(line)]
    if not starts:
        raise DatasetError(path, "", "no frame starting with MODE", "one frame per mode: a line "
                           "'MODE <number> <frequency> <damping> <generalized mass>', then one line per node")
    title = " ".join(line.strip() for _, line in lines[: starts[0]]) or _first_comment(path)
    modes, numbered = [], None
    for k, start in enumerate(starts):
        (number, frequency, damping, mass), first = _frame_header(path, lines, start)
        end = starts[k + 1] if k + 1 < len(starts) else len(lines)
        body = lines[first:end]
        if number in [m.number for m in modes]:
            raise DatasetError(path, f"mode {number} (line {lines[start][0]})", "this mode number a second time",
                               "distinct mode numbers")
        if len(body) != n_nodes:
            raise DatasetError(path, f"mode {number} (line {lines[start][0]})", f"{len(body)} node lines",
                               f"{n_nodes} node lines, one per node of the node map")
        shapes, slopes = [], []
        for node, (line_number, line) in enumerate(body, start=1):
            tokens = _tokens(line)
            values = _numbers(tokens)
            if numbered is None and len(tokens) in (6, 7):
                numbered = len(tokens) == 7
            width = 7 if numbered else 6
            if not (len(tokens) == len(values) == width and (not numbered or values[0] == node)):
                layout = f"the node number {node}, then six" if numbered else "six"
                raise DatasetError(path, f"mode {number}, node {node} (line {line_number})", f'"{line.strip()}"',
                                   f"{layout} numbers: translations x, y, z and rotations x, y, z (every node "
                                   "line of a file with or without the node number, as its first one)")
            values = values[1:] if numbered else values
            shapes.append(tuple(values[:3]))
            slopes.append(tuple(values[3:]))
        modes.append(FeMode(number=number, frequency_rad_s=frequency, damping=damping, generalized_mass=mass,
                            shapes=tuple(shapes), slopes=tuple(slopes)))
    return title, tuple(modes)


def read_modal_data(mod_path, nod_path):
    """The modes of ``mod_path`` on the node map ``nod_path``, in the finite-element units (``"nastran-in"``)."""
    _, nodes = read_node_map(nod_path)
    title, modes = read_modes(mod_path, len(nodes))
    return ModalData(title=title, source=str(mod_path), units="nastran-in", nodes=nodes, modes=modes)
