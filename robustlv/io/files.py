"""Opening a user's file for a reader: a missing or unreadable file is a :class:`DatasetError` naming it."""

import pathlib

from robustlv.errors import DatasetError


def read_bytes(path, what):
    """The bytes of ``path``; ``what`` says what kind of file was expected (named in the error)."""
    path = pathlib.Path(path)
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise DatasetError(path, "", "no such file", f"an existing {what}") from None
    except (IsADirectoryError, PermissionError) as exc:
        raise DatasetError(path, "", f"a file that cannot be read ({exc.__class__.__name__})",
                           f"a readable {what}") from None


def read_lines(path, what):
    """The lines of the text file ``path`` (ASCII or UTF-8)."""
    data = read_bytes(path, what)
    try:
        return data.decode("utf-8").splitlines()
    except UnicodeDecodeError as exc:
        raise DatasetError(path, f"byte {exc.start}", "bytes that are not text", f"a text {what}") from None
