"""Control-design datasets: LQR weights, the gains they made, and FCS settings per slice."""

import dataclasses

from robustlv.data.schema import spec


@dataclasses.dataclass(frozen=True, kw_only=True)
class AxisDesign:
    """LQR design of one axis group (pitch, or lateral roll+yaw).

    The gains minimise J = integral(x' Q x + u' R u) dt with Q = diag(q_weights)
    over ``states`` and R = diag(r_weights) over ``inputs``; ``gains`` holds the
    rows of K (u = -K x), one per input, in the order of ``inputs``.
    """

    states: tuple[str, ...] = spec("-", "design-model states in order, e.g. theta, q, alpha, alpha_int")
    inputs: tuple[str, ...] = spec("-", "acceleration demands in order, e.g. pitch or roll, yaw")
    q_weights: dict[str, float] = spec("-", "diagonal of Q by state name")
    r_weights: dict[str, float] = spec("-", "diagonal of R by input name")
    gains: tuple[tuple[float, ...], ...] = spec("-", "K, one row per input (computed)", default=())

    def _problems(self):
        for name in self.q_weights:
            if name not in self.states:
                yield (f"q_weights[{name}]", f'a weight on "{name}"', f"one of the states {list(self.states)}")
        for name in self.r_weights:
            if name not in self.inputs:
                yield (f"r_weights[{name}]", f'a weight on "{name}"', f"one of the inputs {list(self.inputs)}")
        for name, w in {**self.q_weights, **self.r_weights}.items():
            if w < 0:
                yield (f"q_weights[{name}]", f"{w}", "a non-negative weight")
        for name in self.inputs:
            if self.r_weights.get(name, 0.0) <= 0:
                yield (f"r_weights[{name}]", "no positive weight", "a positive R weight on every input")
        if self.gains and (len(self.gains) != len(self.inputs)
                           or any(len(row) != len(self.states) for row in self.gains)):
            yield ("gains", f"{len(self.gains)} rows", f"{len(self.inputs)} rows of {len(self.states)} gains")


@dataclasses.dataclass(frozen=True, kw_only=True)
class FcsSettings:
    """Analysis-phase flight control system settings."""

    roll_pd: tuple[float, float] = spec("-", "roll proportional and derivative gains [Kp, Kd] on the roll "
                                        "attitude error (rad) and rate (rad/s), giving the roll demand (rad/s^2)",
                                        default=(0.0, 0.0))
    lowpass_bandwidth_rad_s: float = spec("rad/s", "bandwidth of the second-order low-pass filter in each "
                                          "control loop (on the acceleration demand)",
                                          default=30.0, low=0, low_open=True)
    lowpass_damping: float = spec("-", "damping ratio of the low-pass filters", default=0.7, low=0, low_open=True,
                                  high=2)
    estimator_bandwidth_rad_s: float = spec("rad/s", "bandwidth of the alpha and beta estimators",
                                            default=5.0, low=0, low_open=True)
    notch_frequency_rad_s: float = spec("rad/s", "slosh notch in the alpha/beta estimators (0: none)",
                                        default=0.0, low=0)
    notch_damping: float = spec("-", "damping ratio of the notch poles", default=0.3, low=0, high=1)
    notch_zero_damping: float = spec("-", "damping ratio of the notch zeros (depth = zero / pole damping)",
                                     default=0.03, low=0, high=1)
    gust_velocity_ft_s: float = spec("ft/s", "gust that the sensitivity analysis scales its input by",
                                     default=25.0, low=0, low_open=True)
    gust_dispersion_rad: float = spec("rad", "allowed alpha and beta dispersion that the gust sensitivity "
                                      "divides its outputs by", default=0.068, low=0, low_open=True)
    qalpha_max_psf_rad: float = spec("psf rad", "load requirement: the largest Q-bar alpha (and Q-bar beta) a gust "
                                     "may cause; replaces gust_dispersion_rad by this divided by the slice's "
                                     "Q-bar (0: none)", default=0.0, low=0)

    def incidence_max_rad(self, qbar_psf):
        """The allowed incidence: ``qalpha_max_psf_rad / qbar_psf`` under a load requirement, else
        ``gust_dispersion_rad``."""
        if self.qalpha_max_psf_rad > 0 and qbar_psf > 0:
            return self.qalpha_max_psf_rad / qbar_psf
        return self.gust_dispersion_rad


@dataclasses.dataclass(frozen=True, kw_only=True)
class MarginRequirements:
    """Classical and disk margins a design review asks of each loop with slosh and flex.

    Defaults are the usual launch-vehicle review figures: 6 dB and 30 deg for
    the rigid-body loop, 6 dB attenuation for a gain-stabilised mode, 30 deg
    for a phase-stabilised one, no entry into the 8 dB / 40 deg Nichols
    exclusion zones (reference document 2.2), and a disk margin of at least
    alpha = 0.34 (+-3 dB, +-19 deg guaranteed for simultaneous gain and phase
    changes; Seiler, Packard and Gahinet 2020).
    """

    rigid_gain_db: float = spec("dB", "gain margin of the rigid loop, both ways", default=6.0, low=0)
    rigid_phase_deg: float = spec("deg", "phase margin at the rigid-body crossover", default=30.0, low=0)
    mode_attenuation_db: float = spec("dB", "attenuation of a gain-stabilised slosh or flex mode",
                                      default=6.0, low=0)
    mode_phase_deg: float = spec("deg", "phase margin of a phase-stabilised slosh or flex mode", default=30.0,
                                 low=0)
    zone_gain_db: float = spec("dB", "half-height of the Nichols exclusion zone around each critical point",
                               default=8.0, low=0)
    zone_phase_deg: float = spec("deg", "half-width of the Nichols exclusion zone", default=40.0, low=0)
    zone_entries_allowed: bool = spec("-", "whether the loop may enter an exclusion zone", default=False)
    disk_alpha_min: float = spec("-", "disk margin alpha of each loop alone and of the loops together",
                                 default=0.34, low=0)
    disk_skew: float = spec("-", "skew of the disk margins (0: balanced; 1: gain increases, -1: decreases)",
                            default=0.0, low=-1, high=1)


AXES = ("pitch", "lateral")
"""The analysis axes: every per-axis record, check and waiver names one of these."""
CRITERIA = ("np", "rs", "rp", "margins", "disk")
"""What ``robustlv check`` gates: nominal performance, robust stability, robust performance (mu), the classical
margins of the full loops and their disk margins."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class Waiver:
    """A robustness check the design owner accepts failing, and why (e.g. cleared by non-linear simulation).

    ``robustlv check`` and the report still compute and show the bounds; a
    failing check covered by a waiver reads WAIVED with the reason, and
    ``robustlv check --strict`` ignores waivers.
    """

    axes: tuple[str, ...] = spec("-", "axes the waiver covers (pitch, lateral)")
    criteria: tuple[str, ...] = spec("-", "criteria it covers (np, rs, rp, margins, disk)")
    reason: str = spec("-", "why the failing check is accepted")
    evidence: str = spec("-", "where the acceptance is shown (an analysis, a simulation, a test)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class ControlDesign:
    """The control design of one slice."""

    title: str = spec("-", "what the design is", default="")
    pitch: AxisDesign = spec("-", "pitch LQR design")
    lateral: AxisDesign = spec("-", "lateral (roll and yaw) LQR design")
    fcs: FcsSettings = spec("-", "analysis-phase FCS settings", default=FcsSettings())
    requirements: MarginRequirements = spec("-", "margins each loop must meet", default=MarginRequirements())
    waivers: tuple[Waiver, ...] = spec("-", "robustness checks accepted failing, with the reason", default=())

    def waiver_for(self, axis, criterion):
        """The reason of the waiver covering ``axis`` and ``criterion``, or None."""
        for waiver in self.waivers:
            if axis in waiver.axes and criterion in waiver.criteria:
                return waiver.reason
        return None


def check_waivers(design):
    """``(key, found, expected)`` of the first waiver naming an unknown axis or criterion, or an empty reason."""
    for k, waiver in enumerate(design.waivers):
        for key, names, allowed in (("axes", waiver.axes, AXES), ("criteria", waiver.criteria, CRITERIA)):
            wrong = [n for n in names if n not in allowed]
            if wrong or not names:
                return (f"waivers[{k}].{key}", repr(list(names)),
                        f"a non-empty list of names among {', '.join(allowed)}")
        if not waiver.reason.strip():
            return f"waivers[{k}].reason", '""', "the reason the failing check is accepted"
    return None
