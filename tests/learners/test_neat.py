"""The NEAT learner evolves CPPN genomes through the same ask/tell interface."""

from __future__ import annotations

import pickle
import random

import numpy as np
import pytest

from genome.cppn import CppnConfig, CppnGenome, random_cppn
from genome.cppn_network import cppn_network
from learners import make_learner, save_state
from learners.base import LearnerError, load_state

CONFIG = CppnConfig(num_inputs=2, num_outputs=1, pop_size=20)
ROWS = np.random.default_rng(0).uniform(-1.0, 1.0, (32, 2))
TARGET = 0.5 * np.sin(2.0 * ROWS[:, 0]) + 0.3 * ROWS[:, 1]


def regression_fitness(genome: CppnGenome) -> float:
    """Negative mean squared error of the CPPN against a smooth 2-D target."""
    outputs = cppn_network(genome, CONFIG).activate(ROWS)[:, 0]
    return -float(np.mean((outputs - TARGET) ** 2))


def evolve(learner, evaluations):
    batches = []
    used = 0
    while used < evaluations:
        batch = learner.ask()
        learner.tell(batch, [regression_fitness(g) for g in batch])
        batches.append(batch)
        used += len(batch)
    return batches


def new(seed=0, **options):
    return make_learner("neat", cppn_config=CONFIG, rng=np.random.default_rng(seed), **options)


def test_generations_are_batches_of_new_genomes_with_unique_keys():
    learner = new()
    batches = evolve(learner, 100)
    assert len(batches[0]) == 20
    assert all(1 <= len(b) < 20 for b in batches[1:])  # elites are not asked again
    keys = [g.key for b in batches for g in b]
    assert len(keys) == len(set(keys))
    assert all(isinstance(g, CppnGenome) for b in batches for g in b)
    assert learner.generation == len(batches)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_neat_improves_on_its_first_generation(seed):
    learner = new(seed)
    first = learner.ask()
    first_best = max(regression_fitness(g) for g in first)
    learner.tell(first, [regression_fitness(g) for g in first])
    evolve(learner, 280)
    assert learner.best.fitness >= first_best
    assert learner.best.fitness / first_best < 0.7  # error at most 70 % of generation 0's best


def test_same_seed_same_genomes_and_restore_continues_exactly():
    a, b = new(4), new(4)
    evolve(a, 60)
    evolve(b, 60)
    state = save_state(a)
    continued = [g.to_json() for batch in evolve(a, 60) for g in batch]
    resumed = [g.to_json() for batch in evolve(load_state(state), 60) for g in batch]
    again = [g.to_json() for batch in evolve(b, 60) for g in batch]
    assert continued == resumed == again
    other = [g.to_json() for batch in evolve(new(5), 60) for g in batch]
    assert other != [g.to_json() for batch in evolve(new(4), 60) for g in batch]


def test_global_random_state_is_untouched():
    before = random.getstate()
    evolve(new(7), 60)
    assert random.getstate() == before


def test_seed_genome_starts_the_population():
    seed_genome = random_cppn(CONFIG, np.random.default_rng(3), key=99)
    learner = new(seed_genome=seed_genome)
    first = learner.ask()
    assert (first[0].nodes, first[0].connections) == (seed_genome.nodes, seed_genome.connections)
    assert all(g.key != 99 for g in first)
    pickle.loads(pickle.dumps(learner)).ask()


def test_bad_neat_options():
    with pytest.raises(LearnerError, match=r"seed_genome must be a genome\.cppn\.CppnGenome"):
        new(seed_genome=[0.0, 1.0])
    with pytest.raises(LearnerError, match="population_size must be >= 2"):
        new(population_size=1)
    wrong = random_cppn(CppnConfig(num_inputs=2, num_outputs=3), np.random.default_rng(0))
    with pytest.raises(LearnerError, match="seed_genome"):
        new(seed_genome=CppnGenome(key=0, nodes=wrong.nodes[1:], connections=()))
