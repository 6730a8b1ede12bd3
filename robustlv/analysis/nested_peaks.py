"""The robust-stability and robust-performance sweeps made consistent, as the analysis has used them.

The mu logic is :mod:`robustlv.mu.nested` (``mu_RS(M11(j w)) <= mu_RP(M(j w))`` at every frequency); its
functions are importable from here under their names of :mod:`robustlv.mu`.
"""

from robustlv.mu import nested_sweeps, padded_delta, ray_seeded_sweep, with_frequencies

__all__ = ["nested_sweeps", "padded_delta", "ray_seeded_sweep", "with_frequencies"]
