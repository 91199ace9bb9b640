"""The one progress bar of the command line (rich), on stderr.

Shown only when stderr is a terminal, unless asked otherwise (``enabled``; the commands'
``--no-progress``), so piped or logged output never holds bar redraws; stdout keeps the
results alone.
"""

from __future__ import annotations

import sys

__all__ = ["progress_bar", "progress_enabled"]


def progress_enabled(no_progress: bool = False) -> bool:
    """True when a bar should be drawn: stderr is a terminal and ``--no-progress`` not
    given."""
    return not no_progress and sys.stderr.isatty()


def progress_bar(label: str, total: float, *, completed: float = 0.0, unit: str = "",
                 enabled: bool | None = None, transient: bool = False):
    """A ``(rich.progress.Progress, task id)`` pair: ``label``, bar, ``done/total``
    (``unit="s"``: simulated seconds, else a count of ``unit``), elapsed time and ETA.
    Use the bar as a context manager, then ``bar.update(task, completed=x)`` or
    ``bar.advance(task, n)``. ``enabled`` defaults to :func:`progress_enabled`."""
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    enabled = progress_enabled() if enabled is None else enabled
    count = ([TextColumn("{task.completed:.1f}/{task.total:.1f} s")] if unit == "s"
             else [MofNCompleteColumn(), TextColumn(unit)])
    bar = Progress(TextColumn("{task.description}"), BarColumn(), *count,
                   TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
                   console=Console(stderr=True), disable=not enabled, transient=transient)
    task = bar.add_task(label, total=total)
    bar.update(task, completed=completed)  # a float (add_task's type says int)
    return bar, task
