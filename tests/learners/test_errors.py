"""Bad input raises LearnerError with a message that says what is wrong."""

from __future__ import annotations

import numpy as np
import pytest

from learners import VECTOR_LEARNERS, make_learner
from learners.base import LearnerError

X0 = np.zeros(3)
BOUNDS = (-np.ones(3), np.ones(3))


def build(name, **overrides):
    arguments = {"x0": X0, "bounds": BOUNDS, "rng": np.random.default_rng(0), **overrides}
    return make_learner(name, **arguments)


def test_unknown_learner_lists_the_known_ones():
    with pytest.raises(LearnerError, match=r"unknown learner 'sgd' \(known: spsa, power"):
        build("sgd")


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_bounds_of_the_wrong_length(name):
    with pytest.raises(LearnerError, match=rf"learner '{name}': bounds have length 2/2 .* has 3"):
        build(name, bounds=(-np.ones(2), np.ones(2)))


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_unknown_option_is_named(name):
    with pytest.raises(LearnerError, match=rf"learner '{name}': unknown option 'sigmaa'"):
        build(name, sigmaa=0.1)


@pytest.mark.parametrize(
    ("name", "option", "message"),
    [
        ("spsa", {"gains": "slow"}, "gains must be 'fixed' or 'decaying'"),
        ("spsa", {"c": 0.0}, "c must be in"),
        ("spsa", {"epsilon": -1.0}, "epsilon must be > 0"),
        ("power", {"sigma_decay": 1.5}, "sigma_decay must be in"),
        ("power", {"growth": 3}, "growth must be a learners.growth.Growth"),
        ("power-es", {"ranking_size": 1}, "ranking_size must be >= 2"),
        ("es", {"sigma": 0.0}, "sigma must be > 0"),
        ("annealing", {"cooling": 0.0}, "cooling must be in"),
        ("hillclimb", {"neighbours": 0}, "neighbours must be >= 1"),
        ("surrogate", {"levels": 4}, "levels must be a prime"),
        ("surrogate", {"model": "cubic"}, "model must be"),
        ("cmaes", {"popsize": 1}, "popsize must be >= 2"),
    ],
)
def test_bad_option_value(name, option, message):
    with pytest.raises(LearnerError, match=rf"learner '{name}': option {message}"):
        build(name, **option)


@pytest.mark.parametrize("name", VECTOR_LEARNERS)
def test_missing_argument_bad_rng_and_bad_bounds(name):
    with pytest.raises(LearnerError, match="missing argument 'x0'"):
        make_learner(name, bounds=BOUNDS, rng=np.random.default_rng(0))
    with pytest.raises(LearnerError, match=r"rng must be a numpy\.random\.Generator"):
        build(name, rng=42)
    with pytest.raises(LearnerError, match="bounds must be finite"):
        build(name, bounds=(-np.ones(3), np.full(3, np.inf)))
    with pytest.raises(LearnerError, match="lower bound exceeds"):
        build(name, bounds=(np.ones(3), -np.ones(3)))
    with pytest.raises(LearnerError, match="bounds must be a pair"):
        build(name, bounds=np.ones(3))


def test_neat_needs_a_cppn_config_and_vector_learners_refuse_one():
    with pytest.raises(LearnerError, match="missing argument 'cppn_config'"):
        make_learner("neat", rng=np.random.default_rng(0))
    with pytest.raises(LearnerError, match=r"cppn_config must be a genome\.cppn\.CppnConfig"):
        make_learner("neat", cppn_config={"num_inputs": 2}, rng=np.random.default_rng(0))
    with pytest.raises(LearnerError, match="takes x0 and bounds, not cppn_config"):
        build("es", cppn_config=object())
