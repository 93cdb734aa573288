"""Small fakes for the population engine: bodies are a core with three bricks whose rotations
are the genes, brains are three named values, fitness is analytic.

Importable by name (``tests.ecosystem.evolve_fakes``), so process pools can run
:func:`fake_live`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass

import numpy as np

from ecosystem.experiment.config import EvolveConfig
from ecosystem.experiment.run_rows import IndividualRow
from ecosystem.life.individual import (
    Conception,
    DevelopmentFailure,
    LifeSettings,
    Stream,
    rng_for,
)
from ecosystem.life.inheritance import Parent
from ecosystem.life.life_checkpoint import LifeCheckpoint
from ecosystem.life.reproduction import select_parents
from genome.body import BodyGenome, ModuleGene
from genome.body_encoding import AnyBodyGenome
from genome.brain_genome import brain_genome_to_json
from genome.genotype import Genotype
from genome.vector import VectorGenome

TARGET = 0.7
BRAIN_NAMES = ("a", "b", "c")
NOT_DEVELOPED = DevelopmentFailure(reason="develop: the fakes never develop a body")
"""The fakes' lives never look at a body plan."""


def fake_body(genes: Sequence[int]) -> BodyGenome:
    """A core with a brick on each of its first faces, turned by ``genes`` (0..3)."""
    bricks = tuple(ModuleGene(module_type="brick", slot=face, rotation=int(gene))
                   for face, gene in enumerate(genes))
    return BodyGenome(family="robogen",
                      root=ModuleGene(module_type="core", slot=0, rotation=0, children=bricks))


def body_genes(body: AnyBodyGenome) -> list[int]:
    assert isinstance(body, BodyGenome)
    return [brick.rotation for brick in body.root.children]


def fake_brain(values: Sequence[float]) -> VectorGenome:
    """Values named by the first of :data:`BRAIN_NAMES`."""
    return VectorGenome.from_arrays(BRAIN_NAMES[:len(values)], values)


def brain_values(genotype: Genotype) -> np.ndarray:
    assert isinstance(genotype.brain, VectorGenome)
    return np.array(genotype.brain.values)


@dataclass(frozen=True, kw_only=True)
class FakeConceiver:
    config: EvolveConfig

    def conceive_random(self, *, individual_id: int, generation: int, slot: int) -> Conception:
        rng = rng_for(self.config.experiment.seed, generation, slot, Stream.CONCEPTION)
        body = rng.integers(0, 4, size=3).tolist()
        brain = rng.random(3).tolist()
        return Conception(
            id=individual_id, generation=generation, slot=slot, parents=(), born_at=time.time(),
            genotype=Genotype(body=fake_body(body), brain=fake_brain(brain)),
            development=NOT_DEVELOPED,
        )

    def conceive_child(
        self,
        population: Sequence[Parent],
        *,
        individual_id: int,
        generation: int,
        slot: int,
    ) -> Conception:
        rng = rng_for(self.config.experiment.seed, generation, slot, Stream.CONCEPTION)
        a, b = select_parents(population, self.config.population.tournament, rng)
        body = [x if rng.random() < 0.5 else y
                for x, y in zip(body_genes(a.genotype.body), body_genes(b.genotype.body),
                                strict=True)]
        brain_a, brain_b = brain_values(a.genotype), brain_values(b.genotype)
        brain = np.where(rng.random(3) < 0.5, brain_a, brain_b) + 0.05 * rng.standard_normal(3)
        return Conception(
            id=individual_id, generation=generation, slot=slot, parents=(a.id, b.id),
            born_at=time.time(), genotype=Genotype(body=fake_body(body), brain=fake_brain(brain)),
            development=NOT_DEVELOPED,
        )


def fake_fitness(brain: np.ndarray) -> float:
    return float(10.0 - np.sum((brain - TARGET) ** 2) * 10.0)


def fake_live(
    conception: Conception,
    settings: LifeSettings,
    executor: Executor | None = None,
    *,
    resume: LifeCheckpoint | None = None,
    pause_at: int | None = None,
) -> IndividualRow:
    """Infancy = a few steps of gradient ascent (deterministic); darwinian = evaluate as born.
    Lives in one part (``resume`` and ``pause_at`` are accepted and never used)."""
    born = brain_values(conception.genotype)
    curve = [fake_fitness(born)]
    learned = born.copy()
    if settings.inheritance != "darwinian":
        for _ in range(settings.infancy.evaluations - 1):
            learned = learned + 0.2 * (TARGET - learned)
            curve.append(fake_fitness(learned))
    body_json, brain_json = conception.genotype_json
    return IndividualRow(
        id=conception.id, generation=conception.generation, slot=conception.slot,
        parents=conception.parents, born_at=conception.born_at, finished_at=time.time(),
        body_genome=body_json, brain_genome=brain_json,
        learned_brain=brain_genome_to_json(fake_brain(learned)), fitness=max(curve),
        initial_fitness=curve[0], evaluations=len(curve), curve=tuple(curve), reason="ok",
        wall_s=0.0, descriptors={}, terms={},
    )


def fake_signature(body: AnyBodyGenome) -> frozenset[str]:
    return frozenset(f"{i}:{v}" for i, v in enumerate(body_genes(body)))


def reference_conception(individual_id: int, body_name: str | None) -> Conception:
    """Individual ``individual_id`` of generation 0 (slot ``id - 1``): the reference body
    ``body_name`` developed for the default brain, or (None) the fake body that never develops;
    its brain is three fake values."""
    from bodies.library import reference_genome
    from ecosystem.experiment.config import BrainConfig
    from ecosystem.life.individual import develop_body

    brain = fake_brain([0.1, 0.2, 0.3])
    if body_name is None:
        genotype, development = Genotype(body=fake_body([0, 0, 0]), brain=brain), NOT_DEVELOPED
    else:
        body = reference_genome(body_name)
        genotype, development = Genotype(body=body, brain=brain), develop_body(body, BrainConfig())
    return Conception(id=individual_id, generation=0, slot=individual_id - 1, parents=(),
                      born_at=time.time(), genotype=genotype, development=development)
