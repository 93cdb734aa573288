"""NEAT learner: evolves the CPPN genome of a CPPN brain (HyperNEAT-style, paper 001).

Candidates are :class:`genome.cppn.CppnGenome` values (not vectors). The infancy layer expresses
each through the CPPN brain (``CppnBrain.express`` / ``controller_from_cppn``).

This is a NEAT-style generational loop written on the ``genome.cppn`` adapter
(``random_cppn``, ``mutate_cppn``, ``crossover_cppn``, ``CppnGenome.distance``) rather than on
``neat.Population``: neat-python's reproduction draws from the global ``random`` module and keeps
mutable counters in its config, while the adapter's calls are pure functions of our Generator.
What is kept from NEAT (settings from the :class:`~genome.cppn.CppnConfig`):

* **Population** of ``pop_size`` genomes (option ``population_size`` overrides it). Generation 0
  is ``seed_genome`` plus mutants of it when a seed is given, otherwise random CPPNs.
* **Speciation** by neat's genetic distance with ``compatibility_threshold``: each genome joins
  the first species whose representative (its best member of the previous generation) is close
  enough, otherwise founds a new species.
* **Fitness sharing**: a species' share of the offspring is proportional to its members' mean
  fitness (shifted so the worst genome of the generation counts 0; equal shares if all tie),
  at least one child per surviving species, the rest by largest remainders.
* **Stagnation**: a species whose best fitness has not improved for ``max_stagnation``
  generations is dropped unless it holds the best genome.
* **Reproduction** within a species: the best ``elitism`` members survive unchanged; the other
  children come from parents among the top ``survival_threshold`` fraction (at least one):
  with probability ``crossover_rate`` (default 0.75) a crossover of two parents (the fitter one
  first) followed by a mutation, otherwise a mutated copy of one parent.
* **Evaluation**: each ``ask`` is one generation's new genomes (parallel). Elites keep their
  fitness and are not asked again (episodes are deterministic here; this saves budget), so the
  first batch has ``population_size`` genomes and later ones ``population_size - elites``.

Genome keys are unique, increasing integers. The global ``random`` state is never changed
(the adapter seeds a private state from our Generator for every neat call).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from genome.cppn import CppnConfig, CppnGenome, crossover_cppn, mutate_cppn, random_cppn
from genome.errors import GenomeError
from learners.base import LearnerError
from learners.common import AskTellLearner, check_rng, parse_options, require

NAME = "neat"


@dataclass(frozen=True, kw_only=True)
class NeatOptions:
    """NEAT learner options (the rest comes from the CppnConfig)."""

    population_size: int | None = None
    crossover_rate: float = 0.75
    seed_genome: CppnGenome | None = None

    def __post_init__(self) -> None:
        require(
            self.population_size is None or self.population_size >= 2,
            NAME,
            "population_size must be >= 2",
        )
        require(0 <= self.crossover_rate <= 1, NAME, "crossover_rate must be in [0, 1]")
        require(
            self.seed_genome is None or isinstance(self.seed_genome, CppnGenome),
            NAME,
            "seed_genome must be a genome.cppn.CppnGenome",
        )


@dataclass(kw_only=True)
class Species:
    """A species: its representative, members of the current generation, stagnation record."""

    key: int
    representative: CppnGenome
    members: list[tuple[CppnGenome, float]]
    best_fitness: float = -np.inf
    last_improved: int = 0


class NeatLearner(AskTellLearner):
    """Generational NEAT over CPPN genomes (see the module docstring)."""

    name = NAME

    def __init__(self, *, cppn_config: Any, rng: Any, **options: Any) -> None:
        super().__init__()
        if not isinstance(cppn_config, CppnConfig):
            raise LearnerError(
                f"learner {NAME!r}: cppn_config must be a genome.cppn.CppnConfig, "
                f"got {type(cppn_config).__name__}"
            )
        self._rng = check_rng(NAME, rng)
        self.config = cppn_config
        self.options = parse_options(NAME, NeatOptions, options)
        self.population_size = self.options.population_size or cppn_config.pop_size
        self.generation = 0
        self._next_key = 0
        self._species: list[Species] = []
        self._next_species = 0
        self._elites: list[tuple[CppnGenome, float]] = []
        self._offspring: list[CppnGenome] = []
        seed = self.options.seed_genome
        if seed is not None:
            try:
                seed.check_fits(cppn_config)
            except GenomeError as error:
                raise LearnerError(f"learner {NAME!r}: seed_genome: {error}") from error

    def _key(self) -> int:
        self._next_key += 1
        return self._next_key - 1

    # -- generation 0 -----------------------------------------------------------------------
    def _first_generation(self) -> list[CppnGenome]:
        seed = self.options.seed_genome
        if seed is None:
            return [
                random_cppn(self.config, self._rng, key=self._key())
                for _ in range(self.population_size)
            ]
        first = CppnGenome(key=self._key(), nodes=seed.nodes, connections=seed.connections)
        mutants = [
            mutate_cppn(seed, self.config, self._rng, key=self._key())
            for _ in range(self.population_size - 1)
        ]
        return [first, *mutants]

    # -- protocol hooks ---------------------------------------------------------------------
    def _propose(self) -> list[CppnGenome]:
        if self.generation == 0:
            return self._first_generation()
        return self._offspring

    def _update(self, batch: list[CppnGenome], fitness: np.ndarray) -> None:
        scored = self._elites + list(zip(batch, (float(f) for f in fitness), strict=True))
        self._speciate(scored)
        self._drop_stagnant()
        self.generation += 1
        self._elites, self._offspring = self._reproduce()

    # -- NEAT steps -------------------------------------------------------------------------
    def _speciate(self, scored: list[tuple[CppnGenome, float]]) -> None:
        for species in self._species:
            species.members = []
        threshold = self.config.compatibility_threshold
        for genome, value in scored:
            home = next(
                (
                    s
                    for s in self._species
                    if genome.distance(s.representative, self.config) < threshold
                ),
                None,
            )
            if home is None:
                home = Species(
                    key=self._next_species,
                    representative=genome,
                    members=[],
                    last_improved=self.generation,
                )
                self._next_species += 1
                self._species.append(home)
            home.members.append((genome, value))
        self._species = [s for s in self._species if s.members]
        for species in self._species:
            species.members.sort(key=lambda member: -member[1])
            top_genome, top = species.members[0]
            species.representative = top_genome
            if top > species.best_fitness:
                species.best_fitness, species.last_improved = top, self.generation

    def _drop_stagnant(self) -> None:
        best = max(self._species, key=lambda s: s.members[0][1])
        limit = self.config.max_stagnation
        self._species = [
            s for s in self._species if s is best or self.generation - s.last_improved < limit
        ]

    def _shares(self) -> list[int]:
        all_values = [v for s in self._species for _, v in s.members]
        floor = min(all_values)
        means = np.array([np.mean([v - floor for _, v in s.members]) for s in self._species])
        slots = self.population_size - len(self._species)
        weights = means / means.sum() if means.sum() > 0 else np.full(means.size, 1 / means.size)
        raw = weights * max(slots, 0)
        shares = np.floor(raw).astype(int)
        order = np.argsort(-(raw - shares), kind="stable")
        for index in order[: max(slots, 0) - int(shares.sum())]:
            shares[index] += 1
        return [int(s) + 1 for s in shares]

    def _reproduce(self) -> tuple[list[tuple[CppnGenome, float]], list[CppnGenome]]:
        elites: list[tuple[CppnGenome, float]] = []
        children: list[CppnGenome] = []
        for species, share in zip(self._species, self._shares(), strict=True):
            keep = min(self.config.elitism, share, len(species.members))
            elites.extend(species.members[:keep])
            survivors = max(1, int(np.ceil(self.config.survival_threshold * len(species.members))))
            parents = species.members[:survivors]
            children.extend(self._child(parents) for _ in range(share - keep))
        if not children:  # every slot went to an elite: force one new genome
            children.append(self._child(elites[:1]))
        return elites, children

    def _child(self, parents: list[tuple[CppnGenome, float]]) -> CppnGenome:
        rng, config = self._rng, self.config
        if len(parents) > 1 and rng.random() < self.options.crossover_rate:
            i, j = sorted(int(k) for k in rng.choice(len(parents), size=2, replace=False))
            child = crossover_cppn(parents[i][0], parents[j][0], config, rng, key=self._key())
            return mutate_cppn(child, config, rng)
        parent = parents[int(rng.integers(len(parents)))][0]
        return mutate_cppn(parent, config, rng, key=self._key())

    @property
    def species_count(self) -> int:
        return len(self._species)
