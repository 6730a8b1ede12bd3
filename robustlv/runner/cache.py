"""The content-addressed result cache: one file per task value, named by its content key.

Layout: ``ROOT/.gitignore`` (``*``: git ignores the folder) and
``ROOT/<key[:2]>/<key>.entry``. An entry is one header line
``robustlv-cache 1 <payload bytes> <sha256 of payload>`` followed by the
payload, the pickled value. A file whose header, length or checksum does not
match (a truncated or damaged write, a foreign file) is never used: the task
is computed again and the entry replaced. Entries are written to a temporary
file in the same folder and renamed into place, so concurrent runs see a whole
entry or none. Deleting the folder at any time only costs recomputation.

Entries are Python pickles: point a cache only at a folder you trust as you
trust your own code.
"""

import dataclasses
import hashlib
import os
import pathlib
import pickle
import tempfile

from robustlv.errors import RobustlvError

CACHE_FOLDER = ".robustlv-cache"
HEADER = b"robustlv-cache 1"


def default_cache_folder(case_root):
    """``CASE/.robustlv-cache``."""
    return pathlib.Path(case_root) / CACHE_FOLDER


@dataclasses.dataclass(frozen=True)
class Lookup:
    """What the cache holds under a key: ``found`` with its ``value``, or not; ``damaged`` when a file was there
    but failed its checks (it will be replaced)."""

    found: bool
    value: object = None
    damaged: bool = False


@dataclasses.dataclass(frozen=True)
class ResultCache:
    """Task values stored under their content keys in folder ``root`` (created on first use)."""

    root: pathlib.Path

    def __post_init__(self):
        object.__setattr__(self, "root", pathlib.Path(self.root))

    def path(self, key):
        """The entry file of ``key``."""
        return self.root / key[:2] / f"{key}.entry"

    def prepare(self):
        """Create the folder and its ``.gitignore``; a folder that cannot be written is a :class:`RobustlvError`."""
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            ignore = self.root / ".gitignore"
            if not ignore.exists():
                _write_atomic(ignore, b"# robustlv's result cache: safe to delete at any time.\n*\n")
        except OSError as exc:
            raise RobustlvError(f"{self.root}: found a cache folder that cannot be written "
                                f"({exc.strerror or exc}); expected a writable folder (--cache DIR), or "
                                "--no-cache to run without one.") from None

    def load(self, key):
        """The :class:`Lookup` of ``key``."""
        try:
            data = self.path(key).read_bytes()
        except FileNotFoundError:
            return Lookup(found=False)
        except OSError:
            return Lookup(found=False, damaged=True)
        header, newline, payload = data.partition(b"\n")
        fields = header.split(b" ")
        if (not newline or header[:len(HEADER)] != HEADER or len(fields) != 4 or not fields[2].isdigit()
                or int(fields[2]) != len(payload) or hashlib.sha256(payload).hexdigest().encode() != fields[3]):
            return Lookup(found=False, damaged=True)
        try:
            return Lookup(found=True, value=pickle.loads(payload))
        except Exception:  # a whole entry this code cannot read back (e.g. written by another robustlv)
            return Lookup(found=False, damaged=True)

    def store(self, key, value):
        """Write ``value`` under ``key`` atomically (replacing any entry there)."""
        payload = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
        header = HEADER + f" {len(payload)} {hashlib.sha256(payload).hexdigest()}\n".encode()
        path = self.path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        _write_atomic(path, header + payload)


def _write_atomic(path, data):
    """Write ``data`` to a temporary file beside ``path``, flush it to disk, then rename it onto ``path``."""
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        pathlib.Path(temporary).unlink(missing_ok=True)
        raise
