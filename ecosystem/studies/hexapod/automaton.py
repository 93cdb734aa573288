"""The pure automaton experiment of paper 002 (sec. 4): evolve a lookup table whose legs fall
into the tripod gait from (almost) every initial configuration, with no physics.

Fitness (eqs. 1-2): the fraction of the I = S^6 initial configurations (4096 for the 4-zone
discretization) from which the tripod gait (:mod:`ecosystem.studies.hexapod.tripod`) has
emerged after T = 50 synchronous updates. The best possible value with shared left-right tables
is 1 - S^3 / S^6 = 0.984375: the S^3 left-right symmetric configurations stay symmetric under
identical pair controllers and a tripod is not symmetric (the paper's phi_tripod reaches 0.984).

Search: the GA (:class:`learners.table_ga.TableGA`) selects on eq. 1 plus the mean of the graded
:func:`~ecosystem.studies.hexapod.tripod.tripod_score` (in [0, 2], and 2 exactly where every
initial configuration reaches the tripod). Eq. 1 alone is 0 for every random table (the legs of
a tripod set must agree at every step of a cycle: a random table almost never makes them), so
a GA on it alone has nothing to climb; the graded part gives partial credit on the way. From
random tables the GA still stays at eq. 1 = 0 (README); started from the hand-designed
phase-locking table (:func:`brains.ca_tables.phase_locking_table`, eq. 1 = 0.19) it reaches
the maximum, 0.984375.

Speed: a table's whole transition map over the I configurations is computed once
(:func:`transition_maps`, vectorized over the population), then every initial configuration is
advanced T steps by integer gathers on configuration codes; only the last
``max_period + 1`` configurations are decoded to check the tripod.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from brains.automaton import N_LEGS, Discretization, all_configurations, discretization, step_states
from ecosystem.studies.hexapod.tripod import max_period, tripod_on_cycle, tripod_score
from learners import make_learner
from learners.table_ga import TableGA


@dataclass(frozen=True, kw_only=True)
class AutomatonSettings:
    """Paper 002 sec. 4: 4-zone, T = 50, and the GA's P = 50, G = 150, K = 15, pm = 0.005."""

    discretization: str = "4-zone"
    steps: int = 50
    population: int = 50
    generations: int = 150
    keep: int = 15
    mutation_rate: float = 0.005
    start_table: tuple[int, ...] = ()
    """A table the first generation starts from (x0 and its mutants); empty: random tables."""


def encode(states: np.ndarray, disc: Discretization) -> np.ndarray:
    """Configuration codes (leg 0 most significant) of (..., 6) states."""
    codes = np.zeros(states.shape[:-1], dtype=np.int64)
    for leg in range(N_LEGS):
        codes = codes * disc.n_states + states[..., leg]
    return codes


def transition_maps(tables: np.ndarray, disc: Discretization) -> np.ndarray:
    """(P, I): the code each configuration code goes to, for each of the P tables."""
    configs = all_configurations(disc)
    states = np.broadcast_to(configs, (tables.shape[0], *configs.shape))
    return encode(step_states(tables, states, disc), disc)


def tripod_fitness(
    tables: np.ndarray, disc: Discretization, steps: int
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 1 for each of the (P, table_size) ``tables``, and its graded form.

    Returns (fitness, graded), both (P,): the fraction of initial configurations from which the
    tripod has emerged after ``steps`` updates, and the mean of
    :func:`~ecosystem.studies.hexapod.tripod.tripod_score` over them (1 exactly where the
    fitness is 1). Each table's distinct configurations at step ``steps`` are judged once.
    """
    tables = np.atleast_2d(np.asarray(tables, dtype=np.int64))
    maps = transition_maps(tables, disc)
    configs = all_configurations(disc)
    codes = np.broadcast_to(np.arange(maps.shape[1]), maps.shape).copy()
    for _ in range(steps):
        codes = np.take_along_axis(maps, codes, axis=1)
    fitness, graded = np.empty(len(tables)), np.empty(len(tables))
    for p, (table_map, final) in enumerate(zip(maps, codes, strict=True)):
        distinct, inverse = np.unique(final, return_inverse=True)
        window = [distinct]
        for _ in range(max_period(disc)):
            window.append(table_map[window[-1]])
        states = configs[np.stack(window)]                      # (L + 1, distinct, 6)
        fitness[p] = tripod_on_cycle(states, disc)[inverse].mean()
        graded[p] = tripod_score(states, disc)[inverse].mean()
    return fitness, graded


@dataclass(frozen=True, kw_only=True)
class AutomatonResult:
    """One GA run: the best table, its fitness, when it was first reached, the history."""

    seed: int
    best_fitness: float
    best_table: np.ndarray
    generation_reached: int
    """First generation (0-based) whose best member had the final best fitness."""
    best_per_generation: list[float] = field(default_factory=list)
    mean_per_generation: list[float] = field(default_factory=list)
    evaluations: int = 0
    wall_s: float = 0.0


GenerationCallback = Callable[[int, float], None]
"""Progress: (generations done, best fitness so far)."""


def evolve_tripod(
    settings: AutomatonSettings, seed: int, progress: GenerationCallback | None = None
) -> AutomatonResult:
    """The GA of paper 002 sec. 3 on the tripod fitness; deterministic from ``seed``."""
    started = time.perf_counter()
    disc = discretization(settings.discretization)
    size = disc.table_size
    start = np.asarray(settings.start_table or np.zeros(size), dtype=np.int64)
    learner = make_learner(
        "ga", x0=start, bounds=(np.zeros(size), np.full(size, disc.n_outputs - 1)),
        rng=np.random.default_rng(seed), population=settings.population, keep=settings.keep,
        mutation_rate=settings.mutation_rate, start_from_x0=bool(settings.start_table),
    )
    assert isinstance(learner, TableGA)
    for generation in range(settings.generations):
        batch = learner.ask()
        fitness, graded = tripod_fitness(np.stack(batch), disc, settings.steps)
        learner.tell(batch, graded + fitness)
        if progress is not None:
            progress(generation + 1, learner.history[-1].best)
    best = learner.best
    assert best is not None
    bests = [g.best for g in learner.history]
    return AutomatonResult(
        seed=seed, best_fitness=best.fitness, best_table=np.asarray(best.parameters),
        generation_reached=bests.index(max(bests)), best_per_generation=bests,
        mean_per_generation=[g.mean for g in learner.history],
        evaluations=learner.evaluations, wall_s=time.perf_counter() - started,
    )


__all__ = [
    "AutomatonResult",
    "AutomatonSettings",
    "encode",
    "evolve_tripod",
    "transition_maps",
    "tripod_fitness",
]
