"""The learner registry: the derived lists agree with the entries, and every learner it holds,
whatever candidates it takes, improves on a cheap noisy problem of its kind."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from learner_problems import PROBLEMS

from genome.cppn import CppnConfig, CppnGenome
from genome.cppn_network import cppn_network
from learners import (
    CPPN_LEARNERS,
    LEARNER_NAMES,
    REGISTRY,
    TABLE_LEARNERS,
    VECTOR_LEARNERS,
    LearnerError,
    learner_genome_kind,
    make_learner,
)

CPPN_CONFIG = CppnConfig(num_inputs=2, num_outputs=1, pop_size=20)
ROWS = np.random.default_rng(0).uniform(-1.0, 1.0, (32, 2))
TABLE_TARGET = np.random.default_rng(1).integers(0, 4, 30)


def cppn_regression(genome: CppnGenome) -> float:
    """Negative mean squared error of the CPPN against a smooth 2-D target."""
    outputs = cppn_network(genome, CPPN_CONFIG).activate(ROWS)[:, 0]
    return -float(np.mean((outputs - 0.5 * np.sin(2.0 * ROWS[:, 0]) - 0.3 * ROWS[:, 1]) ** 2))


def table_distance(table: Any) -> float:
    """Negative L1 distance of an integer table to a fixed target table."""
    return -float(np.sum(np.abs(np.asarray(table, dtype=float) - TABLE_TARGET)))


@dataclass(frozen=True, kw_only=True)
class KindProblem:
    """A noise-free fitness over one kind of candidates, the learners' arguments, the noise."""

    value: Callable[[Any], float]
    arguments: dict[str, Any]
    noise: float


SPHERE = PROBLEMS["sphere"]
KIND_PROBLEMS: dict[str, KindProblem] = {
    "vector": KindProblem(value=SPHERE.value, noise=SPHERE.noise,
                          arguments={"x0": SPHERE.x0, "bounds": SPHERE.bounds}),
    "cppn": KindProblem(value=cppn_regression, noise=0.01,
                        arguments={"cppn_config": CPPN_CONFIG}),
    "table": KindProblem(value=table_distance, noise=0.1, arguments={
        "x0": np.zeros(TABLE_TARGET.size), "bounds": (np.zeros(TABLE_TARGET.size),
                                                      np.full(TABLE_TARGET.size, 3))}),
}


def test_the_learners_by_candidate_kind_are_these() -> None:
    assert VECTOR_LEARNERS == ("spsa", "power", "power-es", "es", "annealing", "hillclimb",
                               "surrogate", "cmaes")
    assert (CPPN_LEARNERS, TABLE_LEARNERS) == (("neat",), ("ga",))
    assert LEARNER_NAMES == VECTOR_LEARNERS + CPPN_LEARNERS + TABLE_LEARNERS
    assert [learner_genome_kind(n) for n in ("cmaes", "neat", "ga")] == ["vector", "cppn",
                                                                         "table"]
    with pytest.raises(LearnerError, match="unknown learner 'nope' \\(known: spsa, power"):
        learner_genome_kind("nope")


@pytest.mark.parametrize("name", REGISTRY)
def test_every_learner_improves_on_a_cheap_noisy_problem_of_its_kind(name: str) -> None:
    problem = KIND_PROBLEMS[REGISTRY[name].candidates]
    learner = make_learner(name, rng=np.random.default_rng(3), **problem.arguments)
    assert learner.name == name
    noise = np.random.default_rng(4)
    first = max(problem.value(c) for c in learner.ask())
    used = 0
    while used + len(batch := learner.ask()) <= 200:
        learner.tell(batch, [problem.value(c) + problem.noise * noise.standard_normal()
                             for c in batch])
        used += len(batch)
    assert learner.best is not None
    assert problem.value(learner.best.parameters) > first
