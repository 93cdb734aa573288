"""The batch evaluator of an infancy: one episode per candidate, in parallel, results in order.

:class:`ExecutorBatchEvaluator` is the :data:`~ecosystem.life.infancy.BatchEvaluator` that
:func:`ecosystem.life.infancy.learn_part` hands the episodic driver: it ships every candidate of a
batch as an :class:`~ecosystem.life.evaluation.EvaluationTask` to an executor, reports progress
after each finished episode and returns the episodes' outcomes in the candidates' order.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future, as_completed
from dataclasses import dataclass

from bodies.plan import BodyPlan
from brains.base import Brain, Candidate
from ecosystem.life.evaluation import EvaluationTask, evaluate, evaluate_in_kept_world
from ecosystem.sim.episode import EpisodeSettings, Outcome
from ecosystem.sim.world import World


@dataclass(frozen=True, kw_only=True)
class LearningProgress:
    """What a progress display needs after each finished evaluation."""

    evaluations_done: int
    evaluations_total: int
    best_fitness: float
    """Best fitness among the evaluations finished so far (``-inf`` before the first)."""


LearningProgressCallback = Callable[[LearningProgress], None]
"""Hears of every finished evaluation of an infancy."""


class ExecutorBatchEvaluator:
    """Evaluates a batch of candidates as episodes, in parallel through an executor.

    Results come back in the candidates' order whatever the order in which workers finish.
    With ``executor=None`` the episodes run one after the other in this process, and so does a
    batch of one candidate (a (1+1)-ES asks one at a time): shipping it to a worker would only
    add the round trip, and the pool's processes never start for a learner that cannot use
    them. The episodes run in this process share one :class:`~ecosystem.sim.world.World`, reset
    for each (bit-identical to fresh worlds), which :meth:`close` disconnects (``with
    contextlib.closing(evaluator)``); a worker keeps one for all its episodes
    (:func:`~ecosystem.life.evaluation.evaluate_in_kept_world`). ``progress`` is called after
    every finished episode (in the order they finish); a resumed infancy passes the evaluations
    done so far as ``done`` and their best fitness as ``best_fitness``.
    """

    def __init__(
        self,
        plan: BodyPlan,
        brain: Brain,
        episode: EpisodeSettings,
        *,
        executor: Executor | None = None,
        progress: LearningProgressCallback | None = None,
        total: int,
        done: int = 0,
        best_fitness: float = float("-inf"),
    ) -> None:
        self.plan, self.brain, self.episode = plan, brain, episode
        self.executor = executor
        self.progress = progress
        self.total = total
        self.done = done
        self.best_fitness_seen = best_fitness
        self._world: World | None = None

    def close(self) -> None:
        """Disconnect the world of this process's episodes, if one was opened."""
        if self._world is not None:
            self._world.close()
            self._world = None

    def _own_world(self) -> World:
        if self._world is None:
            self._world = World(self.episode.world, timestep_s=self.episode.timestep_s)
        return self._world

    def __call__(self, candidates: Sequence[Candidate]) -> list[Outcome]:
        """The outcome of one episode per candidate, in order."""
        tasks = [
            EvaluationTask(plan=self.plan, brain=self.brain, parameters=c, episode=self.episode)
            for c in candidates
        ]
        if self.executor is None or len(tasks) == 1:
            outcomes: list[Outcome] = []
            for task in tasks:
                outcomes.append(evaluate(task, self._own_world()))
                self._tick(outcomes[-1].fitness)
        else:
            futures = [self.executor.submit(evaluate_in_kept_world, task) for task in tasks]
            outcomes = self._collect(futures)
        return outcomes

    def _collect(self, futures: list[Future[Outcome]]) -> list[Outcome]:
        for future in as_completed(futures):
            self._tick(future.result().fitness)
        return [future.result() for future in futures]

    def _tick(self, fitness: float) -> None:
        self.done += 1
        self.best_fitness_seen = max(self.best_fitness_seen, float(fitness))
        if self.progress is not None:
            self.progress(
                LearningProgress(
                    evaluations_done=self.done,
                    evaluations_total=self.total,
                    best_fitness=self.best_fitness_seen,
                )
            )


__all__ = ["ExecutorBatchEvaluator", "LearningProgress", "LearningProgressCallback"]
