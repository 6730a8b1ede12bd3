"""Reading SOL 103 normal modes from a Nastran ``.f06`` print file.

The layout followed is the one the MSC and NX Nastran Quick Reference Guides
document for the real eigenvalue summary and the ``DISPLACEMENT``/``VECTOR``
print of real eigenvectors (the layout pyNastran's F06 reader also follows; it
is not used here, see the README)::

                                  R E A L   E I G E N V A L U E S
   MODE    EXTRACTION      EIGENVALUE            RADIANS             CYCLES            GENERALIZED         GENERALIZED
    NO.       ORDER                                                                       MASS              STIFFNESS
        1         1        3.947842E+03        6.283185E+01        1.000000E+01        1.000000E+00        3.947842E+03

      EIGENVALUE =  3.947842E+03
          CYCLES =  1.000000E+01         R E A L   E I G E N V E C T O R   N O .          1

      POINT ID.   TYPE          T1             T2             T3             R1             R2             R3
             1      G      0.0            0.0            1.000000E+00   0.0           -2.500000E-03   0.0

Each page starts with a ``1`` in column 1 and its title; a table may run over
page breaks (the next page repeats the table's heading); scalar
and extra points (``TYPE`` S, E) are skipped. Every eigenvector printed must
have a row in the eigenvalue summary, which gives its generalized mass.
"""

import re

from robustlv.errors import DatasetError
from robustlv.io.eigenvectors import NastranEigenvector
from robustlv.io.files import read_lines

EIGENVALUE_TITLE = "R E A L   E I G E N V A L U E S"
EIGENVECTOR_TITLE = re.compile(r"R E A L   E I G E N V E C T O R   N O \.\s+(\d+)")
_FLOAT = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eEdD]?[+-]\d+)?"
_SUMMARY_ROW = re.compile(rf"^\s*(\d+)\s+(\d+)\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})\s*$")
_VECTOR_ROW = re.compile(r"^\s*(\d+)\s+([GSE])\s+(.*)$")
_SUMMARY_HEADINGS = ("MODE", "NO.", "(")
WHAT = "Nastran .f06 file of a SOL 103 run (REAL EIGENVALUES and eigenvector prints)"


def _float(text):
    # Fortran may drop the E of a three-digit exponent (1.234567-100)
    text = text.replace("D", "E").replace("d", "e")
    return float(re.sub(r"(?<=\d)([+-]\d+)$", r"E\1", text) if "E" not in text.upper() else text)


def _content(line):
    """The line without Fortran carriage control (a '0' or '1' in column 1)."""
    return line[1:] if line[:1] in ("0", "1") else line


def _summary(path, lines):
    """Mode number -> (eigenvalue, generalized mass) from every REAL EIGENVALUES table."""
    rows, k = {}, 0
    while k < len(lines):
        if EIGENVALUE_TITLE not in lines[k]:
            k += 1
            continue
        k += 1
        while k < len(lines):
            line = _content(lines[k])
            match = _SUMMARY_ROW.match(line)
            if match:
                rows[int(match[1])] = (_float(match[3]), _float(match[6]))
            elif line.strip() and not line.strip().startswith(_SUMMARY_HEADINGS):
                break
            k += 1
    return rows


def _vectors(path, lines):
    """Mode number -> {grid ID: six components} from every REAL EIGENVECTOR print."""
    vectors, k = {}, 0
    while k < len(lines):
        title = EIGENVECTOR_TITLE.search(lines[k])
        if not title:
            k += 1
            continue
        mode = int(title[1])
        grids = vectors.setdefault(mode, {})
        k += 1
        while k < len(lines):
            line = _content(lines[k])
            match = _VECTOR_ROW.match(line)
            if match is None:
                if line.strip() and not line.strip().startswith("POINT ID."):
                    break
                k += 1
                continue
            if match[2] == "G":
                try:
                    values = [_float(t) for t in match[3].split()]
                except ValueError:
                    values = []
                if len(values) != 6:
                    raise DatasetError(path, f"line {k + 1} (eigenvector {mode}, grid point {match[1]})",
                                       f'"{line.strip()}"', "the grid ID, G and six numbers T1 T2 T3 R1 R2 R3 "
                                       "(a complete eigenvector row; the file may be truncated)")
                grids[int(match[1])] = tuple(values)
            k += 1
    return vectors


def read_f06(path):
    """The real eigenvectors printed in a SOL 103 ``.f06`` file (layout in the module docstring).

    Returns
    -------
    title : str
        The first page heading's title, if any.
    vectors : tuple of NastranEigenvector
        In mode order, each with the generalized mass of its summary row.

    Raises
    ------
    DatasetError
        Naming the file (and line or mode): no eigenvalue summary, no
        eigenvector print, an incomplete eigenvector row, or an eigenvector
        without a summary row.
    """
    lines = read_lines(path, WHAT)
    summary = _summary(path, lines)
    if not summary:
        raise DatasetError(path, "", f'no "{EIGENVALUE_TITLE}" table with rows',
                           f"a {WHAT}, with the real eigenvalue summary")
    vectors = _vectors(path, lines)
    if not vectors:
        raise DatasetError(path, "", "no real eigenvector print", f"a {WHAT}: request DISPLACEMENT(PRINT) or "
                           "VECTOR(PRINT) output in the case control")
    out = []
    for mode in sorted(vectors):
        if mode not in summary:
            raise DatasetError(path, f"eigenvector {mode}", "no row in the REAL EIGENVALUES summary",
                               f"a summary row (mode number, eigenvalue, generalized mass) for every eigenvector; "
                               f"the summary holds modes {sorted(summary)}")
        eigenvalue, mass = summary[mode]
        out.append(NastranEigenvector(mode=mode, eigenvalue=eigenvalue, generalized_mass=mass, grids=vectors[mode]))
    heading = next((line[1:].strip() for line in lines if line[:1] == "1" and line[1:].strip()), "")
    return re.split(r"\s{3,}", heading)[0], tuple(out)
