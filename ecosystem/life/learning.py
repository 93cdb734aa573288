"""The learning loop of an infancy: ask a batch, evaluate it, tell the fitness, to an exact budget.

:func:`run_learning` drives any ask/tell learner (``learners``, maximizing) with any batch
evaluation function: episodes in :func:`ecosystem.life.infancy.learn`, cheap analytic functions
in the tests.

Rules of the loop (all deterministic, independent of the executor and of the number of workers):

* **Order.** A batch is evaluated in parallel, but results are collected in the order the learner
  asked for them; the curve lists every evaluation's fitness in that order.
* **The born brain first.** ``initial`` (the candidate the body is born with, e.g. the learner's
  ``x0``) is evaluation number 1 and its fitness is ``initial_fitness``. It is evaluated together
  with the first batch. If the learner's first candidate *is* ``initial`` (some learners start by
  evaluating their ``x0``), it is not evaluated twice. The separate evaluation of ``initial``
  counts towards the budget but is not told to the learner (it did not ask for it). Without an
  ``initial`` (a CPPN learner without a seed genome), the first candidate of the learner's first
  batch is the initial one.
* **Exact budget.** When the learner's batch holds more candidates than the budget has left, only
  the first ones are evaluated (they enter the curve and may become the best) and that truncated
  batch is **not told** to the learner: learners such as CMA-ES cannot take part of a population.
  So the learner's own state stays at the last full batch.
* **Best.** ``best_fitness`` / ``best_parameters`` are the best over all evaluations, tracked here
  (the first one wins ties), so they include ``initial`` and a truncated last batch.
* **Resuming.** After every told batch the loop hands an :class:`InfancyCheckpoint` (the learner's
  saved state, the curve so far, the best so far, wall time) to the ``checkpoint`` callback.
  ``run_learning(..., resume=checkpoint)`` continues from it with the restored learner and gives
  the same result as a run that was never interrupted. :func:`learn_until` stops at the first
  checkpoint at or after ``pause_at`` evaluations and returns it, so a caller can store it and
  go on later (a population run stores them in its run store: :mod:`ecosystem.life.population`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from brains.base import Candidate
from learners.base import Learner, LearnerError, load_state, save_state

if TYPE_CHECKING:
    from ecosystem.sim.episode import Outcome

BatchEvaluator = Callable[[Sequence[Candidate]], Sequence[float]]
"""Maps a batch of candidates to one fitness each, in order."""


@dataclass(frozen=True, kw_only=True)
class InfancyCheckpoint:
    """The state of an infancy between two batches: enough to resume it exactly.

    ``learner_state`` is :func:`learners.base.save_state` of the learner after its last tell.
    Picklable, so a caller may keep it (population runs keep it in their run store).
    """

    learner_name: str
    learner_state: bytes
    curve: tuple[float, ...]
    initial_parameters: Candidate | None
    initial_fitness: float
    best_parameters: Candidate | None
    best_fitness: float
    wall_s: float

    @property
    def evaluations(self) -> int:
        return len(self.curve)


@dataclass(frozen=True, kw_only=True)
class LearningResult:
    """The outcome of one infancy.

    ``curve[i]`` is the fitness of evaluation ``i`` (in the order the learner asked; ``curve[0]``
    is ``initial_fitness``); ``wall_s`` is the wall-clock time of the learning in seconds,
    summed over resumed sessions.
    """

    learner: str
    best_parameters: Candidate
    best_fitness: float
    initial_parameters: Candidate
    initial_fitness: float
    curve: tuple[float, ...]
    wall_s: float
    best_outcome: Outcome | None = field(default=None, compare=False)
    """The episode of the best evaluation (None from :func:`run_learning`, or after a resume whose
    best was found before the interruption)."""

    @property
    def evaluations(self) -> int:
        return len(self.curve)


def check_budget(evaluations: int) -> int:
    """The budget as an int; LearnerError unless it is a whole number >= 1."""
    if isinstance(evaluations, bool) or int(evaluations) != evaluations or evaluations < 1:
        raise LearnerError(f"the evaluation budget must be a whole number >= 1, got {evaluations}")
    return int(evaluations)


@dataclass(kw_only=True)
class _Tracker:
    """Mutable bookkeeping of one learning loop: the curve and the best so far."""

    total: int
    curve: list[float] = field(default_factory=list)
    initial_parameters: Candidate | None = None
    initial_fitness: float = float("nan")
    best_parameters: Candidate | None = None
    best_fitness: float = float("-inf")
    best_index: int = -1
    previous_wall_s: float = 0.0

    @property
    def remaining(self) -> int:
        return self.total - len(self.curve)

    def record(self, candidates: Sequence[Candidate], fitness: Sequence[float]) -> None:
        for candidate, value in zip(candidates, fitness, strict=True):
            value = float(value)
            if not self.curve:
                self.initial_parameters, self.initial_fitness = candidate, value
            if value > self.best_fitness or self.best_index < 0:
                self.best_parameters, self.best_fitness = candidate, value
                self.best_index = len(self.curve)
            self.curve.append(value)

    def checkpoint(self, learner: Learner, started: float) -> InfancyCheckpoint:
        return InfancyCheckpoint(
            learner_name=learner.name,
            learner_state=save_state(learner),
            curve=tuple(self.curve),
            initial_parameters=self.initial_parameters,
            initial_fitness=self.initial_fitness,
            best_parameters=self.best_parameters,
            best_fitness=self.best_fitness,
            wall_s=self.previous_wall_s + time.perf_counter() - started,
        )

    @classmethod
    def resumed(cls, total: int, checkpoint: InfancyCheckpoint) -> _Tracker:
        if checkpoint.evaluations > total:
            raise LearnerError(
                f"cannot resume: the checkpoint already holds {checkpoint.evaluations} "
                f"evaluations, more than the budget of {total}"
            )
        curve = list(checkpoint.curve)
        return cls(
            total=total,
            curve=curve,
            initial_parameters=checkpoint.initial_parameters,
            initial_fitness=checkpoint.initial_fitness,
            best_parameters=checkpoint.best_parameters,
            best_fitness=checkpoint.best_fitness,
            best_index=curve.index(checkpoint.best_fitness) if curve else -1,
            previous_wall_s=checkpoint.wall_s,
        )


def same_candidate(a: Candidate, b: Candidate) -> bool:
    """True if two candidates are the same parameters (vectors: equal entries)."""
    if isinstance(a, np.ndarray | list | tuple) or isinstance(b, np.ndarray | list | tuple):
        x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return x.shape == y.shape and bool(np.array_equal(x, y))
    return a is b or bool(a == b)


def restore_learner(learner: Learner, checkpoint: InfancyCheckpoint) -> Learner:
    """The learner saved in ``checkpoint``; LearnerError if it is not the kind of ``learner``."""
    if checkpoint.learner_name != learner.name:
        raise LearnerError(
            f"cannot resume: the checkpoint is of learner {checkpoint.learner_name!r}, "
            f"not {learner.name!r}"
        )
    return load_state(checkpoint.learner_state)


def run_learning(
    learner: Learner,
    evaluate_batch: BatchEvaluator,
    *,
    evaluations: int,
    initial: Candidate | None = None,
    resume: InfancyCheckpoint | None = None,
    checkpoint: Callable[[InfancyCheckpoint], None] | None = None,
) -> LearningResult:
    """The ask/evaluate/tell loop with an exact budget (rules in the module doc).

    ``evaluate_batch`` maps a list of candidates to their fitness, in order. ``initial`` is the
    born parameters (evaluated first; None: the learner's first candidate).
    """
    result = _learning_loop(learner, evaluate_batch, evaluations=evaluations, initial=initial,
                            resume=resume, checkpoint=checkpoint, pause_at=None)
    assert isinstance(result, LearningResult)  # never paused without pause_at
    return result


def learn_until(
    learner: Learner,
    evaluate_batch: BatchEvaluator,
    *,
    evaluations: int,
    pause_at: int,
    initial: Candidate | None = None,
    resume: InfancyCheckpoint | None = None,
) -> LearningResult | InfancyCheckpoint:
    """:func:`run_learning` that stops at the first checkpoint holding at least ``pause_at``
    evaluations and returns it (the result instead if the budget is spent first).

    ``learn_until(..., resume=that_checkpoint, pause_at=later)`` goes on from it: a chain of
    calls gives exactly the result of one uninterrupted :func:`run_learning`.
    """
    return _learning_loop(learner, evaluate_batch, evaluations=evaluations, initial=initial,
                          resume=resume, checkpoint=None, pause_at=pause_at)


def _learning_loop(
    learner: Learner,
    evaluate_batch: BatchEvaluator,
    *,
    evaluations: int,
    initial: Candidate | None,
    resume: InfancyCheckpoint | None,
    checkpoint: Callable[[InfancyCheckpoint], None] | None,
    pause_at: int | None,
) -> LearningResult | InfancyCheckpoint:
    total = check_budget(evaluations)
    started = time.perf_counter()
    if resume is not None:
        learner = restore_learner(learner, resume)
        tracker = _Tracker.resumed(total, resume)
    else:
        tracker = _Tracker(total=total)
    while tracker.remaining > 0:
        batch = list(learner.ask())
        if not batch:
            raise LearnerError(f"learner {learner.name!r} asked an empty batch")
        extra = _initial_to_prepend(tracker, batch, initial)
        left = tracker.remaining - len(extra)
        evaluated = batch[:left]
        fitness = [float(f) for f in evaluate_batch(extra + evaluated)]
        tracker.record(extra + evaluated, fitness)
        if len(evaluated) < len(batch):
            break  # truncated last batch: recorded, not told (see the module doc)
        learner.tell(batch, fitness[len(extra) :])
        if checkpoint is not None:
            checkpoint(tracker.checkpoint(learner, started))
        if pause_at is not None and tracker.remaining > 0 and len(tracker.curve) >= pause_at:
            return tracker.checkpoint(learner, started)
    final = tracker.checkpoint(learner, started)
    if final.best_parameters is None or final.initial_parameters is None:
        raise LearnerError("the learning loop ended without an evaluation")
    return LearningResult(
        learner=learner.name,
        best_parameters=final.best_parameters,
        best_fitness=final.best_fitness,
        initial_parameters=final.initial_parameters,
        initial_fitness=final.initial_fitness,
        curve=final.curve,
        wall_s=final.wall_s,
    )


def _initial_to_prepend(
    tracker: _Tracker, batch: list[Candidate], initial: Candidate | None
) -> list[Candidate]:
    """``[initial]`` on the first batch unless it is absent or the learner's first candidate."""
    if tracker.curve or initial is None or same_candidate(batch[0], initial):
        return []
    return [initial]


__all__ = [
    "BatchEvaluator",
    "InfancyCheckpoint",
    "LearningResult",
    "check_budget",
    "learn_until",
    "restore_learner",
    "run_learning",
    "same_candidate",
]
