"""The rows of an evolution run's database (:mod:`ecosystem.experiment.store`), as values."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, kw_only=True)
class IndividualRow:
    """One stored individual; genomes and curves are JSON text, times in seconds.

    ``born_at`` is the Unix time at conception, ``finished_at`` when its row was written;
    ``wall_s`` is the wall time of its life (development, infancy, evaluation) in its worker.
    ``body_genome`` and ``brain_genome`` are the genotype as born; ``learned_brain`` is the brain
    genome at the end of infancy (equal to ``brain_genome`` for darwinian runs).
    """

    id: int
    generation: int
    slot: int
    parents: tuple[int, ...]
    born_at: float
    finished_at: float
    body_genome: str
    brain_genome: str
    learned_brain: str
    fitness: float
    initial_fitness: float
    evaluations: int
    curve: tuple[float, ...]
    reason: str
    wall_s: float
    descriptors: dict[str, float]
    terms: dict[str, float]


@dataclass(frozen=True, kw_only=True)
class GenerationRow:
    """Statistics of the population after one generation (fitness in the fitness unit, cm/s
    for speed). ``population`` lists the ids alive at the end of the generation; ``births`` and
    ``evaluations`` count all individuals and episodes so far."""

    generation: int
    births: int
    evaluations: int
    best: float
    mean: float
    median: float
    diversity: float
    best_id: int
    population: tuple[int, ...]
    finished_at: float


@dataclass(frozen=True, kw_only=True)
class CheckpointRow:
    """The latest infancy checkpoint of individual ``individual_id``: ``evaluations`` done so
    far, ``saved_at`` Unix time, ``state`` the checkpoint as bytes
    (:mod:`ecosystem.life.life_checkpoint`)."""

    individual_id: int
    evaluations: int
    saved_at: float
    state: bytes


__all__ = ["CheckpointRow", "GenerationRow", "IndividualRow"]
