"""The console around a long batch of runs (`workcell sweep`, `workcell compare`): a progress bar
of runs done / total with the elapsed and the estimated remaining time, and SIGTERM taken as
Ctrl-C so a batch stopped by `kill` or a batch system stops its workers and says how to resume.
"""

from __future__ import annotations

import contextlib
import signal
import sys
from typing import Iterator

# Rich's window for the speed behind the time remaining, s: the whole night, so the estimate is
# the mean over every point finished since the start, not over the last half minute's few.
PROGRESS_SPEED_WINDOW_S = 24 * 3600.0


class Progress:
    """A rich progress bar of finished runs on a terminal's stderr (nothing otherwise): runs
    done / total, elapsed and estimated remaining time. `console`: draw there, terminal or not."""

    def __init__(self, label: str, quiet: bool, console: object | None = None) -> None:
        self.bar = None
        if not quiet and (console is not None or sys.stderr.isatty()):
            from rich.progress import BarColumn, MofNCompleteColumn
            from rich.progress import Progress as RichProgress
            from rich.progress import TextColumn, TimeElapsedColumn, TimeRemainingColumn
            self.bar = RichProgress(TextColumn("{task.description}"), BarColumn(),
                                    MofNCompleteColumn(), TimeElapsedColumn(),
                                    TextColumn("eta"), TimeRemainingColumn(), transient=True,
                                    console=console,
                                    speed_estimate_period=PROGRESS_SPEED_WINDOW_S)
            self.task = self.bar.add_task(label, total=None)

    def __enter__(self) -> "Progress":
        if self.bar is not None:
            self.bar.start()
        return self

    def __exit__(self, *exc: object) -> None:
        if self.bar is not None:
            self.bar.stop()

    def done(self, done: int, total: int) -> None:
        if self.bar is not None:
            self.bar.update(self.task, completed=done, total=total)

    def resume(self, done: int, total: int) -> None:
        """Points done before this run (a journal's): done, but no part of the speed."""
        if self.bar is not None:
            self.bar.reset(self.task, total=total, completed=done)


@contextlib.contextmanager
def terminate_as_interrupt() -> Iterator[None]:
    """SIGTERM (`kill`, a batch system's time limit) stops a sweep as Ctrl-C does: its workers
    are stopped and the journal says how to resume, instead of dying with workers left running."""
    def interrupt(signum: int, frame: object) -> None:
        raise KeyboardInterrupt
    try:
        previous = signal.signal(signal.SIGTERM, interrupt)
    except ValueError:   # not the main thread: leave SIGTERM as it is
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
