"""The error robustlv.sim raises for a simulation it cannot set up or run as asked."""

from __future__ import annotations

from robustlv.errors import RobustlvError


class SimulationError(RobustlvError):
    """A simulation request that cannot be met, as one paragraph: where, what was found, what was expected."""

    def __init__(self, where: str, found: str, expected: str) -> None:
        self.where, self.found, self.expected = where, found, expected
        super().__init__(f"{where}: found {found}; expected {expected}.")
