"""The ask/tell contract, checked for every vector learner of the registry."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from learner_problems import PROBLEMS, run_learner

from learners import VECTOR_LEARNERS, make_learner, save_state
from learners.base import LearnerError, load_state

STARTS_AT_X0 = ("power", "power-es", "es", "annealing", "hillclimb")


def drive(learner, function, tells):
    """Ask/tell ``tells`` times; returns every asked batch."""
    batches = []
    for _ in range(tells):
        batch = learner.ask()
        learner.tell(batch, [function(x) for x in batch])
        batches.append(batch)
    return batches


def new(name, seed=0, problem="rastrigin", **options):
    p = PROBLEMS[problem]
    return make_learner(name, x0=p.x0, bounds=p.bounds, rng=np.random.default_rng(seed), **options)


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_candidates_stay_inside_the_bounds(name):
    # Start in a corner, where every perturbation pushes half of the coordinates outside.
    low, high = np.array([-1.0, 0.0, 2.0, -5.0]), np.array([1.0, 0.5, 2.0, 5.0])
    learner = make_learner(name, x0=high, bounds=(low, high), rng=np.random.default_rng(3))
    for batch in drive(learner, lambda x: float(np.sum(x)), 30):
        for x in batch:
            assert x.shape == (4,)
            assert np.all(x >= low) and np.all(x <= high)
            assert x[2] == 2.0  # a zero-width range stays put


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_same_seed_same_sequence_other_seed_other_sequence(name):
    f = PROBLEMS["rastrigin"].value
    a = drive(new(name, seed=5), f, 12)
    b = drive(new(name, seed=5), f, 12)
    c = drive(new(name, seed=6), f, 12)
    flat = [np.concatenate(batches) for batches in (a, b, c)]
    assert np.array_equal(flat[0], flat[1])
    # The surrogate learner has no randomness at all (design, fit, argmax, finite differences).
    assert np.array_equal(flat[0], flat[2]) == (name == "surrogate")


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_restored_learner_continues_exactly_like_the_uninterrupted_one(name):
    f = PROBLEMS["rastrigin"].value
    original = new(name, seed=11)
    drive(original, f, 7)
    state = save_state(original)
    continued = drive(original, f, 9)
    restored = load_state(state)
    resumed = drive(restored, f, 9)
    assert np.array_equal(np.concatenate(continued), np.concatenate(resumed))
    assert np.array_equal(restored.best.parameters, original.best.parameters)
    assert restored.best.fitness == original.best.fitness
    assert restored.evaluations == original.evaluations


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_ask_is_idempotent_until_tell_and_pickles_mid_batch(name):
    learner = new(name, seed=2)
    first = learner.ask()
    again = learner.ask()
    assert all(np.array_equal(x, y) for x, y in zip(first, again, strict=True))
    restored = pickle.loads(pickle.dumps(learner))
    assert all(np.array_equal(x, y) for x, y in zip(first, restored.ask(), strict=True))


@pytest.mark.parametrize("name", STARTS_AT_X0)
def test_sequential_learners_evaluate_x0_first_bit_for_bit(name):
    p = PROBLEMS["rastrigin"]
    x0 = p.x0 + 0.123456789  # not representable exactly through the unit box
    learner = make_learner(name, x0=x0, bounds=p.bounds, rng=np.random.default_rng(0))
    assert np.array_equal(learner.ask()[0], x0)


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_best_is_the_best_told_evaluation(name):
    learner = new(name, seed=4)
    assert learner.best is None
    told = []
    for batch in drive(learner, PROBLEMS["sphere"].value, 10):
        told.extend(batch)
    values = [PROBLEMS["sphere"].value(x) for x in told]
    assert learner.best.fitness == max(values)
    assert np.array_equal(learner.best.parameters, told[int(np.argmax(values))])


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_tell_rejects_what_was_not_asked(name):
    learner = new(name)
    with pytest.raises(LearnerError, match="without a pending ask"):
        learner.tell([np.zeros(4)], [0.0])
    batch = learner.ask()
    with pytest.raises(LearnerError, match="fitness values"):
        learner.tell(batch, [0.0] * (len(batch) + 1))
    with pytest.raises(LearnerError, match="candidate 0 told is not the one asked"):
        learner.tell([b + 1.0 for b in batch], [0.0] * len(batch))
    with pytest.raises(LearnerError, match="NaN"):
        learner.tell(batch, [float("nan")] * len(batch))
    learner.tell(batch, [0.0] * len(batch))  # the pending batch is still there


def test_run_helper_counts_whole_batches():
    run = run_learner("cmaes", PROBLEMS["sphere"], 20, seed=0)
    assert run.evaluations == 16  # popsize 8 for n = 4: two generations fit in 20
