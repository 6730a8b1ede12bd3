"""``montecarlo.json``: per slice and axis, the samples, the unstable ones, margin percentiles, the worst sample
and the robust-stability certificate tried on the samples.

Shape::

    {"case", "robustlv_version", "samples", "seed", "scale_uncertainty", "percentile_method",
     "slices": {"T80": {"error": null, "axes": {"pitch": {
         "samples", "unstable", "parameters": [...], "distributions": {name: "uniform" | "normal"},
         "max_pole_real",
         "percentiles": {"gain_low_db" | "gain_high_db" | "phase_deg" | "disk_alpha" | "disk_phase_deg":
                         {"1", "5", "50"}},
         "worst": {"index", "why", "max_pole_real", figures..., "parameters": {name: {"field", "unit", "delta",
                   "nominal": [...], "value": [...]}}},
         "certificate": null | {"rs_upper", "radius", "certifies_robust_stability", "inside", "inside_unstable",
                                "bug", "contradicting": [{"index", "max_pole_real", "deltas"}]}}},
         "6dof": {"samples", "until_s", "mapping": [{"parameter", "axis", "field", "flight"}], "not_flown",
                  "percentile_method", "percentiles": {"perigee_nmi" | "apogee_nmi" | "inclination_deg" |
                  "max_qalpha_psf_deg" | "max_gimbal_deg": {"1", "5", "50", "95", "99"}},
                  "worst": {"index", "why", figures..., "end_s", "values": {flight path: [...]}},
                  "flights": [{"index", figures..., "end_s", "values"}]}}}}

``"6dof"`` is there with ``--6dof`` only (:mod:`robustlv.montecarlo.flights`).

Non-finite numbers are written as null; numbers keep 6 significant digits.
"""

import numpy as np

from robustlv.montecarlo.flights import FLIGHT_FIGURES, FLIGHT_PERCENTILES
from robustlv.montecarlo.sample import FIGURES
from robustlv.montecarlo.statistics import (
    PERCENTILE_METHOD,
    REPORTED_BUGS,
    certificate_check,
    margin_percentiles,
    worst_sample,
)
from robustlv.report.summary import number


def _worst_entry(sample, parameters):
    by_name = {p.name: p for p in parameters}
    why = "unstable, largest pole real part" if not sample.stable else "smallest disk margin"
    return {"index": sample.index, "why": why, "max_pole_real": number(sample.max_pole_real),
            **{f: number(sample.figure(f)) for f in FIGURES},
            "parameters": {name: {"field": by_name[name].field, "unit": by_name[name].unit, "delta": number(delta),
                                  "nominal": [number(v) for _, v in by_name[name].nominal],
                                  "value": [number(v) for v in by_name[name].values_at(delta)]}
                           for name, delta in sample.deltas.items()}}


def certificate_entry(check):
    """The JSON entry of a :class:`robustlv.montecarlo.statistics.CertificateCheck` (None: no certificate)."""
    if check is None:
        return None
    return {"rs_upper": number(check.rs_upper), "radius": number(check.radius),
            "certifies_robust_stability": check.certifies_robust_stability, "inside": check.inside,
            "inside_unstable": len(check.contradicting), "bug": check.bug,
            "contradicting": [{"index": s.index, "max_pole_real": number(s.max_pole_real),
                               "deltas": {k: number(v) for k, v in s.deltas.items()}}
                              for s in check.contradicting[:REPORTED_BUGS]]}


def axis_entry(samples, parameters, specs, rs_upper):
    """One axis of one slice from its :class:`robustlv.montecarlo.sample.SampleOutcome` records, the slice's
    :class:`robustlv.uncertainty.ParameterUncertainty` maps and set entries ``specs`` (name to
    :class:`robustlv.data.UncertainParameter`), and the axis's robust-stability mu upper bound (None: none)."""
    stable = [s for s in samples if s.stable]
    names = list(samples[0].deltas)
    return {"samples": len(samples), "unstable": len(samples) - len(stable), "parameters": names,
            "distributions": {n: specs[n].distribution or "uniform" for n in names},
            "max_pole_real": number(max(s.max_pole_real for s in samples)),
            "percentiles": {f: {k: number(v) for k, v in margin_percentiles([s.figure(f) for s in stable], f).items()}
                            for f in FIGURES},
            "worst": _worst_entry(worst_sample(samples), parameters),
            "certificate": certificate_entry(certificate_check(samples, rs_upper))}


def run_header(case_name, version, samples, seed, scale_uncertainty):
    """The run's own keys of ``montecarlo.json``."""
    return {"case": case_name, "robustlv_version": version, "samples": samples, "seed": seed,
            "scale_uncertainty": scale_uncertainty, "percentile_method": PERCENTILE_METHOD}


def flights_entry(flights, mapped, not_flown, until_s):
    """The ``"6dof"`` entry of one slice (``--6dof``) from its sample flights, ``[(index, values, FlightFigures)]``
    with ``values`` the flight parameters set (path to values), the slice's
    :class:`robustlv.montecarlo.flights.MappedParameter` records and the names of its parameters not flown. The
    worst flight is the one of largest ``|q alpha|`` (the loads the frequency domain does not see)."""
    def figures(f):
        return {name: number(getattr(f, name)) for name in FLIGHT_FIGURES}

    worst = max(flights, key=lambda s: s[2].max_qalpha_psf_deg)
    return {"samples": len(flights), "until_s": until_s,
            "mapping": [{"parameter": m.name, "axis": m.axis, "field": m.field, "flight": m.flight} for m in mapped],
            "not_flown": list(not_flown), "percentile_method": PERCENTILE_METHOD,
            "percentiles": {name: {str(p): number(v) for p, v in zip(FLIGHT_PERCENTILES, np.percentile(
                [getattr(f, name) for _, _, f in flights], FLIGHT_PERCENTILES, method=PERCENTILE_METHOD))}
                for name in FLIGHT_FIGURES},
            "worst": {"index": worst[0], "why": "largest max Q-alpha", **figures(worst[2]), "end_s": number(
                worst[2].end_s), "values": {k: [number(x) for x in v] for k, v in worst[1].items()}},
            "flights": [{"index": i, **figures(f), "end_s": number(f.end_s),
                         "values": {k: [number(x) for x in v] for k, v in values.items()}}
                        for i, values, f in flights]}
