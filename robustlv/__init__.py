"""robustlv: launch-vehicle flight-control robustness analysis.

From time-slice vehicle datasets to linear models, LQR design, IFL
uncertainty models and mu-analysis, with reports and CI checks.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import robustlv.data.case

__version__ = "0.1.0"


def load_case(path: str | os.PathLike[str]) -> robustlv.data.case.Case:
    """Load a case folder (``case.toml`` and its datasets); see :func:`robustlv.data.load_case`."""
    from robustlv.data.case import load_case as _load_case

    return _load_case(path)


__all__ = ["__version__", "load_case"]
