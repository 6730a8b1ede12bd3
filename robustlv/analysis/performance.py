"""The performance channel: gust in, aerodynamic incidence out, scaled so that the requirement is a gain below 1.

Reference document section 4.4: at max-Q the gust input is multiplied by the
largest gust speed (25 ft/s) and the angle of attack and sideslip outputs are
divided by the largest allowed incidence (0.068 rad, about 4 deg), so the
requirement "``|alpha|`` and ``|beta|`` below 4 deg for gusts up to 25 ft/s" reads
``sigma_max < 1`` at every frequency. The incidences are those of the air
flow, wind included, which make the loads: the vehicle outputs
``qalpha = Q (alpha - alpha_w)`` and ``qbeta = Q (beta - beta_w)`` divided by the
dynamic pressure Q, as the control layer's gust sensitivity
(:func:`robustlv.control.gust.gust_sensitivity`) reads them.
"""

from __future__ import annotations

import dataclasses

from robustlv.data.slice import SliceDataset
from robustlv.errors import RobustlvError
from robustlv.uncertainty import LATERAL, PITCH

LOAD_OUTPUT = {PITCH: "qalpha", LATERAL: "qbeta"}
"""Performance output of each axis (psf rad)."""

GUST_INPUT = "gust"


@dataclasses.dataclass(frozen=True, kw_only=True)
class PerformanceScaling:
    """Scaling of the performance channel of one slice.

    Attributes
    ----------
    gust_ft_s : float
        Largest gust speed (ft/s): the gust input is multiplied by it.
    incidence_max_rad : float
        Largest allowed aerodynamic angle of attack and sideslip (rad).
    qbar_psf : float
        Dynamic pressure (psf) that turns ``qalpha`` back into an incidence
        (with none the output is identically zero and is left unscaled in Q).
    """

    gust_ft_s: float = 25.0
    incidence_max_rad: float = 0.068
    qbar_psf: float = 0.0

    def __post_init__(self):
        for name in ("gust_ft_s", "incidence_max_rad"):
            value = getattr(self, name)
            if not value > 0:
                raise RobustlvError(f"performance scaling: found {name} = {value!r}; expected a positive number "
                                    "(the reference document's max-Q values are 25 ft/s and 0.068 rad).")

    @property
    def output_factor(self) -> float:
        """Factor on ``qalpha`` and ``qbeta``: ``1 / (Q incidence_max)``."""
        return 1.0 / ((self.qbar_psf if self.qbar_psf > 0 else 1.0) * self.incidence_max_rad)


def performance_scaling(dataset: SliceDataset) -> PerformanceScaling:
    """The slice's scaling: gust speed and allowed incidence from its FCS settings, its dynamic pressure.

    The allowed incidence is the FCS settings' ``gust_dispersion_rad``, or
    under a load requirement ``qalpha_max_psf_rad / Q`` (then the scaled
    output is ``Q alpha / qalpha_max``). Without a control design the
    reference document's max-Q values apply.
    """
    design = dataset.control_design
    if design is None:
        return PerformanceScaling(qbar_psf=dataset.flight.qbar_psf)
    return PerformanceScaling(gust_ft_s=design.fcs.gust_velocity_ft_s,
                              incidence_max_rad=design.fcs.incidence_max_rad(dataset.flight.qbar_psf),
                              qbar_psf=dataset.flight.qbar_psf)
