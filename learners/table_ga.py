"""The genetic algorithm over lookup tables of paper 002 (Barfoot, Earon, D'Eleuterio 2006, sec. 3).

A population of ``population`` (P) tables evolves generation by generation. The first
generation is P random tables (each entry uniform in ``[0, n_values)``; ``x0`` only gives the
table length). After a generation is told, the best ``keep`` (K) tables are copied unchanged into
the next one; the other P - K are children, each the single-site crossover of two different
parents drawn uniformly from the best K, then mutated: every entry, with probability
``mutation_rate`` (pm), is replaced by a uniform value (:mod:`genome.table`).

Candidates are int64 arrays. ``x0`` and ``bounds`` follow the vector learners' calling
convention: ``bounds = (zeros, full(n_values - 1))``, the same range for every entry.

``start_from_x0`` (default False): the first generation is ``x0`` and P - 1 mutants of it
(rate pm) instead of random tables: a search that refines a hand-designed table.

``reevaluate_elites`` (default False): in a deterministic simulation a kept table's fitness is
known, so each later ask holds only the P - K children; on hardware (the paper re-ran its best
K each generation, its feet wearing out) set it to ask all P. :attr:`TableGA.history` holds,
per generation, the best and the mean fitness of its P members.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from genome.table import TableGenome, crossover_table, mutate_table
from learners.base import LearnerError
from learners.common import AskTellLearner, check_rng, parse_options, require

NAME = "ga"


@dataclass(frozen=True, kw_only=True)
class TableGaOptions:
    """P, K, pm of paper 002 (sec. 3.1 defaults: P = 50, K = 15, pm = 0.005)."""

    population: int = 50
    keep: int = 15
    mutation_rate: float = 0.005
    reevaluate_elites: bool = False
    start_from_x0: bool = False

    def __post_init__(self) -> None:
        require(self.population >= 2, NAME, f"population must be >= 2, got {self.population}")
        require(2 <= self.keep <= self.population, NAME,
                f"keep must be in [2, population], got {self.keep}")
        require(0.0 <= self.mutation_rate <= 1.0, NAME,
                f"mutation_rate must be in [0, 1], got {self.mutation_rate}")


@dataclass(frozen=True)
class GenerationStats:
    """Best and mean fitness of one generation's P members."""

    best: float
    mean: float


class TableGA(AskTellLearner):
    """Elitist GA with single-site crossover among the best K (see the module doc)."""

    name = NAME

    def __init__(self, *, x0: Any, bounds: Any, rng: Any, **options: Any) -> None:
        super().__init__()
        self.options = parse_options(NAME, TableGaOptions, options)
        self._rng = check_rng(NAME, rng)
        self.size, self.n_values = _table_shape(x0, bounds)
        self._x0 = TableGenome.from_array("ga", self.n_values, np.asarray(x0).reshape(-1))
        self._elites: list[tuple[TableGenome, float]] = []
        self.history: list[GenerationStats] = []

    @property
    def generation(self) -> int:
        """Generations told so far."""
        return len(self.history)

    def _propose(self) -> list[TableGenome]:
        p, k = self.options.population, self.options.keep
        if not self._elites and self.options.start_from_x0:
            rate = self.options.mutation_rate
            return [self._x0] + [mutate_table(self._x0, self._rng, rate=rate)
                                 for _ in range(p - 1)]
        if not self._elites:
            return [self._random() for _ in range(p)]
        children = [self._child() for _ in range(p - k)]
        if self.options.reevaluate_elites:
            return [genome for genome, _ in self._elites] + children
        return children

    def _update(self, batch: list[TableGenome], fitness: np.ndarray) -> None:
        members = list(zip(batch, (float(f) for f in fitness), strict=True))
        if self._elites and not self.options.reevaluate_elites:
            members = self._elites + members
        order = sorted(range(len(members)), key=lambda i: -members[i][1])  # stable: first wins
        values = np.array([f for _, f in members])
        self.history.append(GenerationStats(best=float(values.max()), mean=float(values.mean())))
        self._elites = [members[i] for i in order[: self.options.keep]]

    def _random(self) -> TableGenome:
        values = self._rng.integers(0, self.n_values, size=self.size)
        return TableGenome.from_array("ga", self.n_values, values)

    def _child(self) -> TableGenome:
        first, second = self._rng.choice(len(self._elites), size=2, replace=False)
        crossed = crossover_table(self._elites[first][0], self._elites[second][0], self._rng)
        return mutate_table(crossed, self._rng, rate=self.options.mutation_rate)

    def _export(self, candidate: Any) -> np.ndarray:
        genome: TableGenome = candidate
        return genome.array()

    def _same(self, told: Any, asked: Any) -> bool:
        array = np.asarray(told)
        return array.shape == (self.size,) and bool(np.array_equal(array, asked.array()))


def _table_shape(x0: Any, bounds: Any) -> tuple[int, int]:
    """(table length, n_values) from ``x0`` and uniform integer bounds ``(0, n_values - 1)``."""
    try:
        size = int(np.asarray(x0).reshape(-1).size)
        low = np.asarray(bounds[0], dtype=float).reshape(-1)
        high = np.asarray(bounds[1], dtype=float).reshape(-1)
    except (TypeError, ValueError, IndexError) as error:
        raise LearnerError(f"learner {NAME!r}: x0/bounds are not numeric: {error}") from error
    if size == 0 or low.size != size or high.size != size:
        raise LearnerError(f"learner {NAME!r}: x0 and bounds must have the same, nonzero length")
    if not (np.all(low == 0) and np.all(high == high[0]) and high[0] >= 1
            and float(high[0]).is_integer()):
        raise LearnerError(
            f"learner {NAME!r}: bounds must be (0, n_values - 1) for every entry, integers"
        )
    return size, int(high[0]) + 1


__all__ = ["GenerationStats", "TableGA", "TableGaOptions"]
