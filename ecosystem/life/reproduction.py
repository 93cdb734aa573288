"""Reproduction: tournament selection of parents and conception of a child genotype.

A child has two parents, each the winner of a tournament of ``population.tournament`` (the
configured ``tournament_size``; by default 2 for generational schemes, 4 for steady state)
individuals drawn without replacement (with replacement only if the tournament is larger than
the population); the second tournament excludes the first winner when there is anyone else. The
winner is the fittest entrant; ties go to the older (smaller id).

Its **body genome** is ``crossover_body(a, b)`` with probability ``body.crossover_probability``
(else a copy of ``a``'s), then one ``mutate_body``. Its **brain genome** starts from what the
parents pass on under the inheritance mode (:mod:`ecosystem.life.inheritance`):

* direct brains: uniform crossover by parameter name with probability
  ``brain.crossover_probability`` (else ``a``'s), expressed on the child's body by name (unmatched
  joints get fresh initial values), then Gaussian mutation of each parameter with probability
  ``brain.mutation_rate`` and standard deviation ``brain.mutation_sigma`` times the parameter's
  bound range, clipped into the bounds;
* CPPN brains: ``crossover_cppn`` with probability ``brain.crossover_probability``, then
  ``mutate_cppn`` with probability ``brain.mutation_rate``.

All draws come from the child's CONCEPTION stream (fresh brain values from its BRAIN_INIT stream),
so a conception depends only on the seed, the child's place and its candidate parents.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ecosystem.experiment.config import EvolveConfig
from ecosystem.experiment.store import IndividualRow
from ecosystem.life.individual import (
    Conception,
    Stream,
    brain_from_json,
    brain_to_json,
    is_cppn_brain_name,
    rng_for,
)
from ecosystem.life.inheritance import express_on, inherited_brain_json
from genome.errors import TolError
from genome.vector import VectorGenome, crossover_vector, mutate_vector

RANDOM_BODY_ATTEMPTS = 100
"""Random bodies drawn at most for one initial individual (see ``Breeder.conceive_random``)."""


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

    def body_limits(self) -> Any:
        from genome.body import BodyLimits

        return BodyLimits(
            max_modules=self.config.body.max_modules, max_depth=self.config.body.max_depth
        )

    # ------------------------------------------------------------------ conceptions

    def conceive_random(self, *, individual_id: int, generation: int, slot: int) -> Conception:
        """A random individual of the initial population.

        Random bodies are redrawn (up to :data:`RANDOM_BODY_ATTEMPTS` times) until one develops
        and has a brain (at least one active joint): a population that starts with motionless
        bodies only wastes its first generation.
        """
        from genome.body import random_body
        from genome.serialize import body_to_json

        rng = rng_for(self.seed, generation, slot, Stream.CONCEPTION)
        for _ in range(RANDOM_BODY_ATTEMPTS):
            body = random_body(self.config.body.family, rng, self.body_limits())
            if self._brain_for(body) is not None:
                break
        brain = self._fresh_brain(body, rng_for(self.seed, generation, slot, Stream.BRAIN_INIT))
        return Conception(
            id=individual_id,
            generation=generation,
            slot=slot,
            parents=(),
            born_at=time.time(),
            body_json=body_to_json(body),
            brain_json=brain_to_json(brain),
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
        from genome.serialize import body_to_json

        rng = rng_for(self.seed, generation, slot, Stream.CONCEPTION)
        a, b = select_parents(population, self.config.population.tournament, rng)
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
            brain_json=brain_to_json(brain),
        )

    # ------------------------------------------------------------------ bodies

    def _child_body(self, a: IndividualRow, b: IndividualRow, rng: np.random.Generator) -> Any:
        from genome.serialize import body_from_json
        from genome.variation import crossover_body, mutate_body

        body_a = body_from_json(a.body_genome, source=f"individual {a.id} body")
        body_b = body_from_json(b.body_genome, source=f"individual {b.id} body")
        limits = self.body_limits()
        if rng.random() < self.config.body.crossover_probability:
            body = crossover_body(body_a, body_b, rng, limits)
        else:
            body = body_a
        return mutate_body(body, rng, limits)

    def _brain_for(self, body: Any) -> Any | None:
        """The child's brain spec, or None when its body does not develop or has no brain."""
        from bodies.develop import develop
        from brains import make_brain

        try:
            plan = develop(body)
            return make_brain(self.config.brain.name, plan, **self.config.brain.options)
        except TolError:  # the body's life will fail with the reason; nothing to map onto
            return None

    # ------------------------------------------------------------------ brains

    def _fresh_brain(self, body: Any, rng: np.random.Generator) -> Any:
        spec = self._brain_for(body)
        if is_cppn_brain_name(self.config.brain.name):
            from genome.cppn import random_cppn

            return random_cppn(self._cppn_config(spec), rng)
        if spec is None:
            return VectorGenome(names=(), values=())
        return VectorGenome.from_arrays(spec.parameter_names(), spec.initial_parameters(rng))

    def _cppn_config(self, spec: Any | None) -> Any:
        """The CPPN config of the brain (it does not depend on the body; gecko stands in when
        the child's body has no brain)."""
        if spec is not None:
            return spec.cppn_config
        from bodies.library import reference_plan
        from brains import make_brain

        reference: Any = make_brain(self.config.brain.name, reference_plan("gecko"),
                                    **self.config.brain.options)
        return reference.cppn_config

    def _child_brain(
        self,
        a: IndividualRow,
        b: IndividualRow,
        body: Any,
        rng: np.random.Generator,
        init_rng: np.random.Generator,
    ) -> Any:
        mode = self.config.experiment.inheritance
        brain_a = brain_from_json(inherited_brain_json(a, mode), f"individual {a.id} brain")
        brain_b = brain_from_json(inherited_brain_json(b, mode), f"individual {b.id} brain")
        spec = self._brain_for(body)
        crossing = rng.random() < self.config.brain.crossover_probability
        if is_cppn_brain_name(self.config.brain.name):
            return self._child_cppn(brain_a, brain_b, spec, crossing, rng)
        genome = crossover_vector(brain_a, brain_b, rng) if crossing else brain_a
        if spec is None:
            return genome
        return self._mutated_vector(express_on(genome, spec, init_rng), spec, rng)

    def _mutated_vector(
        self, genome: VectorGenome, spec: Any, rng: np.random.Generator
    ) -> VectorGenome:
        low, high = (np.asarray(v, dtype=float) for v in spec.bounds())
        names = genome.names
        sigma = {n: self.config.brain.mutation_sigma * float(high[i] - low[i])
                 for i, n in enumerate(names)}
        bounds = {n: (float(low[i]), float(high[i])) for i, n in enumerate(names)}
        return mutate_vector(
            genome, rng, sigma=sigma, rate=self.config.brain.mutation_rate, bounds=bounds
        )

    def _child_cppn(
        self, a: Any, b: Any, spec: Any | None, crossing: bool, rng: np.random.Generator
    ) -> Any:
        from genome.cppn import crossover_cppn, mutate_cppn

        config = self._cppn_config(spec)
        child = crossover_cppn(a, b, config, rng) if crossing else a
        if rng.random() < self.config.brain.mutation_rate:
            child = mutate_cppn(child, config, rng)
        return child


__all__ = ["Breeder", "select_parents", "tournament"]
