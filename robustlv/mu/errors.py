"""Error type of the mu engine.

``robustlv.mu`` imports nothing else of robustlv, so it carries its own error
type; callers that gate on robustlv's errors catch it as a ``ValueError``.
"""


class MuError(ValueError):
    """Bad input to the mu engine: block sizes that do not match the matrix,
    a nominally unstable system, a frequency grid that is not usable, ...

    The message is one paragraph naming what was found and what was expected.
    """
