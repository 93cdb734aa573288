"""The rules of learning inside a life, written once: one ask/tell learner, an exact budget.

:class:`LearningEngine` is the bookkeeping both ways of learning in a life share. It asks the
learner (``learners``, maximizing) for a batch, says which candidates run next
(:meth:`~LearningEngine.next_candidates`), records what each one earned
(:meth:`~LearningEngine.record`) and tells the learner, by four rules (all deterministic,
independent of the executor and of the number of workers):

* **The born candidate first.** ``initial`` (the candidate the body is born with, e.g. the
  learner's ``x0``) is evaluation number 1; it runs together with the first batch, and is not
  told to the learner (it did not ask for it), though it counts towards the budget. If the
  learner's first candidate *is* ``initial`` (some learners start by evaluating their ``x0``),
  it runs once, as the learner's. Without an ``initial`` (a CPPN learner without a seed genome),
  the first candidate of the learner's first batch is the initial one.
* **Exact budget.** Exactly ``budget`` candidates run, in the order the learner asked for them;
  the curve lists each one's fitness in that order.
* **A cut last batch is recorded, not told.** When the learner's batch holds more candidates
  than the budget has left, only the first ones run; they enter the curve and may become the
  best, but the batch is not told (learners such as CMA-ES cannot take part of a population), so
  the learner's own state stays at its last full batch.
* **First best wins.** The best is the highest fitness of all evaluations, ``initial`` and a cut
  batch included; of equals, the first.

Two drivers run it: episodic infancy (:mod:`ecosystem.life.infancy`: a fresh episode per
candidate, a batch evaluated by workers through an executor, paused and resumed between batches
through an :class:`InfancyCheckpoint`) and window learning (:mod:`ecosystem.life.windows`: each
candidate runs one window of one persistent life, as in the arena and on the LocoKit robot).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from brains.base import Candidate
from learners.base import Learner, LearnerError, load_state, save_state

if TYPE_CHECKING:
    from ecosystem.sim.outcome import Outcome


@dataclass(frozen=True, kw_only=True)
class InfancyCheckpoint:
    """A learning life paused between two batches: enough to resume it exactly.

    ``learner_state`` is :func:`learners.base.save_state` of the learner after its last tell;
    ``best_outcome`` the episode of the best evaluation (None without episodes); ``wall_s`` the
    wall-clock time of the learning so far, in seconds. Picklable, so a caller may keep it
    (population runs keep it in their run store: :mod:`ecosystem.life.life_checkpoint`).
    """

    learner_name: str
    learner_state: bytes
    curve: tuple[float, ...]
    initial_parameters: Candidate | None
    initial_fitness: float
    best_parameters: Candidate | None
    best_fitness: float
    best_outcome: Outcome | None
    wall_s: float

    @property
    def evaluations(self) -> int:
        return len(self.curve)


@dataclass(frozen=True, kw_only=True)
class LearningResult:
    """The outcome of one learning life.

    ``curve[i]`` is the fitness of evaluation ``i`` (in the order the learner asked; ``curve[0]``
    is ``initial_fitness``); ``wall_s`` is the wall-clock time of the learning in seconds,
    summed over resumed parts.
    """

    learner: str
    best_parameters: Candidate
    best_fitness: float
    initial_parameters: Candidate
    initial_fitness: float
    curve: tuple[float, ...]
    wall_s: float
    best_outcome: Outcome | None = field(default=None, compare=False)
    """The episode of the best evaluation (None when the evaluations are not episodes)."""

    @property
    def evaluations(self) -> int:
        return len(self.curve)


def check_budget(evaluations: int) -> int:
    """The budget as an int; LearnerError unless it is a whole number >= 1."""
    if isinstance(evaluations, bool) or int(evaluations) != evaluations or evaluations < 1:
        raise LearnerError(f"the evaluation budget must be a whole number >= 1, got {evaluations}")
    return int(evaluations)


def same_candidate(a: Candidate, b: Candidate) -> bool:
    """True if two candidates are the same parameters (vectors: equal entries)."""
    if isinstance(a, np.ndarray | list | tuple) or isinstance(b, np.ndarray | list | tuple):
        x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return x.shape == y.shape and bool(np.array_equal(x, y))
    return a is b or bool(a == b)


@dataclass(kw_only=True, eq=False)
class LearningEngine:
    """One learner on a budget of evaluations, by the rules of the module doc (mutable,
    picklable: a life's checkpoint may hold it whole, even in the middle of a batch)."""

    learner: Learner
    budget: int
    initial: Candidate | None = None
    curve: list[float] = field(default_factory=list)
    initial_parameters: Candidate | None = None
    initial_fitness: float = float("nan")
    best_parameters: Candidate | None = None
    best_fitness: float = float("-inf")
    best_outcome: Outcome | None = None
    _batch: list[Candidate] = field(default_factory=list, init=False)
    """The learner's last asked batch, told once all of its candidates have run."""
    _batch_fitness: list[float] = field(default_factory=list, init=False)
    _queue: list[tuple[Candidate, bool]] = field(default_factory=list, init=False)
    """Candidates still to run, each with whether it is a member of the asked batch."""

    def __post_init__(self) -> None:
        self.budget = check_budget(self.budget)

    @property
    def done(self) -> bool:
        """True once the budget is spent."""
        return len(self.curve) >= self.budget

    @property
    def between_batches(self) -> bool:
        """True when every candidate asked so far has run (and a full batch was told)."""
        return not self._queue

    def next_candidates(self) -> list[Candidate]:
        """The candidates still to run of the current batch, in order; asks the learner for a
        new batch when none are left. LearnerError once the budget is spent."""
        if self.done:
            raise LearnerError("the evaluation budget is spent")
        if not self._queue:
            self._ask()
        return [candidate for candidate, _ in self._queue]

    def record(self, fitness: float, outcome: Outcome | None = None) -> None:
        """What the next candidate of :meth:`next_candidates` earned (``outcome``: its episode,
        kept if it is the best); tells the learner once its whole batch has run."""
        if not self._queue:
            raise LearnerError("no candidate is waiting for its fitness")
        candidate, member = self._queue.pop(0)
        value = float(fitness)
        if not self.curve:
            self.initial_parameters, self.initial_fitness = candidate, value
        if value > self.best_fitness or not self.curve:
            self.best_parameters, self.best_fitness = candidate, value
            self.best_outcome = outcome
        self.curve.append(value)
        if member:
            self._batch_fitness.append(value)
            if len(self._batch_fitness) == len(self._batch):
                self.learner.tell(self._batch, self._batch_fitness)
                self._batch, self._batch_fitness = [], []

    def _ask(self) -> None:
        batch = list(self.learner.ask())
        if not batch:
            raise LearnerError(f"learner {self.learner.name!r} asked an empty batch")
        queue = [(candidate, True) for candidate in batch]
        initial = self.initial
        if not self.curve and initial is not None and not same_candidate(batch[0], initial):
            queue.insert(0, (initial, False))  # the born candidate first, not told
        left = self.budget - len(self.curve)
        self._batch, self._batch_fitness, self._queue = batch, [], queue[:left]

    def checkpoint(self, *, wall_s: float) -> InfancyCheckpoint:
        """The engine between two batches as a checkpoint; ``wall_s``: the learning's wall time
        so far (s). LearnerError before the first batch has run or in the middle of one."""
        if not self.curve or not self.between_batches:
            raise LearnerError("a learning life can only be checkpointed between two batches")
        return InfancyCheckpoint(
            learner_name=self.learner.name,
            learner_state=save_state(self.learner),
            curve=tuple(self.curve),
            initial_parameters=self.initial_parameters,
            initial_fitness=self.initial_fitness,
            best_parameters=self.best_parameters,
            best_fitness=self.best_fitness,
            best_outcome=self.best_outcome,
            wall_s=wall_s,
        )

    @classmethod
    def resumed(cls, checkpoint: InfancyCheckpoint, *, learner: Learner,
                budget: int) -> LearningEngine:
        """The engine ``checkpoint`` saved, with its learner restored; LearnerError if that is
        not of the kind of ``learner`` or the checkpoint holds more than ``budget``."""
        if checkpoint.learner_name != learner.name:
            raise LearnerError(
                f"cannot resume: the checkpoint is of learner {checkpoint.learner_name!r}, "
                f"not {learner.name!r}"
            )
        if checkpoint.evaluations > budget:
            raise LearnerError(
                f"cannot resume: the checkpoint already holds {checkpoint.evaluations} "
                f"evaluations, more than the budget of {budget}"
            )
        return cls(
            learner=load_state(checkpoint.learner_state),
            budget=budget,
            curve=list(checkpoint.curve),
            initial_parameters=checkpoint.initial_parameters,
            initial_fitness=checkpoint.initial_fitness,
            best_parameters=checkpoint.best_parameters,
            best_fitness=checkpoint.best_fitness,
            best_outcome=checkpoint.best_outcome,
        )

    def result(self, *, wall_s: float) -> LearningResult:
        """The result once the budget is spent; ``wall_s``: the learning's wall time (s)."""
        if not self.done or self.best_parameters is None or self.initial_parameters is None:
            raise LearnerError("the learning life has not spent its budget yet")
        return LearningResult(
            learner=self.learner.name,
            best_parameters=self.best_parameters,
            best_fitness=self.best_fitness,
            initial_parameters=self.initial_parameters,
            initial_fitness=self.initial_fitness,
            curve=tuple(self.curve),
            wall_s=wall_s,
            best_outcome=self.best_outcome,
        )


__all__ = [
    "InfancyCheckpoint",
    "LearningEngine",
    "LearningResult",
    "check_budget",
    "same_candidate",
]
