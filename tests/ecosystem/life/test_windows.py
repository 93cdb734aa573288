"""Window learning: an ask/tell learner on consecutive windows of one life, one window at a time.
(The rules it follows, and the same curve as the episodic driver: test_learning_engine.py.)"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from ecosystem.life.windows import WindowLearning
from learners import make_learner
from learners.base import LearnerError


def _learner(name: str = "es", seed: int = 0):  # type: ignore[no-untyped-def]
    x0 = np.zeros(3)
    bounds = (np.full(3, -1.0), np.full(3, 1.0))
    return make_learner(name, x0=x0, bounds=bounds, rng=np.random.default_rng(seed))


def _fitness(x: np.ndarray) -> float:
    return -float(np.sum((np.asarray(x) - 0.5) ** 2))


def _live(learning: WindowLearning) -> list[np.ndarray]:
    ran = []
    while not learning.done:
        candidate = learning.next_candidate()
        ran.append(np.asarray(candidate, dtype=float))
        learning.observe(_fitness(candidate))
    return ran


def test_windows_learn_like_the_episodic_loop() -> None:
    learning = WindowLearning(learner=_learner("es", seed=3), budget=60, initial=np.zeros(3))
    _live(learning)
    assert learning.best_fitness > learning.curve[0] + 0.2


def test_a_window_must_be_observed_before_the_next_and_only_once() -> None:
    learning = WindowLearning(learner=_learner(), budget=3)
    with pytest.raises(LearnerError, match="no window"):
        learning.observe(1.0)
    learning.next_candidate()
    with pytest.raises(LearnerError, match="still under way"):
        learning.next_candidate()


def test_learning_pickled_mid_batch_continues_identically() -> None:
    a = WindowLearning(learner=_learner("cmaes", seed=5), budget=20, initial=np.zeros(3))
    for _ in range(7):
        a.observe(_fitness(a.next_candidate()))
    b = pickle.loads(pickle.dumps(a))
    rest_a, rest_b = _live(a), _live(b)
    assert all(np.array_equal(x, y) for x, y in zip(rest_a, rest_b, strict=True))
    assert a.curve == b.curve


def test_between_batches_once_the_learners_whole_batch_has_run() -> None:
    learning = WindowLearning(learner=_learner("cmaes"), budget=20, initial=np.zeros(3))
    assert learning.between_batches
    learning.next_candidate()
    assert not learning.between_batches  # a window under way
    learning.observe(0.0)
    assert not learning.between_batches  # the born window ran, the learner's batch waits
    while not learning.between_batches:
        learning.observe(_fitness(learning.next_candidate()))
    assert len(learning.curve) == 1 + len(_learner("cmaes").ask())
