"""IFL parameter-uncertainty models: one-at-a-time perturbations as normalised wires, LFTs, axes.

Reference document, sections 4.1-4.2 and 4.5. :func:`extract_ifl` builds the
nominal vehicle model and the models at several levels of each parameter,
realises the exact rational dependence (:mod:`.rational`) as wires
``wp_<param>[k]`` / ``zp_<param>[k]`` and returns an :class:`IflModel` holding the augmented plant; :mod:`.axes`
assigns every wire to the pitch or the lateral analysis; :mod:`.lft` closes
wires or loops with names kept.
"""

from robustlv.uncertainty.axes import AXES, COUPLED, LATERAL, PITCH, entry_axes, signal_axes
from robustlv.uncertainty.ifl import (
                                      INDEPENDENT,
                                      REPEATED,
                                      DeltaBlock,
                                      IflModel,
                                      ParameterUncertainty,
                                      augmented_plant,
                                      dataset_at,
                                      extract_ifl,
                                      field_unit,
                                      parameter_ranges,
                                      perturbed_model,
)
from robustlv.uncertainty.lft import lower_lft, upper_lft
from robustlv.uncertainty.named import named_ss, scaled_channels, stacked, subsystem

__all__ = [
    "AXES", "COUPLED", "DeltaBlock", "INDEPENDENT", "IflModel", "LATERAL", "PITCH", "ParameterUncertainty",
    "REPEATED", "augmented_plant", "dataset_at", "entry_axes", "extract_ifl", "field_unit", "lower_lft",
    "named_ss", "parameter_ranges", "perturbed_model", "scaled_channels", "signal_axes", "stacked", "subsystem",
    "upper_lft",
]
