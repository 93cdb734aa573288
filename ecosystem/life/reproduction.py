"""Reproduction: tournament selection of parents and conception of a child genotype.

A child has two parents, each the winner of a tournament of ``population.tournament`` (the
configured ``tournament_size``; by default 2 for generational schemes, 4 for steady state)
individuals drawn without replacement (with replacement only if the tournament is larger than
the population); the second tournament excludes the first winner when there is anyone else. The
winner is the fittest entrant; ties go to the older (smaller id).

Its **body genome** is ``crossover_body(a, b)`` with probability ``body.crossover_probability``
(else a copy of ``a``'s), then one ``mutate_body``; with ``body.encoding = "cppn"`` the same with
the CPPN body operators (:mod:`genome.cppn_body`), redone (up to :data:`CHILD_BODY_ATTEMPTS` times)
until the child has an active joint unless ``body.allow_immobile``. Its **brain genome** starts
from what the parents pass on under the inheritance mode (:mod:`ecosystem.life.inheritance`); the
child's brain varies it (:meth:`brains.base.Brain.child_genome`, with the ``[brain]`` rates):
direct brains cross by parameter name, express on the child's body and mutate each parameter
(:mod:`brains.direct`); CPPN brains cross and mutate the CPPN (:mod:`brains.cppn_mapping`). A child
whose body has no brain gets the brain's bodiless rules (:meth:`brains.base.Brain.bodiless`, the
brain made for the gecko standing in for the body it lacks).

All draws come from the child's CONCEPTION stream (fresh brain values from its BRAIN_INIT stream),
so a conception depends only on the seed, the child's place and its candidate parents.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from brains.base import Brain, GenomeRules, GenomeVariation
from ecosystem.experiment.config import EvolveConfig
from ecosystem.experiment.store import IndividualRow
from ecosystem.life.individual import Conception, Stream, rng_for
from ecosystem.life.inheritance import inherited_brain_json
from genome.body import BodyGenome, BodyLimits
from genome.body_encoding import AnyBodyGenome
from genome.brain_genome import BrainGenome, brain_genome_from_json, brain_genome_to_json
from genome.cppn_body import CppnBodyGenome
from genome.errors import GenomeError, TolError

RANDOM_BODY_ATTEMPTS = 100
"""Random bodies drawn at most for one initial individual (see ``Breeder.conceive_random``)."""
CHILD_BODY_ATTEMPTS = 20
"""Variations of the parents' CPPN bodies tried at most for one child with an active joint."""


def tournament(
    population: Sequence[IndividualRow], size: int, rng: np.random.Generator
) -> IndividualRow:
    """The fittest of ``size`` entrants drawn from ``population`` (ties: the smaller id)."""
    if not population:
        raise ValueError("tournament on an empty population")
    replace = size > len(population)
    picks = rng.choice(len(population), size=size, replace=replace)
    entrants = [population[int(i)] for i in picks]
    return max(entrants, key=lambda row: (row.fitness, -row.id))


def select_parents(
    population: Sequence[IndividualRow], size: int, rng: np.random.Generator
) -> tuple[IndividualRow, IndividualRow]:
    """Two tournament winners; the second is another individual whenever there is one."""
    first = tournament(population, size, rng)
    others = [row for row in population if row.id != first.id]
    second = tournament(others, size, rng) if others else first
    return first, second


@dataclass(frozen=True, kw_only=True)
class Breeder:
    """Conceives random and child genotypes for one run's config (main-process work)."""

    config: EvolveConfig

    @property
    def seed(self) -> int:
        return self.config.experiment.seed

    def body_limits(self) -> BodyLimits:
        return BodyLimits(
            max_modules=self.config.body.max_modules, max_depth=self.config.body.max_depth
        )

    # ------------------------------------------------------------------ conceptions

    def conceive_random(self, *, individual_id: int, generation: int, slot: int) -> Conception:
        """A random individual of the initial population.

        Random bodies are redrawn (up to :data:`RANDOM_BODY_ATTEMPTS` times) until one develops
        and has a brain (at least one active joint): a population that starts with motionless
        bodies only wastes its first generation (``body.allow_immobile`` keeps the first draw).
        """
        from genome.body_encoding import random_body_genome

        rng = rng_for(self.seed, generation, slot, Stream.CONCEPTION)
        body_config = self.config.body
        for _ in range(RANDOM_BODY_ATTEMPTS):
            body = random_body_genome(body_config.encoding, body_config.family, rng,
                                      self.body_limits())
            if body_config.allow_immobile or self._brain_for(body) is not None:
                break
        return self.conceive_with_body(body, individual_id=individual_id, generation=generation,
                                       slot=slot)

    def conceive_with_body(
        self, body: AnyBodyGenome, *, individual_id: int, generation: int, slot: int
    ) -> Conception:
        """An individual of the given body with a random brain (from its BRAIN_INIT stream)."""
        from genome.body_encoding import any_body_to_json as body_to_json

        brain = self._fresh_brain(body, rng_for(self.seed, generation, slot, Stream.BRAIN_INIT))
        return Conception(
            id=individual_id,
            generation=generation,
            slot=slot,
            parents=(),
            born_at=time.time(),
            body_json=body_to_json(body),
            brain_json=brain_genome_to_json(brain),
        )

    def conceive_child(
        self,
        population: Sequence[IndividualRow],
        *,
        individual_id: int,
        generation: int,
        slot: int,
    ) -> Conception:
        """A child of two tournament winners of ``population``."""
        rng = rng_for(self.seed, generation, slot, Stream.CONCEPTION)
        a, b = select_parents(population, self.config.population.tournament, rng)
        return self._conceive(a, b, rng, individual_id=individual_id, generation=generation,
                              slot=slot)

    def conceive_pair(
        self,
        a: IndividualRow,
        b: IndividualRow,
        *,
        individual_id: int,
        generation: int,
        slot: int,
    ) -> Conception:
        """A child of the given parents ``a`` and ``b`` (robots that met and mated)."""
        rng = rng_for(self.seed, generation, slot, Stream.CONCEPTION)
        return self._conceive(a, b, rng, individual_id=individual_id, generation=generation,
                              slot=slot)

    def _conceive(
        self,
        a: IndividualRow,
        b: IndividualRow,
        rng: np.random.Generator,
        *,
        individual_id: int,
        generation: int,
        slot: int,
    ) -> Conception:
        from genome.body_encoding import any_body_to_json as body_to_json

        body = self._child_body(a, b, rng)
        init_rng = rng_for(self.seed, generation, slot, Stream.BRAIN_INIT)
        brain = self._child_brain(a, b, body, rng, init_rng)
        return Conception(
            id=individual_id,
            generation=generation,
            slot=slot,
            parents=(a.id, b.id),
            born_at=time.time(),
            body_json=body_to_json(body),
            brain_json=brain_genome_to_json(brain),
        )

    # ------------------------------------------------------------------ bodies

    def _child_body(
        self, a: IndividualRow, b: IndividualRow, rng: np.random.Generator
    ) -> AnyBodyGenome:
        from genome.body_encoding import any_body_from_json
        from genome.variation import crossover_body, mutate_body

        body_a = any_body_from_json(a.body_genome, source=f"individual {a.id} body")
        body_b = any_body_from_json(b.body_genome, source=f"individual {b.id} body")
        if isinstance(body_a, CppnBodyGenome) and isinstance(body_b, CppnBodyGenome):
            return self._child_cppn_body(body_a, body_b, rng)
        if not (isinstance(body_a, BodyGenome) and isinstance(body_b, BodyGenome)):
            raise GenomeError(f"individuals {a.id} and {b.id} have bodies of two encodings")
        limits = self.body_limits()
        if rng.random() < self.config.body.crossover_probability:
            body = crossover_body(body_a, body_b, rng, limits)
        else:
            body = body_a
        return mutate_body(body, rng, limits)

    def _child_cppn_body(
        self, a: CppnBodyGenome, b: CppnBodyGenome, rng: np.random.Generator
    ) -> CppnBodyGenome:
        """Crossover (with ``body.crossover_probability``) and one mutation of the parents' CPPN
        bodies, redone until the child has an active joint (unless ``body.allow_immobile``)."""
        from genome.cppn_body import crossover_cppn_body, mutate_cppn_body

        for _ in range(CHILD_BODY_ATTEMPTS):
            crossed = rng.random() < self.config.body.crossover_probability
            body = mutate_cppn_body(crossover_cppn_body(a, b, rng) if crossed else a, rng)
            if self.config.body.allow_immobile or self._brain_for(body) is not None:
                break
        return body

    def _brain_for(self, body: AnyBodyGenome) -> Brain | None:
        """The child's brain, or None when its body does not develop or has no brain."""
        from bodies.develop import develop
        from brains import make_brain

        try:
            plan = develop(body)
            return make_brain(self.config.brain.name, plan, **self.config.brain.options)
        except TolError:  # the body's life will fail with the reason; nothing to map onto
            return None

    # ------------------------------------------------------------------ brains

    def _rules_for(self, body: AnyBodyGenome) -> GenomeRules:
        """The genome rules of the child's brain, or the bodiless ones when it has none."""
        brain = self._brain_for(body)
        return brain if brain is not None else self._reference_brain.bodiless()

    @cached_property
    def _reference_brain(self) -> Brain:
        """The configured brain made for the gecko (for children whose body has no brain)."""
        from bodies.library import reference_plan
        from brains import make_brain

        return make_brain(
            self.config.brain.name, reference_plan("gecko"), **self.config.brain.options
        )

    def _fresh_brain(self, body: AnyBodyGenome, rng: np.random.Generator) -> BrainGenome:
        return self._rules_for(body).random_genome(rng)

    def _child_brain(
        self,
        a: IndividualRow,
        b: IndividualRow,
        body: AnyBodyGenome,
        rng: np.random.Generator,
        init_rng: np.random.Generator,
    ) -> BrainGenome:
        mode = self.config.experiment.inheritance
        source_a, source_b = f"individual {a.id} brain", f"individual {b.id} brain"
        brain_a = brain_genome_from_json(inherited_brain_json(a, mode), source_a)
        brain_b = brain_genome_from_json(inherited_brain_json(b, mode), source_b)
        return self._rules_for(body).child_genome(brain_a, brain_b, rng, init_rng, self._variation)

    @property
    def _variation(self) -> GenomeVariation:
        brain = self.config.brain
        return GenomeVariation(
            crossover_probability=brain.crossover_probability,
            mutation_rate=brain.mutation_rate,
            mutation_sigma=brain.mutation_sigma,
        )


__all__ = ["Breeder", "select_parents", "tournament"]
