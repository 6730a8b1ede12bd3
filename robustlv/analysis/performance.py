"""The performance channel: gust in, incidence out, scaled so that the requirement is a gain below 1.

Reference document section 4.4: at max-Q the gust input is multiplied by the
largest gust speed (25 ft/s) and the angle of attack and sideslip outputs are
divided by the largest allowed incidence (0.068 rad, about 4 deg), so the
requirement "|alpha| and |beta| below 4 deg for gusts up to 25 ft/s" reads
``sigma_max < 1`` at every frequency.
"""

import dataclasses

from robustlv.errors import RobustlvError
from robustlv.uncertainty import LATERAL, PITCH

INCIDENCE = {PITCH: "alpha", LATERAL: "beta"}
"""Performance output of each axis."""

GUST_INPUT = "gust"


@dataclasses.dataclass(frozen=True, kw_only=True)
class PerformanceScaling:
    """Scaling of the performance channel of one slice.

    Attributes
    ----------
    gust_ft_s : float
        Largest gust speed (ft/s): the gust input is multiplied by it.
    incidence_max_rad : float
        Largest allowed angle of attack and sideslip (rad): alpha and beta
        are divided by it.
    """

    gust_ft_s: float = 25.0
    incidence_max_rad: float = 0.068

    def __post_init__(self):
        for name in ("gust_ft_s", "incidence_max_rad"):
            value = getattr(self, name)
            if not value > 0:
                raise RobustlvError(f"performance scaling: found {name} = {value!r}; expected a positive number "
                                    "(the reference document's max-Q values are 25 ft/s and 0.068 rad).")
