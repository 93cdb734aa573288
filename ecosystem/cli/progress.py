"""The progress bar of the long-running commands: Rich, on stderr, so `--json` stdout stays pure."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any, Self


class StderrProgress:
    """``HEAD [bar] COUNT_LABEL done/total best B elapsed ETA remaining`` on stderr.

    ``head`` may use ``{task.fields[NAME]}`` for any of ``fields``; ``best`` is always a field.
    Subclasses translate their events into :meth:`show`.
    """

    def __init__(self, total: int, *, head: str, count_label: str = "", **fields: Any) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            ProgressColumn,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        columns: list[ProgressColumn | str] = [TextColumn(head), BarColumn()]
        if count_label:
            columns.append(TextColumn(count_label))
        columns += [
            MofNCompleteColumn(),
            TextColumn("best {task.fields[best]}"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
        ]
        self.progress = Progress(*columns, console=Console(file=sys.stderr))
        self.task = self.progress.add_task(head, total=total, best="-", **fields)

    def __enter__(self) -> Self:
        self.progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.progress.stop()

    def show(self, completed: int, **fields: Any) -> None:
        self.progress.update(self.task, completed=completed, **fields)


class FirstEventProgress:
    """A :class:`StderrProgress` made at the first event, when its total is known: nothing is
    shown for work refused before it starts. Use it as a context manager; subclasses call
    :meth:`bar` from their event handlers."""

    def __init__(self) -> None:
        self._bar: StderrProgress | None = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._bar is not None:
            self._bar.__exit__(*exc)

    def bar(self, make: Callable[[], StderrProgress]) -> StderrProgress:
        """The bar, made by ``make`` (and started) the first time."""
        if self._bar is None:
            self._bar = make()
            self._bar.__enter__()
        return self._bar
