"""Reading SOL 103 eigenvectors from a Nastran punch (``.pch``) file.

The layout followed is the punch output of real eigenvectors documented in the
MSC and NX Nastran Quick Reference Guides (``DISPLACEMENT(PUNCH)`` or
``VECTOR(PUNCH)``): 80-column records, columns 73-80 a line counter, ``$``
lines naming what follows, and for each grid point two records::

    $TITLE   = BEAM MODES                                                        1
    $EIGENVECTOR                                                                 2
    $REAL OUTPUT                                                                 3
    $SUBCASE ID =           1                                                    4
    $EIGENVALUE =  0.3947842E+04  MODE =     5                                   5
          1001       G      0.000000E+00      0.000000E+00      1.000000E+00     6
    -CONT-                  0.000000E+00     -2.500000E-03      0.000000E+00     7

(grid ID, type, T1 T2 T3; then R1 R2 R3). A punch file carries no generalized
masses: the eigenvectors are read as mass-normalised (generalized mass 1,
``NORM=MASS`` of the ``EIGRL``/``EIGR`` card, Nastran's default). A run with
another normalisation is read from its ``.f06`` or OP2 instead, which print
the generalized masses.
"""

import re

from robustlv.errors import DatasetError
from robustlv.io.eigenvectors import NastranEigenvector
from robustlv.io.files import read_lines

_EIGENVALUE = re.compile(r"^\$EIGENVALUE\s*=\s*(\S+)\s+MODE\s*=\s*(\d+)", re.IGNORECASE)
_LABELS = ("TITLE", "SUBTITLE", "LABEL", "EIGENVECTOR", "REAL OUTPUT", "SUBCASE")
WHAT = "Nastran punch file of SOL 103 eigenvectors ($EIGENVALUE = ... MODE = ... records)"


def _values(path, number, text, count, what):
    try:
        values = [float(t.replace("D", "E")) for t in text.split()]
    except ValueError:
        values = []
    if len(values) != count:
        raise DatasetError(path, f"line {number} ({what})", f'"{text.strip()}"',
                           f"{count} numbers in columns 1-72 (a complete record; the file may be truncated)")
    return values


def read_punch(path):
    """The real eigenvectors of a punch file (layout in the module docstring).

    Returns
    -------
    title : str
        The ``$TITLE`` text, if any.
    vectors : tuple of NastranEigenvector
        In file order, each with generalized mass 1.

    Raises
    ------
    DatasetError
        Naming the file and line: no ``$EIGENVALUE`` record, a grid record
        without its ``-CONT-`` record or with too few numbers, a repeated mode.
    """
    lines = [line[:72] for line in read_lines(path, WHAT)]
    title, vectors, mode, k = "", [], None, 0
    while k < len(lines):
        line, number = lines[k], k + 1
        k += 1
        if line.startswith("$"):
            header = _EIGENVALUE.match(line)
            if header:
                if int(header[2]) in [v.mode for v in vectors]:
                    raise DatasetError(path, f"line {number}", f"mode {header[2]} a second time", "distinct modes")
                mode = NastranEigenvector(mode=int(header[2]), eigenvalue=float(header[1].replace("D", "E")),
                                          generalized_mass=1.0, grids={})
                vectors.append(mode)
            elif not line[1:].upper().startswith(_LABELS):
                mode = None  # another result (SPCF, stresses, ...) follows: its records are not eigenvectors
            if line.upper().startswith("$TITLE") and not title:
                title = line.partition("=")[2].strip()
            continue
        if not line.strip() or mode is None:
            continue
        tokens = line.split()
        what = f"mode {mode.mode}, grid point {tokens[0]}"
        if len(tokens) < 2 or not tokens[0].isdigit() or tokens[1] not in ("G", "S", "E"):
            raise DatasetError(path, f"line {number} ({what})", f'"{line.strip()}"',
                               "a grid record: grid ID, point type G, T1 T2 T3")
        if tokens[1] != "G":
            continue
        translations = _values(path, number, line.split(None, 2)[2], 3, what)
        if k >= len(lines) or not lines[k].startswith("-CONT-"):
            raise DatasetError(path, f"line {number + 1} ({what})", "no -CONT- record",
                               "the -CONT- record with R1 R2 R3 after each grid record (the file may be truncated)")
        rotations = _values(path, k + 1, lines[k][6:], 3, what)
        k += 1
        mode.grids[int(tokens[0])] = tuple(translations + rotations)
    if not vectors:
        raise DatasetError(path, "", "no $EIGENVALUE record", f"a {WHAT}")
    return title, tuple(vectors)
