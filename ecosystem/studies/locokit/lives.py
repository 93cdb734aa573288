"""Independent pieces of the LocoKit experiments (robot lives, leg optimizations), spread over
worker processes, with progress counted in steps as they happen.

A :class:`Job` is one independent piece of work: a module-level function, its keyword arguments
and how many *steps* it takes (reward windows of a robot's life, or iterations of a leg
optimization). :func:`run_jobs` runs a list of them, in this process (``executor=None``) or on an
executor of :mod:`ecosystem.runs.executors`, and returns their results in the list's order.
Every job carries its own seed, so the results are the same whatever the number of workers.

Progress: each job's function takes an ``on_step`` keyword (a callable it calls after every step).
In this process that is a counter; in worker processes it puts into a queue of a
``multiprocessing`` manager that this process drains while it waits, so a bar moves with every
window wherever the windows run.
"""

from __future__ import annotations

import multiprocessing
import queue
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future
from dataclasses import dataclass, field
from functools import partial
from typing import Any

from ecosystem.runs.executors import safe_start_method

StepCallback = Callable[[], None]
"""Called by a job after each of its steps."""

Progress = Callable[[int, int], None]
"""``progress(done, total)``: steps done so far of all jobs, and how many there are."""

POLL_S = 0.2
"""How often (s) the waiting process looks at the worker's step queue."""


@dataclass(frozen=True, kw_only=True)
class Job:
    """One independent piece of work: ``function(**kwargs, on_step=...)``, ``steps`` long."""

    function: Callable[..., Any]
    kwargs: dict[str, Any] = field(default_factory=dict)
    steps: int = 1


def run_jobs(
    jobs: Sequence[Job], *, executor: Executor | None = None, progress: Progress | None = None,
) -> list[Any]:
    """The results of ``jobs`` in order; ``progress(done, total)`` after every step."""
    counter = _Counter(sum(job.steps for job in jobs), progress)
    if executor is None:
        return [job.function(**job.kwargs, on_step=counter.step) for job in jobs]
    with multiprocessing.get_context(safe_start_method()).Manager() as manager:
        steps: Any = manager.Queue()
        futures = [
            executor.submit(job.function, **job.kwargs, on_step=partial(steps.put, 1))
            for job in jobs
        ]
        while not all(future.done() for future in futures):
            _drain(steps, counter, timeout_s=POLL_S)
        _drain(steps, counter, timeout_s=0.0)
        return [_result(future) for future in futures]


class _Counter:
    def __init__(self, total: int, progress: Progress | None) -> None:
        self.done, self.total, self._progress = 0, total, progress
        if progress is not None:
            progress(0, total)

    def step(self) -> None:
        self.done = min(self.done + 1, self.total)
        if self._progress is not None:
            self._progress(self.done, self.total)


def _drain(steps: Any, counter: _Counter, *, timeout_s: float) -> None:
    """Count every step in the queue; wait up to ``timeout_s`` for the first."""
    try:
        steps.get(timeout=timeout_s) if timeout_s > 0 else steps.get_nowait()
    except queue.Empty:
        return
    counter.step()
    while True:
        try:
            steps.get_nowait()
        except queue.Empty:
            return
        counter.step()


def _result(future: Future[Any]) -> Any:
    return future.result()


__all__ = ["Job", "Progress", "StepCallback", "run_jobs"]
