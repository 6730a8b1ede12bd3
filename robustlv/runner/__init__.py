"""Running independent tasks (slices, samples) on Dask, with a content-addressed cache and progress.

A task is a pure function of its arguments (any seed is one of them), so its
value is the same in this process, on a local cluster or on a remote worker.
The runner computes nothing itself: it looks tasks up in the cache, sends the
others to ``dask.distributed`` and stores what comes back.
"""

from robustlv.runner.cache import ResultCache, default_cache_folder
from robustlv.runner.engine import Outcome, Task, run_tasks
from robustlv.runner.key import code_version, content_key
from robustlv.runner.progress import Progress

__all__ = ["Outcome", "Progress", "ResultCache", "Task", "code_version", "content_key", "default_cache_folder",
           "run_tasks"]
