"""Loop analysis of one slice: rigid margins, closed-loop stability with slosh and flex, mode peaks, gust
sensitivity."""

from __future__ import annotations

import dataclasses
import os
import pathlib
from collections.abc import Sequence

import control
import numpy as np

from robustlv.control.analysis_law import analysis_law
from robustlv.control.fcs import FlightControlLaw, flight_control_system
from robustlv.control.gust import gust_sensitivity
from robustlv.control.loops import break_loop, break_loops, join
from robustlv.control.margins import loop_margins
from robustlv.control.modes import mode_peaks, slosh_damping
from robustlv.control.plant import actuator_system, analysis_vehicle, assemble_plant, mixing_system, rigid_vehicle
from robustlv.control.plots import plot_bode, plot_gust_sensitivity, plot_nichols, plot_nyquist, plot_time_response
from robustlv.control.responses import attitude_step_response, gust_response
from robustlv.data.slice import SliceDataset

COMMANDS = ("phi_cmd", "theta_cmd", "psi_cmd")


@dataclasses.dataclass(frozen=True)
class SliceLoops:
    """The control layer of one slice, built once and reused by every analysis and plot of the slice.

    Attributes
    ----------
    law : FlightControlLaw
    fcs : control.StateSpace
    vehicle : control.StateSpace
        The analysis vehicle (:func:`robustlv.control.plant.analysis_vehicle`: slosh, flex, tail-wags-dog).
    mixing, actuators : control.StateSpace
        The slice's mixing logic and actuators.
    plant, rigid_plant : control.StateSpace
        With slosh and flex, and without (the rigid-body margins), both with actuators and mixing.
    """

    law: object
    fcs: object
    vehicle: object
    mixing: object
    actuators: object
    plant: object
    rigid_plant: object

    @property
    def demands(self) -> tuple[str, ...]:
        """The acceleration demands of the FCS, in roll, pitch, yaw order."""
        return tuple(d for d in ("roll", "pitch", "yaw") if d in self.fcs.output_labels)

    def close(self, vehicle: control.StateSpace, *, extra_inputs: Sequence[str] = (), extra_outputs: Sequence[str] = (),
          outputs: Sequence[str] = ()) -> control.StateSpace:
        """The FCS, mixing and actuators of the slice closed around another vehicle model (e.g. one with
        uncertainty wires), as :func:`robustlv.control.loops.close_loop` with the slice's own law: inputs the
        commands, ``gust`` and ``extra_inputs``, outputs ``outputs`` + ``extra_outputs``."""
        plant = assemble_plant(vehicle, self.mixing, self.actuators)
        commands = [c for c in COMMANDS if c in self.fcs.input_labels]
        return join(plant, self.fcs, inputs=[*commands, "gust", *extra_inputs], outputs=[*outputs, *extra_outputs])

    def broken_loops(self, demands: Sequence[str], *, rigid: bool = False) -> control.StateSpace:
        """Loop transfer matrix broken at all of ``demands`` at once (:func:`robustlv.control.loops.break_loops`)."""
        return break_loops(self.rigid_plant if rigid else self.plant, self.fcs, list(demands))

    def closed_loop(self, *, rigid: bool = False, outputs: Sequence[str] | None = None) -> control.StateSpace:
        """Closed loop from the commands and ``gust`` to ``outputs`` (default rigid states, gimbals, demands)."""
        plant = self.rigid_plant if rigid else self.plant
        if outputs is None:
            gimbals = [y for y in plant.output_labels if y.startswith(("dy_", "dz_"))]
            outputs = ["phi", "theta", "psi", "p", "q", "r", "alpha", "beta", "qalpha", "qbeta", *gimbals,
                       "roll", "pitch", "yaw"]
        inputs = [c for c in COMMANDS if c in self.fcs.input_labels] + ["gust"]
        return join(plant, self.fcs, inputs=inputs, outputs=outputs)

    def broken_loop(self, demand: str, *, rigid: bool = False) -> control.StateSpace:
        """Loop transfer broken at ``demand`` (:func:`robustlv.control.loops.break_loop`)."""
        return break_loop(self.rigid_plant if rigid else self.plant, self.fcs, demand)


def slice_loops(dataset: SliceDataset, *, law: FlightControlLaw | None = None) -> SliceLoops:
    """Build :class:`SliceLoops` for a slice from its datasets (vehicle with tail-wags-dog, actuators, mixing)."""
    law = analysis_law(dataset, rigid=rigid_vehicle(dataset)) if law is None else law
    mixing, actuators = mixing_system(dataset), actuator_system(dataset)
    vehicle = analysis_vehicle(dataset)
    return SliceLoops(law=law, fcs=flight_control_system(law), vehicle=vehicle, mixing=mixing, actuators=actuators,
                      plant=assemble_plant(vehicle, mixing, actuators),
                      rigid_plant=assemble_plant(analysis_vehicle(dataset, slosh=False, flex=False), mixing, actuators))


@dataclasses.dataclass(frozen=True)
class SliceAnalysis:
    """Stability and performance figures of one slice.

    Attributes
    ----------
    rigid_margins : dict
        Demand name to :class:`~robustlv.control.margins.LoopMargins` of the rigid loop (the margins of the
        loops with slosh and flex, their modes and exclusion-zone entries are
        :func:`robustlv.analysis.margins.axis_margins`).
    max_real_pole : float
        Largest real part of the closed-loop poles with slosh and flex (1/s); negative: stable.
    mode_peaks : dict
        Demand name to :class:`~robustlv.control.modes.ModePeak` tuple.
    slosh : tuple of SloshDamping
    gust_peak : float
        Peak over frequency of the scaled gust sensitivity (1: the allowed dispersion); 0 without aerodynamics.
    """

    rigid_margins: dict
    max_real_pole: float
    mode_peaks: dict
    slosh: tuple
    gust_peak: float


def analyse_loops(dataset: SliceDataset, *, loops: SliceLoops | None = None) -> SliceAnalysis:
    """Rigid margins, stability, mode peaks, slosh damping and gust sensitivity of a slice's design."""
    loops = slice_loops(dataset) if loops is None else loops
    demands = loops.demands
    closed = loops.closed_loop()
    broken = {d: loops.broken_loop(d) for d in demands}
    _, sigma = gust_sensitivity(closed, dataset) if dataset.flight.qbar_psf > 0 else (None, [0.0])
    return SliceAnalysis(
        rigid_margins={d: loop_margins(loops.broken_loop(d, rigid=True)) for d in demands},
        max_real_pole=float(np.max(np.linalg.eigvals(np.asarray(closed.A)).real)),
        mode_peaks={d: mode_peaks(broken[d], dataset) for d in demands},
        slosh=slosh_damping(closed, dataset),
        gust_peak=float(np.max(sigma)))


def write_slice_plots(dataset: SliceDataset, folder: str | os.PathLike[str], *,
                      loops: SliceLoops | None = None) -> list[pathlib.Path]:
    """Bode, Nichols and Nyquist plots of each broken loop, gust sensitivity and time responses, as PNG files.

    Returns
    -------
    list of pathlib.Path
        The files written, named ``<slice>_<what>.png``.
    """
    loops = slice_loops(dataset) if loops is None else loops
    folder = pathlib.Path(folder)
    name = dataset.name
    files = []
    for demand in [d for d in ("roll", "pitch", "yaw") if d in loops.fcs.output_labels]:
        loop = loops.broken_loop(demand)
        files.append(plot_bode(loop, folder / f"{name}_{demand}_bode.png", title=f"{name} {demand} loop"))
        files.append(plot_nichols(loop, folder / f"{name}_{demand}_nichols.png", title=f"{name} {demand} loop"))
        files.append(plot_nyquist(loop, folder / f"{name}_{demand}_nyquist.png", title=f"{name} {demand} loop"))
    closed = loops.closed_loop()
    if dataset.flight.qbar_psf > 0:
        omega, sigma = gust_sensitivity(closed, dataset)
        files.append(plot_gust_sensitivity(omega, sigma, folder / f"{name}_gust_sensitivity.png",
                                           title=f"{name} gust sensitivity"))
    gimbals = tuple(y for y in closed.output_labels if y in ("dy_1", "dz_1"))
    angles = ("phi", "theta", "psi", "alpha", "beta") + gimbals
    step = attitude_step_response(closed)
    files.append(plot_time_response(step, folder / f"{name}_step.png", signals=[("phi", "theta", "psi"), gimbals],
                                    degrees=angles, title=f"{name}: 1 deg roll, pitch and yaw commands"))
    gust = gust_response(closed)
    incidences = ("qalpha", "qbeta") if dataset.flight.qbar_psf > 0 else ("alpha", "beta")
    scales = {q: (1.0 / dataset.flight.qbar_psf, f"{q[1:]} aerodynamic") for q in ("qalpha", "qbeta")
              if dataset.flight.qbar_psf > 0}
    files.append(plot_time_response(gust, folder / f"{name}_gust.png",
                                    signals=[incidences, ("phi", "theta", "psi"), gimbals],
                                    degrees=angles + ("qalpha", "qbeta"), scales=scales,
                                    title=f"{name}: 30 ft/s wind-gust pulse"))
    return files
