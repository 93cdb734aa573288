"""A generation's lives spread over an executor's workers, in parts, longest work first.

Run whole, one task per life, the lives of a generation leave workers idle at its end: the last
life runs alone while the others wait for the next generation. So when lives run in parallel
each runs as a chain of parts (:func:`ecosystem.life.individual.live` with ``pause_at``), each
part half of the evaluations its life has left (:func:`next_pause`: parts shrink toward the
generation's end, where a long part would keep the others waiting), each in whichever worker is
free, and the next part to start is that of the life with the most work left (longest
processing time first):

* lives not started yet come first, the costliest by :func:`expected_cost` first;
* then the life whose remaining evaluations times the seconds per evaluation its earlier parts
  took (their ``wall_s``) is the largest.

At most one part per worker, plus one queued, is in flight (an executor's ``task_slots()``, as
the project's executors have it: :func:`slots_of`; an executor of unknown size gets every life's
next part at once, in that order). A chain of parts gives exactly the row of one uninterrupted
life, so only the order of the work depends on any of this, never a result. A part's checkpoint
is stored only when its life passed a multiple of ``execution.infancy_checkpoint_every``
evaluations since the last one stored.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.life.individual import Conception, DevelopedBody
from ecosystem.life.life_checkpoint import LifeCheckpoint

PartResult = IndividualRow | LifeCheckpoint
SubmitPart = Callable[[Conception, LifeCheckpoint | None, int | None], "Future[PartResult]"]
"""Starts the part of a life from a checkpoint (None: its start) up to ``pause_at`` evaluations
(None: to its end)."""


@runtime_checkable
class SizedExecutor(Protocol):
    """An executor that knows how many tasks are worth keeping in flight on it."""

    def task_slots(self) -> int | None: ...


def slots_of(executor: Executor) -> int | None:
    """The tasks worth keeping in flight on ``executor`` (None: unknown)."""
    return executor.task_slots() if isinstance(executor, SizedExecutor) else None


def expected_cost(conception: Conception) -> tuple[int, int]:
    """How costly the life of ``conception`` is expected to be: (active joints, modules) of its
    developed body (the development it was conceived with), (0, 0) for a body that does not
    develop or has no brain. The active joints predict a life's time best (rank correlation 0.80
    over the default run's lives, modules 0.66). Lives not started yet start in this order, the
    costliest first."""
    development = conception.development
    if not isinstance(development, DevelopedBody):
        return (0, 0)
    return (len(development.plan.active_joints), len(development.plan.modules))


def next_store_point(done: int, store_every: int) -> int | None:
    """The first multiple of ``store_every`` after ``done`` evaluations (None: 0, never)."""
    return (done // store_every + 1) * store_every if store_every > 0 else None


def next_pause(done: int, *, budget: int, store_every: int) -> int | None:
    """Where the part of a life that has ``done`` of its ``budget`` evaluations stops: after
    half of those left (rounded up; 12 go as 6, 3, 2, 1), or at the next multiple of
    ``store_every`` (0: none) if that comes first; None at the budget. A part ends at its
    learner's first checkpoint at or after this (a batch is never cut)."""
    pause = done + math.ceil((budget - done) / 2)
    store_point = next_store_point(done, store_every)
    if store_point is not None:
        pause = min(pause, store_point)
    return None if pause >= budget else pause


def passes_store_point(before: int, after: int, store_every: int) -> bool:
    """Whether going from ``before`` to ``after`` evaluations passes a multiple of
    ``store_every`` (0: never)."""
    return store_every > 0 and after // store_every > before // store_every


@dataclass(kw_only=True)
class _Life:
    """A life of the generation while its parts run."""

    conception: Conception
    order: int
    """Its place among the lives not started, costliest first."""
    resume: LifeCheckpoint | None
    stored_evaluations: int
    """Evaluations of its checkpoint in the store (0: none)."""
    running: bool = False

    @property
    def done(self) -> int:
        return self.resume.evaluations if self.resume is not None else 0

    def work_left_s(self, budget: int) -> float:
        """Expected seconds of work left (infinite before its first part: it has all of it)."""
        if self.resume is None:
            return math.inf
        return (budget - self.done) * self.resume.wall_s / self.resume.evaluations


@dataclass(frozen=True, kw_only=True)
class ParallelLives:
    """How a generation's lives run in parts: the infancy's ``budget`` of evaluations, the
    store's checkpoint interval ``store_every`` (0: none), and at most ``slots`` parts in
    flight (None: every life's next part at once)."""

    submit: SubmitPart
    budget: int
    store_every: int
    slots: int | None
    keep_checkpoint: Callable[[LifeCheckpoint], None]
    commit: Callable[[IndividualRow], None]

    def run(self, lives: Sequence[tuple[Conception, LifeCheckpoint | None]]) -> None:
        """Live every one of ``lives`` (a conception and its stored checkpoint, or None) to its
        end; rows are committed as their lives end. A part that fails raises here, after the
        parts not started are cancelled."""
        ranked = sorted(lives, key=lambda life: (*(-n for n in expected_cost(life[0])),
                                                 life[0].id))
        waiting = [
            _Life(conception=conception, order=place, resume=checkpoint,
                  stored_evaluations=checkpoint.evaluations if checkpoint is not None else 0)
            for place, (conception, checkpoint) in enumerate(ranked)
        ]
        running: dict[Future[PartResult], _Life] = {}
        try:
            while waiting or running:
                self._fill(waiting, running)
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    life = running.pop(future)
                    if self._part_ended(life, future.result()):
                        waiting.remove(life)
        finally:
            for future in running:
                future.cancel()

    def _fill(self, waiting: list[_Life], running: dict[Future[PartResult], _Life]) -> None:
        """Start parts of the lives with the most work left until the slots are full."""
        idle = [life for life in waiting if not life.running]
        idle.sort(key=lambda life: (-life.work_left_s(self.budget), life.order))
        for life in idle:
            if self.slots is not None and len(running) >= self.slots:
                return
            life.running = True
            pause = next_pause(life.done, budget=self.budget, store_every=self.store_every)
            running[self.submit(life.conception, life.resume, pause)] = life

    def _part_ended(self, life: _Life, result: PartResult) -> bool:
        """Keep what a part gave; whether its life ended."""
        life.running = False
        if isinstance(result, IndividualRow):
            self.commit(result)
            return True
        if passes_store_point(life.stored_evaluations, result.evaluations, self.store_every):
            self.keep_checkpoint(result)
            life.stored_evaluations = result.evaluations
        life.resume = result
        return False


__all__ = [
    "ParallelLives",
    "PartResult",
    "SizedExecutor",
    "SubmitPart",
    "expected_cost",
    "next_pause",
    "next_store_point",
    "passes_store_point",
    "slots_of",
]
