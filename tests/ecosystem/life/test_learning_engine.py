"""The rules of learning inside a life, tested once against the engine (born candidate first,
exact budget, a cut last batch recorded but not told, first best wins), and both drivers shown
to follow them: episodic infancy (learn_in_batches) and window learning (WindowLearning) give the
same curve, best and told batches for the same learner and fitness."""

from __future__ import annotations

import pickle
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pytest

from ecosystem.life.infancy import learn_in_batches
from ecosystem.life.learning import LearningEngine, LearningResult, same_candidate
from ecosystem.life.windows import WindowLearning
from learners.base import Best, LearnerError


class ScriptedLearner:
    """Asks fixed batches of distinct vectors (``[k, j]`` for batch k, candidate j, from 1 and 0)
    and records what it is told."""

    name = "scripted"

    def __init__(self, batch: int = 3) -> None:
        self.batch = batch
        self.asked = 0
        self.told: list[tuple[list[np.ndarray], list[float]]] = []

    def ask(self) -> list[Any]:
        self.asked += 1
        return [np.array([float(self.asked), float(j)]) for j in range(self.batch)]

    def tell(self, candidates: Sequence[Any], fitness: Sequence[float]) -> None:
        self.told.append((list(candidates), list(fitness)))

    @property
    def best(self) -> Best | None:
        return None


BORN = np.array([9.0, 9.0])


def run(engine: LearningEngine, fitness: Callable[[np.ndarray], float]) -> list[np.ndarray]:
    """Everything ``engine`` runs until its budget is spent, a batch at a time."""
    ran = []
    while not engine.done:
        for candidate in engine.next_candidates():
            ran.append(candidate)
            engine.record(fitness(candidate))
    return ran


def by_sum(x: np.ndarray) -> float:
    return float(np.sum(x))


def test_the_born_candidate_runs_first_counts_and_is_not_told() -> None:
    learner = ScriptedLearner(batch=3)
    engine = LearningEngine(learner=learner, budget=7, initial=BORN)
    ran = run(engine, by_sum)
    np.testing.assert_array_equal(ran[0], BORN)
    assert engine.initial_fitness == engine.curve[0] == by_sum(BORN)
    assert len(ran) == 7  # the born candidate counts towards the budget
    assert sum(same_candidate(c, BORN) for told, _ in learner.told for c in told) == 0
    assert [len(told) for told, _ in learner.told] == [3, 3]


def test_the_born_candidate_asked_first_by_the_learner_runs_once_as_the_learners() -> None:
    learner = ScriptedLearner(batch=3)
    born = np.array([1.0, 0.0])  # the learner's first candidate
    ran = run(LearningEngine(learner=learner, budget=6, initial=born), by_sum)
    assert sum(same_candidate(c, born) for c in ran) == 1
    assert same_candidate(learner.told[0][0][0], born)


def test_without_a_born_candidate_the_learners_first_is_the_initial_one() -> None:
    engine = LearningEngine(learner=ScriptedLearner(), budget=2)
    run(engine, by_sum)
    assert same_candidate(engine.initial_parameters, np.array([1.0, 0.0]))


def test_the_budget_is_exact_and_a_cut_last_batch_is_recorded_not_told() -> None:
    learner = ScriptedLearner(batch=3)
    engine = LearningEngine(learner=learner, budget=8, initial=BORN)
    ran = run(engine, lambda x: 100.0 if x[0] == 3 else -by_sum(x))
    assert len(ran) == len(engine.curve) == 8  # 1 born + 3 + 3 told + 1 of the third batch
    assert learner.asked == 3 and len(learner.told) == 2
    assert engine.best_fitness == 100.0  # the cut batch's candidate is the best
    np.testing.assert_array_equal(engine.best_parameters, [3.0, 0.0])
    with pytest.raises(LearnerError, match="budget is spent"):
        engine.next_candidates()


def test_the_first_of_equal_bests_wins_and_keeps_its_outcome() -> None:
    engine = LearningEngine(learner=ScriptedLearner(batch=4), budget=4)
    for value, outcome in zip([1.0, 5.0, 5.0, 2.0], ["a", "b", "c", "d"], strict=True):
        engine.next_candidates()
        engine.record(value, outcome)  # type: ignore[arg-type]
    np.testing.assert_array_equal(engine.best_parameters, [1.0, 1.0])
    assert engine.best_fitness == 5.0 and engine.best_outcome == "b"


@pytest.mark.parametrize("budget", [0, -3, 2.5, True])
def test_a_bad_budget_is_a_learner_error(budget: Any) -> None:
    with pytest.raises(LearnerError, match="budget must be a whole number >= 1"):
        LearningEngine(learner=ScriptedLearner(), budget=budget)


def test_a_fitness_without_a_candidate_is_an_error() -> None:
    with pytest.raises(LearnerError, match="no candidate is waiting"):
        LearningEngine(learner=ScriptedLearner(), budget=3).record(1.0)


def test_a_checkpoint_is_taken_between_batches_only_and_resumes_the_same_engine() -> None:
    whole = LearningEngine(learner=ScriptedLearner(), budget=10, initial=BORN)
    run(whole, by_sum)
    engine = LearningEngine(learner=ScriptedLearner(), budget=10, initial=BORN)
    with pytest.raises(LearnerError, match="between two batches"):
        engine.checkpoint(wall_s=0.0)  # nothing has run yet
    first = engine.next_candidates()
    engine.record(by_sum(first[0]))
    with pytest.raises(LearnerError, match="between two batches"):
        engine.checkpoint(wall_s=0.0)
    for candidate in first[1:]:
        engine.record(by_sum(candidate))
    checkpoint = pickle.loads(pickle.dumps(engine.checkpoint(wall_s=1.5)))
    assert checkpoint.evaluations == 4 and checkpoint.wall_s == 1.5
    resumed = LearningEngine.resumed(checkpoint, learner=ScriptedLearner(), budget=10)
    run(resumed, by_sum)
    assert resumed.curve == whole.curve and resumed.best_fitness == whole.best_fitness
    np.testing.assert_array_equal(resumed.best_parameters, whole.best_parameters)
    assert told(resumed.learner) == told(whole.learner)  # type: ignore[arg-type]


def test_resume_refuses_another_learner_or_a_smaller_budget() -> None:
    engine = LearningEngine(learner=ScriptedLearner(), budget=7)
    run(engine, by_sum)
    checkpoint = engine.checkpoint(wall_s=0.0)
    other = ScriptedLearner()
    other.name = "another"
    with pytest.raises(LearnerError, match="checkpoint is of learner 'scripted'"):
        LearningEngine.resumed(checkpoint, learner=other, budget=7)
    with pytest.raises(LearnerError, match="more than the budget of 3"):
        LearningEngine.resumed(checkpoint, learner=ScriptedLearner(), budget=3)


def test_a_result_before_the_budget_is_spent_is_an_error() -> None:
    with pytest.raises(LearnerError, match="not spent its budget"):
        LearningEngine(learner=ScriptedLearner(), budget=3).result(wall_s=0.0)


def noisy(x: np.ndarray) -> float:
    """A fitness with ties: equal for candidates of equal sum, so first-best-wins matters."""
    return float(np.round(-np.sum((np.asarray(x) - 2.0) ** 2)))


def live_windows(learning: WindowLearning, fitness: Callable[[np.ndarray], float]) -> None:
    while not learning.done:
        learning.observe(fitness(learning.next_candidate()))


@pytest.mark.parametrize(("budget", "initial"), [(8, BORN), (9, None), (1, BORN), (6, None)])
def test_both_drivers_follow_the_engine_to_the_same_curve_best_and_tells(
    budget: int, initial: np.ndarray | None,
) -> None:
    by_batches, by_windows, by_engine = (ScriptedLearner(batch=3) for _ in range(3))
    result = learn_in_batches(by_batches, lambda cs: [noisy(c) for c in cs],
                              evaluations=budget, initial=initial)
    learning = WindowLearning(learner=by_windows, budget=budget, initial=initial)
    live_windows(learning, noisy)
    engine = LearningEngine(learner=by_engine, budget=budget, initial=initial)
    run(engine, noisy)
    assert isinstance(result, LearningResult)
    assert result.curve == learning.curve == tuple(engine.curve)
    assert result.best_fitness == learning.best_fitness == engine.best_fitness
    np.testing.assert_array_equal(result.best_parameters, learning.best_parameters)
    np.testing.assert_array_equal(learning.best_parameters, engine.best_parameters)
    assert told(by_batches) == told(by_windows) == told(by_engine)


def told(learner: ScriptedLearner) -> list[tuple[list[list[float]], list[float]]]:
    return [([c.tolist() for c in cs], fs) for cs, fs in learner.told]
