"""Learners that learn online, during a life: one window of a persistent world at a time.

An episodic learner (ask/tell, :mod:`learners.base`) sees whole episodes, each from a fresh
world. An :class:`OnlineLearner` lives through one continuing world instead, window by window:

* :meth:`~OnlineLearner.next_candidate` says what the next window runs (a controller's
  parameters, or a leg configuration: whatever the driving loop turns into a controller);
* the loop runs that window and hands back what it earned, :meth:`~OnlineLearner.observe`;
* :attr:`~OnlineLearner.done` says when the learner's budget is spent.

The learner never sees the world: the driving loop (:mod:`ecosystem.life.persistent_life`) does.
Examples: :class:`learners.coop_q.CoopQLearner` (cooperative Q-learning, paper 002: a window is
one automaton step, the reward its forward progress) and ``ecosystem.life.windows.WindowLearning``
(any ask/tell learner switched window by window in a robot that keeps walking: SPSA on the
LocoKit robot, paper 000; the newborns of an arena, paper 001).
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable


@runtime_checkable
class OnlineLearner(Protocol):
    """What the online driving loop needs of a learner (see the module doc)."""

    @property
    def done(self) -> bool:
        """True once the learner's budget of windows is spent."""
        ...

    def next_candidate(self) -> Any:
        """What the next window runs."""
        ...

    def observe(self, reward: float) -> None:
        """What the window just run earned (higher is better)."""
        ...


__all__ = ["OnlineLearner"]
