"""CPPN genomes on neat-python 2.0: random genomes, mutation and crossover with private randomness.

neat-python keeps its randomness in the global :mod:`random` module and its bookkeeping (the next
node key, innovation numbers) in the mutable config. This adapter hides both:
:func:`random_cppn`, :func:`mutate_cppn` and :func:`crossover_cppn` draw one seed from the caller's
``np.random.Generator``, seed the global ``random`` with it for the duration of the neat call and
restore the previous global state afterwards: same generator state, same child, and nobody else's
``random`` stream is touched. A new node gets the key ``max(existing keys) + 1`` and innovation
numbers come from the connection key (:mod:`genome.cppn_config`), so every call is reproducible on
any worker.

The settings live in :mod:`genome.cppn_config`, the genome values and their JSON form in
:mod:`genome.cppn_genome`; both are re-exported here, so ``genome.cppn`` is the one import for
CPPN genomes. The numpy network that evaluates a genome is :mod:`genome.cppn_network` (used by
CPPN brains and by CPPN-grown bodies).
"""

from __future__ import annotations

import random
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import neat
import numpy as np

from genome.cppn_config import (
    DEFAULT_ACTIVATIONS,
    CppnConfig,
    KeyedInnovationTracker,
    connection_innovation,
    cos_activation,
)
from genome.cppn_genome import CPPN_SCHEMA, CppnConnection, CppnGenome, CppnNode

_NEAT_LOCK = threading.Lock()
"""Serializes neat calls within one process: the global ``random`` state is process-wide."""


@contextmanager
def _private_random(rng: np.random.Generator) -> Iterator[None]:
    """Seed the global ``random`` from ``rng`` for one neat call; restore it afterwards."""
    seed = int(rng.integers(0, 2**63 - 1))
    with _NEAT_LOCK:
        saved = random.getstate()
        random.seed(seed)
        try:
            yield
        finally:
            random.setstate(saved)


def _prepared_genome_config(config: CppnConfig) -> Any:
    """The shared neat genome config, with the history-free bookkeeping reset."""
    genome_config = config.shared_neat_config.genome_config
    genome_config.node_indexer = None  # next node key = max(existing keys) + 1
    genome_config.innovation_tracker = KeyedInnovationTracker()
    return genome_config


def random_cppn(config: CppnConfig, rng: np.random.Generator, *, key: int = 0) -> CppnGenome:
    """A new random CPPN (neat's ``configure_new``); deterministic given ``rng``'s state."""
    with _private_random(rng):
        genome_config = _prepared_genome_config(config)
        genome = neat.DefaultGenome(key)
        genome.configure_new(genome_config)
    return CppnGenome.from_neat(genome)


def mutate_cppn(
    genome: CppnGenome, config: CppnConfig, rng: np.random.Generator, *, key: int | None = None
) -> CppnGenome:
    """A mutated copy (neat's ``mutate``: structure, weights, biases, activations).

    The child keeps the parent's key unless ``key`` is given; ``genome`` is not changed.
    """
    genome.check_fits(config)
    with _private_random(rng):
        genome_config = _prepared_genome_config(config)
        child = genome.to_neat()
        child.mutate(genome_config)
    return CppnGenome.from_neat(child, key=genome.key if key is None else key)


def crossover_cppn(
    a: CppnGenome,
    b: CppnGenome,
    config: CppnConfig,
    rng: np.random.Generator,
    *,
    key: int | None = None,
) -> CppnGenome:
    """NEAT crossover with ``a`` as the fitter parent (its disjoint and excess genes are kept).

    Matching genes (same connection, same node key) take each attribute from either parent at
    random. The child has ``a``'s key unless ``key`` is given.
    """
    a.check_fits(config)
    b.check_fits(config)
    with _private_random(rng):
        genome_config = _prepared_genome_config(config)
        parent_a, parent_b = a.to_neat(), b.to_neat()
        parent_a.fitness, parent_b.fitness = 1.0, 0.0
        child = neat.DefaultGenome(a.key if key is None else key)
        child.configure_crossover(parent_a, parent_b, genome_config)
    return CppnGenome.from_neat(child)


__all__ = [
    "CPPN_SCHEMA",
    "DEFAULT_ACTIVATIONS",
    "CppnConfig",
    "CppnConnection",
    "CppnGenome",
    "CppnNode",
    "KeyedInnovationTracker",
    "connection_innovation",
    "cos_activation",
    "crossover_cppn",
    "mutate_cppn",
    "random_cppn",
]
