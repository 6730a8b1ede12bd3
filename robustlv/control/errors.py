"""Error type of the control layer."""

from __future__ import annotations

from robustlv.errors import RobustlvError


class ControlError(RobustlvError):
    """A system or design that the control layer cannot use as it is.

    Parameters
    ----------
    what : str
        The system or design the problem is in (``pitch design model of T80``).
    found : str
        What it holds.
    expected : str
        What robustlv expected instead.
    """

    def __init__(self, what: str, found: str, expected: str) -> None:
        self.what = what
        self.found = found
        self.expected = expected
        super().__init__(f"{what}: found {found}; expected {expected}.")
