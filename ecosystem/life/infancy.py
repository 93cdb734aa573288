"""Infancy: a newborn learns to control its own body, one learner, a budget of episodes.

:func:`learn` joins a body plan, a brain and a learner: the learning loop
(:func:`ecosystem.life.learning.run_learning`, its rules are in that module) asks the learner for
batches of candidates, the batch evaluator (:class:`ecosystem.life.batch_evaluator.
ExecutorBatchEvaluator`) runs one episode per candidate in parallel, until exactly
``evaluations`` episodes have run. The learner comes from
:mod:`ecosystem.life.learner_setup`; the JSON form of a result from
:mod:`ecosystem.life.infancy_json`. :func:`learn_part` is the same infancy in parts: it stops at
a checkpoint (an :class:`InfancyPause`) and goes on from one, with the same final result.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import Executor
from contextlib import closing
from dataclasses import dataclass, replace

from bodies.plan import BodyPlan
from brains.base import Brain, Candidate
from ecosystem.life.batch_evaluator import ExecutorBatchEvaluator, ProgressCallback
from ecosystem.life.learning import (
    InfancyCheckpoint,
    LearningResult,
    check_budget,
    learn_until,
    run_learning,
)
from ecosystem.sim.episode import EpisodeSettings, Outcome
from learners.base import Learner


def learn(
    plan: BodyPlan,
    brain: Brain,
    learner: Learner,
    *,
    evaluations: int,
    episode: EpisodeSettings,
    executor: Executor | None = None,
    progress: ProgressCallback | None = None,
    initial: Candidate | None = None,
    resume: InfancyCheckpoint | None = None,
    checkpoint: Callable[[InfancyCheckpoint], None] | None = None,
) -> LearningResult:
    """Let ``plan`` learn to move with ``brain`` and ``learner`` for ``evaluations`` episodes.

    The learner's candidates are ``brain``'s (parameter vectors, or CPPN genomes for a CPPN
    learner); ``episode`` are the settings of every episode. ``executor`` runs the episodes of a
    batch in parallel (None: one after the other in this process); results are identical either
    way. ``initial`` is the born candidate (:attr:`InfancySetup.initial
    <ecosystem.life.learner_setup.InfancySetup.initial>`; None: the learner's first).
    ``resume``/``checkpoint``: resuming an interrupted infancy (:mod:`ecosystem.life.learning`).
    """
    total = check_budget(evaluations)
    with closing(ExecutorBatchEvaluator(
        plan,
        brain,
        episode,
        executor=executor,
        progress=progress,
        total=total,
        done=resume.evaluations if resume is not None else 0,
        best_fitness=resume.best_fitness if resume is not None else float("-inf"),
    )) as evaluator:
        result = run_learning(
            learner,
            evaluator,
            evaluations=total,
            initial=initial,
            resume=resume,
            checkpoint=checkpoint,
        )
    return replace(result, best_outcome=evaluator.best_outcome)


@dataclass(frozen=True, kw_only=True)
class InfancyPause:
    """An infancy stopped between two batches: the learning loop's checkpoint and the episode of
    the best evaluation so far (so the final result carries it, however often it paused)."""

    checkpoint: InfancyCheckpoint
    best_outcome: Outcome | None

    @property
    def evaluations(self) -> int:
        return self.checkpoint.evaluations


def learn_part(
    plan: BodyPlan,
    brain: Brain,
    learner: Learner,
    *,
    evaluations: int,
    episode: EpisodeSettings,
    pause_at: int,
    executor: Executor | None = None,
    initial: Candidate | None = None,
    resume: InfancyPause | None = None,
) -> LearningResult | InfancyPause:
    """:func:`learn` up to the first checkpoint with at least ``pause_at`` evaluations (then an
    :class:`InfancyPause`), or to the end of the budget (then the result). ``resume`` goes on
    from a pause: a chain of parts gives exactly the result of one :func:`learn`, best episode
    included."""
    total = check_budget(evaluations)
    with closing(ExecutorBatchEvaluator(
        plan,
        brain,
        episode,
        executor=executor,
        total=total,
        done=resume.evaluations if resume is not None else 0,
        best_fitness=resume.checkpoint.best_fitness if resume is not None else float("-inf"),
        best_outcome=resume.best_outcome if resume is not None else None,
    )) as evaluator:
        result = learn_until(
            learner,
            evaluator,
            evaluations=total,
            pause_at=pause_at,
            initial=initial,
            resume=resume.checkpoint if resume is not None else None,
        )
    if isinstance(result, InfancyCheckpoint):
        return InfancyPause(checkpoint=result, best_outcome=evaluator.best_outcome)
    return replace(result, best_outcome=evaluator.best_outcome)


__all__ = ["InfancyPause", "learn", "learn_part"]
