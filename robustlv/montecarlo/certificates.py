"""What the mu analysis hands a Monte Carlo run: per slice and axis, the parameters it perturbs and its certified
robust-stability peak.

Either from the slices' analyses as this run makes them (:func:`from_slice_result`, a
``robustlv.report.run.SliceResult``) or from the ``summary.json`` of a report made at the same
uncertainty scale (:func:`from_summary`, ``robustlv montecarlo --mu FILE``). ``summary.json`` keeps 6
significant digits of ``rs.upper``; the region read from it is shrunk by ``SUMMARY_ROUNDING`` so that the
rounding never enlarges it. Only a bound certified on the whole frequency axis (``certified = "axis"``) is a
certificate; a bound that holds on the evaluated frequencies only (``"grid"``) certifies no region, and the axis
then has none.
"""

import dataclasses
import json
import math
import pathlib

from robustlv.errors import DatasetError
from robustlv.report.verdict import Check

AXIS_CERTIFIED = "axis"
"""A peak's ``certified`` value when its upper bound holds at every frequency."""
SUMMARY_ROUNDING = 1e-5
"""Relative amount added to a bound read from ``summary.json`` (more than its 6 digits' rounding)."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class AxisCertificate:
    """One axis of one slice as mu saw it.

    Attributes
    ----------
    axis : str
    parameters : tuple of str
        The uncertain parameters the axis's analysis perturbs (its own and coupled wires).
    rs_upper : float or None
        Upper bound of the robust-stability mu peak certified on the whole frequency axis (None: none).
    """

    axis: str
    parameters: tuple
    rs_upper: float | None


def from_slice_result(result):
    """The :class:`AxisCertificate` of each axis with parameters of a slice's
    ``robustlv.report.run.SliceResult`` (its ``summary`` names them, its rs checks hold the bounds)."""
    rs = {c.axis: c.upper for c in result.checks
          if isinstance(c, Check) and c.criterion == "rs" and c.certified == AXIS_CERTIFIED}
    return [AxisCertificate(axis=axis, parameters=tuple(entry["parameters"]), rs_upper=rs.get(axis))
            for axis, entry in result.summary["axes"].items() if entry["parameters"]]


@dataclasses.dataclass(frozen=True, kw_only=True)
class SliceCertificates:
    """The certificates of one slice, or why it has none (the analysis's error)."""

    name: str
    axes: tuple
    error: str | None


def from_summary(path, names, scale_uncertainty):
    """:class:`SliceCertificates` of ``names`` read from a report's ``summary.json`` at ``path``.

    A file that cannot be read, is not a report summary, lacks one of the slices or was made at another
    uncertainty scale is a :class:`robustlv.errors.DatasetError` naming what it holds and what was expected.
    """
    try:
        summary = json.loads(pathlib.Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise DatasetError(path, "", f"a file that cannot be read ({exc.strerror or exc})",
                           "the summary.json of a robustlv report (--mu FILE)") from None
    except ValueError as exc:
        raise DatasetError(path, "", f"text that is not JSON ({exc})", "the summary.json of a robustlv report") \
            from None
    slices = summary.get("slices") if isinstance(summary, dict) else None
    if not isinstance(slices, dict):
        raise DatasetError(path, "slices", "nothing", "a report summary's per-slice entries")
    out = []
    for name in names:
        entry = slices.get(name)
        if not isinstance(entry, dict):
            raise DatasetError(path, f"slices.{name}", "nothing",
                               f"the slice's entry (run robustlv report with --slices {name}, or leave --mu out)")
        if entry.get("error"):
            out.append(SliceCertificates(name=name, axes=(), error=entry["error"]))
            continue
        scale = entry.get("scale_uncertainty")
        if not isinstance(scale, (int, float)) or not math.isclose(scale, scale_uncertainty, rel_tol=1e-5):
            raise DatasetError(path, f"slices.{name}.scale_uncertainty", repr(scale),
                               f"{scale_uncertainty:g}, the --scale-uncertainty of this run (a certificate holds "
                               "for the scale it was computed at)")
        axes = []
        for axis, data in (entry.get("axes") or {}).items():
            try:
                parameters, upper = tuple(data["parameters"]), data["rs"]["upper"]
                if data["rs"].get("certified") != AXIS_CERTIFIED:
                    upper = None
            except (KeyError, TypeError):
                raise DatasetError(path, f"slices.{name}.axes.{axis}", "no rs.upper or parameters",
                                   "a report summary's axis entry") from None
            if parameters:
                axes.append(AxisCertificate(axis=axis, parameters=parameters,
                                            rs_upper=None if upper is None else float(upper) * (1 + SUMMARY_ROUNDING)))
        out.append(SliceCertificates(name=name, axes=tuple(axes), error=None))
    return out
