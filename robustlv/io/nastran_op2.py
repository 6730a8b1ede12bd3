"""Reading SOL 103 normal modes from a Nastran OP2 (``PARAM,POST,-1`` or ``-2``) binary file.

The layout followed is the OUTPUT2 format of the MSC Nastran DMAP
Programmer's Guide (the one pyNastran's OP2 reader also follows; it is not used
here, see the README). The file is a sequence of Fortran unformatted records
``[n bytes][payload][n bytes]``, 32-bit words of either byte order. Single
words ("keys") frame the data::

    header      3 [date]  7 ["NASTRAN FORT TAPE ID CODE - "]  2 [label]  -1  0
    data block  2 [name]  -1  7 [trailer]  -2
                1 0  n [record 0]  -3   1 0  n [record 1]  -4  ...   1 0  0

A positive key ``n`` announces a record of ``n`` words (a long record may come
in several pieces, each with its key); ``-k`` ends record ``k - 2``; ``0``
after ``1 0`` ends the data block. Two data blocks are read:

* ``LAMA``, the real eigenvalue table: record 2 holds 7 words per mode: mode
  number, extraction order (integers), eigenvalue, radians, cycles,
  generalized mass, generalized stiffness (floats).
* ``OUGV1`` (or ``BOUGV1``), the eigenvectors: per mode an identification
  record of 146 words (word 1 approach code ``10 * 2 + device``, 2 real
  eigenvalues; word 2 table code 7, eigenvectors; word 5 the mode number;
  word 9 format code 1, real; word 10 the number of words per point, 8) and
  a data record of 8 words per point: ``10 * grid ID + device code``, point
  type (1 a grid point), T1 T2 T3 R1 R2 R3.
"""

import struct

from robustlv.errors import DatasetError
from robustlv.io.eigenvectors import NastranEigenvector
from robustlv.io.files import read_bytes

WHAT = "Nastran OP2 file of a SOL 103 run (LAMA and OUGV1 data blocks, 32-bit words)"
EIGENVECTOR_BLOCKS = ("OUGV1", "BOUGV1")
_REAL_EIGENVALUES, _EIGENVECTOR_TABLE, _REAL, _WORDS_PER_POINT, _GRID = 2, 7, 1, 8, 1


class _Records:
    """Fortran records of an OP2 file, read in order; every problem names the file and the byte."""

    def __init__(self, path, data):
        self.path, self.data, self.at = path, data, 0
        first = data[:4]
        if len(first) < 4:
            self.fail("an empty or nearly empty file", "the OUTPUT2 records of an OP2 file")
        self.order = "<" if struct.unpack("<i", first)[0] in (4, 8) else ">"
        if struct.unpack(self.order + "i", first)[0] != 4:
            self.fail("a first record that is not a 4-byte key (a 64-bit or non-OP2 file)", WHAT)

    def fail(self, found, expected):
        raise DatasetError(self.path, f"byte {self.at}", found, expected)

    @property
    def done(self):
        return self.at >= len(self.data)

    def record(self):
        start = self.at
        if start + 4 > len(self.data):
            self.fail("the end of the file inside a record", f"a complete {WHAT} (the file may be truncated)")
        (size,) = struct.unpack_from(self.order + "i", self.data, start)
        end = start + 4 + size
        if size < 0 or end + 4 > len(self.data) or struct.unpack_from(self.order + "i", self.data, end)[0] != size:
            self.fail(f"a record of {size} bytes without its matching end marker",
                      f"a complete {WHAT} (the file may be truncated or corrupt)")
        self.at = end + 4
        return self.data[start + 4:end]

    def key(self, expected=None):
        payload = self.record()
        if len(payload) != 4:
            self.at -= len(payload) + 8
            self.fail(f"a {len(payload)}-byte record", "a 4-byte key of the OUTPUT2 layout")
        (value,) = struct.unpack(self.order + "i", payload)
        if expected is not None and value != expected:
            self.at -= 12
            self.fail(f"the key {value}", f"the key {expected} of the OUTPUT2 layout")
        return value

    def words(self, count):
        payload = self.record()
        if len(payload) != 4 * count:
            self.fail(f"a record of {len(payload)} bytes", f"{count} words as its key announced")
        return payload


def _blocks(path, data):
    """Data block name -> list of its records (bytes), for every block of the file."""
    file = _Records(path, data)
    key = file.key()
    if key == 3:
        file.words(3)
        file.key(7)
        file.words(7)
        file.key(2)
        file.words(2)
        file.key(-1)
        file.key(0)
        key = None
    blocks = {}
    while not file.done:
        key = file.key() if key is None else key
        if key == 0:
            break
        if key != 2:
            file.fail(f"the key {key}", "the key 2 before a data block name")
        name = file.words(2).decode("latin-1").strip()
        file.key(-1)
        file.key(7)
        file.words(7)
        file.key(-2)
        records = []
        while True:
            file.key(1)
            file.key(0)
            key = file.key()
            if key == 0:
                break
            payload = b""
            while key > 0:
                payload += file.words(key)
                key = file.key()
            records.append(payload)
        blocks.setdefault(name, records)
        key = None
    return file.order, blocks


def _eigenvalues(path, order, records):
    """Mode number -> (eigenvalue, generalized mass) of a LAMA block."""
    if len(records) < 3 or len(records[2]) % 28:
        raise DatasetError(path, "LAMA", f"{len(records)} records", "a header, an identification record and a "
                           "data record of 7 words per mode")
    rows = struct.iter_unpack(order + "ii5f", records[2])
    return {mode: (eigenvalue, mass) for mode, _, eigenvalue, _, _, mass, _ in rows}


def _eigenvectors(path, order, name, records):
    """Mode number -> {grid ID: six components} of an OUGV1 block."""
    vectors = {}
    for ident, data in zip(records[1::2], records[2::2]):
        if len(ident) < 40:
            raise DatasetError(path, name, f"an identification record of {len(ident) // 4} words", "146 words")
        approach, table, _, _, mode, _, _, _, form, wide = struct.unpack_from(order + "10i", ident)
        if (approach // 10, table, form, wide) != (_REAL_EIGENVALUES, _EIGENVECTOR_TABLE, _REAL, _WORDS_PER_POINT):
            raise DatasetError(path, f"{name} mode {mode}", f"approach code {approach}, table code {table}, format "
                               f"code {form}, {wide} words per point", "real eigenvectors of SOL 103 (approach code "
                               "2x, table code 7, format code 1, 8 words per point)")
        if len(data) % 32:
            raise DatasetError(path, f"{name} mode {mode}", f"a data record of {len(data)} bytes",
                               "8 words per point")
        vectors[mode] = {key // 10: tuple(values) for key, kind, *values in struct.iter_unpack(order + "2i6f", data)
                         if kind == _GRID}
    return vectors


def read_op2(path):
    """The real eigenvectors of a SOL 103 OP2 file (layout in the module docstring).

    Returns
    -------
    title : str
        Empty (the title lives in the identification records and is not read).
    vectors : tuple of NastranEigenvector
        In mode order, with the eigenvalue and generalized mass of the LAMA table.

    Raises
    ------
    DatasetError
        Naming the file and the byte or data block: a truncated or corrupt
        record, a 64-bit file, no LAMA or OUGV1 block, eigenvectors that are not
        real SOL 103 ones, an eigenvector without a LAMA row.
    """
    order, blocks = _blocks(path, read_bytes(path, WHAT))
    if "LAMA" not in blocks:
        raise DatasetError(path, "", f"data blocks {sorted(blocks)} and no LAMA", f"a {WHAT}")
    summary = _eigenvalues(path, order, blocks["LAMA"])
    name = next((n for n in EIGENVECTOR_BLOCKS if n in blocks), None)
    if name is None:
        raise DatasetError(path, "", f"data blocks {sorted(blocks)} and no OUGV1", f"a {WHAT} (request "
                           "DISPLACEMENT or VECTOR output with PARAM,POST,-1)")
    vectors = _eigenvectors(path, order, name, blocks[name])
    missing = sorted(set(vectors) - set(summary))
    if missing:
        raise DatasetError(path, f"{name} mode {missing[0]}", "no row in the LAMA table",
                           f"a LAMA row for every eigenvector; LAMA holds modes {sorted(summary)}")
    return "", tuple(NastranEigenvector(mode=m, eigenvalue=summary[m][0], generalized_mass=summary[m][1],
                                        grids=vectors[m]) for m in sorted(vectors))
