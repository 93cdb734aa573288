"""Window learning: an ask/tell learner run on consecutive windows of one persistent life.

An episodic infancy runs each candidate from a fresh world. Here the world is never reset: the
robot runs each candidate for one *window* of its own life, continuing from wherever the previous
window left it (SPSA on the LocoKit robot, paper 000; the newborns of an arena, paper 001).
:class:`WindowLearning` is the window driver of :class:`ecosystem.life.learning.LearningEngine`
(whose rules it follows: the born candidate first, an exact budget of windows, a cut last batch
recorded but not told, the first best wins), one window at a time:
:meth:`~WindowLearning.next_candidate` says what the next window runs,
:meth:`~WindowLearning.observe` reports what it earned. It is a
:class:`learners.online.OnlineLearner`, so :func:`ecosystem.life.persistent_life.live_windows`
drives it in one persistent :class:`~ecosystem.sim.episode.Simulation`; the arena drives it in its
own many-robot world. It is picklable, so a checkpoint of a life can hold its learning.
"""

from __future__ import annotations

from brains.base import Candidate
from ecosystem.life.learning import LearningEngine
from learners.base import Learner, LearnerError


class WindowLearning:
    """``learner`` on ``budget`` consecutive windows; ``initial`` is the born candidate (None:
    the learner's first). LearnerError for a bad budget."""

    def __init__(self, *, learner: Learner, budget: int, initial: Candidate | None = None) -> None:
        self.engine = LearningEngine(learner=learner, budget=budget, initial=initial)
        self._running: Candidate | None = None

    @property
    def done(self) -> bool:
        """True once the budget of windows is spent."""
        return self.engine.done

    @property
    def running(self) -> Candidate | None:
        """The candidate of the window under way (None between windows)."""
        return self._running

    @property
    def between_batches(self) -> bool:
        """True when no window is under way and the learner's last batch has run whole."""
        return self._running is None and self.engine.between_batches

    @property
    def curve(self) -> tuple[float, ...]:
        """Every observed window's fitness, in order."""
        return tuple(self.engine.curve)

    @property
    def best_parameters(self) -> Candidate | None:
        """The candidate of the best window so far (the first of equals; None before any)."""
        return self.engine.best_parameters

    @property
    def best_fitness(self) -> float:
        """The fitness of the best window so far (``-inf`` before any)."""
        return self.engine.best_fitness

    def next_candidate(self) -> Candidate:
        """The candidate the next window runs; LearnerError if the budget is spent or a window
        is still under way."""
        if self._running is not None:
            raise LearnerError("a window is still under way: observe it first")
        self._running = self.engine.next_candidates()[0]
        return self._running

    def observe(self, reward: float) -> None:
        """The fitness the running window earned; the learner is told when its batch is done."""
        if self._running is None:
            raise LearnerError("no window is under way")
        self._running = None
        self.engine.record(reward)


__all__ = ["WindowLearning"]
