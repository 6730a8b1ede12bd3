"""The broken loops of one axis around vehicles rebuilt at drawn parameters, as upper LFTs built once per slice.

Breaking a loop by signal names (:func:`robustlv.control.loops.break_loops`) costs more than the margins read from
it, and the rebuilt vehicle differs from the nominal one only in its matrices. So, as
:class:`robustlv.analysis.Rebuilder` does for the closed loop, each broken loop is built once around the nominal
vehicle with a full matrix channel (:func:`robustlv.analysis.rebuilt.with_channel`: inputs ``w`` into the state
derivatives and outputs, outputs ``z = [x; u]``), and with ``dP = [A B; C D](rebuilt) - [A B; C D](nominal)``
the loop of a rebuilt vehicle is the exact upper LFT

    L(rebuilt) = F_u(L_with_channel, dP)

(:func:`robustlv.uncertainty.upper_lft`, partitioned once per loop: :class:`robustlv.uncertainty.lft.UpperLft`):
the same matrices, to rounding, as assembling the rebuilt vehicle with the nominal mixing and actuators and breaking
it again (:func:`robustlv.montecarlo.sample.flown_by_nominal_fcs`), with the same state names. The rigid loops
(without slosh and flex) get their own channel around the nominal rigid vehicle.
"""

import dataclasses

import control

from robustlv.analysis.margins import AXIS_DEMANDS
from robustlv.analysis.rebuilt import with_channel
from robustlv.control.loops import break_loops
from robustlv.control.plant import analysis_vehicle, assemble_plant
from robustlv.uncertainty import stacked
from robustlv.uncertainty.lft import UpperLft


@dataclasses.dataclass(frozen=True, kw_only=True)
class AxisLoops:
    """The broken loops of one axis for one vehicle.

    Attributes
    ----------
    loops, rigid : dict
        Demand to its loop broken alone (the others closed), with slosh and flex and without.
    multiloop : control.StateSpace
        The axis's loops broken together (the single loop for pitch).
    """

    loops: dict
    rigid: dict
    multiloop: control.StateSpace


class _Channelled:
    """One vehicle's nominal model with its channel, and the loops broken around it."""

    def __init__(self, nominal, loops, groups):
        self.nominal = stacked(nominal)
        plant, self.w, self.z = with_channel(nominal)
        plant = assemble_plant(plant, loops.mixing, loops.actuators)
        self.broken = {group: UpperLft(break_loops(plant, loops.fcs, list(group), name=f"{'+'.join(group)}_loop",
                                                   extra_inputs=self.w, extra_outputs=self.z), self.w, self.z)
                       for group in groups}

    def at(self, model):
        change = stacked(model) - self.nominal
        return {group: loop(change) for group, loop in self.broken.items()}


class PerturbedLoops:
    """The broken loops of ``axis`` of a slice's control layer ``loops``
    (:class:`robustlv.control.slice_analysis.SliceLoops`) around rebuilt vehicles:
    ``perturbed.at(vehicle, rigid_vehicle) -> AxisLoops``, with ``vehicle`` and ``rigid_vehicle`` the analysis
    vehicle of the perturbed dataset with and without slosh and flex
    (:func:`robustlv.control.plant.analysis_vehicle`)."""

    def __init__(self, dataset, loops, axis):
        self.demands = tuple(d for d in AXIS_DEMANDS[axis] if d in loops.demands)
        singles = [(d,) for d in self.demands]
        self._full = _Channelled(analysis_vehicle(dataset), loops, [*singles, self.demands])
        self._rigid = _Channelled(analysis_vehicle(dataset, slosh=False, flex=False), loops, singles)

    def at(self, vehicle: control.StateSpace, rigid_vehicle: control.StateSpace) -> AxisLoops:
        full, rigid = self._full.at(vehicle), self._rigid.at(rigid_vehicle)
        return AxisLoops(loops={d: full[(d,)] for d in self.demands}, rigid={d: rigid[(d,)] for d in self.demands},
                         multiloop=full[self.demands])
