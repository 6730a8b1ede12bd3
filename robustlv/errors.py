"""Error types robustlv raises for problems a user can fix.

The command line prints these as one paragraph and exits 2 (bad input) without
a traceback; anything else is a bug in robustlv.
"""


class RobustlvError(Exception):
    """A problem with the user's input, reported as one readable paragraph."""


class DatasetError(RobustlvError):
    """A dataset file that cannot be used as it is.

    Parameters
    ----------
    file : str or os.PathLike
        The file the problem is in.
    key : str
        Dotted key path inside the file (``mass.mass_slug``, ``engines[E1].thrust_lbf``);
        empty when the problem is the file as a whole.
    found : str
        What the file holds there.
    expected : str
        What robustlv expected instead.
    """

    def __init__(self, file, key, found, expected):
        self.file = str(file)
        self.key = key
        self.found = found
        self.expected = expected
        where = f"{self.file}: {key}" if key else self.file
        super().__init__(f"{where}: found {found}; expected {expected}.")
