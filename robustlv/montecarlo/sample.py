"""One Monte Carlo sample: the vehicle rebuilt at drawn parameters, flown by the nominal FCS, its stability and
margins.

For each sample the axis's parameters are drawn (:mod:`robustlv.montecarlo.draws`), the others left at nominal,
as the mu analysis of the axis and its region check perturb them. The rebuilt (non-LFT) vehicle's closed loop
gives the stability (:meth:`robustlv.analysis.Rebuilder.largest_pole_real_of`: stable when every pole has a
negative real part); the same rebuilt vehicle, with the nominal mixing, actuators and flight control system,
gives the full-loop classical margins and the disk margins of the axis's loops as
:func:`robustlv.analysis.axis_margins` reads them (:func:`sample_margins`: the rigid figures and the disk margin
of the loops broken together, what a sample keeps). The loops are upper LFTs of the rebuilt vehicle's matrices
around channels built once per slice (:mod:`robustlv.montecarlo.loops`); :func:`flown_by_nominal_fcs` is the
straightforward path (the rebuilt vehicle assembled and broken by signal names) the tests hold them to. A batch
of samples is one runner task.
"""

import dataclasses
from collections.abc import Sequence

import numpy as np

from robustlv.analysis.disk import response_disk_margin
from robustlv.analysis.loop import control_layer_close
from robustlv.analysis.margins import rigid_figures
from robustlv.analysis.rebuilt import Rebuilder
from robustlv.control.plant import analysis_vehicle, assemble_plant
from robustlv.control.slice_analysis import slice_loops
from robustlv.data import SliceDataset
from robustlv.data.design import MarginRequirements
from robustlv.montecarlo.draws import draw_sample
from robustlv.montecarlo.loops import AxisLoops, PerturbedLoops
from robustlv.uncertainty import dataset_at, parameter_ranges

FIGURES = ("gain_low_db", "gain_high_db", "phase_deg", "disk_alpha", "disk_phase_deg")
"""The margins of a sample, in the order of :class:`SampleOutcome`'s fields."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class SampleOutcome:
    """One sample of one axis.

    Attributes
    ----------
    index : int
        Its number in the run (0 to samples - 1).
    deltas : dict
        Parameter name to normalised delta (the axis's parameters).
    max_pole_real : float
        Largest real part of the rebuilt closed loop's poles (1/s).
    gain_low_db : float
        Low-frequency (aerodynamic) gain margin, the weakest (nearest 0 dB) of the axis's loops; -inf: none.
    gain_high_db : float
        High-frequency rigid gain margin, the smallest of the axis's loops; +inf: none.
    phase_deg : float
        Rigid phase margin, the smallest of the axis's loops.
    disk_alpha, disk_phase_deg : float
        Disk margin of the axis's loops broken together (the single loop for pitch) and the phase it guarantees.
    """

    index: int
    deltas: dict
    max_pole_real: float
    gain_low_db: float
    gain_high_db: float
    phase_deg: float
    disk_alpha: float
    disk_phase_deg: float

    @property
    def stable(self) -> bool:
        """Every pole of the rebuilt closed loop in the open left half-plane."""
        return self.max_pole_real < 0.0

    def figure(self, name: str) -> float:
        """One of :data:`FIGURES`."""
        return getattr(self, name)


def flown_by_nominal_fcs(loops, dataset):
    """The control layer ``loops`` (:class:`robustlv.control.slice_analysis.SliceLoops`) of the nominal slice
    with the vehicle of ``dataset`` (a perturbed copy) in place of its own: the nominal law, FCS, mixing and
    actuators. The straightforward path to a sample's loops, which :class:`SampleEvaluator` replaces by LFTs
    (tests/test_montecarlo_fast_path.py and tests/benchmarks/bench_scale.py compare the two)."""
    vehicle = analysis_vehicle(dataset)
    rigid = analysis_vehicle(dataset, slosh=False, flex=False)
    return dataclasses.replace(loops, vehicle=vehicle, plant=assemble_plant(vehicle, loops.mixing, loops.actuators),
                               rigid_plant=assemble_plant(rigid, loops.mixing, loops.actuators))


@dataclasses.dataclass(frozen=True, kw_only=True)
class SampleMargins:
    """The margins a sample keeps (:class:`SampleOutcome`'s), read as :func:`robustlv.analysis.axis_margins`
    reads them: the weakest rigid figures of the axis's loops (:func:`robustlv.analysis.margins.rigid_figures`)
    and the disk margin of the loops broken together, on the grid of every loop's modes."""

    gain_low_db: float
    gain_high_db: float
    phase_deg: float
    disk_alpha: float
    disk_phase_deg: float


def sample_margins(loops: AxisLoops, dataset: SliceDataset, requirements: MarginRequirements) -> SampleMargins:
    """:class:`SampleMargins` of an axis's broken loops ``loops`` (:class:`robustlv.montecarlo.loops.AxisLoops`)
    of the vehicle of ``dataset``, without what a sample does not keep (mode margins, Nichols entries, delay margin,
    loop-at-a-time disk margins of a multi-loop axis)."""
    figures = [rigid_figures(loops.loops[d], loops.rigid[d], dataset, d) for d in loops.loops]
    disk = response_disk_margin(loops.multiloop_response, np.unique(np.concatenate([f.omega for f in figures])),
                                skew=requirements.disk_skew, name="+".join(loops.loops))
    return SampleMargins(gain_low_db=max(f.gain_low_db for f in figures),
                         gain_high_db=min(f.gain_high_db for f in figures),
                         phase_deg=min(f.phase_deg for f in figures), disk_alpha=disk.alpha,
                         disk_phase_deg=disk.phase_deg)


class SampleEvaluator:
    """Evaluates samples of one slice and axis: ``evaluator(index) -> SampleOutcome``.

    What does not depend on the sample is built once: the nominal control layer, the rebuilt closed loop's channel
    (:class:`robustlv.analysis.Rebuilder`) and the broken loops' (:class:`robustlv.montecarlo.loops.PerturbedLoops`).
    Per sample the dataset is perturbed and its vehicle built once, with and without slosh and flex.

    Parameters
    ----------
    dataset : SliceDataset
        With its uncertainty set and control design loaded.
    axis : {"pitch", "lateral"}
    names : sequence of str
        The axis's uncertain parameters (those the mu analysis of the axis perturbs).
    seed : int
    scale_uncertainty : float
        Factor on every variation of the set.
    """

    def __init__(self, dataset, axis, names, seed, scale_uncertainty):
        self.dataset, self.axis, self.seed = dataset, axis, seed
        uncertainty = dataset.uncertainty_set.scaled(scale_uncertainty)
        self.parameters = parameter_ranges(dataset, uncertainty)
        specs = {s.name: s for s in uncertainty.parameters}
        self.drawn = [p for p in self.parameters if p.name in set(names)]
        self.specs = [specs[p.name] for p in self.drawn]
        self.loops = slice_loops(dataset)
        self.requirements = dataset.control_design.requirements
        self.rebuild = Rebuilder(dataset, self.parameters, close=control_layer_close(dataset, loops=self.loops))
        self.broken = PerturbedLoops(dataset, self.loops, axis)

    def deltas(self, index):
        """The draw of sample ``index``."""
        return draw_sample(self.specs, self.drawn, self.seed, self.dataset.name, self.axis, index)

    def __call__(self, index):
        deltas = self.deltas(index)
        perturbed = dataset_at(self.dataset, self.parameters, deltas)
        vehicle = analysis_vehicle(perturbed)
        margins = sample_margins(self.broken.at(vehicle, analysis_vehicle(perturbed, slosh=False, flex=False)),
                                 perturbed, self.requirements)
        return SampleOutcome(index=index, deltas=deltas, max_pole_real=self.rebuild.largest_pole_real_of(vehicle),
                             **dataclasses.asdict(margins))


def sample_batch(dataset: SliceDataset, axis: str, names: Sequence[str], seed: int, scale_uncertainty: float,
                 start: int, stop: int) -> tuple[SampleOutcome, ...]:
    """Samples ``start`` to ``stop - 1`` of one slice and axis (a runner task): a tuple of :class:`SampleOutcome`."""
    evaluate = SampleEvaluator(dataset, axis, names, seed, scale_uncertainty)
    return tuple(evaluate(index) for index in range(start, stop))
