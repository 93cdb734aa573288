"""Small fakes for the population engine: genomes are JSON lists of floats, fitness is analytic.

Importable by name (``tests.ecosystem.evolve_fakes``), so process pools can run
:func:`fake_live`.
"""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass

import numpy as np

from ecosystem.experiment.config import EvolveConfig
from ecosystem.experiment.store import IndividualRow
from ecosystem.life.individual import Conception, LifeSettings, Stream, rng_for
from ecosystem.life.inheritance import inherited_brain_json
from ecosystem.life.life_checkpoint import LifeCheckpoint
from ecosystem.life.reproduction import select_parents

TARGET = 0.7


@dataclass(frozen=True, kw_only=True)
class FakeConceiver:
    config: EvolveConfig

    def conceive_random(self, *, individual_id: int, generation: int, slot: int) -> Conception:
        rng = rng_for(self.config.experiment.seed, generation, slot, Stream.CONCEPTION)
        body = rng.integers(0, 4, size=3).tolist()
        brain = rng.random(3).tolist()
        return Conception(
            id=individual_id, generation=generation, slot=slot, parents=(), born_at=time.time(),
            body_json=json.dumps(body), brain_json=json.dumps(brain),
        )

    def conceive_child(
        self,
        population: Sequence[IndividualRow],
        *,
        individual_id: int,
        generation: int,
        slot: int,
    ) -> Conception:
        rng = rng_for(self.config.experiment.seed, generation, slot, Stream.CONCEPTION)
        a, b = select_parents(population, self.config.population.tournament, rng)
        body = [x if rng.random() < 0.5 else y
                for x, y in zip(json.loads(a.body_genome), json.loads(b.body_genome), strict=True)]
        mode = self.config.experiment.inheritance
        brain_a = np.array(json.loads(inherited_brain_json(a, mode)))
        brain_b = np.array(json.loads(inherited_brain_json(b, mode)))
        brain = np.where(rng.random(3) < 0.5, brain_a, brain_b) + 0.05 * rng.standard_normal(3)
        return Conception(
            id=individual_id, generation=generation, slot=slot, parents=(a.id, b.id),
            born_at=time.time(), body_json=json.dumps(body), brain_json=json.dumps(brain.tolist()),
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
    born = np.array(json.loads(conception.brain_json))
    curve = [fake_fitness(born)]
    learned = born.copy()
    if settings.inheritance != "darwinian":
        for _ in range(settings.infancy.evaluations - 1):
            learned = learned + 0.2 * (TARGET - learned)
            curve.append(fake_fitness(learned))
    return IndividualRow(
        id=conception.id, generation=conception.generation, slot=conception.slot,
        parents=conception.parents, born_at=conception.born_at, finished_at=time.time(),
        body_genome=conception.body_json, brain_genome=conception.brain_json,
        learned_brain=json.dumps(learned.tolist()), fitness=max(curve),
        initial_fitness=curve[0], evaluations=len(curve), curve=tuple(curve), reason="ok",
        wall_s=0.0, descriptors={}, terms={},
    )


def fake_signature(row: IndividualRow) -> frozenset[str]:
    return frozenset(f"{i}:{v}" for i, v in enumerate(json.loads(row.body_genome)))
