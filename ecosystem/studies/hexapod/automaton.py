"""The pure automaton experiment of paper 002 (sec. 4): evolve a lookup table whose legs fall
into the tripod gait from (almost) every initial configuration, with no physics.

Fitness (eqs. 1-2): the fraction of the I = S^6 initial configurations (4096 for the 4-zone
discretization) from which the tripod gait (:mod:`ecosystem.studies.hexapod.tripod`) has
emerged after T = 50 synchronous updates. The best possible value with shared left-right tables
is 1 - S^3 / S^6 = 0.984375: the S^3 left-right symmetric configurations stay symmetric under
identical pair controllers and a tripod is not symmetric (the paper's phi_tripod reaches 0.984).

Search: the GA (:class:`learners.table_ga.TableGA`, the paper's P, G, K, pm) selects on eq. 1
first. Eq. 1 is 0 for all but about 6e-8 of random tables (no tripod cycle at all, see
:mod:`ecosystem.studies.hexapod.stepping`), so on eq. 1 alone (``shaping="none"``) the GA
has nothing to climb and stays at 0. With ``shaping="stepping"`` (the default) ties in eq. 1
are broken by :func:`~ecosystem.studies.hexapod.stepping.stepping_credit` (in [0, 1]): the
selection value is ``eq1 + credit / (2 I)``, and eq. 1 moves in steps of 1 / I, so a table
with a higher eq. 1 always ranks first. The number reported is eq. 1 alone, of the best table.
From random tables the GA first makes legs step on from the stance configurations, falls on a
tripod cycle, and from then on climbs on eq. 1 itself (docs/results.md, "Paper 002").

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

from brains.automaton import (
    N_LEGS,
    AutomatonError,
    Discretization,
    all_configurations,
    discretization,
    step_states,
)
from ecosystem.studies.hexapod.stepping import stepping_credit
from ecosystem.studies.hexapod.tripod import max_period, tripod_on_cycle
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
    shaping: str = "stepping"
    """How ties in eq. 1 are broken: ``"stepping"`` (the stepping credit) or ``"none"``."""

    def __post_init__(self) -> None:
        if self.shaping not in SHAPINGS:
            raise AutomatonError(
                f"unknown shaping {self.shaping!r} (known: {', '.join(SHAPINGS)})")


SHAPINGS: tuple[str, ...] = ("stepping", "none")
"""The tie-breakers of :class:`AutomatonSettings`."""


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


def tripod_fitness(tables: np.ndarray, disc: Discretization, steps: int) -> np.ndarray:
    """Eq. 1 for each of the (P, table_size) ``tables``: (P,) fractions of initial
    configurations from which the tripod has emerged after ``steps`` updates. Each table's
    distinct configurations at step ``steps`` are judged once.
    """
    tables = np.atleast_2d(np.asarray(tables, dtype=np.int64))
    maps = transition_maps(tables, disc)
    configs = all_configurations(disc)
    codes = np.broadcast_to(np.arange(maps.shape[1]), maps.shape).copy()
    for _ in range(steps):
        codes = np.take_along_axis(maps, codes, axis=1)
    fitness = np.empty(len(tables))
    for p, (table_map, final) in enumerate(zip(maps, codes, strict=True)):
        distinct, inverse = np.unique(final, return_inverse=True)
        window = [distinct]
        for _ in range(max_period(disc)):
            window.append(table_map[window[-1]])
        states = configs[np.stack(window)]                      # (L + 1, distinct, 6)
        fitness[p] = tripod_on_cycle(states, disc)[inverse].mean()
    return fitness


def selection_fitness(
    tables: np.ndarray, disc: Discretization, steps: int, shaping: str
) -> tuple[np.ndarray, np.ndarray]:
    """(eq. 1, the value the GA ranks by) for each of ``tables`` (module doc)."""
    fitness = tripod_fitness(tables, disc, steps)
    if shaping == "none":
        return fitness, fitness
    ties = stepping_credit(tables, disc) / (2 * disc.n_states**N_LEGS)
    return fitness, fitness + ties


@dataclass(frozen=True, kw_only=True)
class AutomatonResult:
    """One GA run: the best table, its fitness, when it was first reached, the history."""

    seed: int
    best_fitness: float
    """Eq. 1 of the best table."""
    best_table: np.ndarray
    generation_reached: int
    """First generation (0-based) whose best member had the final best eq. 1."""
    best_per_generation: list[float] = field(default_factory=list)
    """Eq. 1 of the best table so far, per generation."""
    mean_per_generation: list[float] = field(default_factory=list)
    """Mean eq. 1 of the tables evaluated in each generation."""
    first_tripod_generation: int = -1
    """First generation with eq. 1 > 0 (-1: never)."""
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
    bests: list[float] = []
    means: list[float] = []
    for generation in range(settings.generations):
        batch = learner.ask()
        fitness, selection = selection_fitness(np.stack(batch), disc, settings.steps,
                                               settings.shaping)
        learner.tell(batch, [float(v) for v in selection])
        bests.append(max([float(fitness.max()), *bests[-1:]]))
        means.append(float(fitness.mean()))
        if progress is not None:
            progress(generation + 1, bests[-1])
    best = learner.best
    assert best is not None
    best_table = np.asarray(best.parameters)
    best_fitness = float(tripod_fitness(best_table, disc, settings.steps)[0])
    return AutomatonResult(
        seed=seed, best_fitness=best_fitness, best_table=best_table,
        generation_reached=bests.index(max(bests)), best_per_generation=bests,
        mean_per_generation=means,
        first_tripod_generation=next((g for g, b in enumerate(bests) if b > 0), -1),
        evaluations=learner.evaluations, wall_s=time.perf_counter() - started,
    )


__all__ = [
    "SHAPINGS",
    "AutomatonResult",
    "AutomatonSettings",
    "encode",
    "evolve_tripod",
    "selection_fitness",
    "transition_maps",
    "tripod_fitness",
]
