"""Monte Carlo dispersions in the frequency domain, beside mu.

Each slice's uncertain parameters are drawn inside their ranges (:mod:`.draws`), the vehicle rebuilt and flown by
the nominal FCS for each sample (:mod:`.sample`), and per axis the unstable samples, the margin percentiles, the
worst sample and the mu certificate tried on the samples are written to ``montecarlo.json``
(:mod:`.statistics`, :mod:`.summary`, :mod:`.run`), with histograms and a margin scatter (:mod:`.plots`).
"""

from robustlv.montecarlo.run import JSON_FILE, MonteCarloRun, run_montecarlo
from robustlv.montecarlo.sample import FIGURES, SampleOutcome, sample_batch

__all__ = ["FIGURES", "JSON_FILE", "MonteCarloRun", "SampleOutcome", "run_montecarlo", "sample_batch"]
