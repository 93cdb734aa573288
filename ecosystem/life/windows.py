"""Learning inside a life: an ask/tell learner run on consecutive windows of one persistent world.

An episodic learner asks a batch of candidates, each is run from a fresh world, and it is told
their fitness. Here the world is never reset: the robot runs each candidate for one *window* of
its own life, continuing from wherever the previous window left it (as SPSA on the LocoKit robot,
paper 000, and the newborns of an arena, paper 001). :class:`WindowLearning` is the learner's side
of that loop, one window at a time: :meth:`~WindowLearning.next_candidate` says what the next
window runs, :meth:`~WindowLearning.observe` reports what it earned: it is a
:class:`learners.online.OnlineLearner`, so :func:`ecosystem.life.online.live_online` drives it in
one persistent :class:`~ecosystem.sim.episode.Simulation` (the arena drives it in its own
many-robot world).

The rules are the episodic infancy loop's (:mod:`ecosystem.life.infancy`): the born candidate
(``initial``) runs first unless it is the learner's first candidate; a batch is told once all of
its candidates have run; the budget is exact, so the last batch may be cut short, in which case
its windows count (best and curve) but the learner is not told. The best candidate so far is the
one with the highest window fitness (the first of equals). Everything here is picklable, so a
checkpoint of a life can hold its learning.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from learners.base import Learner, LearnerError


@dataclass(kw_only=True)
class WindowLearning:
    """One learner on ``budget`` consecutive windows (see the module doc)."""

    learner: Learner
    budget: int
    initial: Any = None
    curve: list[float] = field(default_factory=list)
    best: Any = None
    best_fitness: float = float("-inf")
    _batch: list[Any] = field(default_factory=list)
    _fitness: list[float] = field(default_factory=list)
    _queue: list[tuple[Any, bool]] = field(default_factory=list)
    """Candidates still to run, each with whether it is a member of the asked batch."""
    _running: Any = None
    _running_member: bool = False

    def __post_init__(self) -> None:
        if isinstance(self.budget, bool) or int(self.budget) != self.budget or self.budget < 1:
            raise LearnerError(f"the window budget must be a whole number >= 1, got {self.budget}")

    @property
    def done(self) -> bool:
        """True once the budget is spent."""
        return len(self.curve) >= self.budget

    @property
    def running(self) -> Any:
        """The candidate of the window under way (None between windows)."""
        return self._running

    def next_candidate(self) -> Any:
        """The candidate the next window runs; LearnerError if the budget is spent or a window
        is still under way."""
        if self.done:
            raise LearnerError("the window budget is spent")
        if self._running is not None:
            raise LearnerError("a window is still under way: observe it first")
        if not self._queue:
            self._ask()
        self._running, self._running_member = self._queue.pop(0)
        return self._running

    def observe(self, fitness: float) -> None:
        """The fitness the running window earned; tells the learner when its batch is done."""
        if self._running is None:
            raise LearnerError("no window is under way")
        candidate, value = self._running, float(fitness)
        self._running = None
        if value > self.best_fitness or self.best is None:
            self.best, self.best_fitness = candidate, value
        self.curve.append(value)
        if self._running_member:
            self._fitness.append(value)
            if len(self._fitness) == len(self._batch):
                self.learner.tell(self._batch, self._fitness)
                self._batch, self._fitness = [], []

    def _ask(self) -> None:
        batch = list(self.learner.ask())
        if not batch:
            raise LearnerError(f"learner {self.learner.name!r} asked an empty batch")
        first_window = not self.curve
        prepend = first_window and self.initial is not None and not _same(batch[0], self.initial)
        self._batch, self._fitness = batch, []
        self._queue = [(self.initial, False)] if prepend else []
        self._queue.extend((candidate, True) for candidate in batch)


def _same(a: Any, b: Any) -> bool:
    import numpy as np

    if isinstance(a, np.ndarray | list | tuple) or isinstance(b, np.ndarray | list | tuple):
        x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return x.shape == y.shape and bool(np.array_equal(x, y))
    return a is b or bool(a == b)


__all__ = ["WindowLearning"]
