"""Writing a report folder: ``index.html``, one ``<slice>.html`` per slice and ``summary.json``."""

import dataclasses
import json
import pathlib

from robustlv import __version__
from robustlv.data import load_case, write_atomic
from robustlv.errors import RobustlvError
from robustlv.report.evaluate import REPORT_POINTS
from robustlv.report.index_page import index_page
from robustlv.report.run import slice_runs


def select_slices(case, names):
    """The slices to run: ``names`` (validated against the case, with a did-you-mean) or all of them."""
    if not names:
        return case.slice_names
    for name in names:
        case.slice(name)
    return [n for n in case.slice_names if n in names]


def prepare_folder(out):
    """Create the output folder (and parents) and make sure it can be written, before any work is done."""
    out = pathlib.Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".robustlv-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise RobustlvError(f"{out}: found a folder that cannot be written ({exc.strerror or exc}); expected a "
                            "writable output folder (--out DIR).") from None
    return out


@dataclasses.dataclass(frozen=True)
class WrittenReport:
    """A report folder just written: its ``summary`` (as in ``summary.json``), the
    :class:`robustlv.report.run.SliceResult` of each slice (``results``, in case order) and the slices whose
    results were read from the cache (``from_cache``). The files do not say which: a report is the same, byte
    for byte, whether its slices were computed or read."""

    summary: dict
    results: tuple
    from_cache: tuple


def make_report(case_path, out, *, slices=None, scale_uncertainty=1.0, workers=None, points=REPORT_POINTS,
                scheduler=None, cache=None):
    """Analyse the case's slices and write the report into folder ``out``; return a :class:`WrittenReport`.

    ``workers``, ``scheduler`` and ``cache`` say where the slices run and where unchanged ones are read from
    (see :func:`robustlv.report.run.run_slices`).
    """
    case = load_case(case_path)
    names = select_slices(case, slices)
    out = prepare_folder(out)
    runs = slice_runs(case, names, scale_uncertainty=scale_uncertainty, workers=workers, points=points,
                      scheduler=scheduler, cache=cache)
    summaries = {}
    for result in (run.value for run in runs):
        summaries[result.name] = result.summary
        write_atomic(out / f"{result.name}.html", result.html)
    summary = {"case": case.name, "robustlv_version": __version__, "frequency_points": points,
               "slices": summaries}
    write_atomic(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    write_atomic(out / "index.html", index_page(case.name, summaries, __version__))
    return WrittenReport(summary=summary, results=tuple(run.value for run in runs),
                         from_cache=tuple(run.label for run in runs if run.from_cache))


def write_report(case_path, out, **options):
    """:func:`make_report`'s summary dict (the options are :func:`make_report`'s)."""
    return make_report(case_path, out, **options).summary
