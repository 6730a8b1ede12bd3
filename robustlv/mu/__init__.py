"""Structured singular value (mu): block structures, certified bounds, sweeps.

Pure numerics on matrices and frequency responses; imports nothing else of
robustlv.
"""

from robustlv.mu.blocks import BlockStructure, ComplexFull, ComplexScalar, RealScalar
from robustlv.mu.bounds import MuBounds, mu
from robustlv.mu.effort import EFFORTS, Effort
from robustlv.mu.errors import MuError
from robustlv.mu.frequency_response import frequency_response
from robustlv.mu.lower_ray import RayBound, ray_lower_bound
from robustlv.mu.nested import nested_sweeps, padded_delta, ray_seeded_sweep, with_frequencies
from robustlv.mu.options import MuOptions
from robustlv.mu.stability import unstable_poles
from robustlv.mu.sweep import MuSweep, mu_sweep
from robustlv.mu.upper_box import BoxCertificate, box_certificate

__all__ = [
    "BlockStructure", "ComplexFull", "ComplexScalar", "RealScalar",
    "MuBounds", "mu", "MuError", "frequency_response", "MuOptions", "Effort", "EFFORTS", "MuSweep", "mu_sweep",
    "RayBound", "ray_lower_bound", "BoxCertificate", "box_certificate", "unstable_poles",
    "nested_sweeps", "padded_delta", "ray_seeded_sweep", "with_frequencies",
]
