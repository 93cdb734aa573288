"""The episodic driver (learn_in_batches) with a small ask/tell learner and analytic fitness
functions: it learns, pauses at batch boundaries, and a chain of parts equals one uninterrupted
run. (The rules it follows: test_learning_engine.py; the same curve with 1 and 2 worker
processes, with real episodes: test_cli_learn.py.)"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pytest

from ecosystem.life.infancy import learn_in_batches
from ecosystem.life.learning import InfancyCheckpoint, LearningResult
from learners.base import Best


class BatchHillClimber:
    """A tiny (1+lambda) hill climber: enough of a learner to drive the loop."""

    name = "test-hillclimber"

    def __init__(self, x0: np.ndarray, rng: np.random.Generator, *, batch: int = 3,
                 parent_first: bool = False) -> None:
        self.parent = np.asarray(x0, dtype=float)
        self.parent_fitness = float("-inf")
        self.rng = rng
        self.batch = batch
        self.parent_first = parent_first
        self.told: list[int] = []
        self._best: Best | None = None

    def ask(self) -> list[Any]:
        noise = self.rng.normal(scale=0.3, size=(self.batch, self.parent.size))
        candidates = list(self.parent + noise)
        if self.parent_first and not self.told:
            candidates[0] = self.parent.copy()
        return candidates

    def tell(self, candidates: Sequence[Any], fitness: Sequence[float]) -> None:
        assert len(candidates) == len(fitness) == self.batch
        self.told.append(len(candidates))
        index = int(np.argmax(fitness))
        if fitness[index] > self.parent_fitness:
            self.parent, self.parent_fitness = np.asarray(candidates[index]), fitness[index]
            self._best = Best(self.parent, self.parent_fitness)

    @property
    def best(self) -> Best | None:
        return self._best


def negative_sphere(x: np.ndarray) -> float:
    return -float(np.sum((np.asarray(x) - 1.0) ** 2))


def sphere_batch(candidates: Sequence[Any]) -> list[float]:
    return [negative_sphere(c) for c in candidates]


X0 = np.zeros(4)


def fresh(seed: int = 0, **options: Any) -> BatchHillClimber:
    return BatchHillClimber(X0, np.random.default_rng(seed), **options)


def whole(learner: BatchHillClimber, evaluations: int) -> LearningResult:
    result = learn_in_batches(learner, sphere_batch, evaluations=evaluations, initial=X0)
    assert isinstance(result, LearningResult)
    return result


def test_learning_improves_on_the_born_parameters() -> None:
    result = whole(fresh(batch=4), 61)
    assert result.best_fitness > 0.5 * result.initial_fitness  # -4 -> better than -2
    assert result.initial_fitness == negative_sphere(X0) == result.curve[0]
    assert result.wall_s >= 0.0


def test_a_chain_of_parts_equals_one_uninterrupted_run() -> None:
    uninterrupted = whole(fresh(seed=5), 14)
    part = learn_in_batches(fresh(seed=5), sphere_batch, evaluations=14, initial=X0, pause_at=5)
    stops = []
    while isinstance(part, InfancyCheckpoint):
        stops.append(part.evaluations)
        part = learn_in_batches(fresh(seed=99), sphere_batch, evaluations=14, initial=X0,
                                resume=part, pause_at=part.evaluations + 5)
    assert stops == [7, 13]  # the first told batch at or after 5, then after 7 + 5 = 12
    assert part.curve == uninterrupted.curve
    assert part.best_fitness == uninterrupted.best_fitness
    np.testing.assert_array_equal(part.best_parameters, uninterrupted.best_parameters)
    assert part.initial_fitness == uninterrupted.initial_fitness


def test_no_pause_when_the_budget_ends_at_the_pause() -> None:
    result = learn_in_batches(fresh(), sphere_batch, evaluations=7, initial=X0, pause_at=7)
    assert isinstance(result, LearningResult) and result.evaluations == 7


def test_a_batch_evaluator_with_too_few_results_is_an_error() -> None:
    with pytest.raises(ValueError, match="shorter"):
        learn_in_batches(fresh(), lambda cs: sphere_batch(cs)[:-1], evaluations=7)
