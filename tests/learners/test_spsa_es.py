"""SPSA (paper 000, eqs. 4-6) and the (1+1)-ES: their rules, and the noisy 10-D sphere."""

from __future__ import annotations

import math

import numpy as np
import pytest
from learner_problems import Problem, run_learner, sphere

from learners import make_learner
from learners.base import LearnerError

SPHERE10 = Problem(
    name="sphere10", function=sphere, dimension=10, bound=5.0, start=3.0, noise=0.01, optimum=0.0
)
"""Noisy 10-D sphere: start at distance 9.5 from the optimum, noise N(0, 0.01^2)."""


def unit_learner(name, x0, **options):
    """A learner on the unit box, so unit coordinates are parameter values."""
    n = len(x0)
    bounds = (np.zeros(n), np.ones(n))
    return make_learner(
        name, x0=np.asarray(x0), bounds=bounds, rng=np.random.default_rng(0), **options
    )


def test_spsa_pair_is_theta_plus_minus_c_bernoulli():
    spsa = unit_learner("spsa", [0.5] * 6)
    plus, minus = spsa.ask()
    delta = (plus - 0.5) / 0.025
    assert np.allclose(np.abs(delta), 1.0)
    assert np.allclose(minus, 0.5 - 0.025 * delta)


def test_spsa_step_is_eq_4_to_6_with_the_max_step():
    spsa = unit_learner("spsa", [0.5] * 4, a=0.0015, c=0.025, epsilon=0.05)
    plus, minus = spsa.ask()
    delta = np.sign(plus - minus)
    # y+ - y- = 1 (a 1 cm/s difference): a * g = 0.0015 / 0.05 = 0.03 per coordinate.
    spsa.tell([plus, minus], [1.0, 0.0])
    assert np.allclose(spsa.theta, 0.5 + 0.03 * delta)
    plus, minus = spsa.ask()
    delta = np.sign(plus - minus)
    before = spsa.theta
    spsa.tell([plus, minus], [0.0, 100.0])  # a huge step, clipped to epsilon
    assert np.allclose(spsa.theta, before - 0.05 * delta)


def test_spsa_paper_gain_is_10_8_degrees_per_cm_s_on_a_full_cycle_phase():
    spsa = make_learner(
        "spsa",
        x0=np.zeros(8),
        bounds=(-np.pi * np.ones(8), np.pi * np.ones(8)),
        rng=np.random.default_rng(1),
    )
    plus, minus = spsa.ask()
    assert np.allclose(np.degrees(np.abs(plus)), 9.0)  # c = 0.025 of a cycle
    spsa.tell([plus, minus], [1.0, 0.0])
    assert np.allclose(np.degrees(np.abs(spsa.theta)), 10.8)


def test_spsa_decaying_gains_follow_spall():
    spsa = unit_learner("spsa", [0.5], gains="decaying", a=0.2, c=0.1, A=10)
    a_k, c_k = spsa.gains(4)
    assert a_k == pytest.approx(0.2 / 15**0.602)
    assert c_k == pytest.approx(0.1 / 5**0.101)
    assert unit_learner("spsa", [0.5]).gains(1000) == (0.0015, 0.025)


def test_spsa_clipped_pair_divides_by_the_actual_spread():
    spsa = unit_learner("spsa", [0.99, 0.5], a=0.0005, c=0.025)
    plus, minus = spsa.ask()
    spread = plus - minus
    delta = np.sign(spread)
    assert abs(spread[0]) == pytest.approx(0.035)  # 0.99 + 0.025 was clipped to 1
    assert abs(spread[1]) == pytest.approx(0.05)  # 2 c
    difference = -delta[0]  # y+ - y-: the step on coordinate 0 points away from the bound
    spsa.tell([plus, minus], [difference, 0.0])
    # g_i = (y+ - y-) / (x+_i - x-_i): a / 0.035 on the clipped coordinate, not a / (2 c).
    assert spsa.theta[0] == pytest.approx(0.99 - 0.0005 / 0.035)
    assert spsa.theta[1] == pytest.approx(0.5 + 0.0005 * difference * delta[1] / 0.05)


def test_spsa_wrap_moves_an_angle_through_the_end_of_its_range():
    spsa = unit_learner("spsa", [0.99, 0.01], a=0.0015, c=0.025, wrap=True)
    plus, minus = spsa.ask()
    assert np.all((plus >= 0) & (plus < 1) & (minus >= 0) & (minus < 1))
    delta = np.where(np.isclose(plus, np.remainder([0.99 + 0.025, 0.01 + 0.025], 1.0)), 1.0, -1.0)
    np.testing.assert_allclose(minus, np.remainder(np.array([0.99, 0.01]) - 0.025 * delta, 1.0))
    spsa.tell([plus, minus], [1.0, 0.0])  # eq. 4 exactly: (y+ - y-) / (2 c Delta_i)
    np.testing.assert_allclose(spsa.theta, np.remainder([0.99 + 0.03 * delta[0],
                                                         0.01 + 0.03 * delta[1]], 1.0))
    assert not np.allclose(spsa.theta, [1.0, 0.0])  # not stuck on the bounds
    with pytest.raises(LearnerError, match="wrap"):
        unit_learner("spsa", [0.5], c=0.3, wrap=True)


@pytest.mark.parametrize(
    "options",
    [{"gains": "decaying", "a": 0.005}, {"a": 0.0003}],
    ids=["decaying", "fixed"],
)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spsa_comes_near_the_optimum_of_a_noisy_10d_sphere(options, seed):
    run = run_learner("spsa", SPHERE10, 400, seed, **options)
    distance = np.linalg.norm(run.learner.theta - SPHERE10.x_opt)
    assert distance < 0.1  # 1 % of the start's distance 9.5


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_one_plus_one_es_comes_near_the_optimum_of_a_noisy_10d_sphere(seed):
    run = run_learner("es", SPHERE10, 400, seed)
    distance = np.linalg.norm(run.learner.best.parameters - SPHERE10.x_opt)
    assert distance < 0.5  # 5 % of the start's distance 9.5


def test_one_fifth_rule_factors():
    es = unit_learner("es", [0.5] * 3, sigma=0.1)
    es.tell(es.ask(), [0.0])  # x0 evaluated: the parent
    d = math.sqrt(4.0)
    es.tell(es.ask(), [1.0])  # success
    assert es.sigma == pytest.approx(0.1 * math.exp(1 / d))
    es.tell(es.ask(), [-1.0])  # failure
    assert es.sigma == pytest.approx(0.1 * math.exp(1 / d) * math.exp(-0.25 / d))
    # Stationary at a success rate of 1/5: one success and four failures leave sigma unchanged.
    start = es.sigma
    for value in (2.0, -5.0, -5.0, -5.0, -5.0):
        es.tell(es.ask(), [value])
    assert es.sigma == pytest.approx(start)


def test_es_parent_is_replaced_only_by_at_least_as_good_offspring():
    es = unit_learner("es", [0.5, 0.5])
    es.tell(es.ask(), [1.0])
    worse = es.ask()
    es.tell(worse, [0.5])
    assert np.array_equal(es.parent, [0.5, 0.5]) and es.parent_fitness == 1.0
    equal = es.ask()
    es.tell(equal, [1.0])
    assert np.array_equal(es.parent, equal[0]) and es.parent_fitness == 1.0


def test_es_reevaluation_averages_the_parent_fitness():
    es = unit_learner("es", [0.5, 0.5], reevaluate_every=2)
    es.tell(es.ask(), [1.0])
    for _ in range(2):
        es.tell(es.ask(), [0.0])  # two failures
    again = es.ask()
    assert np.array_equal(again[0], [0.5, 0.5])  # the parent again
    es.tell(again, [0.0])
    assert es.parent_fitness == 0.5
    offspring = es.ask()
    es.tell(offspring, [0.6])  # beats the averaged parent (0.5), not the first measurement (1.0)
    assert np.array_equal(es.parent, offspring[0]) and es.parent_fitness == 0.6


PHASE_TARGET = np.array([np.pi, -np.pi / 2, np.pi / 2, 0.5, -1.0, 2.0, -2.5, 1.5])


def gait_speed_cm_s(phases: np.ndarray) -> float:
    """A synthetic gait: 10 cm/s plus up to 5 cm/s for phase shifts matching PHASE_TARGET."""
    return 10.0 + 5.0 * float(np.mean(np.cos(phases - PHASE_TARGET)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spsa_with_the_paper_gains_learns_eight_phase_shifts(seed):
    # Paper 000's set-up: eight phase shifts from 0, speed measured in cm/s with noise
    # sigma 0.5 cm/s, fixed gains a = 0.0015 and c = 0.025 (the defaults).
    spsa = make_learner(
        "spsa",
        x0=np.zeros(8),
        bounds=(np.full(8, -np.pi), np.full(8, np.pi)),
        rng=np.random.default_rng(seed),
    )
    noise = np.random.default_rng(seed + 50)
    for _ in range(150):  # 300 evaluations
        pair = spsa.ask()
        spsa.tell(pair, [gait_speed_cm_s(x) + 0.5 * noise.standard_normal() for x in pair])
    assert gait_speed_cm_s(np.zeros(8)) < 9.6
    assert gait_speed_cm_s(spsa.theta) > 13.0  # of at most 15
