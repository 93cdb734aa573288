"""The lookup-table GA of paper 002: elitism, parents from the best K, mutation rate, seeds."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from learners import LearnerError, learner_genome_kind, make_learner
from learners.table_ga import TableGA


def new(size=40, n_values=4, seed=0, **options) -> TableGA:
    learner = make_learner("ga", x0=np.zeros(size), bounds=(np.zeros(size),
                           np.full(size, n_values - 1)), rng=np.random.default_rng(seed),
                           **options)
    assert isinstance(learner, TableGA)
    return learner


def ones(batch):
    return [float(np.sum(t)) for t in batch]


def test_ga_is_a_table_learner_with_checked_arguments():
    assert learner_genome_kind("ga") == "table"
    with pytest.raises(LearnerError, match="bounds must be"):
        make_learner("ga", x0=np.zeros(3), bounds=(np.zeros(3), np.full(3, 0.5)),
                     rng=np.random.default_rng(0))
    with pytest.raises(LearnerError, match="keep"):
        new(population=10, keep=11)


def test_the_best_k_survive_unchanged_and_children_replace_the_rest():
    ga = new(population=20, keep=5)
    first = ga.ask()
    assert len(first) == 20
    fitness = ones(first)
    ga.tell(first, fitness)
    elites = [first[i] for i in np.argsort(fitness)[::-1][:5]]
    children = ga.ask()
    assert len(children) == 15  # the kept five are not re-run
    ga.tell(children, ones(children))
    survivors = {tuple(g.values) for g, _ in ga._elites}
    kept = [tuple(e) for e in elites if float(np.sum(e)) >= sorted(
        ones(children) + [float(np.sum(e)) for e in elites])[-5]]
    assert set(kept) <= survivors
    assert ga.history[1].best >= ga.history[0].best


def test_best_fitness_never_falls_and_the_ga_climbs():
    ga = new(size=60, n_values=2, population=30, keep=8, mutation_rate=0.02, seed=1)
    for _ in range(30):
        batch = ga.ask()
        ga.tell(batch, ones(batch))
    bests = [g.best for g in ga.history]
    assert all(b >= a for a, b in itertools.pairwise(bests))
    assert bests[-1] >= 55 > bests[0]


def test_children_mutate_at_the_rate_pm():
    ga = new(size=4000, n_values=2, population=12, keep=2, mutation_rate=0.1, seed=3)
    batch = ga.ask()
    ga.tell(batch, [1.0, 1.0] + [0.0] * 10)
    a, b = batch[0], batch[1]
    agree = a == b  # where both parents agree, crossover gives that value: only mutation differs
    changed = [np.mean(child[agree] != a[agree]) for child in ga.ask()]
    # pm, of which half of the uniform draws give the old value back
    assert abs(float(np.mean(changed)) - 0.05) < 0.01


def test_same_seed_same_run():
    runs = []
    for _ in range(2):
        ga = new(seed=9, population=10, keep=3)
        for _ in range(5):
            batch = ga.ask()
            ga.tell(batch, ones(batch))
        runs.append([g.best for g in ga.history] + list(ga.best.parameters))
    assert runs[0] == runs[1]


def test_a_run_can_start_from_x0_and_its_mutants():
    x0 = np.arange(40) % 4
    ga = make_learner("ga", x0=x0, bounds=(np.zeros(40), np.full(40, 3)),
                      rng=np.random.default_rng(0), population=10, keep=3, mutation_rate=0.05,
                      start_from_x0=True)
    first = ga.ask()
    assert np.array_equal(first[0], x0)
    assert all(np.mean(t != x0) < 0.3 for t in first[1:])
