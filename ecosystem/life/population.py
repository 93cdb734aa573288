"""Populations: generational (mu+lambda, mu,lambda) and steady-state evolution, resumable.

**Ids and places.** Individuals are numbered 1, 2, ... in birth order. The initial population is
generation 0 (``mu`` random individuals, slots 0..mu-1). A generational run then has
``generations`` generations of ``offspring`` children each; a steady-state run has ``births``
births one at a time, birth ``k`` (0-based) being slot ``k % offspring`` of generation
``1 + k // offspring`` (a "generation" of a steady-state run is ``offspring`` consecutive births,
the unit of its statistics).

**Schemes.**

* ``plus`` (mu+lambda): the next population is the best ``mu`` of parents and children;
* ``comma`` (mu,lambda): the best ``mu`` of the children only;
* ``steady-state``: each birth picks parents from the current population, the child lives, joins
  it, and one individual dies: the ``worst`` (lowest fitness; ties: the oldest) or the ``oldest``.

"Best" sorts by fitness, ties going to the older individual (smaller id), so survival is
deterministic.

**Resume.** The run is a pure function of its config: conceptions depend only on the seed, the
place of the child and the population it is conceived from, and that population only on the
stored individuals. So :func:`evolve` simply walks the run from the start: individuals already in
the store are taken from it (their stored genome is checked against the re-conceived one), the
others live and are committed one by one as they finish. A run killed at any moment and started
again therefore loses nothing, duplicates nothing, and ends exactly where an uninterrupted run
ends. Infancies resume in their middle: when it passes a multiple of
``execution.infancy_checkpoint_every`` evaluations a life stops at a checkpoint, the main
process stores it (:mod:`ecosystem.life.life_checkpoint`) and lets it go on, and a resumed run
starts each unfinished life from its stored checkpoint (checked to be the same genotype).

**Parallelism.** Generational runs let all children of a generation live in parallel, each life
in parts (each half of the evaluations it has left) that run in whichever worker is free, the
life with the most work left first (:mod:`ecosystem.life.parallel_lives`; each part runs its
episodes in its worker). Steady-state runs have one birth at a time; the child's infancy runs
in the main process and its learner batches go through the executor.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor, Future
from dataclasses import dataclass
from typing import Protocol, TypeVar

import numpy as np

from ecosystem.experiment.config import EvolveConfig
from ecosystem.experiment.run_rows import GenerationRow, IndividualRow
from ecosystem.experiment.store import RunStore
from ecosystem.experiment.store_error import StoreError
from ecosystem.life.individual import Conception, LifeSettings
from ecosystem.life.inheritance import Parent, parent_from_row
from ecosystem.life.life_checkpoint import LifeCheckpoint, checkpoint_from_row, checkpoint_row
from ecosystem.life.parallel_lives import ParallelLives, next_store_point, slots_of
from genome.body_encoding import AnyBodyGenome

Signature = Callable[[AnyBodyGenome], frozenset[str]]
"""A set describing a body genome, for the diversity measure."""


class Ranked(Protocol):
    """Anything ranked by fitness, ties going to the older (smaller id)."""

    @property
    def id(self) -> int: ...

    @property
    def fitness(self) -> float: ...


RankedT = TypeVar("RankedT", bound=Ranked)


class Conceiver(Protocol):
    """Makes conceptions (see :class:`ecosystem.life.reproduction.Breeder`)."""

    def conceive_random(self, *, individual_id: int, generation: int, slot: int) -> Conception: ...

    def conceive_child(
        self,
        population: Sequence[Parent],
        *,
        individual_id: int,
        generation: int,
        slot: int,
    ) -> Conception: ...


class LiveFunction(Protocol):
    """:func:`ecosystem.life.individual.live`: a life, or a part of one when ``pause_at`` is
    given (then a :class:`LifeCheckpoint` may come back, and ``resume`` goes on from it)."""

    def __call__(
        self,
        conception: Conception,
        settings: LifeSettings,
        executor: Executor | None = ...,
        *,
        resume: LifeCheckpoint | None = ...,
        pause_at: int | None = ...,
    ) -> IndividualRow | LifeCheckpoint: ...


@dataclass(frozen=True, kw_only=True)
class RunProgress:
    """Reported after every birth (and once at the start, with what is already stored)."""

    generation: int
    births_done: int
    births_total: int
    best_fitness: float
    resumed: int
    """How many of ``births_done`` were found in the store rather than lived by this call of
    :func:`evolve`."""


RunProgressCallback = Callable[[RunProgress], None]
GenerationCallback = Callable[[GenerationRow], None]
"""Called with each generation's statistics right after the store committed them."""


def total_births(config: EvolveConfig) -> int:
    p = config.population
    if p.scheme == "steady-state":
        return p.mu + p.births
    return p.mu + p.generations * p.offspring


def life_settings(config: EvolveConfig) -> LifeSettings:
    return LifeSettings(
        root_seed=config.experiment.seed,
        inheritance=config.experiment.inheritance,
        brain=config.brain,
        infancy=config.infancy,
        episode=config.episode,
    )


# ----------------------------------------------------------------------------- statistics


def body_signature(genome: AnyBodyGenome) -> frozenset[str]:
    """The body as a set of ``"<slot path>:<module type>"`` entries (one per module gene; a CPPN
    body's genes are the tree it grows)."""
    from bodies.cppn_growth import grow_tree
    from genome.body import BodyGenome, iter_sites, path_name

    body = genome if isinstance(genome, BodyGenome) else grow_tree(genome)
    return frozenset(f"{path_name(s.path)}:{s.gene.module_type}" for s in iter_sites(body.root))


def diversity(bodies: Sequence[AnyBodyGenome], signature: Signature = body_signature) -> float:
    """Mean pairwise Jaccard distance between the bodies' signatures, in [0, 1].

    0 means every body is the same tree of modules; 1 means no two bodies share a module type at
    any slot path. A population of one has diversity 0.
    """
    sets = [signature(body) for body in bodies]
    distances = [
        1.0 - len(a & b) / len(a | b) if a | b else 0.0
        for a, b in itertools.combinations(sets, 2)
    ]
    return float(np.mean(distances)) if distances else 0.0


def generation_row(
    generation: int,
    population: Sequence[Parent],
    stored: dict[int, IndividualRow],
    births: int,
    signature: Signature,
) -> GenerationRow:
    """Statistics of ``population`` after ``generation``; ``births`` counts everyone so far."""
    fitness = np.array([parent.fitness for parent in population], dtype=float)
    best = best_of(population)
    evaluations = sum(stored[i].evaluations for i in range(1, births + 1))
    return GenerationRow(
        generation=generation,
        births=births,
        evaluations=int(evaluations),
        best=float(fitness.max()),
        mean=float(fitness.mean()),
        median=float(np.median(fitness)),
        diversity=diversity([parent.genotype.body for parent in population], signature),
        best_id=best.id,
        population=tuple(sorted(parent.id for parent in population)),
        finished_at=time.time(),
    )


def ranked(rows: Iterable[RankedT]) -> list[RankedT]:
    """Best first: higher fitness, then older (smaller id)."""
    return sorted(rows, key=lambda row: (-row.fitness, row.id))


def best_of(rows: Iterable[RankedT]) -> RankedT:
    return ranked(rows)[0]


def survivors(
    scheme: str, mu: int, parents: Sequence[RankedT], children: Sequence[RankedT]
) -> list[RankedT]:
    """The next generation of a generational scheme (``plus`` or ``comma``)."""
    pool = list(children) if scheme == "comma" else [*parents, *children]
    return sorted(ranked(pool)[:mu], key=lambda row: row.id)


def dies(death: str, population: Sequence[RankedT]) -> RankedT:
    """Who dies after a steady-state birth: the ``worst`` (ties: oldest) or the ``oldest``."""
    if death == "oldest":
        return min(population, key=lambda row: row.id)
    return min(population, key=lambda row: (row.fitness, row.id))


# ----------------------------------------------------------------------------- the run


@dataclass(kw_only=True)
class _EvolutionRun:
    """A run as this process walks it (from its start, taking what the store holds): what it
    needs, and its counters."""

    config: EvolveConfig
    store: RunStore
    conceiver: Conceiver
    live: LiveFunction
    executor: Executor | None
    progress: RunProgressCallback | None
    on_generation: GenerationCallback | None
    signature: Signature
    stored: dict[int, IndividualRow]
    generations_stored: set[int]
    births_total: int
    checkpoints: dict[int, LifeCheckpoint]
    """The infancy checkpoints found in the store when this process began the run (where
    unfinished lives resume); a life's later checkpoints go to the store and straight on to its
    next part."""
    resumed: int = 0
    best_fitness: float = float("-inf")

    @property
    def settings(self) -> LifeSettings:
        return life_settings(self.config)

    def report(self, generation: int) -> None:
        if self.progress is not None:
            self.progress(
                RunProgress(
                    generation=generation,
                    births_done=len(self.stored),
                    births_total=self.births_total,
                    best_fitness=self.best_fitness,
                    resumed=self.resumed,
                )
            )

    def commit(self, row: IndividualRow, generation: int) -> None:
        self.store.add_individual(row)  # drops its checkpoint in the same transaction
        self.stored[row.id] = row
        self.checkpoints.pop(row.id, None)
        self.best_fitness = max(self.best_fitness, row.fitness)
        self.report(generation)

    def known(self, conception: Conception) -> IndividualRow | None:
        """The stored row of ``conception``, checked to be the same genotype."""
        row = self.stored.get(conception.id)
        if row is None:
            return None
        same = (
            (row.body_genome, row.brain_genome) == conception.genotype_json
            and row.parents == conception.parents
            and (row.generation, row.slot) == (conception.generation, conception.slot)
        )
        if not same:
            raise StoreError(
                f"{self.store.directory}: stored individual {row.id} differs from the one "
                "this run conceives again: the run was made by different code or config"
            )
        return row

    def parent(self, conception: Conception) -> Parent:
        """The lived individual of ``conception`` as a parent."""
        row = self.stored[conception.id]
        return parent_from_row(row, conception.genotype, self.config.experiment.inheritance)

    def live_all(self, conceptions: Sequence[Conception], generation: int) -> list[Parent]:
        """All ``conceptions`` as parents: stored ones, and the others lived in parallel, in
        parts (:mod:`ecosystem.life.parallel_lives`)."""
        pending = [c for c in conceptions if self.known(c) is None]
        if self.executor is None or len(pending) <= 1:
            for conception in pending:
                self.commit(self.live_here(conception), generation)
        else:
            ParallelLives(
                submit=self.submit_part,
                budget=self.config.infancy.evaluations,
                store_every=self.config.execution.infancy_checkpoint_every,
                slots=slots_of(self.executor),
                keep_checkpoint=self.keep_checkpoint,
                commit=lambda row: self.commit(row, generation),
            ).run([(c, self.checkpoint_of(c)) for c in pending])
        return [self.parent(c) for c in conceptions]

    def live_here(self, conception: Conception) -> IndividualRow:
        """The life of ``conception`` in this process (its batches through the executor), part
        after part, each checkpoint stored."""
        resume = self.checkpoint_of(conception)
        while True:
            result = self.live(conception, self.settings, self.executor, resume=resume,
                               pause_at=self.pause_at(resume))
            if not isinstance(result, LifeCheckpoint):
                return result
            self.keep_checkpoint(result)
            resume = result

    def submit_part(
        self, conception: Conception, resume: LifeCheckpoint | None, pause_at: int | None
    ) -> Future[IndividualRow | LifeCheckpoint]:
        """The part of the life of ``conception`` from ``resume`` to ``pause_at``, in a worker."""
        assert self.executor is not None
        return self.executor.submit(self.live, conception, self.settings, resume=resume,
                                    pause_at=pause_at)

    def pause_at(self, resume: LifeCheckpoint | None) -> int | None:
        """Where the next part of a life lived here stops: the next multiple of
        ``execution.infancy_checkpoint_every`` (None: it runs to its end)."""
        return next_store_point(resume.evaluations if resume is not None else 0,
                                self.config.execution.infancy_checkpoint_every)

    def keep_checkpoint(self, checkpoint: LifeCheckpoint) -> None:
        """Store the checkpoint of a life's finished part (replacing its previous one)."""
        self.store.save_checkpoint(checkpoint_row(checkpoint))

    def checkpoint_of(self, conception: Conception) -> LifeCheckpoint | None:
        """The stored checkpoint of ``conception``, checked to be the same genotype."""
        checkpoint = self.checkpoints.get(conception.id)
        if checkpoint is None:
            return None
        if (checkpoint.body_json, checkpoint.brain_json) != conception.genotype_json:
            raise StoreError(
                f"{self.store.directory}: the infancy checkpoint of individual {conception.id} "
                "is of another genotype than the one this run conceives again: the run was "
                "made by different code or config"
            )
        return checkpoint

    def close_generation(self, generation: int, population: Sequence[Parent], births: int) -> None:
        """Store the statistics of ``generation`` (once); ``births``: the last id born so far."""
        if generation in self.generations_stored:
            return
        row = generation_row(generation, population, self.stored, births, self.signature)
        self.store.add_generation(row)
        self.generations_stored.add(generation)
        if self.on_generation is not None:
            self.on_generation(row)


def evolve(
    config: EvolveConfig,
    store: RunStore,
    *,
    conceiver: Conceiver,
    live: LiveFunction,
    executor: Executor | None = None,
    progress: RunProgressCallback | None = None,
    on_generation: GenerationCallback | None = None,
    signature: Signature = body_signature,
) -> list[IndividualRow]:
    """Run (or resume) the evolution of ``config`` into ``store``; the final population.
    ``on_generation`` is called with each generation this call stores."""
    stored = {row.id: row for row in store.individuals()}
    run = _EvolutionRun(
        config=config,
        store=store,
        conceiver=conceiver,
        live=live,
        executor=executor,
        progress=progress,
        on_generation=on_generation,
        signature=signature,
        stored=stored,
        generations_stored={g.generation for g in store.generations()},
        checkpoints={
            key: checkpoint_from_row(row, str(store.directory))
            for key, row in store.checkpoints().items()
        },
        births_total=total_births(config),
        resumed=len(stored),
        best_fitness=max((row.fitness for row in stored.values()), default=float("-inf")),
    )
    run.report(0)
    population = _initial_population(run)
    if config.population.scheme == "steady-state":
        population = _steady_state(run, population)
    else:
        population = _generational(run, population)
    return [stored[parent.id] for parent in population]


def _initial_population(run: _EvolutionRun) -> list[Parent]:
    conceptions = [
        run.conceiver.conceive_random(individual_id=slot + 1, generation=0, slot=slot)
        for slot in range(run.config.population.mu)
    ]
    population = run.live_all(conceptions, 0)
    run.close_generation(0, population, run.config.population.mu)
    return population


def _generational(run: _EvolutionRun, population: list[Parent]) -> list[Parent]:
    p = run.config.population
    next_id = p.mu + 1
    for generation in range(1, p.generations + 1):
        conceptions = []
        for slot in range(p.offspring):
            conceptions.append(
                run.conceiver.conceive_child(
                    population, individual_id=next_id, generation=generation, slot=slot
                )
            )
            next_id += 1
        children = run.live_all(conceptions, generation)
        population = survivors(p.scheme, p.mu, population, children)
        run.close_generation(generation, population, next_id - 1)
    return population


def _steady_state(run: _EvolutionRun, population: list[Parent]) -> list[Parent]:
    p = run.config.population
    for birth in range(p.births):
        generation, slot = 1 + birth // p.offspring, birth % p.offspring
        conception = run.conceiver.conceive_child(
            population, individual_id=p.mu + birth + 1, generation=generation, slot=slot
        )
        if run.known(conception) is None:
            run.commit(run.live_here(conception), generation)
        population = [*population, run.parent(conception)]
        dead = dies(p.death, population)
        population = [parent for parent in population if parent.id != dead.id]
        if slot == p.offspring - 1 or birth == p.births - 1:
            run.close_generation(generation, population, p.mu + birth + 1)
    return population


__all__ = [
    "Conceiver",
    "GenerationCallback",
    "LiveFunction",
    "Ranked",
    "RunProgress",
    "RunProgressCallback",
    "best_of",
    "body_signature",
    "dies",
    "diversity",
    "evolve",
    "generation_row",
    "life_settings",
    "ranked",
    "survivors",
    "total_births",
]
