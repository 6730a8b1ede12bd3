"""A progress bar on a terminal (``[#####.....] 5/13 slices, running T100, T120``); nothing otherwise."""

import os
import sys

WIDTH = 30


class Progress:
    """Counts finished tasks and names those in work, on ``stream`` (default stderr) when it is a terminal and
    the ``CI`` environment variable is not set; silent otherwise."""

    def __init__(self, total, unit="slices", stream=None):
        self.total, self.unit, self.done = total, unit, 0
        self.stream = sys.stderr if stream is None else stream
        self.active = total > 0 and self.stream.isatty() and not os.environ.get("CI")

    def show(self, working):
        """Redraw the bar, naming the tasks in ``working`` (labels)."""
        if not self.active:
            return
        filled = int(WIDTH * self.done / self.total)
        names = ", ".join(list(working)[:4]) + (", ..." if len(working) > 4 else "")
        doing = f", running {names}" if names else ""
        self.stream.write(f"\r\x1b[K[{'#' * filled}{'.' * (WIDTH - filled)}] {self.done}/{self.total} "
                          f"{self.unit}{doing}")
        if self.done == self.total:
            self.stream.write("\n")
        self.stream.flush()

    def finished(self, working=()):
        """One more task done; ``working`` are the tasks still in work."""
        self.done += 1
        self.show(working)
