"""Episodic infancy: a newborn learns to control its own body, a fresh episode per candidate.

The episodic driver of :class:`ecosystem.life.learning.LearningEngine` (its rules are in that
module): :func:`learn_in_batches` hands the engine's candidates, a batch at a time, to a batch
evaluator and records what each earned, until the budget is spent. :func:`learn_part` joins a
body plan, a brain and a learner to it: the batch evaluator (:class:`ecosystem.life.
batch_evaluator.ExecutorBatchEvaluator`) runs one episode per candidate, in parallel through an
executor. Both can pause at the first batch boundary at or after ``pause_at`` evaluations and
return an :class:`~ecosystem.life.learning.InfancyCheckpoint`; ``resume`` goes on from one, with
the same final result as an infancy never paused. :func:`learn` is :func:`learn_part` without a
pause. The learner comes from :mod:`ecosystem.life.learner_setup`; the JSON form of a result
from :mod:`ecosystem.life.infancy_json`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from contextlib import closing

from bodies.plan import BodyPlan
from brains.base import Brain, Candidate
from ecosystem.life.batch_evaluator import ExecutorBatchEvaluator, LearningProgressCallback
from ecosystem.life.learning import InfancyCheckpoint, LearningEngine, LearningResult
from ecosystem.sim.episode import EpisodeSettings
from ecosystem.sim.outcome import Outcome
from learners.base import Learner

BatchEvaluator = Callable[[Sequence[Candidate]], Sequence[Outcome | float]]
"""Maps a batch of candidates to what each earned, in order: an episode's outcome (whose
fitness counts, and which is kept if it is the best), or a bare fitness."""


def learn_in_batches(
    learner: Learner,
    evaluate_batch: BatchEvaluator,
    *,
    evaluations: int,
    initial: Candidate | None = None,
    resume: InfancyCheckpoint | None = None,
    pause_at: int | None = None,
) -> LearningResult | InfancyCheckpoint:
    """Learn for exactly ``evaluations`` evaluations, ``evaluate_batch`` a batch at a time.

    ``initial`` is the born candidate (None: the learner's first). With ``pause_at``, stop at
    the first told batch that brings the evaluations to at least ``pause_at`` (budget left) and
    return its checkpoint; ``resume`` goes on from such a checkpoint (with ``learner``'s kind
    restored from it): a chain of parts gives exactly the result of one uninterrupted call.
    """
    started = time.perf_counter()
    if resume is not None:
        engine = LearningEngine.resumed(resume, learner=learner, budget=evaluations)
        previous_wall_s = resume.wall_s
    else:
        engine = LearningEngine(learner=learner, budget=evaluations, initial=initial)
        previous_wall_s = 0.0
    while not engine.done:
        candidates = engine.next_candidates()
        for _, evaluated in zip(candidates, evaluate_batch(candidates), strict=True):
            if isinstance(evaluated, Outcome):
                engine.record(evaluated.fitness, evaluated)
            else:
                engine.record(evaluated)
        if pause_at is not None and not engine.done and len(engine.curve) >= pause_at:
            return engine.checkpoint(wall_s=previous_wall_s + time.perf_counter() - started)
    return engine.result(wall_s=previous_wall_s + time.perf_counter() - started)


def learn_part(
    plan: BodyPlan,
    brain: Brain,
    learner: Learner,
    *,
    evaluations: int,
    episode: EpisodeSettings,
    pause_at: int | None,
    executor: Executor | None = None,
    progress: LearningProgressCallback | None = None,
    initial: Candidate | None = None,
    resume: InfancyCheckpoint | None = None,
) -> LearningResult | InfancyCheckpoint:
    """Let ``plan`` learn to move with ``brain`` and ``learner`` for ``evaluations`` episodes,
    pausing at ``pause_at`` (None: never) and resuming from ``resume`` (:func:`learn_in_batches`).

    The learner's candidates are ``brain``'s (parameter vectors, or CPPN genomes for a CPPN
    learner); ``episode`` are the settings of every episode. ``executor`` runs the episodes of a
    batch in parallel (None: one after the other in this process); results are identical either
    way. ``progress`` hears of every finished episode. ``initial`` is the born candidate
    (:attr:`InfancySetup.initial <ecosystem.life.learner_setup.InfancySetup.initial>`; None:
    the learner's first).
    """
    evaluator = ExecutorBatchEvaluator(
        plan, brain, episode, executor=executor, progress=progress, total=evaluations,
        done=resume.evaluations if resume is not None else 0,
        best_fitness=resume.best_fitness if resume is not None else float("-inf"),
    )
    with closing(evaluator):
        return learn_in_batches(learner, evaluator, evaluations=evaluations, initial=initial,
                                resume=resume, pause_at=pause_at)


def learn(
    plan: BodyPlan,
    brain: Brain,
    learner: Learner,
    *,
    evaluations: int,
    episode: EpisodeSettings,
    executor: Executor | None = None,
    progress: LearningProgressCallback | None = None,
    initial: Candidate | None = None,
    resume: InfancyCheckpoint | None = None,
) -> LearningResult:
    """:func:`learn_part` without a pause: the whole infancy (the rest of it, from ``resume``)."""
    result = learn_part(plan, brain, learner, evaluations=evaluations, episode=episode,
                        pause_at=None, executor=executor, progress=progress, initial=initial,
                        resume=resume)
    assert isinstance(result, LearningResult)  # never paused without pause_at
    return result


__all__ = ["BatchEvaluator", "learn", "learn_in_batches", "learn_part"]
