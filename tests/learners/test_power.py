"""RL PoWER and its (10+1)-ES improvement (paper 001): the rules as documented."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from learners import make_learner
from learners.base import LearnerError
from learners.growth import Growth
from learners.policy_ranking import power_weights


def unit(name, x0, **options):
    n = len(x0)
    return make_learner(
        name,
        x0=np.asarray(x0, dtype=float),
        bounds=(np.zeros(n), np.ones(n)),
        rng=np.random.default_rng(0),
        **options,
    )


class AddControlPoint:
    """Spline-like growth for tests: ``joints`` rows of n periodic points -> n + 1 points."""

    def __init__(self, joints: int) -> None:
        self.joints = joints

    def __call__(self, vector: np.ndarray) -> np.ndarray:
        rows = vector.reshape(self.joints, -1)
        n = rows.shape[1]
        old_t, new_t = np.arange(n) / n, np.arange(n + 1) / (n + 1)
        return np.concatenate([np.interp(new_t, old_t, row, period=1.0) for row in rows])


def test_power_weights_use_rewards_and_shift_negative_ones():
    assert np.allclose(power_weights(np.array([1.0, 3.0]), worst_seen=0.5), [0.25, 0.75])
    assert np.allclose(power_weights(np.array([-1.0, 1.0]), worst_seen=-3.0), [2 / 6, 4 / 6])
    assert np.allclose(power_weights(np.zeros(4), worst_seen=0.0), 0.25)


def test_power_exploitation_is_the_reward_weighted_ranking():
    power = unit("power", [0.5, 0.5], sigma=1e-12)
    first = power.ask()
    power.tell(first, [1.0])
    second = power.ask()
    power.tell(second, [3.0])
    expected = (1.0 * first[0] + 3.0 * second[0]) / 4.0
    assert np.allclose(power.ask()[0], expected, atol=1e-9)


def test_power_sigma_starts_at_0_8_and_decays_0_98_per_evaluation():
    power = unit("power", [0.5] * 3)
    assert power.sigma == 0.8
    for _ in range(11):
        power.tell(power.ask(), [1.0])
    assert power.sigma == pytest.approx(0.8 * 0.98**10)  # the first evaluation is x0 itself


def test_power_ranking_keeps_the_best_ten():
    power = unit("power", [0.5] * 2)
    rewards = np.random.default_rng(3).uniform(0, 10, 25)
    for value in rewards:
        power.tell(power.ask(), [value])
    kept = [reward for _, reward in power.ranking]
    assert kept == sorted(rewards, reverse=True)[:10]


@pytest.mark.parametrize("name", ["power", "power-es"])
def test_spline_growth_lengthens_policies_and_bounds(name):
    growth = Growth(every_evaluations=5, resample=AddControlPoint(joints=2), max_growths=2)
    learner = make_learner(
        name,
        x0=np.full(6, 0.5),
        bounds=(np.zeros(6), np.ones(6)),
        rng=np.random.default_rng(1),
        growth=growth,
    )
    lengths = []
    for _ in range(16):
        batch = learner.ask()
        lengths.append(batch[0].size)
        learner.tell(batch, [float(np.sum(batch[0]))])
    assert lengths == [6] * 5 + [8] * 5 + [10] * 6  # 3 -> 4 -> 5 points per joint, then stop
    low, high = learner.bounds
    assert np.array_equal(low, np.zeros(10)) and np.array_equal(high, np.ones(10))
    assert all(vector.size == 10 for vector, _ in learner.ranking)
    restored = pickle.loads(pickle.dumps(learner))
    assert np.array_equal(restored.ask()[0], learner.ask()[0])


def test_power_es_child_is_the_weighted_mean_of_the_two_best_of_three():
    # With three members both binary tournaments always end with the best two.
    es = unit("power-es", [0.5, 0.5], sigma=1e-9, min_sigma=1e-9, max_sigma=1e-9)
    members = []
    for value in (1.0, 4.0, 2.0):
        batch = es.ask()
        es.tell(batch, [value])
        members.append(batch[0])
    child = es.ask()[0]
    expected = (4.0 * members[1] + 2.0 * members[2]) / 6.0
    assert np.allclose(child, expected, atol=1e-6)


def test_power_es_is_elitist_ten_plus_one():
    es = unit("power-es", [0.5] * 3)
    rewards = np.random.default_rng(5).uniform(0, 1, 40)
    for value in rewards:
        es.tell(es.ask(), [value])
    kept = [reward for _, reward in es.ranking]
    assert kept == sorted(rewards, reverse=True)[:10]


def test_power_es_step_sizes_self_adapt():
    es = unit("power-es", [0.5] * 4, sigma=0.2, tau=0.5)
    sigmas = []
    for _ in range(30):
        batch = es.ask()
        sigmas.append(es._child_sigma)
        es.tell(batch, [-float(np.sum((batch[0] - 0.3) ** 2))])
    log_ratios = np.diff(np.log(sigmas[1:]))
    assert np.std(log_ratios) > 0.1  # sigma' = sigma * exp(tau N(0,1)) varies
    assert len({round(s, 12) for s in sigmas}) > 20


def test_growth_rejects_bad_schedules_and_mismatched_resamples():
    with pytest.raises(LearnerError, match="every_evaluations must be >= 1"):
        Growth(every_evaluations=0, resample=AddControlPoint(joints=1))
    power = unit("power", [0.5] * 4)
    batch = power.ask()
    with pytest.raises(LearnerError, match=r"grow\(\) between ask\(\) and tell\(\)"):
        power.grow(AddControlPoint(joints=2))
    power.tell(batch, [1.0])
    power.grow(AddControlPoint(joints=2))
    assert power.ask()[0].size == 6
