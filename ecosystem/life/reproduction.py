"""Reproduction: tournament selection of parents and conception of a child genotype.

A child has two parents, each the winner of a tournament of ``population.tournament`` (the
configured ``tournament_size``; by default 2 for generational schemes, 4 for steady state)
individuals drawn without replacement (with replacement only if the tournament is larger than
the population); the second tournament excludes the first winner when there is anyone else. The
winner is the fittest entrant; ties go to the older (smaller id).

Parents are :class:`~ecosystem.life.inheritance.Parent` values: the genotype each passes on
under the run's inheritance mode (:mod:`ecosystem.life.inheritance`), and its fitness. Its
**body genome** is ``crossover_body(a, b)`` with probability ``body.crossover_probability``
(else a copy of ``a``'s), then one ``mutate_body``; with ``body.encoding = "cppn"`` the same with
the CPPN body operators (:mod:`genome.cppn_body`), redone (up to :data:`CHILD_BODY_ATTEMPTS` times)
until the child has an active joint unless ``body.allow_immobile``. Its **brain genome** starts
from the brain genomes the parents pass on; the child's brain varies it
(:meth:`brains.base.Brain.child_genome`, with the ``[brain]`` rates): direct brains cross by
parameter name, express on the child's body and mutate each parameter (:mod:`brains.direct`);
CPPN brains cross and mutate the CPPN (:mod:`brains.cppn_mapping`). A child whose body has no
brain gets the brain's bodiless rules (:meth:`brains.base.Brain.bodiless`, the
brain made for the gecko standing in for the body it lacks).

All draws come from the child's CONCEPTION stream (fresh brain values from its BRAIN_INIT stream),
so a conception depends only on the seed, the child's place and its candidate parents. The
child's body develops once, here (:func:`ecosystem.life.individual.develop_body`): the
conception carries the development to its life.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from brains.base import Brain, GenomeRules, GenomeVariation
from ecosystem.experiment.config import EvolveConfig
from ecosystem.life.individual import (
    Conception,
    DevelopedBody,
    Development,
    Stream,
    develop_body,
    rng_for,
)
from ecosystem.life.inheritance import Parent
from genome.body import BodyGenome, BodyLimits
from genome.body_encoding import AnyBodyGenome
from genome.cppn_body import CppnBodyGenome
from genome.errors import GenomeError
from genome.genotype import Genotype

RANDOM_BODY_ATTEMPTS = 100
"""Random bodies drawn at most for one initial individual (see ``Breeder.conceive_random``)."""
CHILD_BODY_ATTEMPTS = 20
"""Variations of the parents' CPPN bodies tried at most for one child with an active joint."""


def tournament(population: Sequence[Parent], size: int, rng: np.random.Generator) -> Parent:
    """The fittest of ``size`` entrants drawn from ``population`` (ties: the smaller id)."""
    if not population:
        raise ValueError("tournament on an empty population")
    replace = size > len(population)
    picks = rng.choice(len(population), size=size, replace=replace)
    entrants = [population[int(i)] for i in picks]
    return max(entrants, key=lambda parent: (parent.fitness, -parent.id))


def select_parents(
    population: Sequence[Parent], size: int, rng: np.random.Generator
) -> tuple[Parent, Parent]:
    """Two tournament winners; the second is another individual whenever there is one."""
    first = tournament(population, size, rng)
    others = [parent for parent in population if parent.id != first.id]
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
            development = self._develop(body)
            if body_config.allow_immobile or isinstance(development, DevelopedBody):
                break
        return self._founder(body, development, individual_id=individual_id,
                             generation=generation, slot=slot)

    def conceive_with_body(
        self, body: AnyBodyGenome, *, individual_id: int, generation: int, slot: int
    ) -> Conception:
        """An individual of the given body with a random brain (from its BRAIN_INIT stream)."""
        return self._founder(body, self._develop(body), individual_id=individual_id,
                             generation=generation, slot=slot)

    def _founder(
        self,
        body: AnyBodyGenome,
        development: Development,
        *,
        individual_id: int,
        generation: int,
        slot: int,
    ) -> Conception:
        init_rng = rng_for(self.seed, generation, slot, Stream.BRAIN_INIT)
        brain = self._rules_for(development).random_genome(init_rng)
        return Conception(
            id=individual_id,
            generation=generation,
            slot=slot,
            parents=(),
            born_at=time.time(),
            genotype=Genotype(body=body, brain=brain),
            development=development,
        )

    def conceive_child(
        self,
        population: Sequence[Parent],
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
        a: Parent,
        b: Parent,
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
        a: Parent,
        b: Parent,
        rng: np.random.Generator,
        *,
        individual_id: int,
        generation: int,
        slot: int,
    ) -> Conception:
        body, development = self._child_body(a, b, rng)
        init_rng = rng_for(self.seed, generation, slot, Stream.BRAIN_INIT)
        brain = self._rules_for(development).child_genome(
            a.genotype.brain, b.genotype.brain, rng, init_rng, self._variation
        )
        return Conception(
            id=individual_id,
            generation=generation,
            slot=slot,
            parents=(a.id, b.id),
            born_at=time.time(),
            genotype=Genotype(body=body, brain=brain),
            development=development,
        )

    # ------------------------------------------------------------------ bodies

    def _child_body(
        self, a: Parent, b: Parent, rng: np.random.Generator
    ) -> tuple[AnyBodyGenome, Development]:
        """The child's body genome and its development."""
        from genome.variation import crossover_body, mutate_body

        body_a, body_b = a.genotype.body, b.genotype.body
        if isinstance(body_a, CppnBodyGenome) and isinstance(body_b, CppnBodyGenome):
            return self._child_cppn_body(body_a, body_b, rng)
        if not (isinstance(body_a, BodyGenome) and isinstance(body_b, BodyGenome)):
            raise GenomeError(f"individuals {a.id} and {b.id} have bodies of two encodings")
        limits = self.body_limits()
        if rng.random() < self.config.body.crossover_probability:
            body = crossover_body(body_a, body_b, rng, limits)
        else:
            body = body_a
        child = mutate_body(body, rng, limits)
        return child, self._develop(child)

    def _child_cppn_body(
        self, a: CppnBodyGenome, b: CppnBodyGenome, rng: np.random.Generator
    ) -> tuple[CppnBodyGenome, Development]:
        """Crossover (with ``body.crossover_probability``) and one mutation of the parents' CPPN
        bodies, redone until the child has an active joint (unless ``body.allow_immobile``)."""
        from genome.cppn_body import crossover_cppn_body, mutate_cppn_body

        for _ in range(CHILD_BODY_ATTEMPTS):
            crossed = rng.random() < self.config.body.crossover_probability
            body = mutate_cppn_body(crossover_cppn_body(a, b, rng) if crossed else a, rng)
            development = self._develop(body)
            if self.config.body.allow_immobile or isinstance(development, DevelopedBody):
                break
        return body, development

    def _develop(self, body: AnyBodyGenome) -> Development:
        """The body plan of ``body`` and the child's brain for it, or why it has none."""
        return develop_body(body, self.config.brain)

    # ------------------------------------------------------------------ brains

    def _rules_for(self, development: Development) -> GenomeRules:
        """The genome rules of the child's brain, or the bodiless ones when it has none."""
        if isinstance(development, DevelopedBody):
            return development.brain
        return self._reference_brain.bodiless()

    @cached_property
    def _reference_brain(self) -> Brain:
        """The configured brain made for the gecko (for children whose body has no brain)."""
        from bodies.library import reference_plan
        from brains import make_brain

        return make_brain(
            self.config.brain.name, reference_plan("gecko"), **self.config.brain.options
        )

    @property
    def _variation(self) -> GenomeVariation:
        brain = self.config.brain
        return GenomeVariation(
            crossover_probability=brain.crossover_probability,
            mutation_rate=brain.mutation_rate,
            mutation_sigma=brain.mutation_sigma,
        )


__all__ = ["Breeder", "select_parents", "tournament"]
