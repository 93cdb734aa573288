"""Every vector learner improves its start on noisy sphere, Rosenbrock and Rastrigin.

Setting (see ``learner_problems.py``): 4 parameters, the learner's default options, noise
N(0, 0.1^2) on every evaluation, a budget of 100 evaluations (whole batches only). The factor is
``f(x0) / f(best)`` (noise-free values; all problems have maximum 0 off-centre), and
:data:`FACTORS` is the documented minimum: it holds for seeds 0-19 (the slow test checks all 20,
the default test seeds 0-2). The table of docs/learners.md quotes these numbers.
"""

from __future__ import annotations

import pytest
from learner_problems import PROBLEMS, run_learner

from learners import VECTOR_LEARNERS

BUDGET = 100

FACTORS: dict[str, dict[str, float]] = {
    "spsa": {"sphere": 100, "rosenbrock": 150, "rastrigin": 1.5},
    "power": {"sphere": 15, "rosenbrock": 15, "rastrigin": 3},
    "power-es": {"sphere": 10, "rosenbrock": 5, "rastrigin": 2.5},
    "es": {"sphere": 90, "rosenbrock": 200, "rastrigin": 1.5},
    "annealing": {"sphere": 70, "rosenbrock": 130, "rastrigin": 2},
    "hillclimb": {"sphere": 90, "rosenbrock": 200, "rastrigin": 1.5},
    "surrogate": {"sphere": 120, "rosenbrock": 500, "rastrigin": 40},
    "cmaes": {"sphere": 8, "rosenbrock": 20, "rastrigin": 2.5},
}

CASES = [(name, problem) for name in VECTOR_LEARNERS for problem in PROBLEMS]


def test_every_vector_learner_has_documented_factors():
    assert set(FACTORS) == set(VECTOR_LEARNERS)
    assert all(set(row) == set(PROBLEMS) for row in FACTORS.values())


def check(name: str, problem: str, seed: int) -> None:
    run = run_learner(name, PROBLEMS[problem], BUDGET, seed)
    assert run.evaluations <= BUDGET
    assert run.factor >= FACTORS[name][problem], (
        f"{name} on {problem}, seed {seed}: f(x0) = {run.initial:.4g}, best {run.best:.4g}, "
        f"factor {run.factor:.3g} < {FACTORS[name][problem]}"
    )


@pytest.mark.parametrize(("name", "problem"), CASES)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_learner_improves_its_start_by_the_documented_factor(name, problem, seed):
    check(name, problem, seed)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "problem"), CASES)
def test_documented_factor_holds_for_twenty_seeds(name, problem):
    for seed in range(20):
        check(name, problem, seed)
