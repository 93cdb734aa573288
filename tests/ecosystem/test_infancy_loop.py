"""The infancy loop (run_learning) with a small ask/tell learner and analytic fitness functions:
exact budget, the born parameters first, truncated batches not told, resume == uninterrupted.
(The same curve with 1 and 2 worker processes, with real episodes: test_cli_learn.py.)"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pytest

from ecosystem.life.learning import InfancyCheckpoint, learn_until, run_learning, same_candidate
from learners.base import Best, LearnerError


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


def test_budget_is_exact_and_the_truncated_batch_is_not_told() -> None:
    learner = fresh(batch=3)
    result = run_learning(learner, sphere_batch, evaluations=8, initial=X0)
    assert result.evaluations == 8 == len(result.curve)
    assert learner.told == [3, 3]  # 1 initial + 3 + 3 told, then 1 of the third batch untold
    assert result.initial_fitness == negative_sphere(X0) == result.curve[0]
    assert result.best_fitness == max(result.curve)
    assert negative_sphere(result.best_parameters) == result.best_fitness


def test_learning_improves_on_the_born_parameters() -> None:
    result = run_learning(fresh(batch=4), sphere_batch, evaluations=61, initial=X0)
    assert result.best_fitness > 0.5 * result.initial_fitness  # -4 -> better than -2
    assert result.wall_s >= 0.0


def test_initial_is_not_evaluated_twice_when_the_learner_asks_it_first() -> None:
    seen: list[np.ndarray] = []

    def recording_batch(candidates: Sequence[Any]) -> list[float]:
        seen.extend(np.asarray(c) for c in candidates)
        return sphere_batch(candidates)

    learner = fresh(batch=3, parent_first=True)
    result = run_learning(learner, recording_batch, evaluations=6, initial=X0)
    assert sum(same_candidate(s, X0) for s in seen) == 1
    assert learner.told == [3, 3]
    assert result.initial_fitness == negative_sphere(X0)


def test_without_initial_the_first_candidate_is_the_initial_one() -> None:
    result = run_learning(fresh(), sphere_batch, evaluations=3)
    assert result.initial_fitness == result.curve[0] == negative_sphere(result.initial_parameters)
    assert not same_candidate(result.initial_parameters, X0)


def test_budget_of_one_evaluates_only_the_born_parameters() -> None:
    learner = fresh()
    result = run_learning(learner, sphere_batch, evaluations=1, initial=X0)
    assert result.curve == (negative_sphere(X0),)
    assert learner.told == []


@pytest.mark.parametrize("budget", [0, -3, 2.5])
def test_bad_budget_is_a_learner_error(budget: Any) -> None:
    with pytest.raises(LearnerError, match="budget must be a whole number >= 1"):
        run_learning(fresh(), sphere_batch, evaluations=budget)


def test_resume_from_a_checkpoint_equals_an_uninterrupted_run() -> None:
    uninterrupted = run_learning(fresh(seed=5), sphere_batch, evaluations=14, initial=X0)
    checkpoints: list[InfancyCheckpoint] = []
    run_learning(fresh(seed=5), sphere_batch, evaluations=14, initial=X0,
                 checkpoint=checkpoints.append)
    assert [c.evaluations for c in checkpoints] == [4, 7, 10, 13]
    middle = checkpoints[1]
    resumed = run_learning(fresh(seed=99), sphere_batch, evaluations=14, initial=X0,
                           resume=middle)
    assert resumed.curve == uninterrupted.curve
    assert resumed.best_fitness == uninterrupted.best_fitness
    np.testing.assert_array_equal(resumed.best_parameters, uninterrupted.best_parameters)
    assert resumed.initial_fitness == uninterrupted.initial_fitness


def test_resume_refuses_another_learner_or_a_smaller_budget() -> None:
    checkpoints: list[InfancyCheckpoint] = []
    run_learning(fresh(), sphere_batch, evaluations=7, checkpoint=checkpoints.append)
    other = fresh()
    other.name = "another"
    with pytest.raises(LearnerError, match="checkpoint is of learner 'test-hillclimber'"):
        run_learning(other, sphere_batch, evaluations=7, resume=checkpoints[-1])
    with pytest.raises(LearnerError, match="more than the budget of 3"):
        run_learning(fresh(), sphere_batch, evaluations=3, resume=checkpoints[-1])


def test_a_chain_of_parts_equals_one_uninterrupted_run() -> None:
    uninterrupted = run_learning(fresh(seed=5), sphere_batch, evaluations=14, initial=X0)
    part = learn_until(fresh(seed=5), sphere_batch, evaluations=14, initial=X0, pause_at=5)
    stops = []
    while isinstance(part, InfancyCheckpoint):
        stops.append(part.evaluations)
        part = learn_until(fresh(seed=99), sphere_batch, evaluations=14, initial=X0,
                           resume=part, pause_at=part.evaluations + 5)
    assert stops == [7, 13]  # the first told batch at or after 5, then after 7 + 5 = 12
    assert part.curve == uninterrupted.curve
    np.testing.assert_array_equal(part.best_parameters, uninterrupted.best_parameters)
